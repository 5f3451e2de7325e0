//! Command-line arguments (clap derive).
//!
//! Size options follow resvg's CLI: `-w/--width`, `--height` (long only,
//! since clap reserves `-h` for help; `-H` is accepted as the short form),
//! `-z/--zoom`. Width and height keep the aspect ratio; both together fit
//! the image inside that box, as resvg does. `--zoom` conflicts with them.
//!
//! Exit codes: 0 success, 1 any error (printed as `strokex: <file>:
//! <problem>`), 2 usage errors (clap's default).

use std::path::{Path, PathBuf};

use anyhow::{anyhow, Result};
use clap::{Args, Parser, Subcommand, ValueEnum};
use strokex::DEFAULT_TOLERANCE;

#[derive(Debug, Parser)]
#[command(
    name = "strokex",
    version,
    about = "Headless SVG-to-raster renderer built on GPU stroke expansion"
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
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Render an SVG to a PNG, or many SVGs into a folder with `-o DIR`
    /// (strokes expanded and rasterized on the GPU or by the CPU twins).
    Render(RenderArgs),
    /// Compare two PNGs pixel by pixel; exit 1 when they differ beyond the
    /// thresholds (and write a diff image).
    Compare(CompareArgs),
    /// Print what a scene holds and which pipeline stages it needs.
    Info(InfoArgs),
    /// Expand the strokes of an SVG into fill outlines (JSON or SVG).
    Expand(ExpandArgs),
}

/// Output size options shared by the commands that draw.
#[derive(Debug, Args, Clone, Default, PartialEq)]
pub struct SizeArgs {
    /// Output width in pixels; keeps the aspect ratio.
    #[arg(short = 'w', long, value_name = "PX", value_parser = clap::value_parser!(u32).range(1..))]
    pub width: Option<u32>,
    /// Output height in pixels; keeps the aspect ratio.
    #[arg(short = 'H', long, value_name = "PX", value_parser = clap::value_parser!(u32).range(1..))]
    pub height: Option<u32>,
    /// Scale the SVG size by this factor.
    #[arg(short = 'z', long, value_name = "FACTOR", value_parser = parse_zoom, allow_negative_numbers = true, conflicts_with_all = ["width", "height"])]
    pub zoom: Option<f32>,
    /// Refuse outputs of more pixels than this [default: 67108864, i.e.
    /// 8192 x 8192].
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u64).range(1..))]
    pub max_pixels: Option<u64>,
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

impl SizeArgs {
    /// The library options for this size, otherwise the defaults.
    pub fn options(&self) -> strokex::Options {
        strokex::Options {
            width: self.width,
            height: self.height,
            zoom: self.zoom,
            max_pixels: self.max_pixels.unwrap_or(strokex::DEFAULT_MAX_PIXELS),
            parse_timeout: Some(parse_timeout()),
            ..strokex::Options::default()
        }
    }

    /// [`SizeArgs::options`] for the file `input`: relative image
    /// references resolve against its folder, as resvg does.
    pub fn options_for(&self, input: &Path) -> strokex::Options {
        strokex::Options {
            resources_dir: std::fs::canonicalize(input)
                .ok()
                .and_then(|p| p.parent().map(Path::to_path_buf)),
            ..self.options()
        }
    }
}

/// How long parsing one file may take: `STROKEX_PARSE_TIMEOUT_S` seconds
/// (a positive number), else [`strokex::DEFAULT_PARSE_TIMEOUT`].
pub fn parse_timeout() -> std::time::Duration {
    std::env::var("STROKEX_PARSE_TIMEOUT_S")
        .ok()
        .and_then(|v| v.trim().parse::<f64>().ok())
        .filter(|s| s.is_finite() && *s > 0.0)
        .map_or(
            strokex::DEFAULT_PARSE_TIMEOUT,
            std::time::Duration::from_secs_f64,
        )
}

/// `strokex render`: `IN.svg OUT.png` (single file), or `INPUT... -o
/// OUTDIR` (batch: files and folders, searched recursively for `*.svg`).
#[derive(Debug, Args)]
pub struct RenderArgs {
    /// `IN.svg OUT.png`, or with `-o DIR`: input SVG files and folders
    /// (searched recursively for *.svg).
    #[arg(value_name = "PATH", required = true, num_args = 1..)]
    pub paths: Vec<PathBuf>,
    /// Batch mode: render every input into this folder, mirroring the
    /// structure of input folders (created as needed).
    #[arg(short = 'o', long = "out-dir", value_name = "OUTDIR")]
    pub out_dir: Option<PathBuf>,
    /// Batch mode: number of files rendered in parallel (default: every core).
    #[arg(short = 'j', long, value_name = "N", value_parser = clap::value_parser!(u32).range(1..), requires = "out_dir")]
    pub jobs: Option<u32>,
    /// Batch mode: leave outputs that already exist alone (counted as skipped).
    #[arg(long, requires = "out_dir")]
    pub skip_existing: bool,
    /// Single-file mode: after writing OUT.png, compare it with this PNG
    /// (like `strokex compare EXPECTED OUT.png`); exit 1 beyond the thresholds.
    #[arg(long, value_name = "EXPECTED.png", conflicts_with = "out_dir")]
    pub expect: Option<PathBuf>,
    #[command(flatten)]
    pub thresholds: CompareOptions,
    #[command(flatten)]
    pub opts: RenderOptions,
}

