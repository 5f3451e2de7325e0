//! feOffset (Filter Effects 1, §15.19): the input moved by (dx, dy), given
//! in user units and scaled to layer pixels by the engine.
//!
//! As in resvg, a fractional offset is truncated towards zero to whole
//! pixels (no resampling), and an offset of zero passes
//! the input through unchanged.

use rayon::prelude::*;

/// The whole-pixel shift for (dx, dy), or `None` when both are zero and
/// the input passes through.
pub fn whole_pixels(dx: f32, dy: f32) -> Option<(i64, i64)> {
    if dx == 0.0 && dy == 0.0 {
        return None;
    }
    // `as` saturates (and maps NaN to 0): a huge offset moves everything out.
    Some((dx as i64, dy as i64))
}

/// `out(x, y) = src(x - dx, y - dy)`, transparent where that is outside.
pub fn shift(src: &[u8], w: u32, h: u32, dx: i64, dy: i64, out: &mut [u8]) {
    let (wi, hi) = (w as i64, h as i64);
    let row_len = w as usize * 4;
    // Output columns that read inside the image: x in [dx, w + dx) ∩ [0, w).
    let x0 = dx.clamp(0, wi);
    let x1 = wi.saturating_add(dx).clamp(0, wi);
    out.par_chunks_exact_mut(row_len)
        .enumerate()
        .for_each(|(y, row)| {
            row.fill(0);
            let sy = (y as i64).saturating_sub(dy);
            if sy < 0 || sy >= hi || x0 >= x1 {
                return;
            }
            let src_row = &src[sy as usize * row_len..(sy as usize + 1) * row_len];
            let (a, b) = (x0 as usize, x1 as usize);
            // x0 - dx lies in [0, w) when x0 < x1.
            let s = x0.saturating_sub(dx) as usize;
            row[a * 4..b * 4].copy_from_slice(&src_row[s * 4..(s + b - a) * 4]);
        });
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn truncates_towards_zero() {
        assert_eq!(whole_pixels(0.0, 0.0), None);
        assert_eq!(whole_pixels(1.9, -1.9), Some((1, -1)));
        assert_eq!(whole_pixels(0.4, 0.0), Some((0, 0)));
        assert_eq!(whole_pixels(f32::INFINITY, 0.0), Some((i64::MAX, 0)));
    }

    #[test]
    fn shifts_and_clears() {
        // 3 x 2 image, pixel values = index.
        let src: Vec<u8> = (0..6).flat_map(|i| [i, i, i, i]).collect();
        let mut out = vec![7; 24];
        shift(&src, 3, 2, 1, 1, &mut out);
        let px: Vec<u8> = out.chunks(4).map(|p| p[0]).collect();
        // Row 0 is empty; row 1 = [0, src(0,0), src(1,0)].
        assert_eq!(px, [0, 0, 0, 0, 0, 1]);
        shift(&src, 3, 2, -2, 0, &mut out);
        let px: Vec<u8> = out.chunks(4).map(|p| p[0]).collect();
        assert_eq!(px, [2, 0, 0, 5, 0, 0]);
        shift(&src, 3, 2, i64::MAX, 0, &mut out);
        assert!(out.iter().all(|&v| v == 0));
    }
}
