//! A rendered image: [`Image`], with the warnings and figures of its render.

use std::time::Duration;

use image::ImageEncoder as _;

/// Something the renderer did not do as the file asks, reported with the
/// result rather than printed. `NoFont`, `Image`, `UnknownElement` and
/// `Parser` are the parser's warnings (from usvg, through
/// [`crate::log_capture`]); `NotDrawn` and `Undecodable` the renderer's.
/// The two about images read alike: `image "a.png" not drawn: no such
/// file …` when usvg could not load it (it names the reference), `image
/// not drawn: its PNG data does not decode: …` when strokex could not
/// decode what usvg loaded (usvg keeps the data, not the reference).
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Warning {
    /// Features of the file that are not drawn yet, sorted, each once
    /// (`"filter"`, `"pattern"`, …).
    NotDrawn(Vec<&'static str>),
    /// No loaded font matches a text's `font-family` list (as usvg wrote
    /// it), so that text is not drawn.
    NoFont { families: String },
    /// An image the file refers to was not drawn: `href` as written,
    /// `problem` why (no such file, unreadable, not an image format usvg
    /// reads).
    Image { href: String, problem: String },
    /// An image usvg loaded could not be drawn: its data does not decode,
    /// or it is too large (why, in words: "its PNG data does not decode:
    /// …").
    Undecodable(String),
    /// An element in the SVG namespace that SVG does not define (ignored).
    UnknownElement(String),
    /// Any other warning of the parser or of a library it uses, in its
    /// words.
    Parser(String),
    /// A filter that was not applied: `id` is the filter's, `problem` why
    /// (a region or a primitive past `strokex_filter::Limits`, ...). The
    /// element it is on is not drawn, as resvg leaves it.
    Filter { id: String, problem: String },
    /// Offscreen content (a pattern tile, a filter layer, an feImage)
    /// drawn at a lower resolution or left out, to keep the work bounded.
    Offscreen { element: String, problem: String },
}

impl std::fmt::Display for Warning {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Warning::NotDrawn(what) => write!(f, "not drawn yet: {}", what.join(", ")),
            Warning::NoFont { families } => write!(
                f,
                "no loaded font matches font-family {families}: that text is not drawn"
            ),
            Warning::Image { href, problem } => write!(f, "image {href:?} not drawn: {problem}"),
            Warning::Undecodable(why) => write!(f, "image not drawn: {why}"),
            Warning::UnknownElement(name) => write!(f, "unknown element <{name}> ignored"),
            Warning::Parser(msg) => write!(f, "usvg: {msg}"),
            Warning::Filter { id, problem } => write!(f, "filter '{id}' not applied: {problem}"),
            Warning::Offscreen { element, problem } => write!(f, "{element}: {problem}"),
        }
    }
}

/// What one render measured and chose, for `-v` and benchmarks.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RenderStats {
    pub parse: Duration,
    pub encode: Duration,
    pub expand: Duration,
    pub raster: Duration,
    /// Encoded paths (clip paths included) and path tags.
    pub paths: usize,
    pub segments: usize,
    /// Lines of the soup.
    pub lines: usize,
    /// Where strokes were expanded: `"cpu"` or `"gpu"`.
    pub expand_backend: &'static str,
    /// Where the scene was rasterized: `"cpu"`, `"gpu"`, or `"cpu: WHY"`
    /// when the GPU was asked for but the scene did not fit it.
    pub raster_backend: String,
    /// The GPU adapter, when one was used.
    pub adapter: Option<String>,
    /// System font faces loaded for this render (0 when none were needed
    /// or they were loaded before), and how long that took.
    pub fonts_loaded: usize,
    pub font_load: Duration,
    /// The offscreen scenes (filtered groups' layers, pattern tiles)
    /// drawn before the scene, always on the CPU twins.
    pub offscreen: crate::images::OffscreenStats,
}

/// An un-premultiplied RGBA8 image, row-major, 4 bytes a pixel: the bytes
/// the PNG holds.
#[derive(Clone, Debug)]
pub struct Image {
    pub(crate) width: u32,
    pub(crate) height: u32,
    pub(crate) rgba: Vec<u8>,
    pub(crate) warnings: Vec<Warning>,
    pub(crate) stats: RenderStats,
}

impl Image {
    pub fn width(&self) -> u32 {
        self.width
    }

    pub fn height(&self) -> u32 {
        self.height
    }

    /// RGBA8, not premultiplied, row-major.
    pub fn pixels(&self) -> &[u8] {
        &self.rgba
    }

    /// The pixel at `(x, y)`.
    pub fn pixel(&self, x: u32, y: u32) -> [u8; 4] {
        let i = ((y as usize) * (self.width as usize) + x as usize) * 4;
        [
            self.rgba[i],
            self.rgba[i + 1],
            self.rgba[i + 2],
            self.rgba[i + 3],
        ]
    }

    /// What was not drawn as the file asks.
    pub fn warnings(&self) -> &[Warning] {
        &self.warnings
    }

    /// Timings and backends of the render.
    pub fn stats(&self) -> &RenderStats {
        &self.stats
    }

    /// The image as an RGBA8 PNG. The encoder is deterministic: the same
    /// pixels give the same bytes.
    pub fn to_png(&self) -> Vec<u8> {
        encode_png(self.width, self.height, &self.rgba)
    }
}

/// RGBA8 pixels as a PNG.
pub fn encode_png(width: u32, height: u32, rgba: &[u8]) -> Vec<u8> {
    let mut out = Vec::new();
    // Writing into a Vec cannot fail, and the size matches the pixels
    // (every `Image` is built that way; a mismatch is a bug).
    image::codecs::png::PngEncoder::new(&mut out)
        .write_image(rgba, width, height, image::ExtendedColorType::Rgba8)
        .expect("RGBA8 pixels of the given size encode as PNG");
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn png_round_trips() {
        let rgba = vec![255, 0, 0, 255, 0, 0, 0, 0];
        let png = encode_png(2, 1, &rgba);
        let back = image::load_from_memory(&png).unwrap().to_rgba8();
        assert_eq!((back.width(), back.height()), (2, 1));
        assert_eq!(back.as_raw(), &rgba);
    }
}
