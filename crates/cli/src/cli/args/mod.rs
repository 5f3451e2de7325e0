//! Command-line arguments (clap derive).
//!
//! Names follow resvg's and rsvg-convert's where they overlap: `-w`/`-h`/
//! `-z`, `--dpi`, `--background`, the font options, `--export-id`,
//! `--query-all`, `-` for standard input and output. Help is `--help`
//! (`-h` is the height). Modules: [`svg`] (reading and sizing an SVG),
//! [`fonts`], [`values`] (value parsers).
//!
//! Exit codes: 0 success, 1 any error (printed as `strokex: <file>:
//! <problem>`) or a comparison that failed, 2 usage errors (clap's) and
//! comparisons that could not be made (`compare`, `render --expect`).

pub mod fonts;
pub mod svg;
pub mod values;

use std::path::{Path, PathBuf};

use anyhow::{anyhow, Result};
use clap::{Args, Parser, Subcommand, ValueEnum};
use strokex::DEFAULT_TOLERANCE;

pub use svg::{is_stdio, SvgArgs};
use values::{parse_color, parse_shard, parse_share, parse_tolerance, Shard};

#[derive(Debug, Parser)]
#[command(
    name = "strokex",
    version,
    about = "Headless SVG-to-raster renderer built on GPU stroke expansion",
    disable_help_flag = true
)]
pub struct Cli {
    #[command(flatten)]
    pub global: GlobalArgs,
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Args)]
pub struct GlobalArgs {
    /// Print what happens (backend, sizes, timings) on stderr.
    #[arg(short, long, global = true, conflicts_with = "quiet")]
    pub verbose: bool,
    /// Silence warnings (errors are still printed).
    #[arg(short, long, global = true)]
    pub quiet: bool,
    /// Print help (`-h` is the height, as in resvg and rsvg-convert).
    #[arg(long, global = true, action = clap::ArgAction::Help)]
    pub help: Option<bool>,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Render an SVG to a PNG, or many SVGs into a folder with `-o DIR`
    /// (strokes expanded and rasterized on the GPU or by the CPU twins).
    #[command(disable_help_flag = true)]
    Render(RenderArgs),
    /// Compare two PNGs pixel by pixel; exit 0 when they match, 1 when they
    /// differ beyond the thresholds (and write a diff image), 2 when they
    /// cannot be compared.
    #[command(disable_help_flag = true)]
    Compare(CompareArgs),
    /// Print what a scene holds and which pipeline stages it needs.
    #[command(disable_help_flag = true)]
    Info(InfoArgs),
    /// Expand the strokes of an SVG into fill outlines (JSON or SVG).
    #[command(disable_help_flag = true)]
    Expand(ExpandArgs),
}

/// Which implementation expands strokes and rasterizes: the GPU kernels
/// or their CPU twins (a scene expanded on the GPU is rasterized there
/// too). `-v` prints the choice and the adapter.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum, Default)]
pub enum Backend {
    /// A hardware GPU when there is one, else the CPU twin (a software
    /// Vulkan driver such as lavapipe is slower than the CPU twin).
    #[default]
    Auto,
    /// The GPU kernels on any wgpu adapter, lavapipe included; an error
    /// without one, never a silent fallback.
    Gpu,
    /// The CPU twin.
    Cpu,
}

impl From<Backend> for strokex::Backend {
    fn from(b: Backend) -> Self {
        match b {
            Backend::Auto => strokex::Backend::Auto,
            Backend::Gpu => strokex::Backend::Gpu,
            Backend::Cpu => strokex::Backend::Cpu,
        }
    }
}

