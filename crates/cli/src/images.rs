//! The pixels of an encoding's images, before it is rasterized:
//!
//! * raster images of the document (PNG, JPEG, GIF, WebP) decoded with the
//!   `image` crate and premultiplied as resvg does (`⌊c · a / 255 + ½⌋` in
//!   f64, the first frame of an animation); an image that does not decode,
//!   or is larger than [`MAX_IMAGE_PIXELS`], paints nothing and is named in
//!   a warning;
//! * offscreen scenes (`ImageSource::Scene`: the layers of filtered groups
//!   and pattern tiles, which the encoder made) drawn into premultiplied
//!   RGBA8, as resvg holds its layers, recursively (a sub-scene may hold
//!   images and sub-scenes of its own), always by the CPU twins (expansion
//!   and rasterizer): so the pixels a scene paints are the same bytes
//!   whichever backend draws the scene itself, and the GPU and CPU
//!   renders of the scene stay byte-identical. A filtered layer then goes
//!   through `strokex_filter::apply`, with [`SubRenderer`] drawing what
//!   feImage references.
//!
//! Nesting is bounded twice: the encoder stops at
//! `strokex_encode::offscreen::MAX_DEPTH` levels, and feImage content,
//! which is encoded here while a filter runs, at [`MAX_FEIMAGE_DEPTH`].

use std::borrow::Cow;
use std::cell::RefCell;
use std::sync::Arc;
use std::time::{Duration, Instant};

use strokex_encode::{Coverage, EncodeWarning, Encoding, ImagePixels, ImageSource, SubScene};

use crate::Warning;

/// Largest image decoded, in pixels (a 16384 × 16384 RGBA8 image is 1 GiB):
/// a larger one is refused before its pixels are allocated.
pub const MAX_IMAGE_PIXELS: u64 = 1 << 28;

/// Deepest nesting of feImage content drawn while a filter runs (an feImage
/// that shows a filtered element whose filter has an feImage, ...).
pub const MAX_FEIMAGE_DEPTH: u32 = 4;

/// What drawing an encoding's offscreen scenes did (for
/// [`crate::RenderStats`]).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct OffscreenStats {
    /// Filtered groups' layers drawn and filtered (on the CPU twins).
    pub filter_layers: usize,
    /// Pattern tiles drawn (on the CPU twins).
    pub pattern_tiles: usize,
    /// Pixels of all of them.
    pub pixels: u64,
    /// How long drawing and filtering them took.
    pub took: Duration,
}

/// An encoding with every image turned into pixels.
pub(crate) struct Resolved<'a> {
    pub enc: Cow<'a, Encoding>,
    /// The encoder's warnings, then the images' (each once).
    pub warnings: Vec<Warning>,
    pub offscreen: OffscreenStats,
}

/// What one resolve collects on its way down.
struct Collect {
    tol: f32,
    /// The coverage of anti-aliased paths in feImage content.
    anti_aliased: Coverage,
    warnings: Vec<Warning>,
    stats: OffscreenStats,
}

impl Collect {
    fn warn(&mut self, w: Warning) {
        if !self.warnings.contains(&w) {
            self.warnings.push(w);
        }
    }
}

/// The library's words for an encoder warning.
pub(crate) fn encode_warning(w: &EncodeWarning) -> Warning {
    match w {
        EncodeWarning::Filter(f) => Warning::Filter {
            id: f.filter_id.clone(),
            problem: f.problem.to_string(),
        },
        EncodeWarning::Offscreen { element, problem } => Warning::Offscreen {
            element: element.clone(),
            problem: problem.clone(),
        },
    }
}

/// `enc` with every encoded image decoded and every offscreen scene drawn
/// (borrowed when there is none); `tol` is the expansion tolerance for the
/// offscreen scenes, `anti_aliased` the coverage of the anti-aliased paths
/// that a filter's feImage draws (the encoder has set the others').
pub(crate) fn resolve(enc: &Encoding, tol: f32, anti_aliased: Coverage) -> Resolved<'_> {
    let t = Instant::now();
    let mut c = Collect {
        tol,
        anti_aliased,
        warnings: Vec::new(),
        stats: OffscreenStats::default(),
    };
    for w in &enc.warnings {
        c.warn(encode_warning(w));
    }
    let out = resolve_in(enc, 0, &mut c);
    c.stats.took = t.elapsed();
    Resolved {
        enc: out,
        warnings: c.warnings,
        offscreen: c.stats,
    }
}

