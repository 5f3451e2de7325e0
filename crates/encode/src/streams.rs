//! The encoded scene: parallel streams (paper §8.2).
//!
//! Path data layout. Points are `[f32; 2]` pairs, in the path's local
//! coordinates (the transform stream maps them to output pixels). Each
//! subpath writes its start point, then each segment appends its
//! `count` points; a segment reads `count + 1` points starting at its
//! monoid `pathseg_offset`, so consecutive segments share their endpoint.
//! The subpath boundary sits at the subpath's end (the subpath-end bit),
//! not at the moveto.
//!
//! * Fill subpaths are always closed: when the last point differs from
//!   the first, a closing line is inserted. The last segment carries the
//!   subpath-end bit. There is no cap marker. Zero-length fill subpaths
//!   (every point equal to the start) are dropped.
//! * Stroke subpaths: a closed subpath (`Z`) whose last point differs from
//!   its first gets the closing line too. Then every stroked subpath ends with
//!   the *stroke cap marker*: a tag with count 2, subpath end, and the
//!   closed bit if the subpath was closed. It reads 3 points: the subpath's
//!   last point, its start point, and the start tangent *vector* (not a
//!   point: [`crate::first_tangent`] of the first segment, exact f32
//!   differences of the encoded points), which the start cap or the closing
//!   join needs. The marker writes 2 points (start, tangent); the
//!   subpath-end increment of the monoid skips to the next subpath's start.
//! * Zero-length stroke subpaths are kept (round and square caps draw a dot
//!   or square, direction +x): `M x y Z` is written as one zero-length line,
//!   and a closed zero-length subpath is written *open* (no closed bit), as
//!   SVG 2 and tiny-skia draw caps on it. See `subpath.rs`.
//! * Empty paths and moveto-only subpaths encode nothing; a path whose
//!   subpaths all vanish gets no draw entry.
//! * The first tag of each path has the transform and style bits set when
//!   its transform or style differs from the previous path's (always on the
//!   first path): one transform or style entry serves many paths.
//! * Every tag has the F32 bit set.

/// A 2D affine transform `[a, b, c, d, e, f]`: x' = a x + c y + e,
/// y' = b x + d y + f (the SVG matrix order). Shared with WGSL as
/// `array<f32, 6>` (24 bytes).
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(C)]
pub struct Transform(pub [f32; 6]);

impl Transform {
    pub const IDENTITY: Transform = Transform([1.0, 0.0, 0.0, 1.0, 0.0, 0.0]);

    pub fn apply(&self, p: [f32; 2]) -> [f32; 2] {
        let m = &self.0;
        [
            m[0] * p[0] + m[2] * p[1] + m[4],
            m[1] * p[0] + m[3] * p[1] + m[5],
        ]
    }

    /// Largest singular value of the linear part: the most any local length
    /// is stretched in device space.
    pub fn max_scale(&self) -> f32 {
        let [a, b, c, d, _, _] = self.0.map(f64::from);
        // Singular values of [[a c][b d]]: sqrt of eigenvalues of M^T M.
        let s1 = a * a + b * b + c * c + d * d;
        let det = a * d - b * c;
        let disc = (s1 * s1 - 4.0 * det * det).max(0.0).sqrt();
        ((s1 + disc) * 0.5).sqrt() as f32
    }
}

/// Line join, as SVG 2 names them.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[repr(u8)]
pub enum Join {
    Bevel = 0,
    Miter = 1,
    MiterClip = 2,
    Round = 3,
}

/// Line cap.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[repr(u8)]
pub enum Cap {
    Butt = 0,
    Square = 1,
    Round = 2,
}

/// Fill rule.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[repr(u8)]
pub enum FillRule {
    NonZero = 0,
    EvenOdd = 1,
}

/// Stroke parameters in local (pre-transform) units.
#[derive(Clone, Debug, PartialEq)]
pub struct Stroke {
    pub width: f32,
    pub join: Join,
    pub start_cap: Cap,
    pub end_cap: Cap,
    pub miter_limit: f32,
    /// Dash lengths, already validated (non-negative, positive sum) and
    /// repeated to even length; empty means solid.
    pub dash_array: Vec<f32>,
    pub dash_offset: f32,
}

/// One entry of the style stream.
#[derive(Clone, Debug, PartialEq)]
pub enum Style {
    Fill(FillRule),
    Stroke(Stroke),
}

