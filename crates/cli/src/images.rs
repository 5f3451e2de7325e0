//! The pixels of an encoding's images, before it is rasterized: raster
//! images of the document (PNG, JPEG, GIF, WebP) decoded with the `image`
//! crate and premultiplied as resvg does (`⌊c · a / 255 + ½⌋` in f64, the
//! first frame of an animation). An image that does not decode, or is
//! larger than [`MAX_IMAGE_PIXELS`], paints nothing and is named in a
//! warning.

use std::borrow::Cow;
use std::sync::Arc;

use strokex_encode::{Encoding, ImagePixels, ImageSource};

/// Largest image decoded, in pixels (a 16384 × 16384 RGBA8 image is 1 GiB):
/// a larger one is refused before its pixels are allocated.
pub const MAX_IMAGE_PIXELS: u64 = 1 << 28;

/// `enc` with every encoded image decoded (borrowed when there is none),
/// and why each image that could not be decoded was left out.
pub(crate) fn resolve(enc: &Encoding) -> (Cow<'_, Encoding>, Vec<String>) {
    if !enc
        .images
        .iter()
        .any(|i| matches!(i, ImageSource::Encoded { .. }))
    {
        return (Cow::Borrowed(enc), Vec::new());
    }
    let mut out = enc.clone();
    let mut problems = Vec::new();
    for src in &mut out.images {
        if let ImageSource::Encoded { kind, .. } = src {
            *src = match decode(kind) {
                Ok(p) => ImageSource::Pixels(p),
                Err(why) => {
                    problems.push(why.clone());
                    ImageSource::Missing(why)
                }
            };
        }
    }
    (Cow::Owned(out), problems)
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
    let mut rgba = img.into_rgba8().into_raw();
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

#[cfg(test)]
mod tests {
    use super::*;

    fn png(w: u32, h: u32, rgba: &[u8]) -> Vec<u8> {
        crate::encode_png(w, h, rgba)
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
