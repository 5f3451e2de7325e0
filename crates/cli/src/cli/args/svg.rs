//! How an SVG is read and sized, the same for every command that reads
//! one: output size (`-w`/`-h`/`-z` as in resvg and rsvg-convert), `--dpi`,
//! fonts, the resources folder, languages and the default rendering hints;
//! and their library form ([`strokex::Options`]).
//!
//! Sizes: width and height keep the aspect ratio; both together fit the
//! image inside that box, as resvg does. `--zoom` conflicts with them.
//! `-h` is the height, as in resvg and rsvg-convert; help is `--help`.

use std::path::{Path, PathBuf};

use anyhow::Result;
use clap::Args;

use super::fonts::FontArgs;
use super::values::{
    parse_anti_alias, parse_dpi, parse_image_rendering, parse_languages, parse_shape_rendering,
    parse_text_rendering, parse_zoom, Languages,
};

/// Output size options.
#[derive(Debug, Args, Clone, Default, PartialEq)]
pub struct SizeArgs {
    /// Output width in pixels; keeps the aspect ratio.
    #[arg(short = 'w', long, value_name = "PX", value_parser = clap::value_parser!(u32).range(1..))]
    pub width: Option<u32>,
    /// Output height in pixels; keeps the aspect ratio.
    #[arg(short = 'h', short_alias = 'H', long, value_name = "PX", value_parser = clap::value_parser!(u32).range(1..))]
    pub height: Option<u32>,
    /// Scale the SVG size by this factor.
    #[arg(short = 'z', long, value_name = "FACTOR", value_parser = parse_zoom, allow_negative_numbers = true, conflicts_with_all = ["width", "height"])]
    pub zoom: Option<f32>,
    /// Refuse outputs of more pixels than this [default: 67108864, i.e.
    /// 8192 x 8192].
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u64).range(1..))]
    pub max_pixels: Option<u64>,
}

/// Everything about reading and sizing an SVG.
#[derive(Debug, Args, Clone, Default, PartialEq)]
pub struct SvgArgs {
    #[command(flatten)]
    pub size: SizeArgs,
    /// Resolution for units such as mm and in (10..=4000) [default: 96].
    #[arg(long, value_name = "DPI", value_parser = parse_dpi)]
    pub dpi: Option<f32>,
    /// Where relative image references resolve [default: the SVG's folder;
    /// none for standard input].
    #[arg(long, value_name = "DIR")]
    pub resources_dir: Option<PathBuf>,
    /// Languages for `systemLanguage`, comma-separated (`en-US, ru`)
    /// [default: en].
    #[arg(long, value_name = "LANG", value_parser = parse_languages)]
    pub languages: Option<Languages>,
    /// Default shape-rendering: optimizeSpeed, crispEdges or
    /// geometricPrecision [default: geometricPrecision].
    #[arg(long, value_name = "HINT", value_parser = parse_shape_rendering)]
    pub shape_rendering: Option<usvg::ShapeRendering>,
    /// Default text-rendering: optimizeSpeed, optimizeLegibility or
    /// geometricPrecision [default: optimizeLegibility].
    #[arg(long, value_name = "HINT", value_parser = parse_text_rendering)]
    pub text_rendering: Option<usvg::TextRendering>,
    /// Default image-rendering: optimizeQuality, optimizeSpeed, smooth,
    /// high-quality, crisp-edges or pixelated [default: optimizeQuality].
    #[arg(long, value_name = "HINT", value_parser = parse_image_rendering)]
    pub image_rendering: Option<usvg::ImageRendering>,
    /// Anti-aliasing: exact (each pixel's exact share of area) or resvg
    /// (tiny-skia's 4 x 4 samples per pixel, to match golden images made
    /// with resvg) [default: exact].
    #[arg(long, value_name = "MODE", value_parser = parse_anti_alias)]
    pub anti_alias: Option<strokex::AntiAlias>,
    #[command(flatten)]
    pub fonts: FontArgs,
}

/// Whether `p` names standard input or output (`-`).
pub fn is_stdio(p: &Path) -> bool {
    p.as_os_str() == "-"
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

impl SvgArgs {
    /// The library options for these flags, with the resources folder of
    /// the file `input`: `--resources-dir`, else the folder of `input` (as
    /// resvg does), none for standard input. Errors name a font path that
    /// does not exist.
    pub fn options_for(&self, input: &Path) -> Result<strokex::Options> {
        let d = strokex::Options::default();
        let resources_dir = match &self.resources_dir {
            Some(dir) => Some(dir.clone()),
            None if is_stdio(input) => None,
            None => std::fs::canonicalize(input)
                .ok()
                .and_then(|p| p.parent().map(Path::to_path_buf)),
        };
        Ok(strokex::Options {
            width: self.size.width,
            height: self.size.height,
            zoom: self.size.zoom,
            max_pixels: self.size.max_pixels.unwrap_or(strokex::DEFAULT_MAX_PIXELS),
            parse_timeout: Some(parse_timeout()),
            dpi: self.dpi.unwrap_or(d.dpi),
            resources_dir,
            languages: self.languages.as_ref().map(|l| l.0.clone()),
            shape_rendering: self.shape_rendering.unwrap_or(d.shape_rendering),
            text_rendering: self.text_rendering.unwrap_or(d.text_rendering),
            image_rendering: self.image_rendering.unwrap_or(d.image_rendering),
            anti_alias: self.anti_alias.unwrap_or(d.anti_alias),
            fonts: self.fonts.options()?,
            ..d
        })
    }
}