impl RenderArgs {
    /// The single-file form `IN.svg OUT.png`: no `-o`, two paths, the
    /// second ending in `.png`, the first not a folder.
    pub fn single(&self) -> Option<(&PathBuf, &PathBuf)> {
        match (&self.out_dir, self.paths.as_slice()) {
            (None, [input, output])
                if !input.is_dir()
                    && output
                        .extension()
                        .is_some_and(|e| e.eq_ignore_ascii_case("png")) =>
            {
                Some((input, output))
            }
            _ => None,
        }
    }

    /// A usage error when the paths fit neither form.
    pub fn usage_error(&self) -> Option<String> {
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
                "output {} does not end in .png: give `IN.svg OUT.png`, or \
                 `INPUT... -o OUTDIR` to render several files",
                output.display()
            ),
            _ => "several inputs need an output folder: `INPUT... -o OUTDIR`".to_string(),
        })
    }
}

/// How each file is drawn (the same for every file of a batch).
#[derive(Debug, Args, Clone)]
pub struct RenderOptions {
    #[command(flatten)]
    pub size: SizeArgs,
    /// Flattening tolerance in device pixels (finite, > 0).
    #[arg(long, value_name = "PX", default_value_t = DEFAULT_TOLERANCE, value_parser = parse_tolerance, allow_negative_numbers = true)]
    pub tolerance: f32,
    /// Where strokes are expanded: `gpu` (any adapter, lavapipe included;
    /// an error without one), `cpu` (the CPU twin) or `auto` (a hardware GPU
    /// if there is one, else the CPU twin). Rasterizing follows: on the GPU
    /// for scenes expanded there, unless a scene is too large for it.
    #[arg(long, value_enum, default_value_t = Backend::Auto)]
    pub backend: Backend,
    /// Background colour under the scene: `#rgb`, `#rgba`, `#rrggbb`,
    /// `#rrggbbaa` or a name (white, black, transparent, red, ...);
    /// transparent when absent.
    #[arg(long, value_name = "COLOR", value_parser = parse_color)]
    pub background: Option<[u8; 4]>,
}

