//! Helpers the primitives share: row-parallel iteration, transposition
//! (so column passes run as row passes over contiguous memory), and
//! float-to-byte conversion that never lets NaN through.

use rayon::prelude::*;

/// `src` holds `h` rows of `w` pixels of 4 elements; the result holds `w`
/// rows of `h` pixels: pixel (x, y) moves to (y, x). Done in 32 x 32 blocks
/// for cache locality, bands of output rows in parallel.
pub fn transpose<T: Copy + Default + Send + Sync>(src: &[T], w: usize, h: usize) -> Vec<T> {
    const B: usize = 32;
    let mut dst = vec![T::default(); src.len()];
    dst.par_chunks_mut(B * h * 4)
        .enumerate()
        .for_each(|(band, out)| {
            // Output rows band*B .. band*B + out.len() / (h*4) are input columns.
            let x0 = band * B;
            let xs = out.len() / (h * 4);
            for y0 in (0..h).step_by(B) {
                let y1 = (y0 + B).min(h);
                for dx in 0..xs {
                    let x = x0 + dx;
                    for y in y0..y1 {
                        let s = (y * w + x) * 4;
                        let d = (dx * h + y) * 4;
                        out[d..d + 4].copy_from_slice(&src[s..s + 4]);
                    }
                }
            }
        });
    dst
}

/// `v` in [0, 1] to a byte, rounded to nearest; NaN gives 0.
#[inline]
pub fn unit_to_u8(v: f32) -> u8 {
    if v.is_nan() {
        0
    } else {
        (v.clamp(0.0, 1.0) * 255.0 + 0.5) as u8
    }
}

/// `v` in [0, 1] to a byte, truncated (`floor(v · 255)`) as resvg
/// quantises feColorMatrix, feComponentTransfer and arithmetic feComposite
/// (the suite's references show it at low alpha); NaN gives 0.
#[inline]
pub fn unit_to_u8_floor(v: f32) -> u8 {
    if v.is_nan() {
        0
    } else {
        (v.clamp(0.0, 1.0) * 255.0) as u8
    }
}

/// `v` clamped to [lo, hi]; NaN gives `lo`.
#[inline]
pub fn clamp_nan(v: f32, lo: f32, hi: f32) -> f32 {
    if v.is_nan() {
        lo
    } else {
        v.clamp(lo, hi)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn transpose_moves_pixels() {
        let (w, h) = (37usize, 70usize);
        let src: Vec<u16> = (0..w * h * 4).map(|i| i as u16).collect();
        let t = transpose(&src, w, h);
        for y in 0..h {
            for x in 0..w {
                for c in 0..4 {
                    assert_eq!(t[(x * h + y) * 4 + c], src[(y * w + x) * 4 + c]);
                }
            }
        }
        assert_eq!(transpose(&t, h, w), src);
    }

    #[test]
    fn bytes_from_floats() {
        assert_eq!(unit_to_u8(f32::NAN), 0);
        assert_eq!(unit_to_u8(2.0), 255);
        assert_eq!(unit_to_u8(-1.0), 0);
        assert_eq!(unit_to_u8(0.5), 128);
        assert_eq!(unit_to_u8_floor(0.5), 127);
        assert_eq!(unit_to_u8_floor(f32::NAN), 0);
        assert_eq!(unit_to_u8_floor(7.0), 255);
        assert_eq!(clamp_nan(f32::NAN, 0.0, 1.0), 0.0);
    }
}