impl Style {
    pub fn is_stroke(&self) -> bool {
        matches!(self, Style::Stroke(_))
    }

    /// The stroke, for a stroke style.
    pub fn stroke(&self) -> Option<&Stroke> {
        match self {
            Style::Stroke(s) => Some(s),
            Style::Fill(_) => None,
        }
    }
}

/// GPU layout of a style entry, shared with `Style` in `shaders/flatten.wgsl`:
/// 4 × 32-bit words, 16 bytes.
///
/// | word | content |
/// |------|---------|
/// | 0 | flags: bit 0 stroke (else fill); bit 1 even-odd; bits 2-3 join; bits 4-5 start cap; bits 6-7 end cap |
/// | 1 | f32 line width (local units; 0 for fills) |
/// | 2 | f32 miter limit |
/// | 3 | reserved, 0 |
#[derive(Clone, Copy, Debug, PartialEq, Default)]
#[repr(C)]
pub struct GpuStyle {
    pub flags: u32,
    pub line_width: f32,
    pub miter_limit: f32,
    pub reserved: u32,
}

impl GpuStyle {
    pub const FLAG_STROKE: u32 = 1;
    pub const FLAG_EVEN_ODD: u32 = 2;

    pub fn from_style(style: &Style) -> GpuStyle {
        match style {
            Style::Fill(rule) => GpuStyle {
                flags: if *rule == FillRule::EvenOdd {
                    Self::FLAG_EVEN_ODD
                } else {
                    0
                },
                line_width: 0.0,
                miter_limit: 0.0,
                reserved: 0,
            },
            Style::Stroke(s) => GpuStyle {
                flags: Self::FLAG_STROKE
                    | (s.join as u32) << 2
                    | (s.start_cap as u32) << 4
                    | (s.end_cap as u32) << 6,
                line_width: s.width,
                miter_limit: s.miter_limit,
                reserved: 0,
            },
        }
    }
}

/// A colour, straight (not premultiplied) RGBA in 0..=1.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Color {
    pub r: f32,
    pub g: f32,
    pub b: f32,
    pub a: f32,
}

/// Gradient spread method.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Spread {
    Pad,
    Reflect,
    Repeat,
}

/// A gradient stop: offset in 0..=1 and straight colour (stop opacity folded
/// into alpha).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Stop {
    pub offset: f32,
    pub color: Color,
}

/// Gradient geometry, in user space of the path (usvg has already resolved
/// bounding-box units into `transform`).
#[derive(Clone, Debug, PartialEq)]
pub enum GradientKind {
    Linear {
        x1: f32,
        y1: f32,
        x2: f32,
        y2: f32,
    },
    Radial {
        cx: f32,
        cy: f32,
        r: f32,
        fx: f32,
        fy: f32,
        fr: f32,
    },
}

#[derive(Clone, Debug, PartialEq)]
pub struct Gradient {
    pub kind: GradientKind,
    /// gradientTransform combined with the path's absolute transform: maps
    /// gradient space to output pixels.
    pub transform: Transform,
    pub spread: Spread,
    pub stops: Vec<Stop>,
}

