//! Geometric Hermite interpolation by an Euler spiral (paper §7.2), without
//! an iterative solve.
//!
//! Normalize the spiral to unit arc length, u = s - 1/2 ∈ [-1/2, 1/2], and
//! measure tangent angles from the chord. The tangent angle is
//! θ(u) = c + k0 u + k1 u²/2. The requested end tangents are θ(-1/2) = -th0
//! and θ(1/2) = th1 (so a circular arc has th0 = th1 and both are positive
//! when it turns counter-clockwise). Then:
//!
//! * k0 = th0 + th1 exactly (θ(1/2) - θ(-1/2) = k0; the k1 term cancels), so
//!   only k1 needs approximating;
//! * c = th1 - k0/2 - k1/8;
//! * k1 is fixed by the chord condition Im ∫ exp(iθ) du = 0. Reflections give
//!   the symmetry: k1 is odd in d = th1 - th0 and even in σ = th0 + th1.
//!   To first order (θ small) Im ∫ θ du = c + k1/24 = d/2 - k1/12, so
//!   k1 ≈ 6 d. Higher terms are a least-squares fit in d·σ^(2i)·d^(2j), total
//!   degree ≤ 7, fitted on |th0|, |th1| ≤ [`ANGLE_FIT_MAX`] = 1.5 and
//!   re-derived by `tests/euler_hermite_derivation.rs` (Newton on the exact
//!   f64 chord condition, then least squares). The leading terms agree with
//!   the Taylor series k1 = d (6 - σ²/10 - d²/70 + ...). Accuracy: the
//!   spiral's actual end tangents miss the requested ones by at most 1e-6 rad
//!   over the fit range (the test asserts < 2e-6).
//!
//! The chord normalization (arc length = |chord| / |V|, V = ∫ exp(iθ) du)
//! is not a separate series: it is computed with the same integral used for
//! evaluation ([`super::integral`]), so p1 is reached exactly by
//! construction; `tests/euler_hermite_derivation.rs` bounds 1/|V| over the
//! fit range by `CHORD_TO_ARC_MAX`.

/// Coefficients of k1 = d · Σ K1_COEFFS[n] · σ^(2i) d^(2j), ordered by total
/// degree then by i descending: 1, σ², d², σ⁴, σ²d², d⁴, σ⁶, σ⁴d², σ²d⁴, d⁶.
pub const K1_COEFFS: [f32; 10] = [
    5.999_999_5,
    -0.100_007_82,
    -0.014_281_400_5,
    -0.000_706_770_05,
    0.000_231_564_48,
    -9.468_556e-5,
    -9.486_319e-6,
    7.101_771e-5,
    1.879_262e-5,
    5.742_734_3e-7,
];

/// Largest |th0|, |th1| for which the polynomial is trusted (its fit range);
/// beyond it the cubic converter subdivides instead.
pub const ANGLE_FIT_MAX: f32 = 1.5;

/// Spiral parameters (k0, k1, c) for chord-relative end angles th0, th1.
/// Inputs are clamped to [-π, π] so the output is bounded for any input.
pub fn from_angles(th0: f32, th1: f32) -> (f32, f32, f32) {
    let pi = core::f32::consts::PI;
    let th0 = th0.clamp(-pi, pi);
    let th1 = th1.clamp(-pi, pi);
    let k0 = th0 + th1;
    let d = th1 - th0;
    let k1 = d * poly_even(k0 * k0, d * d);
    let c = th1 - 0.5 * k0 - 0.125 * k1;
    (k0, k1, c)
}

/// The even series Σ K1_COEFFS[n] σ^(2i) d^(2j) given σ², d².
fn poly_even(s2: f32, d2: f32) -> f32 {
    let k = &K1_COEFFS;
    let deg2 = k[1] * s2 + k[2] * d2;
    let deg4 = s2 * (k[3] * s2 + k[4] * d2) + k[5] * d2 * d2;
    let deg6 = s2 * s2 * (k[6] * s2 + k[7] * d2) + d2 * d2 * (k[8] * s2 + k[9] * d2);
    k[0] + deg2 + deg4 + deg6
}
