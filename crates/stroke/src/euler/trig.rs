//! sin and cos of the CPU twin, the same bits for one value and for a
//! batch on vector lanes.
//!
//! `f32::sin_cos` is glibc's `sincosf`, which has no lane form and whose
//! result depends on the variant the loader picks (an FMA one on newer
//! x86). [`sin_cos`] instead evaluates in f64 with IEEE adds, multiplies
//! and conversions only, which a vector lane performs exactly as a scalar
//! register does (Rust never fuses a multiply and an add), so
//! [`sin_cos_batch`], the same loop compiled for AVX2 where the CPU has
//! it (runtime dispatch through `pulp`), gives the same bits:
//!
//! 1. reduction by π/2 in two parts (Cody–Waite): `k = round(x · 2/π)`
//!    (ties to even, by adding and subtracting 1.5 · 2⁵²), then
//!    `r = (x − k P1) − k P2` with `P1` π/2 cut to 33 bits, so that `k P1`
//!    is exact for `|k| < 2²⁰` and `x − k P1` is exact (the two are
//!    close); `|r| ≤ π/4`, off by under 10⁻²⁰ for `|x| ≤` [`REDUCE_MAX`];
//! 2. Taylor polynomials on `[−π/4, π/4]`: sin to `r⁹`, cos to `r¹⁰`; the
//!    first terms left out are below 2.5 · 10⁻⁹ and 1.2 · 10⁻¹⁰ of the
//!    value, under 0.05 of an f32 ulp;
//! 3. the quadrant `k mod 4` picks and signs the pair, and one rounding to
//!    f32 ends it: within 0.55 ulp of the true value (test
//!    `trig_is_within_0_55_ulp` against f64's own sin and cos).
//!
//! Past [`REDUCE_MAX`] (no caller of the twin gets there: its angles are
//! clamped, see [`super::hermite`]) and for non-finite input both forms
//! use f64's `sin_cos`, rounded.

use std::sync::OnceLock;

/// Largest |x| reduced in two parts (`|k| < 2²⁰` with margin).
pub const REDUCE_MAX: f32 = 524_288.0;

const FRAC_2_PI: f64 = std::f64::consts::FRAC_2_PI;
/// π/2 to 33 significant bits.
const P1: f64 = 1.570_796_326_734_125_6;
/// π/2 − P1.
const P2: f64 = 6.077_100_506_506_192e-11;
/// 1.5 · 2⁵²: adding it rounds to an integer, ties to even.
const ROUND: f64 = 6_755_399_441_055_744.0;

const S1: f64 = -1.0 / 6.0;
const S2: f64 = 1.0 / 120.0;
const S3: f64 = -1.0 / 5040.0;
const S4: f64 = 1.0 / 362_880.0;
const C1: f64 = -0.5;
const C2: f64 = 1.0 / 24.0;
const C3: f64 = -1.0 / 720.0;
const C4: f64 = 1.0 / 40_320.0;
const C5: f64 = -1.0 / 3_628_800.0;

/// The reduced evaluation, valid for `|x| ≤ REDUCE_MAX`; branch-free so
/// that a loop of it vectorizes.
#[inline(always)]
fn reduced(x: f32) -> (f32, f32) {
    let x = f64::from(x);
    let t = x * FRAC_2_PI + ROUND;
    let q = t.to_bits() & 3;
    let k = t - ROUND;
    let r = (x - k * P1) - k * P2;
    let r2 = r * r;
    let s = r + r * r2 * (S1 + r2 * (S2 + r2 * (S3 + r2 * S4)));
    let c = 1.0 + r2 * (C1 + r2 * (C2 + r2 * (C3 + r2 * (C4 + r2 * C5))));
    let (sin, cos) = match q {
        0 => (s, c),
        1 => (c, -s),
        2 => (-s, -c),
        _ => (-c, s),
    };
    (sin as f32, cos as f32)
}

/// The evaluation outside the reduced range.
#[cold]
fn wide(x: f32) -> (f32, f32) {
    let (s, c) = f64::from(x).sin_cos();
    (s as f32, c as f32)
}

/// `(sin x, cos x)` (module docs).
#[inline]
pub fn sin_cos(x: f32) -> (f32, f32) {
    if x.abs() <= REDUCE_MAX {
        reduced(x)
    } else {
        wide(x)
    }
}