fn resolve_in<'a>(enc: &'a Encoding, feimage_depth: u32, c: &mut Collect) -> Cow<'a, Encoding> {
    if !enc
        .images
        .iter()
        .any(|i| matches!(i, ImageSource::Encoded { .. } | ImageSource::Scene(_)))
    {
        return Cow::Borrowed(enc);
    }
    let mut out = enc.clone();
    for src in &mut out.images {
        let made = match src {
            ImageSource::Encoded { kind, .. } => decode(kind).map_err(Warning::Undecodable),
            ImageSource::Scene(sub) => draw_sub_scene(sub, feimage_depth, c),
            _ => continue,
        };
        *src = match made {
            Ok(p) => ImageSource::Pixels(p),
            Err(w) => {
                let why = w.to_string();
                c.warn(w);
                ImageSource::Missing(why)
            }
        };
    }
    Cow::Owned(out)
}

/// Draws `enc` on the CPU twins into premultiplied RGBA8 (transparent
/// where it draws nothing).
fn draw_premultiplied(enc: &Encoding, tol: f32) -> Result<Vec<u8>, String> {
    strokex_raster::check_size(enc.width, enc.height).map_err(|e| e.to_string())?;
    if enc.draws.is_empty() {
        return Ok(vec![0; enc.width as usize * enc.height as usize * 4]);
    }
    let soup = strokex_stroke::expand_cpu(enc, tol).map_err(|e| e.to_string())?;
    let r = strokex_raster::render_premultiplied(enc, &soup).map_err(|e| e.to_string())?;
    Ok(r.image.rgba)
}

/// One offscreen scene's pixels: its images first, then its content, then
/// its filters.
fn draw_sub_scene(
    sub: &SubScene,
    feimage_depth: u32,
    c: &mut Collect,
) -> Result<ImagePixels, Warning> {
    let offscreen = |problem: String| Warning::Offscreen {
        element: if sub.is_filter_layer() {
            format!("filter {}", filter_names(sub))
        } else {
            "pattern".into()
        },
        problem,
    };
    let inner = resolve_in(&sub.encoding, feimage_depth, c);
    let (w, h) = (inner.width, inner.height);
    let rgba = draw_premultiplied(&inner, c.tol).map_err(offscreen)?;
    c.stats.pixels += u64::from(w) * u64::from(h);
    let rgba = if sub.is_filter_layer() {
        c.stats.filter_layers += 1;
        let mut px = strokex_filter::Pixmap::from_vec(w, h, rgba)
            .ok_or_else(|| offscreen("the layer has no pixels".into()))?;
        let renderer = SubRenderer {
            tol: c.tol,
            anti_aliased: c.anti_aliased,
            depth: feimage_depth + 1,
            warnings: RefCell::new(Vec::new()),
        };
        let problems = strokex_filter::apply(
            &sub.filters,
            sub.filter_transform,
            &mut px,
            &renderer,
            &strokex_filter::Limits::default(),
        );
        for p in problems {
            c.warn(Warning::Filter {
                id: p.filter_id.clone(),
                problem: p.problem.to_string(),
            });
        }
        for w in renderer.warnings.into_inner() {
            c.warn(w);
        }
        px.into_vec()
    } else {
        c.stats.pattern_tiles += 1;
        rgba
    };
    Ok(ImagePixels {
        width: w,
        height: h,
        data: Arc::new(rgba),
    })
}

fn filter_names(sub: &SubScene) -> String {
    sub.filters
        .iter()
        .map(|f| f.id())
        .collect::<Vec<_>>()
        .join(", ")
}

/// Draws what a filter's feImage references ([`strokex_filter::
/// GroupRenderer`]): the group's children encoded at the target's size
/// (`strokex_encode::encode_group`), their images and offscreen scenes
/// drawn, then the whole on the CPU twins, composited source-over onto the
/// target. Beyond [`MAX_FEIMAGE_DEPTH`] it draws nothing and warns.
#[derive(Debug)]
pub struct SubRenderer {
    tol: f32,
    anti_aliased: Coverage,
    depth: u32,
    warnings: RefCell<Vec<Warning>>,
}

impl SubRenderer {
    fn warn(&self, w: Warning) {
        let mut ws = self.warnings.borrow_mut();
        if !ws.contains(&w) {
            ws.push(w);
        }
    }
}

