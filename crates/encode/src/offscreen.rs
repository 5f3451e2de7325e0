//! Bounds on the content the encoder sends offscreen ([`crate::SubScene`]:
//! the layers of filtered groups and pattern tiles), and the tile geometry
//! of a pattern.
//!
//! Pattern tiles are drawn at device resolution as resvg 0.50 draws them
//! (`render_pattern_pixmap` in its `path.rs`): with M the path's transform
//! times `patternTransform`, the tile has `round(w · Sx) × round(h · Sy)`
//! pixels for the pattern rectangle `w × h`, where `Sx = |(a, b)|` and
//! `Sy = |(c, d)|` are the lengths M gives the unit axes; its content is
//! drawn with `scale(W / w, H / h)` for the rounded size `W × H`, and the
//! tile is painted through `M · translate(x, y) · scale(w / W, h / H)`,
//! repeated, with bicubic sampling. A tile that rounds to zero pixels on
//! either side paints nothing (resvg cannot make it either).
//!
//! Every sub-scene is held in memory until the scene is drawn, and may
//! nest (a pattern inside a pattern, a filter inside a tile), so the walk
//! counts them: at most [`MAX_DEPTH`] levels, at most
//! [`MAX_TOTAL_PIXELS`] pixels in all, and a tile of more than
//! [`MAX_TILE_PIXELS`] pixels is drawn at a lower resolution (its aspect
//! kept). Each case is an [`crate::EncodeWarning::Offscreen`].

/// Deepest nesting of offscreen content (a pattern in a pattern in a
/// filter, ...). usvg already breaks reference cycles; this bounds long
/// legitimate chains.
pub const MAX_DEPTH: u32 = 8;

/// Most pixels all the offscreen images of one encoding may have together:
/// 2^26 (256 MiB of RGBA8; 30 times a 4K canvas).
pub const MAX_TOTAL_PIXELS: u64 = 1 << 26;

/// Most pixels one pattern tile may have: 2^24 (a 4096 × 4096 tile, 64
/// MiB), twice a 4K canvas; a larger tile is drawn at a lower resolution.
pub const MAX_TILE_PIXELS: u64 = 1 << 24;

/// The pixel size of a pattern tile for a pattern rectangle `w × h` drawn
/// with axis scales `sx`, `sy` (module docs), and whether it was reduced
/// to [`MAX_TILE_PIXELS`]. `None` when it rounds to nothing or is not
/// finite.
pub(crate) fn tile_size(w: f32, h: f32, sx: f32, sy: f32) -> Option<((u32, u32), bool)> {
    let (tw, th) = ((w * sx).round(), (h * sy).round());
    if !(tw >= 1.0 && th >= 1.0 && tw.is_finite() && th.is_finite()) {
        return None;
    }
    let (tw, th) = (f64::from(tw), f64::from(th));
    let area = tw * th;
    let max = MAX_TILE_PIXELS as f64;
    if area <= max {
        return Some(((tw as u32, th as u32), false));
    }
    let f = (max / area).sqrt();
    let w2 = (tw * f).floor().clamp(1.0, max);
    let h2 = (th * f).floor().clamp(1.0, (max / w2).floor());
    Some(((w2 as u32, h2 as u32), true))
}

/// A stream transform as usvg's.
pub(crate) fn to_usvg(t: crate::Transform) -> usvg::Transform {
    let [a, b, c, d, e, f] = t.0;
    usvg::Transform::from_row(a, b, c, d, e, f)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tiles_round_as_resvg_and_stay_bounded() {
        assert_eq!(tile_size(20.0, 10.0, 1.5, 2.0), Some(((30, 20), false)));
        // 0.4 px rounds to nothing: no tile.
        assert_eq!(tile_size(0.4, 10.0, 1.0, 1.0), None);
        assert_eq!(tile_size(f32::NAN, 10.0, 1.0, 1.0), None);
        assert_eq!(tile_size(1e30, 1e30, 1e30, 1.0), None);
        // A huge tile keeps its aspect and fits the limit.
        let ((w, h), capped) = tile_size(100_000.0, 50_000.0, 1.0, 1.0).unwrap();
        assert!(capped);
        assert!(u64::from(w) * u64::from(h) <= MAX_TILE_PIXELS);
        assert!(
            (f64::from(w) / f64::from(h) - 2.0).abs() < 0.01,
            "{w} x {h}"
        );
        // A thin one: its long side is cut so the area fits.
        let ((w, h), capped) = tile_size(1.0e9, 1.0, 1.0, 1.0).unwrap();
        assert!(capped && h == 1 && u64::from(w) <= MAX_TILE_PIXELS);
    }
}
