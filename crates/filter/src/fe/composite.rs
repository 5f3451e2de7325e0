//! feComposite (Filter Effects 1, §15.12) and feMerge (§15.16): the
//! Porter-Duff operators on premultiplied colour, `in` (A) onto `in2` (B):
//!
//! | operator | result |
//! | --- | --- |
//! | over | A + B (1 - αA) |
//! | in | A αB |
//! | out | A (1 - αB) |
//! | atop | A αB + B (1 - αA) |
//! | xor | A (1 - αB) + B (1 - αA) |
//! | lighter | min(1, A + B) |
//! | arithmetic | k1 A B + k2 A + k3 B + k4, alpha clamped to [0, 1], colour to [0, alpha] |
//!
//! The Porter-Duff operators are computed exactly in integers
//! (`round(x / 255)`); arithmetic in `f32`, truncated to bytes as resvg
//! does.

use rayon::prelude::*;
use usvg::filter::CompositeOperator;

use super::util::clamp_nan;
use crate::color::div255;

const CHUNK: usize = 4 * 512;

/// Writes `a` composited onto `b` with `op` into `out`.
pub fn apply(op: CompositeOperator, a: &[u8], b: &[u8], out: &mut [u8]) {
    out.par_chunks_mut(CHUNK)
        .zip(a.par_chunks(CHUNK))
        .zip(b.par_chunks(CHUNK))
        .for_each(|((o, a), b)| {
            for ((o, a), b) in o
                .chunks_exact_mut(4)
                .zip(a.chunks_exact(4))
                .zip(b.chunks_exact(4))
            {
                o.copy_from_slice(&pixel(op, a, b));
            }
        });
}

/// `src` drawn source-over onto `dst`, in place (feMerge's step).
pub fn source_over_in_place(src: &[u8], dst: &mut [u8]) {
    dst.par_chunks_mut(CHUNK)
        .zip(src.par_chunks(CHUNK))
        .for_each(|(d, s)| {
            for (d, s) in d.chunks_exact_mut(4).zip(s.chunks_exact(4)) {
                let inv = 255 - s[3] as u32;
                for i in 0..4 {
                    d[i] = (s[i] as u32 + div255(d[i] as u32 * inv) as u32).min(255) as u8;
                }
            }
        });
}

/// One pixel of `a` composited onto `b`.
pub fn pixel(op: CompositeOperator, a: &[u8], b: &[u8]) -> [u8; 4] {
    let (aa, ba) = (a[3] as u32, b[3] as u32);
    let mut o = [0u8; 4];
    match op {
        CompositeOperator::Over => {
            for i in 0..4 {
                o[i] = (a[i] as u32 + div255(b[i] as u32 * (255 - aa)) as u32).min(255) as u8;
            }
        }
        CompositeOperator::In => {
            for i in 0..4 {
                o[i] = div255(a[i] as u32 * ba);
            }
        }
        CompositeOperator::Out => {
            for i in 0..4 {
                o[i] = div255(a[i] as u32 * (255 - ba));
            }
        }
        CompositeOperator::Atop => {
            for i in 0..4 {
                let v = a[i] as u32 * ba + b[i] as u32 * (255 - aa);
                o[i] = div255(v.min(255 * 255));
            }
        }
        CompositeOperator::Xor => {
            for i in 0..4 {
                let v = a[i] as u32 * (255 - ba) + b[i] as u32 * (255 - aa);
                o[i] = div255(v.min(255 * 255));
            }
        }
        CompositeOperator::Lighter => {
            for i in 0..4 {
                o[i] = (a[i] as u32 + b[i] as u32).min(255) as u8;
            }
        }
        CompositeOperator::Arithmetic { k1, k2, k3, k4 } => {
            let f = |i: usize| {
                let x = a[i] as f32 / 255.0;
                let y = b[i] as f32 / 255.0;
                k1 * x * y + k2 * x + k3 * y + k4
            };
            let alpha = clamp_nan(f(3), 0.0, 1.0);
            if alpha > 0.0 {
                // Truncated to bytes, as resvg does; truncation keeps
                // colour <= alpha.
                for (i, v) in o.iter_mut().take(3).enumerate() {
                    *v = (clamp_nan(f(i), 0.0, alpha) * 255.0) as u8;
                }
                o[3] = (alpha * 255.0) as u8;
            }
        }
    }
    o
}