/// `strokex render`: `IN.svg OUT.png` (single file; `-` for standard input
/// or output), `INPUT... -o OUTDIR` (batch: files and folders, searched
/// recursively for `*.svg` and `*.svgz`), `--query-all IN.svg`, or
/// `--list-fonts`.
#[derive(Debug, Args)]
pub struct RenderArgs {
    /// `IN.svg OUT.png` (`-` reads standard input, or writes standard
    /// output), or with `-o DIR`: input SVG files and folders.
    #[arg(value_name = "PATH", required_unless_present_any = ["list_fonts", "files_from"], num_args = 1..)]
    pub paths: Vec<PathBuf>,
    /// Batch mode: render every input into this folder, mirroring the
    /// structure of input folders (created as needed).
    #[arg(
        short = 'o',
        long = "out-dir",
        value_name = "OUTDIR",
        help_heading = "Batch"
    )]
    pub out_dir: Option<PathBuf>,
    /// Batch mode: number of files rendered in parallel (default: every core).
    #[arg(short = 'j', long, value_name = "N", value_parser = clap::value_parser!(u32).range(1..), requires = "out_dir", help_heading = "Batch")]
    pub jobs: Option<u32>,
    /// Batch mode: leave outputs that already exist alone (counted as skipped).
    #[arg(long, requires = "out_dir", help_heading = "Batch")]
    pub skip_existing: bool,
    /// Batch mode: read more inputs from FILE, one path a line (`-`:
    /// standard input); each is mirrored under OUTDIR by its path as listed.
    #[arg(
        long,
        value_name = "FILE",
        requires = "out_dir",
        help_heading = "Batch"
    )]
    pub files_from: Option<PathBuf>,
    /// Batch mode: render only shard K of N (1 <= K <= N) of the sorted
    /// inputs, so N machines or jobs split one conversion.
    #[arg(long, value_name = "K/N", value_parser = parse_shard, requires = "out_dir", help_heading = "Batch")]
    pub shard: Option<Shard>,
    /// After writing OUT.png, compare it with this golden PNG (as `strokex
    /// compare GOLDEN OUT.png`): exit 1 beyond the thresholds or when the
    /// golden is missing, 2 when it cannot be compared; refused (exit 2)
    /// when OUT.png is the golden itself.
    #[arg(
        long,
        value_name = "GOLDEN.png",
        conflicts_with = "out_dir",
        help_heading = "Golden images"
    )]
    pub expect: Option<PathBuf>,
    /// With --expect: write the golden when it is missing or differs (also
    /// with STROKEX_UPDATE_GOLDEN=1), and say which.
    #[arg(long, requires = "expect", help_heading = "Golden images")]
    pub update: bool,
    /// Print `id,x,y,w,h` for every element with an id (SVG units), as
    /// resvg does, and render nothing.
    #[arg(long, conflicts_with_all = ["out_dir", "expect", "export_id", "export_area_drawing"])]
    pub query_all: bool,
    /// Print the generic font families and every font face loaded (with
    /// the font options given), and render nothing.
    #[arg(long, conflicts_with_all = ["out_dir", "expect", "query_all"], help_heading = "Fonts")]
    pub list_fonts: bool,
    #[command(flatten)]
    pub thresholds: CompareOptions,
    #[command(flatten)]
    pub opts: RenderOptions,
}

impl RenderArgs {
    /// The single-file form `IN.svg OUT.png`: no `-o`, two paths, the
    /// second ending in `.png` or `-`, the first not a folder.
    pub fn single(&self) -> Option<(&PathBuf, &PathBuf)> {
        if self.query_all || self.list_fonts {
            return None;
        }
        match (&self.out_dir, self.paths.as_slice()) {
            (None, [input, output])
                if !input.is_dir()
                    && (is_stdio(output)
                        || output
                            .extension()
                            .is_some_and(|e| e.eq_ignore_ascii_case("png"))) =>
            {
                Some((input, output))
            }
            _ => None,
        }
    }

    /// A usage error when the paths fit none of the forms.
    pub fn usage_error(&self) -> Option<String> {
        if self.list_fonts {
            return (!self.paths.is_empty())
                .then(|| "--list-fonts takes no input or output".to_string());
        }
        if self.query_all {
            return (self.paths.len() != 1)
                .then(|| "--query-all takes one input: `--query-all IN.svg`".to_string());
        }
        if self.out_dir.is_some() || self.single().is_some() {
            return None;
        }
        Some(match self.paths.as_slice() {
            [_] => "missing the output: give `IN.svg OUT.png`, or `INPUT... -o OUTDIR` \
                    to render files and folders into a folder"
                .to_string(),
            [input, _] if input.is_dir() => format!(
                "{} is a folder: to render folders, give an output folder with `-o OUTDIR`",
                input.display()
            ),
            [_, output] => format!(
                "output {} does not end in .png: give `IN.svg OUT.png` (`-` for standard \
                 output), or `INPUT... -o OUTDIR` to render several files",
                output.display()
            ),
            _ => "several inputs need an output folder: `INPUT... -o OUTDIR`".to_string(),
        })
    }

    /// Whether to update goldens: `--update` or `STROKEX_UPDATE_GOLDEN`
    /// set to `1`, `true` or `yes`.
    pub fn update_golden(&self) -> bool {
        self.update
            || std::env::var("STROKEX_UPDATE_GOLDEN").is_ok_and(|v| {
                matches!(v.trim().to_ascii_lowercase().as_str(), "1" | "true" | "yes")
            })
    }
}

