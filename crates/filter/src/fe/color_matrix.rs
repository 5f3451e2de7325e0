//! feColorMatrix (Filter Effects 1, §15.10), on straight (unpremultiplied)
//! colour in [0, 1]:
//!
//! - `matrix`: `[R' G' B' A'] = M · [R G B A 1]` with the 20 given values;
//! - `saturate` s and `hueRotate` θ: the 3 x 3 matrices of the
//!   specification (luminance weights 0.213, 0.715, 0.072), alpha kept;
//! - `luminanceToAlpha`: `A' = 0.2125 R + 0.7154 G + 0.0721 B`, colour 0.
//!
//! Results are clamped to [0, 1], truncated to bytes (as resvg does) and
//! premultiplied again.

use rayon::prelude::*;
use usvg::filter::ColorMatrixKind;

use super::util::unit_to_u8_floor;
use crate::color::{premul, unpremul_table};

/// The 4 x 5 matrix a `kind` applies (rows R, G, B, A; last column the
/// offset).
pub fn matrix(kind: &ColorMatrixKind) -> [f32; 20] {
    match kind {
        ColorMatrixKind::Matrix(m) => {
            let mut out = [0.0; 20];
            for (o, v) in out.iter_mut().zip(m.iter()) {
                *o = *v;
            }
            out
        }
        ColorMatrixKind::Saturate(s) => {
            let s = s.get();
            #[rustfmt::skip]
            let m = [
                0.213 + 0.787 * s, 0.715 - 0.715 * s, 0.072 - 0.072 * s, 0.0, 0.0,
                0.213 - 0.213 * s, 0.715 + 0.285 * s, 0.072 - 0.072 * s, 0.0, 0.0,
                0.213 - 0.213 * s, 0.715 - 0.715 * s, 0.072 + 0.928 * s, 0.0, 0.0,
                0.0, 0.0, 0.0, 1.0, 0.0,
            ];
            m
        }
        ColorMatrixKind::HueRotate(deg) => {
            let (sin, cos) = deg.to_radians().sin_cos();
            #[rustfmt::skip]
            let m = [
                0.213 + cos * 0.787 - sin * 0.213,
                0.715 - cos * 0.715 - sin * 0.715,
                0.072 - cos * 0.072 + sin * 0.928,
                0.0, 0.0,
                0.213 - cos * 0.213 + sin * 0.143,
                0.715 + cos * 0.285 + sin * 0.140,
                0.072 - cos * 0.072 - sin * 0.283,
                0.0, 0.0,
                0.213 - cos * 0.213 - sin * 0.787,
                0.715 - cos * 0.715 + sin * 0.715,
                0.072 + cos * 0.928 + sin * 0.072,
                0.0, 0.0,
                0.0, 0.0, 0.0, 1.0, 0.0,
            ];
            m
        }
        ColorMatrixKind::LuminanceToAlpha => {
            #[rustfmt::skip]
            let m = [
                0.0, 0.0, 0.0, 0.0, 0.0,
                0.0, 0.0, 0.0, 0.0, 0.0,
                0.0, 0.0, 0.0, 0.0, 0.0,
                0.2125, 0.7154, 0.0721, 0.0, 0.0,
            ];
            m
        }
    }
}

/// One straight pixel through `m`.
pub fn straight_pixel(m: &[f32; 20], p: [u8; 4]) -> [u8; 4] {
    let c = p.map(|v| v as f32 / 255.0);
    let mut out = [0u8; 4];
    for (row, o) in out.iter_mut().enumerate() {
        let r = &m[row * 5..row * 5 + 5];
        *o = unit_to_u8_floor(r[0] * c[0] + r[1] * c[1] + r[2] * c[2] + r[3] * c[3] + r[4]);
    }
    out
}

/// Applies `kind` to premultiplied `data` in place.
pub fn apply(kind: &ColorMatrixKind, data: &mut [u8]) {
    let m = matrix(kind);
    let un = unpremul_table();
    data.par_chunks_mut(4 * 512).for_each(|chunk| {
        for p in chunk.chunks_exact_mut(4) {
            let a = p[3];
            let un = &un[a as usize];
            let s = [un[p[0] as usize], un[p[1] as usize], un[p[2] as usize], a];
            let o = straight_pixel(&m, s);
            p.copy_from_slice(&[
                premul(o[0], o[3]),
                premul(o[1], o[3]),
                premul(o[2], o[3]),
                o[3],
            ]);
        }
    });
}

#[cfg(test)]
mod tests {
    use super::*;
    use usvg::filter::ColorMatrixKind as K;

    fn saturate(s: f32) -> K {
        K::Saturate(usvg::PositiveF32::new(s).unwrap())
    }

    #[test]
    fn saturate_zero_is_luminance_grey() {
        // Opaque red: every channel becomes 0.213 -> 54.3 -> 54.
        let mut d = vec![255, 0, 0, 255];
        apply(&saturate(0.0), &mut d);
        assert_eq!(d, [54, 54, 54, 255]);
        // saturate 1 is the identity.
        let mut d = vec![10, 20, 30, 255];
        apply(&saturate(1.0), &mut d);
        assert_eq!(d, [10, 20, 30, 255]);
    }

    #[test]
    fn hue_rotate_180_by_hand() {
        // cos = -1, sin = 0: R' row = (0.213 - 0.787, 0.715 + 0.715, 0.072 + 0.072).
        let m = matrix(&K::HueRotate(180.0));
        assert!((m[0] - (0.213 - 0.787)).abs() < 1e-6);
        assert!((m[1] - 1.43).abs() < 1e-6);
        assert!((m[2] - 0.144).abs() < 1e-6);
        // Opaque green (0, 1, 0): R' = 1.43 -> 1, G' = 0.715 - 0.285 = 0.43,
        // B' = 0.715 + 0.715 = 1.43 -> 1.
        let mut d = vec![0, 255, 0, 255];
        apply(&K::HueRotate(180.0), &mut d);
        // 0.43 * 255 = 109.65, truncated.
        assert_eq!(d, [255, 109, 255, 255]);
    }

    #[test]
    fn luminance_to_alpha() {
        let mut d = vec![0, 0, 255, 255, 0, 255, 0, 255];
        apply(&K::LuminanceToAlpha, &mut d);
        // Blue: 0.0721 * 255 = 18.4; green: 0.7154 * 255 = 182.4.
        assert_eq!(d, [0, 0, 0, 18, 0, 0, 0, 182]);
    }

    #[test]
    fn matrix_works_on_straight_colour() {
        // Swap red and blue, alpha halves, offset +0.1 on green.
        #[rustfmt::skip]
        let m = vec![
            0.0, 0.0, 1.0, 0.0, 0.0,
            0.0, 1.0, 0.0, 0.0, 0.1,
            1.0, 0.0, 0.0, 0.0, 0.0,
            0.0, 0.0, 0.0, 0.5, 0.0,
        ];
        // Straight (200, 0, 100) at alpha 255 -> (100, 25.5, 200) at 127.5,
        // truncated: (100, 25, 200) at 127.
        let mut d = vec![200, 0, 100, 255];
        apply(&K::Matrix(m), &mut d);
        assert_eq!(
            d,
            [premul(100, 127), premul(25, 127), premul(200, 127), 127]
        );
    }
}
