//! Command-line arguments (clap derive).
//!
//! Size options follow resvg's CLI: `-w/--width`, `--height` (long only,
//! since clap reserves `-h` for help; `-H` is accepted as the short form),
//! `-z/--zoom`. Width and height keep the aspect ratio; both together fit
//! the image inside that box, as resvg does. `--zoom` conflicts with them.
//!
//! Exit codes: 0 success, 1 any error (printed as `strokex: <file>:
//! <problem>`), 2 usage errors (clap's default).

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand, ValueEnum};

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
    /// Print what happens (adapter, sizes, timings) on stderr.
    #[arg(short, long, global = true, conflicts_with = "quiet")]
    pub verbose: bool,
    /// Silence warnings (errors are still printed).
    #[arg(short, long, global = true)]
    pub quiet: bool,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Render an SVG to a PNG (not available yet: lands with the rasterizer).
    Render(RenderArgs),
    /// Print what a scene holds and which pipeline stages it needs.
    Info(InfoArgs),
    /// Expand the strokes of an SVG into fill outlines (JSON or SVG).
    Expand(crate::cmd::expand::ExpandArgs),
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
}

/// Which implementation runs the pipeline.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum, Default)]
pub enum Backend {
    /// A hardware GPU when there is one, else the CPU twin.
    #[default]
    Auto,
    /// Any wgpu adapter, software ones (lavapipe) included; none is an error.
    Gpu,
    /// The CPU twin.
    Cpu,
}

impl From<Backend> for strokex_gpu::BackendRequest {
    fn from(b: Backend) -> Self {
        match b {
            Backend::Auto => strokex_gpu::BackendRequest::Auto,
            Backend::Gpu => strokex_gpu::BackendRequest::Gpu,
            Backend::Cpu => strokex_gpu::BackendRequest::Cpu,
        }
    }
}

/// Flattening tolerance: the largest distance, in device pixels, between
/// the true outline and its approximation.
pub const DEFAULT_TOLERANCE: f32 = 0.25;

#[derive(Debug, Args)]
pub struct RenderArgs {
    /// Input SVG file.
    pub input: PathBuf,
    /// Output PNG file.
    pub output: PathBuf,
    #[command(flatten)]
    pub size: SizeArgs,
    /// Flattening tolerance in device pixels (finite, > 0).
    #[arg(long, value_name = "PX", default_value_t = DEFAULT_TOLERANCE, value_parser = parse_tolerance, allow_negative_numbers = true)]
    pub tolerance: f32,
    #[arg(long, value_enum, default_value_t = Backend::Auto)]
    pub backend: Backend,
    /// Background colour (accepted for resvg compatibility; used once
    /// rendering lands).
    #[arg(long, value_name = "COLOR")]
    pub background: Option<String>,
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

/// `--tolerance`: a finite number > 0.
pub fn parse_tolerance(s: &str) -> Result<f32, String> {
    positive_finite(s, "tolerance")
}

/// `--zoom`: a finite number > 0.
pub fn parse_zoom(s: &str) -> Result<f32, String> {
    positive_finite(s, "zoom")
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
        assert_eq!(r.tolerance, DEFAULT_TOLERANCE);
        assert_eq!(r.backend, Backend::Auto);
        assert_eq!(r.size, SizeArgs::default());
    }
}
