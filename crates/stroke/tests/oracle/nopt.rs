//! Near-optimal line count of a flattened parallel curve (paper §2.1).
//!
//! For a curve flattened to tolerance d, the paper's subdivision density is
//! √|κ(s)| / √(8d), so the (asymptotically optimal) number of lines is
//! n = √(1/(8d)) · ∫ √|κ| ds. For the parallel curve at offset h,
//! κ_h = κ/(1 − hκ) and ds_h = |1 − hκ|·|p'| dt (see `exact`), so
//! √|κ_h| ds_h = √(|κ|·|1 − hκ|) · |p'| dt. The integral over t ∈ [0, 1] is
//! evaluated with composite 5-point Gauss–Legendre on `PIECES` equal pieces
//! (its convergence is checked in `oracle_selfcheck.rs`).

use super::exact::Cubic;

const PIECES: usize = 256;

// 5-point Gauss–Legendre nodes and weights on [−1, 1].
const GL_X: [f64; 5] = [
    0.0,
    -0.538_469_310_105_683_1,
    0.538_469_310_105_683_1,
    -0.906_179_845_938_664,
    0.906_179_845_938_664,
];
const GL_W: [f64; 5] = [
    0.568_888_888_888_888_9,
    0.478_628_670_499_366_47,
    0.478_628_670_499_366_47,
    0.236_926_885_056_189_08,
    0.236_926_885_056_189_08,
];

/// ∫₀¹ f(t) dt by composite Gauss–Legendre with `pieces` pieces.
pub fn integrate(f: impl Fn(f64) -> f64, pieces: usize) -> f64 {
    let mut sum = 0.0;
    let w = 1.0 / pieces as f64;
    for i in 0..pieces {
        let mid = (i as f64 + 0.5) * w;
        for k in 0..5 {
            sum += GL_W[k] * f(mid + 0.5 * w * GL_X[k]);
        }
    }
    sum * 0.5 * w
}

/// ∫ √|κ_h| ds_h over the parallel curve at signed offset `h`.
pub fn sqrt_curvature_integral(c: &Cubic, h: f64, pieces: usize) -> f64 {
    integrate(
        |t| {
            let k = c.curvature(t);
            (k.abs() * (1.0 - h * k).abs()).sqrt() * c.d1(t).len()
        },
        pieces,
    )
}

/// Arc length of the parallel curve at signed offset `h`.
pub fn offset_arc_length(c: &Cubic, h: f64) -> f64 {
    integrate(|t| c.offset_speed(t, h), PIECES)
}

/// n_opt for both parallel curves (±h) at tolerance `tol`.
pub fn n_opt(c: &Cubic, h: f64, tol: f64) -> f64 {
    let scale = (1.0 / (8.0 * tol)).sqrt();
    scale * (sqrt_curvature_integral(c, h, PIECES) + sqrt_curvature_integral(c, -h, PIECES))
}