impl RenderOptions {
    /// The library options for rendering `input`.
    pub fn options_for(&self, input: &Path) -> strokex::Options {
        strokex::Options {
            tolerance: self.tolerance,
            backend: self.backend.into(),
            background: self.background,
            ..self.size.options_for(input)
        }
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
    pub size: SizeArgs,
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
    pub fn options(&self) -> strokex::Options {
        strokex::Options {
            tolerance: self.tolerance,
            backend: self.backend.into(),
            ..self.size.options_for(&self.input)
        }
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
    pub size: SizeArgs,
    /// Print JSON instead of text.
    #[arg(long)]
    pub json: bool,
}

/// `--max-diff-share`: a number in 0..=1.
pub fn parse_share(s: &str) -> Result<f64, String> {
    let v: f64 = s
        .trim()
        .parse()
        .map_err(|_| format!("share must be a number, got {s:?}"))?;
    if !(0.0..=1.0).contains(&v) {
        return Err(format!("share must be between 0 and 1, got {s}"));
    }
    Ok(v)
}

/// `--tolerance`: a finite number > 0.
pub fn parse_tolerance(s: &str) -> Result<f32, String> {
    positive_finite(s, "tolerance")
}

/// `--zoom`: a finite number > 0.
pub fn parse_zoom(s: &str) -> Result<f32, String> {
    positive_finite(s, "zoom")
}

/// Named colours `--background` accepts (CSS basic colours and a few
/// common extras), straight RGBA8.
const NAMED_COLORS: &[(&str, [u8; 4])] = &[
    ("transparent", [0, 0, 0, 0]),
    ("black", [0, 0, 0, 255]),
    ("white", [255, 255, 255, 255]),
    ("red", [255, 0, 0, 255]),
    ("green", [0, 128, 0, 255]),
    ("blue", [0, 0, 255, 255]),
    ("lime", [0, 255, 0, 255]),
    ("yellow", [255, 255, 0, 255]),
    ("cyan", [0, 255, 255, 255]),
    ("aqua", [0, 255, 255, 255]),
    ("magenta", [255, 0, 255, 255]),
    ("fuchsia", [255, 0, 255, 255]),
    ("gray", [128, 128, 128, 255]),
    ("grey", [128, 128, 128, 255]),
    ("silver", [192, 192, 192, 255]),
    ("maroon", [128, 0, 0, 255]),
    ("olive", [128, 128, 0, 255]),
    ("navy", [0, 0, 128, 255]),
    ("purple", [128, 0, 128, 255]),
    ("teal", [0, 128, 128, 255]),
    ("orange", [255, 165, 0, 255]),
];

/// `--background`: a CSS-like colour, `#rgb`, `#rgba`, `#rrggbb`,
/// `#rrggbbaa` or a name from [`NAMED_COLORS`] (case-insensitive), as
/// straight RGBA8.
pub fn parse_color(s: &str) -> Result<[u8; 4], String> {
    let t = s.trim();
    let bad = || {
        format!(
            "colour must be #rgb, #rgba, #rrggbb, #rrggbbaa or a name such as white, \
             black or transparent, got {s:?}"
        )
    };
    if let Some(hex) = t.strip_prefix('#') {
        if !hex.bytes().all(|b| b.is_ascii_hexdigit()) {
            return Err(bad());
        }
        let digit = |i: usize| u8::from_str_radix(&hex[i..i + 1], 16).map_err(|_| bad());
        let byte = |i: usize| u8::from_str_radix(&hex[i..i + 2], 16).map_err(|_| bad());
        return match hex.len() {
            3 | 4 => {
                let mut c = [255u8; 4];
                for (i, v) in c.iter_mut().take(hex.len()).enumerate() {
                    *v = digit(i)? * 17;
                }
                Ok(c)
            }
            6 | 8 => {
                let mut c = [255u8; 4];
                for (i, v) in c.iter_mut().take(hex.len() / 2).enumerate() {
                    *v = byte(2 * i)?;
                }
                Ok(c)
            }
            _ => Err(bad()),
        };
    }
    NAMED_COLORS
        .iter()
        .find(|(name, _)| name.eq_ignore_ascii_case(t))
        .map(|&(_, c)| c)
        .ok_or_else(bad)
}

fn positive_finite(s: &str, what: &str) -> Result<f32, String> {
    let v: f32 = s
        .trim()
        .parse()
        .map_err(|_| format!("{what} must be a number, got {s:?}"))?;
    if !v.is_finite() {
        return Err(format!("{what} must be finite, got {s}"));
    }
    if v <= 0.0 {
        return Err(format!("{what} must be greater than 0, got {s}"));
    }
    Ok(v)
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
    fn tolerance_parsing() {
        assert_eq!(parse_tolerance("0.5"), Ok(0.5));
        assert_eq!(parse_tolerance(" 2 "), Ok(2.0));
        for bad in ["0", "-1", "nan", "NaN", "inf", "-inf", "1e39", "abc", ""] {
            assert!(parse_tolerance(bad).is_err(), "{bad:?} accepted");
        }
    }

    #[test]
    fn color_parsing() {
        assert_eq!(parse_color("#fff"), Ok([255, 255, 255, 255]));
        assert_eq!(parse_color("#1a2"), Ok([0x11, 0xaa, 0x22, 255]));
        assert_eq!(parse_color("#1a28"), Ok([0x11, 0xaa, 0x22, 0x88]));
        assert_eq!(parse_color("#102030"), Ok([0x10, 0x20, 0x30, 255]));
        assert_eq!(parse_color("#10203040"), Ok([0x10, 0x20, 0x30, 0x40]));
        assert_eq!(parse_color("#ABCDEF"), Ok([0xab, 0xcd, 0xef, 255]));
        assert_eq!(parse_color("white"), Ok([255, 255, 255, 255]));
        assert_eq!(parse_color("Black"), Ok([0, 0, 0, 255]));
        assert_eq!(parse_color("transparent"), Ok([0, 0, 0, 0]));
        assert_eq!(parse_color("red"), Ok([255, 0, 0, 255]));
        assert_eq!(parse_color("green"), Ok([0, 128, 0, 255]));
        assert_eq!(parse_color("blue"), Ok([0, 0, 255, 255]));
        for bad in [
            "",
            "#",
            "#12",
            "#12345",
            "#1234567",
            "#123456789",
            "#ggg",
            "#+12",
            "#-1-",
            "#é12",
            "whit",
            "rgb(1,2,3)",
            "0xffffff",
        ] {
            assert!(parse_color(bad).is_err(), "{bad:?} accepted");
        }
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
        assert_eq!(r.opts.size, SizeArgs::default());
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
    }

    #[test]
    fn share_parsing() {
        assert_eq!(parse_share("0"), Ok(0.0));
        assert_eq!(parse_share("0.01"), Ok(0.01));
        assert_eq!(parse_share("1"), Ok(1.0));
        for bad in ["-0.1", "1.5", "nan", "inf", "x", ""] {
            assert!(parse_share(bad).is_err(), "{bad:?} accepted");
        }
    }
}