#[cfg(test)]
mod tests {
    use super::*;

    const A: [u8; 4] = [100, 0, 0, 200]; // premultiplied red-ish, alpha 0.784
    const B: [u8; 4] = [0, 0, 150, 150]; // premultiplied blue, alpha 0.588

    fn r(v: f64) -> u8 {
        v.round() as u8
    }

    #[test]
    fn porter_duff_by_hand() {
        use CompositeOperator::*;
        // over: A + B (1 - 200/255)
        let o = pixel(Over, &A, &B);
        assert_eq!(
            o,
            [
                100,
                0,
                r(150.0 * 55.0 / 255.0),
                r(200.0 + 150.0 * 55.0 / 255.0)
            ]
        );
        // in: A * 150/255
        let o = pixel(In, &A, &B);
        assert_eq!(
            o,
            [r(100.0 * 150.0 / 255.0), 0, 0, r(200.0 * 150.0 / 255.0)]
        );
        // out: A * 105/255
        let o = pixel(Out, &A, &B);
        assert_eq!(
            o,
            [r(100.0 * 105.0 / 255.0), 0, 0, r(200.0 * 105.0 / 255.0)]
        );
        // atop: A αB + B (1 - αA): alpha = αB.
        let o = pixel(Atop, &A, &B);
        assert_eq!(o[3], 150);
        assert_eq!(o[0], r(100.0 * 150.0 / 255.0));
        assert_eq!(o[2], r(150.0 * 55.0 / 255.0));
        // xor alpha: αA (1 - αB) + αB (1 - αA)
        let o = pixel(Xor, &A, &B);
        assert_eq!(o[3], r((200.0 * 105.0 + 150.0 * 55.0) / 255.0));
        let o = pixel(Lighter, &A, &B);
        assert_eq!(o, [100, 0, 150, 255]);
    }

    #[test]
    fn arithmetic_clamps() {
        // k2 = k3 = 1: the sum, alpha clamped to 1.
        let op = CompositeOperator::Arithmetic {
            k1: 0.0,
            k2: 1.0,
            k3: 1.0,
            k4: 0.0,
        };
        assert_eq!(pixel(op, &A, &B), [100, 0, 150, 255]);
        // k4 = 0.5 alone: colour 0.5 clamped to alpha 0.5, 127.5 truncated.
        let op = CompositeOperator::Arithmetic {
            k1: 0.0,
            k2: 0.0,
            k3: 0.0,
            k4: 0.5,
        };
        assert_eq!(pixel(op, &A, &B), [127, 127, 127, 127]);
        // Negative alpha: transparent.
        let op = CompositeOperator::Arithmetic {
            k1: 0.0,
            k2: -1.0,
            k3: 0.0,
            k4: 0.0,
        };
        assert_eq!(pixel(op, &A, &B), [0, 0, 0, 0]);
        // k1: the product A B: 100/255 * 0 = 0 for red, alpha 200*150/255².
        let op = CompositeOperator::Arithmetic {
            k1: 1.0,
            k2: 0.0,
            k3: 0.0,
            k4: 0.0,
        };
        // 200 * 150 / 255 = 117.6, truncated.
        assert_eq!(pixel(op, &A, &B), [0, 0, 0, 117]);
    }

    #[test]
    fn merge_step_is_over() {
        let mut d = B.to_vec();
        source_over_in_place(&A, &mut d);
        assert_eq!(d, pixel(CompositeOperator::Over, &A, &B).to_vec());
    }
}
