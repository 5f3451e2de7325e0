//! What a file is when it is not an SVG, from its first bytes ("magic
//! numbers"), so that a PNG renamed `.svg` is reported as "not an SVG (PNG
//! data)" rather than as an XML or UTF-8 error deep in the parser, and a
//! golden that is not a PNG is named for what it is.
//!
//! The signatures are the ones each format's specification fixes at offset
//! 0: PNG (ISO/IEC 15948 §5.2: the 8 bytes `89 50 4E 47 0D 0A 1A 0A`), JPEG
//! (ITU T.81: SOI `FF D8` followed by a marker `FF`), GIF (`GIF87a`,
//! `GIF89a`), WebP (a RIFF container, `RIFF` size `WEBP`), PDF (`%PDF-`),
//! PostScript (`%!PS`), TIFF (`II*\0` little-endian, `MM\0*` big-endian),
//! ZIP (local file header `PK\3\4`), TrueType/OpenType fonts (`\0\1\0\0`,
//! `OTTO`, `true`), WOFF (`wOFF`, `wOF2`). gzip (`1F 8B`) is not here: it
//! is how SVGZ files start.

/// The format `bytes` start like, when it is one of the non-SVG formats
/// above; `None` for anything else (SVG or not, the parser decides).
pub fn foreign_format(bytes: &[u8]) -> Option<&'static str> {
    let starts = |sig: &[u8]| bytes.starts_with(sig);
    if starts(b"\x89PNG\r\n\x1a\n") {
        Some("PNG")
    } else if starts(b"\xff\xd8\xff") {
        Some("JPEG")
    } else if starts(b"GIF87a") || starts(b"GIF89a") {
        Some("GIF")
    } else if bytes.len() >= 12 && starts(b"RIFF") && &bytes[8..12] == b"WEBP" {
        Some("WebP")
    } else if starts(b"%PDF-") {
        Some("PDF")
    } else if starts(b"%!PS") {
        Some("PostScript")
    } else if starts(b"II*\0") || starts(b"MM\0*") {
        Some("TIFF")
    } else if starts(b"PK\x03\x04") {
        Some("ZIP")
    } else if starts(b"\0\x01\0\0") || starts(b"OTTO") || starts(b"true") {
        Some("font")
    } else if starts(b"wOFF") || starts(b"wOF2") {
        Some("WOFF font")
    } else {
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn signatures() {
        // A real PNG's first bytes, as the image crate writes them.
        let png = crate::encode_png(1, 1, &[0, 0, 0, 0]);
        assert_eq!(foreign_format(&png), Some("PNG"));
        assert_eq!(foreign_format(b"\xff\xd8\xff\xe0\0\x10JFIF"), Some("JPEG"));
        assert_eq!(foreign_format(b"GIF89a\x01\0"), Some("GIF"));
        assert_eq!(foreign_format(b"RIFF\x10\0\0\0WEBPVP8 "), Some("WebP"));
        assert_eq!(foreign_format(b"%PDF-1.7\n"), Some("PDF"));
        assert_eq!(foreign_format(b"PK\x03\x04\x14\0"), Some("ZIP"));
        assert_eq!(foreign_format(b"MM\0*\0\0\0\x08"), Some("TIFF"));
        assert_eq!(foreign_format(b"OTTO\0\x0a"), Some("font"));
    }

    #[test]
    fn svg_and_svgz_are_not_foreign() {
        for ok in [
            &b"<svg xmlns='http://www.w3.org/2000/svg'/>"[..],
            b"<?xml version='1.0'?><svg/>",
            b"\xef\xbb\xbf<svg/>",
            b"\x1f\x8b\x08\0",
            b"",
            b"RIFF\x10\0\0\0WAVE",
            b"\x89PN",
        ] {
            assert_eq!(foreign_format(ok), None, "{ok:?}");
        }
    }
}
