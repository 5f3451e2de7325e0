//! What a render is asked to do: [`Options`].
//!
//! The size fields follow resvg's CLI: `width` alone scales to that width,
//! `height` alone to that height (both keep the aspect ratio), both fit the
//! image inside the box, `zoom` scales the SVG's own size and may not be
//! combined with them.

use std::path::PathBuf;
use std::sync::Arc;
use std::time::Duration;

/// Flattening tolerance strokex renders with unless told otherwise: the
/// largest distance, in device pixels, between the true outline and its
/// approximation (`strokex_stroke::DEFAULT_TOLERANCE` says why 0.1).
pub const DEFAULT_TOLERANCE: f32 = strokex_stroke::DEFAULT_TOLERANCE;

/// Default limit on the output's pixel count (8192 x 8192, 256 MiB of
/// RGBA8). A declared size of 100000 x 100000 is far more likely a hostile
/// or broken file than a wanted image.
pub const DEFAULT_MAX_PIXELS: u64 = 1 << 26;

/// Default limit on the time one parse may take: usvg is very slow on some
/// path data (an arc far from the origin, see [`crate::parse`]).
pub const DEFAULT_PARSE_TIMEOUT: Duration = Duration::from_secs(30);

/// Where strokes are expanded and scenes rasterized.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Backend {
    /// A hardware GPU for scenes large enough to gain from it
    /// ([`crate::AUTO_GPU_MIN_SEGMENTS`]), else the CPU twins. A software
    /// Vulkan driver such as lavapipe is slower than the CPU twins, so it
    /// is never chosen here.
    #[default]
    Auto,
    /// The GPU kernels on any wgpu adapter, lavapipe included; an error
    /// without one, never a silent fallback.
    Gpu,
    /// The CPU twins.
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

/// How anti-aliased edges are covered (paths whose `shape-rendering` is
/// `crispEdges` or `optimizeSpeed` are drawn without anti-aliasing either
/// way).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum AntiAlias {
    /// Each pixel's exact share of area inside the path
    /// (`strokex_raster::fine`): the nearest to the true coverage.
    #[default]
    Exact,
    /// As resvg draws: tiny-skia's 4 × 4 samples per pixel
    /// (`strokex_raster::sampled`), so that golden images made with resvg
    /// match where an edge falls on a row or column of sample centres (an
    /// edge 7/8 into a pixel is 0 or 1/4 covered there, 1/8 exactly).
    Resvg,
}

impl AntiAlias {
    /// The encoder's coverage for anti-aliased paths.
    pub fn coverage(self) -> strokex_encode::Coverage {
        match self {
            AntiAlias::Exact => strokex_encode::Coverage::Area,
            AntiAlias::Resvg => strokex_encode::Coverage::Sampled,
        }
    }
}

/// Which fonts text is laid out with (usvg turns text into paths while it
/// parses, so this matters only to [`crate::render_svg`] and friends).
#[derive(Debug, Clone)]
pub struct FontOptions {
    /// A ready font database. When set, the other sources below are not
    /// loaded (the family names still apply).
    pub database: Option<Arc<usvg::fontdb::Database>>,
    /// Load the system's fonts (default true). They are loaded once per
    /// process, and only for files that hold text.
    pub system_fonts: bool,
    /// Font files to load.
    pub font_files: Vec<PathBuf>,
    /// Folders whose fonts to load.
    pub font_dirs: Vec<PathBuf>,
    /// The family for text that names none (usvg's default: Times New Roman).
    pub default_family: Option<String>,
    /// The size for text that gives none (usvg's default: 12).
    pub default_size: Option<f32>,
    /// The families the generic names map to (fontdb's defaults when `None`).
    pub serif: Option<String>,
    pub sans_serif: Option<String>,
    pub cursive: Option<String>,
    pub fantasy: Option<String>,
    pub monospace: Option<String>,
}

/// Equal when they load the same fonts the same way (a given database
/// compares by identity).
impl PartialEq for FontOptions {
    fn eq(&self, o: &FontOptions) -> bool {
        let same_db = match (&self.database, &o.database) {
            (None, None) => true,
            (Some(a), Some(b)) => Arc::ptr_eq(a, b),
            _ => false,
        };
        same_db
            && self.system_fonts == o.system_fonts
            && self.font_files == o.font_files
            && self.font_dirs == o.font_dirs
            && self.default_family == o.default_family
            && self.default_size == o.default_size
            && self.serif == o.serif
            && self.sans_serif == o.sans_serif
            && self.cursive == o.cursive
            && self.fantasy == o.fantasy
            && self.monospace == o.monospace
    }
}

impl Default for FontOptions {
    fn default() -> FontOptions {
        FontOptions {
            database: None,
            system_fonts: true,
            font_files: Vec::new(),
            font_dirs: Vec::new(),
            default_family: None,
            default_size: None,
            serif: None,
            sans_serif: None,
            cursive: None,
            fantasy: None,
            monospace: None,
        }
    }
}

/// Everything a render takes besides the SVG. `Options::default()` renders
/// at the SVG's own size, on a transparent background, at
/// [`DEFAULT_TOLERANCE`], on [`Backend::Auto`].
#[derive(Debug, Clone, PartialEq)]
pub struct Options {
    /// Output width in pixels (keeps the aspect ratio unless `height` is
    /// given too: then the image fits inside `width x height`).
    pub width: Option<u32>,
    /// Output height in pixels.
    pub height: Option<u32>,
    /// Scale the SVG's own size by this factor (not with width or height).
    pub zoom: Option<f32>,
    /// Straight RGBA8 under the scene; transparent when `None`.
    pub background: Option<[u8; 4]>,
    /// Flattening tolerance, device pixels (finite, > 0).
    pub tolerance: f32,
    pub backend: Backend,
    /// Refuse outputs of more pixels than this.
    pub max_pixels: u64,
    pub fonts: FontOptions,
    /// Where relative image references resolve (the SVG file's folder, for
    /// the CLI); `None`: they do not resolve.
    pub resources_dir: Option<PathBuf>,
    /// Languages for `systemLanguage` (usvg's default: `["en"]`).
    pub languages: Option<Vec<String>>,
    /// Longest a parse may take; `None`: no limit (and no parser thread).
    pub parse_timeout: Option<Duration>,
    /// Resolution for units such as `mm` and `in` (usvg's default: 96).
    pub dpi: f32,
    /// Defaults for elements that set no `shape-rendering`,
    /// `text-rendering` or `image-rendering` of their own.
    pub shape_rendering: usvg::ShapeRendering,
    pub text_rendering: usvg::TextRendering,
    pub image_rendering: usvg::ImageRendering,
    /// Which part of the picture to render: the page, the drawing's
    /// bounding box, or one element ([`crate::Area`]).
    pub area: crate::Area,
    /// How anti-aliased edges are covered: exact area, or as resvg.
    pub anti_alias: AntiAlias,
}

impl Default for Options {
    fn default() -> Options {
        Options {
            width: None,
            height: None,
            zoom: None,
            background: None,
            tolerance: DEFAULT_TOLERANCE,
            backend: Backend::Auto,
            max_pixels: DEFAULT_MAX_PIXELS,
            fonts: FontOptions::default(),
            resources_dir: None,
            languages: None,
            parse_timeout: Some(DEFAULT_PARSE_TIMEOUT),
            dpi: 96.0,
            shape_rendering: usvg::ShapeRendering::default(),
            text_rendering: usvg::TextRendering::default(),
            image_rendering: usvg::ImageRendering::default(),
            area: crate::Area::Page,
            anti_alias: AntiAlias::Exact,
        }
    }
}