/// What a drawn path is painted with. `opacity` is the fill or stroke opacity
/// (not group opacity, which lives in the group structure).
#[derive(Clone, Debug, PartialEq)]
pub enum Paint {
    Solid(Color),
    Gradient(Gradient),
    /// Pixels of one of the encoding's images ([`Encoding::images`]).
    Image(ImagePaint),
    /// Paint kinds not drawn yet: named so the renderer can warn.
    Unsupported(&'static str),
}

/// How an image is sampled between its pixels (`image-rendering`, as resvg
/// maps it: `optimizeQuality`, `high-quality` bicubic, `smooth` bilinear,
/// `optimizeSpeed`, `crisp-edges`, `pixelated` nearest).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[repr(u8)]
pub enum ImageQuality {
    Nearest = 0,
    Bilinear = 1,
    Bicubic = 2,
}

/// What an image paint shows beyond the image's edges.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[repr(u8)]
pub enum Extend {
    /// The edge pixels continue (a raster image: only its own rectangle is
    /// drawn, so this matters only to filtering at the edge).
    Pad = 0,
    /// The image tiles the plane (a pattern).
    Repeat = 1,
}

/// A paint from an image: `transform` maps the image's pixel space
/// (`[0, width) × [0, height)`, pixel centres at half-integers) to output
/// pixels.
#[derive(Clone, Debug, PartialEq)]
pub struct ImagePaint {
    /// Index into [`Encoding::images`].
    pub image: u32,
    pub transform: Transform,
    pub quality: ImageQuality,
    pub extend: Extend,
}

/// Premultiplied RGBA8 pixels, row-major, 4 bytes a pixel.
#[derive(Clone, Debug, PartialEq)]
pub struct ImagePixels {
    pub width: u32,
    pub height: u32,
    pub data: std::sync::Arc<Vec<u8>>,
}

/// Where an image's pixels come from. The rasterizer draws only
/// [`ImageSource::Pixels`]; the renderer turns the others into pixels first
/// (decoding, or rendering a scene).
#[derive(Clone, Debug)]
pub enum ImageSource {
    /// A raster image of the document (PNG, JPEG, GIF or WebP data, as usvg
    /// loaded it), `width × height` pixels as usvg measured it.
    Encoded {
        kind: Box<usvg::ImageKind>,
        width: u32,
        height: u32,
    },
    Pixels(ImagePixels),
    /// Pixels that could not be had (an image that does not decode): drawn
    /// as nothing, and named in a warning.
    Missing(String),
    /// Pixels the renderer draws offscreen first: a filtered group's layer
    /// or a pattern tile ([`SubScene`]).
    Scene(Box<SubScene>),
}

/// Part of the tree drawn offscreen, into an image of its own that the
/// scene then paints: the layer of a group with filters (drawn, then
/// filtered with [`SubScene::filters`]) or one tile of a pattern.
#[derive(Clone, Debug)]
pub struct SubScene {
    /// The content, in the image's own pixels (`encoding.width ×
    /// encoding.height` is the image's size). It may hold images and
    /// sub-scenes of its own.
    pub encoding: Encoding,
    /// The filters to run over the drawn layer, in order (empty for a
    /// pattern tile); usvg's, shared.
    pub filters: Vec<std::sync::Arc<usvg::filter::Filter>>,
    /// The group's user space to layer pixels, for the filters
    /// (`strokex_filter::FilterLayer::layer_transform`).
    pub filter_transform: usvg::Transform,
}

impl SubScene {
    /// Whether this is a filtered group's layer (rather than a pattern
    /// tile).
    pub fn is_filter_layer(&self) -> bool {
        !self.filters.is_empty()
    }
}

impl PartialEq for SubScene {
    /// Same content, same filters (the same shared usvg filters, by
    /// identity) and transform.
    fn eq(&self, other: &SubScene) -> bool {
        self.encoding == other.encoding
            && self.filter_transform == other.filter_transform
            && self.filters.len() == other.filters.len()
            && self
                .filters
                .iter()
                .zip(&other.filters)
                .all(|(a, b)| std::sync::Arc::ptr_eq(a, b))
    }
}

/// What the encoder could not do as the file asks, with the element's
/// name: the renderer reports these with its own warnings.
#[derive(Clone, Debug, PartialEq)]
pub enum EncodeWarning {
    /// A filtered group's layer could not be made (it would pass
    /// `strokex_filter::Limits`): the group is not drawn.
    Filter(strokex_filter::Warning),
    /// A pattern tile or filter layer capped or left out to keep offscreen
    /// work bounded (nesting depth, total pixels, tile size); `element` is
    /// the pattern's or filter's id.
    Offscreen { element: String, problem: String },
}

impl std::fmt::Display for EncodeWarning {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            EncodeWarning::Filter(w) => write!(f, "{w}"),
            EncodeWarning::Offscreen { element, problem } => write!(f, "{element}: {problem}"),
        }
    }
}

impl PartialEq for ImageSource {
    fn eq(&self, other: &ImageSource) -> bool {
        match (self, other) {
            (
                ImageSource::Encoded {
                    kind: a,
                    width: wa,
                    height: ha,
                },
                ImageSource::Encoded {
                    kind: b,
                    width: wb,
                    height: hb,
                },
            ) => wa == wb && ha == hb && encoded_bytes(a) == encoded_bytes(b),
            (ImageSource::Pixels(a), ImageSource::Pixels(b)) => a == b,
            (ImageSource::Missing(a), ImageSource::Missing(b)) => a == b,
            (ImageSource::Scene(a), ImageSource::Scene(b)) => a == b,
            _ => false,
        }
    }
}