/// Whether batches run on the widest lanes the CPU has: yes unless
/// `STROKEX_NO_LANES` is set (to anything), which keeps every batch on
/// the baseline instructions (the bits are the same either way; this is
/// for checking that, and for timing both).
fn lanes_enabled() -> bool {
    static ON: OnceLock<bool> = OnceLock::new();
    *ON.get_or_init(|| std::env::var_os("STROKEX_NO_LANES").is_none())
}

fn arch() -> Option<pulp::Arch> {
    static ARCH: OnceLock<Option<pulp::Arch>> = OnceLock::new();
    *ARCH.get_or_init(|| lanes_enabled().then(pulp::Arch::new))
}

/// [`sin_cos`] of each of `xs` into `sin` and `cos` (as far as all three
/// reach), on vector lanes where the CPU has them: the same bits as one by
/// one.
pub fn sin_cos_batch(xs: &[f32], sin: &mut [f32], cos: &mut [f32]) {
    let n = xs.len().min(sin.len()).min(cos.len());
    let (xs, sin, cos) = (&xs[..n], &mut sin[..n], &mut cos[..n]);
    let mut body = || {
        for ((x, s), c) in xs.iter().zip(sin.iter_mut()).zip(cos.iter_mut()) {
            // Out-of-range values are evaluated on 0 here and redone below,
            // so that the loop has no branch.
            let v = if x.abs() <= REDUCE_MAX { *x } else { 0.0 };
            (*s, *c) = reduced(v);
        }
    };
    match arch() {
        Some(a) => a.dispatch(body),
        None => body(),
    }
    for ((x, s), c) in xs.iter().zip(sin.iter_mut()).zip(cos.iter_mut()) {
        if !(x.abs() <= REDUCE_MAX) {
            (*s, *c) = wide(*x);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Distance of `got` from `want` in ulps of f32 at `want`.
    fn ulps(got: f32, want: f64) -> f64 {
        let w = want.abs().max(f64::from(f32::MIN_POSITIVE));
        let e = w.log2().floor() as i32;
        let ulp = 2f64.powi(e - 23);
        (f64::from(got) - want).abs() / ulp
    }

    fn inputs() -> Vec<f32> {
        let mut xs = vec![0.0, -0.0, 1e-30, -1e-30, 1e-6, 0.5, 1.0, 1.5, 2.0, 3.0];
        for k in -64..=64 {
            // Multiples of π/4 as f32: the reduction's hardest values.
            let v = (k as f64 * std::f64::consts::FRAC_PI_4) as f32;
            xs.extend([
                v,
                f32::from_bits(v.to_bits() + 1),
                f32::from_bits(v.to_bits().wrapping_sub(1)),
            ]);
        }
        let mut next = super::super::xorshift(0x2545_f491);
        for _ in 0..200_000 {
            let u = next();
            xs.push(((u - 0.5) * 200.0) as f32);
            xs.push(((u - 0.5) * 2.0 * f64::from(REDUCE_MAX)) as f32);
        }
        xs.retain(|x| x.is_finite());
        xs
    }

    #[test]
    fn trig_is_within_0_55_ulp() {
        let mut worst = 0.0f64;
        for x in inputs() {
            let (s, c) = sin_cos(x);
            let (ws, wc) = f64::from(x).sin_cos();
            let e = ulps(s, ws).max(ulps(c, wc));
            assert!(
                e <= 0.55,
                "x = {x:e}: sin {s:e} ({ws:e}), cos {c:e} ({wc:e}): {e} ulp"
            );
            worst = worst.max(e);
        }
        assert!(
            worst > 0.4,
            "worst {worst}: the measure is too lax to mean anything"
        );
    }

    #[test]
    fn batch_is_the_scalar_bits() {
        let mut xs = inputs();
        xs.extend([
            1e6,
            -3e7,
            f32::MAX,
            f32::INFINITY,
            f32::NAN,
            REDUCE_MAX,
            -REDUCE_MAX,
        ]);
        for chunk in xs.chunks(77) {
            let mut s = [0f32; 77];
            let mut c = [0f32; 77];
            sin_cos_batch(chunk, &mut s, &mut c);
            for (i, &x) in chunk.iter().enumerate() {
                let (ws, wc) = sin_cos(x);
                assert_eq!(
                    (s[i].to_bits(), c[i].to_bits()),
                    (ws.to_bits(), wc.to_bits()),
                    "x = {x:e}"
                );
            }
        }
    }

    #[test]
    fn non_finite_input_gives_nan() {
        for x in [f32::INFINITY, f32::NEG_INFINITY, f32::NAN] {
            let (s, c) = sin_cos(x);
            assert!(s.is_nan() && c.is_nan(), "{x}");
        }
    }
}