impl strokex_filter::GroupRenderer for SubRenderer {
    fn render(
        &self,
        group: &usvg::Group,
        transform: usvg::Transform,
        target: &mut strokex_filter::Pixmap,
    ) {
        let feimage = |problem: String| Warning::Offscreen {
            element: "feImage".into(),
            problem,
        };
        if self.depth > MAX_FEIMAGE_DEPTH {
            self.warn(feimage(format!(
                "nested more than {MAX_FEIMAGE_DEPTH} feImage levels deep; not drawn"
            )));
            return;
        }
        let t = transform;
        let ts = strokex_encode::Transform([t.sx, t.ky, t.kx, t.sy, t.tx, t.ty]);
        let enc = match strokex_encode::encode_group(
            group,
            ts,
            target.width(),
            target.height(),
            self.anti_aliased,
        ) {
            Ok(e) => e,
            Err(e) => {
                self.warn(feimage(e.to_string()));
                return;
            }
        };
        let mut c = Collect {
            tol: self.tol,
            anti_aliased: self.anti_aliased,
            warnings: enc.warnings.iter().map(encode_warning).collect(),
            stats: OffscreenStats::default(),
        };
        let inner = resolve_in(&enc, self.depth, &mut c);
        for w in c.warnings {
            self.warn(w);
        }
        match draw_premultiplied(&inner, self.tol) {
            Ok(src) => source_over(&src, target.data_mut()),
            Err(e) => self.warn(feimage(e)),
        }
    }
}

/// `dst = src + dst · (1 − src_α)` on premultiplied RGBA8, rounded.
fn source_over(src: &[u8], dst: &mut [u8]) {
    for (s, d) in src.chunks_exact(4).zip(dst.chunks_exact_mut(4)) {
        let inv = 255 - u32::from(s[3]);
        for k in 0..4 {
            let v = u32::from(s[k]) + (u32::from(d[k]) * inv + 127) / 255;
            d[k] = v.min(255) as u8;
        }
    }
}

/// Decodes one raster image to premultiplied RGBA8.
pub fn decode(kind: &usvg::ImageKind) -> Result<ImagePixels, String> {
    use image::ImageFormat as F;
    let (data, format, name) = match kind {
        usvg::ImageKind::PNG(d) => (d, F::Png, "PNG"),
        usvg::ImageKind::JPEG(d) => (d, F::Jpeg, "JPEG"),
        usvg::ImageKind::GIF(d) => (d, F::Gif, "GIF"),
        usvg::ImageKind::WEBP(d) => (d, F::WebP, "WebP"),
        usvg::ImageKind::SVG(_) => return Err("it is an SVG, not a raster image".into()),
    };
    let mut reader = image::ImageReader::with_format(std::io::Cursor::new(data.as_slice()), format);
    let mut limits = image::Limits::default();
    limits.max_alloc = Some(MAX_IMAGE_PIXELS * 4);
    reader.limits(limits);
    let img = reader
        .decode()
        .map_err(|e| format!("its {name} data does not decode: {e}"))?;
    let (w, h) = (img.width(), img.height());
    if u64::from(w) * u64::from(h) > MAX_IMAGE_PIXELS {
        return Err(format!(
            "it is a {name} of {w} x {h} pixels, more than the limit of {MAX_IMAGE_PIXELS}"
        ));
    }
    let mut rgba = to_8_bits(img).into_rgba8().into_raw();
    for p in rgba.chunks_exact_mut(4) {
        let a = f64::from(p[3]) / 255.0;
        for c in &mut p[..3] {
            *c = (f64::from(*c) * a + 0.5) as u8;
        }
    }
    Ok(ImagePixels {
        width: w,
        height: h,
        data: Arc::new(rgba),
    })
}