/// The data of a raster image kind (nested SVG documents are not stored as
/// images: the encoder draws them as groups).
fn encoded_bytes(k: &usvg::ImageKind) -> Option<&[u8]> {
    match k {
        usvg::ImageKind::JPEG(d)
        | usvg::ImageKind::PNG(d)
        | usvg::ImageKind::GIF(d)
        | usvg::ImageKind::WEBP(d) => Some(d.as_slice()),
        usvg::ImageKind::SVG(_) => None,
    }
}

/// One entry of the draw stream, one per encoded path, in path order.
#[derive(Clone, Debug, PartialEq)]
pub struct Draw {
    pub paint: Paint,
    /// Fill or stroke opacity, 0..=1.
    pub opacity: f32,
    /// The SVG element id, or empty.
    pub id: String,
    /// How its pixels are covered: exact area, tiny-skia's 4 × 4 samples,
    /// or without anti-aliasing ([`Coverage`]).
    pub coverage: Coverage,
}

/// How a path's pixels are covered (`strokex_raster`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum Coverage {
    /// The exact share of each pixel's area where the winding is inside by
    /// the fill rule (`strokex_raster::fine`, `overlap`).
    #[default]
    Area,
    /// Anti-aliased as resvg draws (tiny-skia's supersampling scan
    /// converter): 4 × 4 samples per pixel at sub-pixel centres, weighted
    /// as tiny-skia sums them (`strokex_raster::sampled`). For output that
    /// matches golden images made by resvg; it is further from the true
    /// coverage (up to 1/16 of a pixel per edge).
    Sampled,
    /// Without anti-aliasing, as resvg draws a path whose
    /// `shape-rendering` is `crispEdges` or `optimizeSpeed` (usvg gives the
    /// glyphs of `text-rendering="optimizeSpeed"` `crispEdges`), in a clip
    /// too: a pixel is covered wholly where the path's winding at its
    /// centre is inside by the fill rule, else not at all (tiny-skia's
    /// non-AA scan converter; `strokex_raster::aliased`). A stroke is its
    /// outline filled so.
    Aliased,
}

/// How a group's layer is composited onto what lies below it
/// (`mix-blend-mode`, Compositing and Blending Level 1). The values are
/// shared with the fine stage (`BLEND_*` in `shaders/fine.wgsl`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
#[repr(u8)]
pub enum BlendMode {
    #[default]
    Normal = 0,
    Multiply = 1,
    Screen = 2,
    Overlay = 3,
    Darken = 4,
    Lighten = 5,
    ColorDodge = 6,
    ColorBurn = 7,
    HardLight = 8,
    SoftLight = 9,
    Difference = 10,
    Exclusion = 11,
    Hue = 12,
    Saturation = 13,
    Color = 14,
    Luminosity = 15,
    /// `plus-lighter`: the sum, clamped.
    PlusLighter = 16,
}

/// What a mask takes from its content (`mask-type`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[repr(u8)]
pub enum MaskKind {
    /// `0.2126 R + 0.7152 G + 0.0722 B` of the premultiplied content.
    Luminance = 0,
    Alpha = 1,
}

/// A group of the scene: what its `Begin` item opens.
#[derive(Clone, Debug, PartialEq)]
pub struct Group {
    pub opacity: f32,
    /// Whether the group's clip follows its content: a `BeginClip` …
    /// `EndClip` span after its content.
    pub clipped: bool,
    /// Whether one or more masks follow (its content and clip): `BeginMask`
    /// … `EndMask` spans just before its `End`.
    pub masked: bool,
    pub blend: BlendMode,
    /// `isolation: isolate`: the group draws into a layer of its own even
    /// when nothing else asks for one, so blending inside it sees only its
    /// own content.
    pub isolate: bool,
    /// Features of this group, or of images/text directly in it, that the
    /// renderer does not draw yet: "mask", "filter", "blend-mode", "image",
    /// "text". Groups inside clip paths record none (clips ignore them).
    pub unsupported: Vec<&'static str>,
}

impl Group {
    /// A group with nothing but its content: opacity 1, no clip or mask,
    /// normal blending.
    pub fn plain() -> Group {
        Group {
            opacity: 1.0,
            clipped: false,
            masked: false,
            blend: BlendMode::Normal,
            isolate: false,
            unsupported: Vec::new(),
        }
    }

    /// Whether the group draws into a layer of its own (usvg's
    /// `should_isolate`, filters aside): an opacity below 1, a clip, a mask,
    /// a blend mode or `isolation: isolate`.
    pub fn needs_layer(&self) -> bool {
        self.opacity < 1.0
            || self.clipped
            || self.masked
            || self.blend != BlendMode::Normal
            || self.isolate
    }