/// How each file is drawn (the same for every file of a batch).
#[derive(Debug, Args, Clone)]
pub struct RenderOptions {
    #[command(flatten)]
    pub svg: SvgArgs,
    /// Flattening tolerance in device pixels (finite, > 0).
    #[arg(long, value_name = "PX", default_value_t = DEFAULT_TOLERANCE, value_parser = parse_tolerance, allow_negative_numbers = true)]
    pub tolerance: f32,
    /// Where strokes are expanded: `gpu` (any adapter, lavapipe included;
    /// an error without one), `cpu` (the CPU twin) or `auto` (a hardware GPU
    /// if there is one, else the CPU twin). Rasterizing follows: on the GPU
    /// for scenes expanded there, unless a scene is too large for it.
    #[arg(long, value_enum, default_value_t = Backend::Auto)]
    pub backend: Backend,
    /// Background colour under the scene: any CSS colour (white,
    /// cornflowerblue, #rgba, rgb(255 0 0 / 50%), ...); transparent when
    /// absent.
    #[arg(long, value_name = "COLOR", value_parser = parse_color)]
    pub background: Option<[u8; 4]>,
    /// Render only the element with this id, on an image of its bounding
    /// box (sizes apply to the box).
    #[arg(long, value_name = "ID", conflicts_with = "export_area_drawing")]
    pub export_id: Option<String>,
    /// Crop the image to the drawing's bounding box.
    #[arg(long)]
    pub export_area_drawing: bool,
}

impl RenderOptions {
    /// The area to render.
    pub fn area(&self) -> strokex::Area {
        match (&self.export_id, self.export_area_drawing) {
            (Some(id), _) => strokex::Area::Element(id.clone()),
            (None, true) => strokex::Area::Drawing,
            (None, false) => strokex::Area::Page,
        }
    }

    /// The library options for rendering `input`.
    pub fn options_for(&self, input: &Path) -> Result<strokex::Options> {
        Ok(strokex::Options {
            tolerance: self.tolerance,
            backend: self.backend.into(),
            background: self.background,
            area: self.area(),
            ..self.svg.options_for(input)?
        })
    }
}

/// `strokex expand IN.svg -o OUT.json|OUT.svg`.
#[derive(Debug, Args)]
pub struct ExpandArgs {
    /// Input SVG file.
    pub input: PathBuf,
    /// Output file: `.json` (outlines as data) or `.svg` (outlines drawn).
    #[arg(short, long, value_name = "OUT")]
    pub output: PathBuf,
    #[command(flatten)]
    pub svg: SvgArgs,
    /// Flattening tolerance in device pixels (finite, > 0).
    #[arg(long, value_name = "PX", default_value_t = DEFAULT_TOLERANCE, value_parser = parse_tolerance, allow_negative_numbers = true)]
    pub tolerance: f32,
    /// Which stroke expansion runs: `gpu` (any adapter, lavapipe included;
    /// an error without one), `cpu` (the CPU twin) or `auto` (a hardware GPU
    /// if there is one, else the CPU twin).
    #[arg(long, value_enum, default_value_t = Backend::Auto)]
    pub backend: Backend,
}

impl ExpandArgs {
    /// The library options for expanding the input.
    pub fn options(&self) -> Result<strokex::Options> {
        Ok(strokex::Options {
            tolerance: self.tolerance,
            backend: self.backend.into(),
            ..self.svg.options_for(&self.input)?
        })
    }
}

/// What `expand -o` asks for, from its extension.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ExpandFormat {
    Json,
    Svg,
}

impl ExpandFormat {
    pub fn from_path(p: &Path) -> Result<ExpandFormat> {
        match p
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase)
            .as_deref()
        {
            Some("json") => Ok(ExpandFormat::Json),
            Some("svg") => Ok(ExpandFormat::Svg),
            _ => Err(anyhow!("{}: output must end in .json or .svg", p.display())),
        }
    }
}

/// `strokex compare EXPECTED.png ACTUAL.png`.
#[derive(Debug, Args)]
pub struct CompareArgs {
    /// The reference PNG.
    pub expected: PathBuf,
    /// The PNG to check.
    pub actual: PathBuf,
    #[command(flatten)]
    pub thresholds: CompareOptions,
}

/// Comparison thresholds and the diff image (`compare`, `render --expect`).
#[derive(Debug, Args, Clone, PartialEq)]
pub struct CompareOptions {
    /// A pixel differs when some RGBA channel differs by more than N (0..=255).
    #[arg(long, value_name = "N", default_value_t = 1)]
    pub channel_tolerance: u8,
    /// The share of pixels allowed to differ (0..=1).
    #[arg(long, value_name = "F", default_value_t = 0.0, value_parser = parse_share)]
    pub max_diff_share: f64,
    /// Where to write the diff image when the images differ beyond the
    /// thresholds [default: next to ACTUAL as `<stem>.diff.png`].
    #[arg(long, value_name = "OUT.png")]
    pub diff: Option<PathBuf>,
}

#[derive(Debug, Args)]
pub struct InfoArgs {
    /// Input SVG file.
    pub input: PathBuf,
    #[command(flatten)]
    pub svg: SvgArgs,
    /// Print JSON instead of text.
    #[arg(long)]
    pub json: bool,
    /// The backend whose choices to list (where expansion and rasterizing
    /// would run, and why): `gpu`, `cpu` or `auto`, as for `render`.
    #[arg(long, value_enum, default_value_t = Backend::Auto)]
    pub backend: Backend,
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::CommandFactory;