/// A 16-bit image's channels cut to their high byte, as resvg reads a PNG
/// (tiny-skia's `Pixmap::decode_png` asks the `png` crate to strip 16-bit
/// samples, which keeps the high byte); `image`'s own conversion rounds
/// (`⌊(v + 128) / 257⌋`), one level above on many samples, which at low
/// alpha moves the colour a user sees by far more. 8-bit images pass as
/// they are.
fn to_8_bits(img: image::DynamicImage) -> image::DynamicImage {
    use image::{DynamicImage as D, ImageBuffer};
    fn high<P: image::Pixel<Subpixel = u16>, Q: image::Pixel<Subpixel = u8>>(
        b: ImageBuffer<P, Vec<u16>>,
    ) -> ImageBuffer<Q, Vec<u8>> {
        let (w, h) = b.dimensions();
        let bytes = b.into_raw().into_iter().map(|v| (v >> 8) as u8).collect();
        // The same width, height and channel count: the buffer fits.
        ImageBuffer::from_raw(w, h, bytes).expect("one byte per 16-bit sample")
    }
    match img {
        D::ImageLuma16(b) => D::ImageLuma8(high(b)),
        D::ImageLumaA16(b) => D::ImageLumaA8(high(b)),
        D::ImageRgb16(b) => D::ImageRgb8(high(b)),
        D::ImageRgba16(b) => D::ImageRgba8(high(b)),
        other => other,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 16-bit RGBA PNG of the given samples.
    fn png16(w: u32, h: u32, rgba: &[u16]) -> Vec<u8> {
        use image::ImageEncoder;
        let bytes: Vec<u8> = rgba.iter().flat_map(|v| v.to_ne_bytes()).collect();
        let mut out = Vec::new();
        image::codecs::png::PngEncoder::new(&mut out)
            .write_image(&bytes, w, h, image::ExtendedColorType::Rgba16)
            .unwrap();
        out
    }

    #[test]
    fn sixteen_bit_png_keeps_the_high_byte_as_resvg() {
        // Alpha 0x0dff: high byte 13 (resvg); rounded it would be 14. Red
        // 0xff80 → 255; green 0x8000 → 128; blue 0x00ff → 0 (rounded: 1).
        let data = png16(1, 1, &[0xff80, 0x8000, 0x00ff, 0xffff]);
        let p = decode(&usvg::ImageKind::PNG(Arc::new(data))).unwrap();
        assert_eq!(p.data.as_slice(), &[255, 128, 0, 255]);
        let data = png16(1, 1, &[0xffff, 0xffff, 0xffff, 0x0dff]);
        let p = decode(&usvg::ImageKind::PNG(Arc::new(data))).unwrap();
        assert_eq!(p.data.as_slice(), &[13, 13, 13, 13]);
        // resvg's own reading of the same bytes.
        let pm =
            tiny_skia::Pixmap::decode_png(&png16(1, 1, &[0xffff, 0xffff, 0xffff, 0x0dff])).unwrap();
        assert_eq!(pm.data(), p.data.as_slice());
    }

    fn png(w: u32, h: u32, rgba: &[u8]) -> Vec<u8> {
        crate::encode_png(w, h, rgba)
    }

    #[test]
    fn feimage_content_composites_source_over() {
        // dst = src + dst (255 - src_a) / 255, rounded: 200 * 127 / 255 =
        // 99.6 -> 100; alpha 128 + 127 = 255; a transparent source keeps
        // the target.
        let mut dst = [0, 0, 200, 255, 10, 20, 30, 40];
        source_over(&[100, 0, 0, 128, 0, 0, 0, 0], &mut dst);
        assert_eq!(dst, [100, 0, 100, 255, 10, 20, 30, 40]);
    }

    #[test]
    fn png_decodes_premultiplied() {
        let data = png(2, 1, &[255, 0, 0, 255, 200, 100, 50, 128]);
        let p = decode(&usvg::ImageKind::PNG(Arc::new(data))).unwrap();
        assert_eq!((p.width, p.height), (2, 1));
        // 200 · 128/255 = 100.4 → 100; 100 · … = 50.2 → 50; 50 · … = 25.1.
        assert_eq!(p.data.as_slice(), &[255, 0, 0, 255, 100, 50, 25, 128]);
    }

    #[test]
    fn bad_data_is_an_error_not_a_panic() {
        for kind in [
            usvg::ImageKind::PNG(Arc::new(b"not a png".to_vec())),
            usvg::ImageKind::JPEG(Arc::new(vec![0xff, 0xd8, 0xff])),
            usvg::ImageKind::GIF(Arc::new(Vec::new())),
            usvg::ImageKind::WEBP(Arc::new(b"RIFF".to_vec())),
        ] {
            let e = decode(&kind).unwrap_err();
            assert!(e.contains("does not decode"), "{e}");
        }
    }

    /// CRC-32 (IEEE, reflected, as PNG chunks use it), bit by bit.
    fn crc32(bytes: &[u8]) -> u32 {
        let mut c = !0u32;
        for &b in bytes {
            c ^= u32::from(b);
            for _ in 0..8 {
                c = if c & 1 != 0 {
                    (c >> 1) ^ 0xedb8_8320
                } else {
                    c >> 1
                };
            }
        }
        !c
    }

    #[test]
    fn a_huge_declared_size_is_refused_before_allocating() {
        // A valid 1 x 1 PNG whose header is rewritten to claim 60000 x
        // 60000 pixels (3.6e9, above the limit), with a correct checksum.
        let mut data = png(1, 1, &[0, 0, 0, 0]);
        // The IHDR chunk: length at 8, type at 12, width and height at
        // 16..24, CRC of type + data at 29..33.
        assert_eq!(&data[12..16], b"IHDR");
        assert_eq!(
            crc32(&data[12..29]).to_be_bytes(),
            data[29..33],
            "checksum rule"
        );
        data[16..20].copy_from_slice(&60000u32.to_be_bytes());
        data[20..24].copy_from_slice(&60000u32.to_be_bytes());
        let crc = crc32(&data[12..29]).to_be_bytes();
        data[29..33].copy_from_slice(&crc);
        let e = decode(&usvg::ImageKind::PNG(Arc::new(data))).unwrap_err();
        assert!(
            e.contains("does not decode") || e.contains("more than the limit"),
            "{e}"
        );
    }
}