    /// Whether the group is left out of the picture: its content needs a
    /// filter, which is not drawn yet (nothing rather than something wrong).
    pub fn never_drawn(&self) -> bool {
        self.unsupported.contains(&"filter")
    }
}

/// One item of the scene stream ([`Encoding::scene`]): the structure of
/// the drawing in paint order, as vello's draw tags give it. Paths are drawn
/// by `Draw`; a group's items lie between its `Begin` and `End`:
///
/// `Begin(g) content [BeginClip clip-content EndClip] [BeginMask(k)
/// mask-content EndMask]* End`
///
/// The clip bracket is there exactly when `groups[g].clipped`, one or more
/// mask spans exactly when `groups[g].masked`: each multiplies the group's
/// layer by the luminance or alpha of its content (a mask's own mask is the
/// next span, so the product is the same as resvg's nesting; a mask's region
/// is a clip span at the end of its content). Clip content is
/// drawn for its coverage only (its paths are opaque black fills) and may
/// hold groups with clips of their own; a clip that is itself clipped
/// (`clip-path` on a `clipPath`) nests one more `BeginClip … EndClip` at the
/// end of its content, so its coverage is multiplied by the inner clip's
/// (resvg's intersection). Clip paths are paths of the one path stream like
/// every other, so one expansion of the encoding gives the lines of all.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SceneItem {
    /// Draw path `i` (an index into `draws` and into the path stream). The
    /// `Draw` items name the paths 0, 1, 2, … in that order, each once.
    Draw(u32),
    /// Open group `g` (an index into `groups`).
    Begin(u32),
    /// The clip content of the group (or clip) being closed follows.
    BeginClip,
    EndClip,
    /// A mask of the group being closed follows: painted content (groups,
    /// clips, masks of its own) whose luminance or alpha multiplies the
    /// group's layer at `EndMask`.
    BeginMask(MaskKind),
    EndMask,
    /// Close the innermost open group.
    End,
}

/// Paint the encoder left out because it cannot change a pixel (issue 6:
/// work a scene does not need is skipped before expansion).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Skipped {
    /// Fills and strokes whose device-space bounds, stroke extent and one
    /// pixel of anti-aliasing included, lie wholly outside the output.
    pub culled: u32,
    /// Fills and strokes with opacity 0, and strokes of zero width.
    pub invisible: u32,
}

/// The encoded scene.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Encoding {
    pub path_tags: Vec<crate::PathTag>,
    /// Points, see the module docs for the layout.
    pub path_data: Vec<[f32; 2]>,
    pub transforms: Vec<Transform>,
    pub styles: Vec<Style>,
    /// One per encoded path, in path order.
    pub draws: Vec<Draw>,
    /// The groups the scene stream opens, in the order of their `Begin`.
    pub groups: Vec<Group>,
    /// The scene stream: paths, groups and clips in paint order.
    pub scene: Vec<SceneItem>,
    /// The images that image paints show.
    pub images: Vec<ImageSource>,
    /// Unsupported features present in the scene (masks, patterns, filters,
    /// raster images, blend modes, ...), sorted and unique.
    pub unsupported: Vec<&'static str>,
    /// Output size in pixels.
    pub width: u32,
    pub height: u32,
    /// What was left out, and why.
    pub skipped: Skipped,
    /// What the encoder could not do as asked (the whole walk's, sub-scenes
    /// included, on the top-level encoding).
    pub warnings: Vec<EncodeWarning>,
}

impl Encoding {
    /// Number of encoded paths (path-end bits).
    pub fn n_paths(&self) -> usize {
        self.draws.len()
    }

    /// For every path, whether it is drawn as clip content (inside a
    /// `BeginClip` … `EndClip` span of the scene stream) rather than
    /// painted. Paths the stream does not draw count as painted.
    pub fn clip_paths(&self) -> Vec<bool> {
        let mut out = vec![false; self.draws.len()];
        let mut depth = 0usize;
        for item in &self.scene {
            match *item {
                SceneItem::BeginClip => depth += 1,
                SceneItem::EndClip => depth = depth.saturating_sub(1),
                SceneItem::Draw(i) if depth > 0 => {
                    if let Some(c) = out.get_mut(i as usize) {
                        *c = true;
                    }
                }
                _ => {}
            }
        }
        out
    }
}
