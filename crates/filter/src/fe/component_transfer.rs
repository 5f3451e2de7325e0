//! feComponentTransfer (Filter Effects 1, §15.11): each channel of the
//! straight colour C in [0, 1] through its function, then clamped:
//!
//! - `table` v0..vn: for C < 1, k = floor(C n), C' = vk + (C - k/n) n (vk+1 - vk);
//!   C' = vn at C = 1 (one value: constant);
//! - `discrete` v0..vn-1: k = floor(C n), C' = vk (vn-1 at C = 1);
//! - `linear`: C' = slope C + intercept;
//! - `gamma`: C' = amplitude C^exponent + offset;
//! - `identity`, or an empty table: C unchanged.
//!
//! Results are truncated to bytes, as resvg does. Since the input is 8-bit, each function becomes a 256-entry lookup
//! table per filter, computed once per primitive from these formulas.

use rayon::prelude::*;
use usvg::filter::{ComponentTransfer, TransferFunction};

use super::util::unit_to_u8_floor;
use crate::color::{premul, unpremul_table};

/// The transfer function at `c` in [0, 1], unclamped (may be NaN or
/// infinite for hostile parameters; the caller clamps).
pub fn eval(f: &TransferFunction, c: f32) -> f32 {
    match f {
        TransferFunction::Identity => c,
        TransferFunction::Table(v) if v.is_empty() => c,
        TransferFunction::Discrete(v) if v.is_empty() => c,
        TransferFunction::Table(v) => {
            let n = v.len() - 1;
            if n == 0 {
                return v[0];
            }
            if c >= 1.0 {
                return v[n];
            }
            let k = ((c * n as f32).floor().max(0.0) as usize).min(n - 1);
            v[k] + (c - k as f32 / n as f32) * n as f32 * (v[k + 1] - v[k])
        }
        TransferFunction::Discrete(v) => {
            let n = v.len();
            let k = ((c * n as f32).floor().max(0.0) as usize).min(n - 1);
            v[k]
        }
        TransferFunction::Linear { slope, intercept } => slope * c + intercept,
        TransferFunction::Gamma {
            amplitude,
            exponent,
            offset,
        } => amplitude * c.powf(*exponent) + offset,
    }
}

/// The 256-entry table of `f` on 8-bit input.
pub fn lut(f: &TransferFunction) -> [u8; 256] {
    let mut t = [0u8; 256];
    for (i, v) in t.iter_mut().enumerate() {
        *v = unit_to_u8_floor(eval(f, i as f32 / 255.0));
    }
    t
}

/// Applies `fe`'s four functions to premultiplied `data` in place.
pub fn apply(fe: &ComponentTransfer, data: &mut [u8]) {
    let t = [
        lut(fe.func_r()),
        lut(fe.func_g()),
        lut(fe.func_b()),
        lut(fe.func_a()),
    ];
    let un = unpremul_table();
    data.par_chunks_mut(4 * 512).for_each(|chunk| {
        for p in chunk.chunks_exact_mut(4) {
            let a = p[3];
            let un = &un[a as usize];
            let s = [un[p[0] as usize], un[p[1] as usize], un[p[2] as usize]];
            let na = t[3][a as usize];
            for i in 0..3 {
                p[i] = premul(t[i][s[i] as usize], na);
            }
            p[3] = na;
        }
    });
}

#[cfg(test)]
mod tests {
    use super::*;
    use TransferFunction as F;

    #[test]
    fn table_interpolates() {
        let f = F::Table(vec![0.0, 1.0, 0.0]);
        // n = 2: C = 0.25 -> k = 0, 0 + 0.25 * 2 * 1 = 0.5; C = 0.75 -> 1 - 0.5.
        assert!((eval(&f, 0.25) - 0.5).abs() < 1e-6);
        assert!((eval(&f, 0.75) - 0.5).abs() < 1e-6);
        assert_eq!(eval(&f, 1.0), 0.0);
        assert_eq!(eval(&F::Table(vec![0.3]), 0.9), 0.3);
        assert_eq!(eval(&F::Table(vec![]), 0.9), 0.9);
    }

    #[test]
    fn discrete_steps() {
        let f = F::Discrete(vec![0.1, 0.5, 0.9]);
        assert_eq!(eval(&f, 0.0), 0.1);
        assert_eq!(eval(&f, 0.34), 0.5);
        assert_eq!(eval(&f, 0.67), 0.9);
        assert_eq!(eval(&f, 1.0), 0.9);
    }

    #[test]
    fn linear_and_gamma() {
        let f = F::Linear {
            slope: 0.5,
            intercept: 0.25,
        };
        // 0.75 * 255 = 191.25 -> 191.
        assert_eq!(lut(&f)[255], 191);
        let g = F::Gamma {
            amplitude: 2.0,
            exponent: 2.0,
            offset: 0.0,
        };
        // 2 * (128/255)^2 = 0.50392 -> 128.5 -> 128.
        assert_eq!(lut(&g)[128], 128);
        // 0^-1 is infinite: clamped to 1, never NaN.
        let h = F::Gamma {
            amplitude: 1.0,
            exponent: -1.0,
            offset: 0.0,
        };
        assert_eq!(lut(&h)[0], 255);
        let nan = F::Linear {
            slope: f32::INFINITY,
            intercept: f32::NEG_INFINITY,
        };
        assert_eq!(lut(&nan)[100], 0);
    }
}