    #[test]
    fn clap_definition_is_consistent() {
        Cli::command().debug_assert();
    }

    #[test]
    fn format_from_extension() {
        assert_eq!(
            ExpandFormat::from_path(Path::new("a.json")).unwrap(),
            ExpandFormat::Json
        );
        assert_eq!(
            ExpandFormat::from_path(Path::new("a.SVG")).unwrap(),
            ExpandFormat::Svg
        );
        assert!(ExpandFormat::from_path(Path::new("a.png")).is_err());
        assert!(ExpandFormat::from_path(Path::new("noext")).is_err());
    }

    #[test]
    fn zoom_conflicts_with_width() {
        let r = Cli::try_parse_from(["strokex", "info", "a.svg", "--zoom", "2", "--width", "10"]);
        assert!(r.is_err());
    }

    #[test]
    fn defaults() {
        let cli = Cli::try_parse_from(["strokex", "render", "a.svg", "b.png"]).unwrap();
        let Command::Render(r) = cli.command else {
            panic!("not render")
        };
        assert_eq!(r.opts.tolerance, DEFAULT_TOLERANCE);
        assert_eq!(r.opts.backend, Backend::Auto);
        assert_eq!(r.opts.svg, SvgArgs::default());
        assert_eq!(r.thresholds.channel_tolerance, 1);
        assert_eq!(r.thresholds.max_diff_share, 0.0);
        assert_eq!(
            r.single().map(|(i, o)| (i.clone(), o.clone())),
            Some(("a.svg".into(), "b.png".into()))
        );
        assert!(r.usage_error().is_none());
    }

    #[test]
    fn render_forms() {
        let parse = |args: &[&str]| {
            let mut v = vec!["strokex", "render"];
            v.extend_from_slice(args);
            match Cli::try_parse_from(v).map(|c| c.command) {
                Ok(Command::Render(r)) => Ok(r),
                Ok(_) => panic!("not render"),
                Err(e) => Err(e),
            }
        };
        let r = parse(&["a.svg", "b.svg", "-o", "out"]).unwrap();
        assert!(r.single().is_none() && r.usage_error().is_none());
        assert_eq!(r.paths.len(), 2);
        for bad in [
            &["a.svg", "b.svg"][..],
            &["a.svg", "b.png", "c.png"],
            &["a.svg"],
        ] {
            assert!(parse(bad).unwrap().usage_error().is_some(), "{bad:?}");
        }
        // Batch-only options need -o; --expect is single-file only.
        assert!(parse(&["a.svg", "b.png", "--jobs", "2"]).is_err());
        assert!(parse(&["a.svg", "b.png", "--skip-existing"]).is_err());
        assert!(parse(&["a.svg", "-o", "d", "--jobs", "0"]).is_err());
        assert!(parse(&["a.svg", "-o", "d", "--expect", "g.png"]).is_err());
        assert!(parse(&["a.svg", "-o", "d", "--jobs", "3", "--skip-existing"]).is_ok());
        // `-` is standard input or output.
        let r = parse(&["-", "-"]).unwrap();
        assert!(r.single().is_some() && r.usage_error().is_none());
        // --query-all takes one input, --list-fonts none.
        assert!(parse(&["--query-all", "a.svg"])
            .unwrap()
            .usage_error()
            .is_none());
        assert!(parse(&["--query-all", "a.svg", "b.png"])
            .unwrap()
            .usage_error()
            .is_some());
        assert!(parse(&["--list-fonts"]).unwrap().usage_error().is_none());
        assert!(parse(&["--query-all", "a.svg", "--export-id", "x"]).is_err());
        assert!(parse(&["a.svg", "b.png", "--update"]).is_err());
        assert!(parse(&["a.svg", "b.png", "--shard", "1/2"]).is_err());
        assert!(parse(&["-o", "d", "--files-from", "list"]).is_ok());
    }

    /// `-h` is the height (resvg, rsvg-convert); help is `--help` only.
    #[test]
    fn h_is_height() {
        let cli = Cli::try_parse_from(["strokex", "render", "a.svg", "b.png", "-h", "60"]).unwrap();
        let Command::Render(r) = cli.command else {
            panic!("not render")
        };
        assert_eq!(r.opts.svg.size.height, Some(60));
        let e = Cli::try_parse_from(["strokex", "render", "--help"]).unwrap_err();
        assert_eq!(e.kind(), clap::error::ErrorKind::DisplayHelp);
        let e = Cli::try_parse_from(["strokex", "--help"]).unwrap_err();
        assert_eq!(e.kind(), clap::error::ErrorKind::DisplayHelp);
        assert!(Cli::try_parse_from(["strokex", "-h"]).is_err());
    }
}
