//! The Euler-spiral position integral  ∫ exp(i θ(u)) du  with
//! θ(u) = c + k0 u + k1 u²/2, for a spiral normalized to unit arc length and
//! parametrized by u ∈ [-1/2, 1/2] (paper §3: curvature linear in arc length,
//! so the tangent angle is quadratic).
//!
//! There is no elementary closed form (it is a Fresnel integral). We use
//! composite 5-point Gauss–Legendre quadrature. The rule integrates
//! polynomials of degree 9 exactly; on a piece where the phase θ changes by at
//! most `MAX_PHASE_PER_PIECE` radians the truncation error of the Taylor
//! series of exp(iθ) beyond degree 9 is below f32 rounding
//! (`tests/euler_integral.rs` checks it against f64 adaptive Simpson). The
//! piece count is bounded (`MAX_PIECES`), so the loop has a fixed worst-case
//! trip count for the WGSL port; |θ'| is bounded because every caller clamps
//! k0 and k1 (see [`crate::euler::hermite`]).

use super::vec2::Vec2;

/// Largest phase change handled by one Gauss–Legendre piece.
pub const MAX_PHASE_PER_PIECE: f32 = 1.0;
/// Upper bound on pieces (bounded work per call).
pub const MAX_PIECES: u32 = 16;

/// 5-point Gauss–Legendre nodes on [-1, 1].
pub const GL_X: [f32; 5] = [-0.906_179_85, -0.538_469_3, 0.0, 0.538_469_3, 0.906_179_85];
/// Their weights.
pub const GL_W: [f32; 5] = [
    0.236_926_88,
    0.478_628_67,
    0.568_888_9,
    0.478_628_67,
    0.236_926_88,
];

/// ∫_a^b (cos θ(u), sin θ(u)) du with θ(u) = c + k0 u + k1 u² / 2.
pub fn spiral_integral(c: f32, k0: f32, k1: f32, a: f32, b: f32) -> Vec2 {
    let w = b - a;
    // Max |θ'| on [a, b] is at an end (θ' is linear in u).
    let slope = (k0 + k1 * a).abs().max((k0 + k1 * b).abs());
    let spread = slope * w.abs();
    let pieces = ((spread / MAX_PHASE_PER_PIECE).ceil() as u32).clamp(1, MAX_PIECES);
    let hw = w / pieces as f32;
    let mut sum = Vec2::ZERO;
    for p in 0..pieces {
        let mid = a + hw * (p as f32 + 0.5);
        let mut acc = Vec2::ZERO;
        for i in 0..5 {
            let u = mid + 0.5 * hw * GL_X[i];
            let th = c + u * (k0 + 0.5 * k1 * u);
            acc = acc + Vec2::from_angle(th) * GL_W[i];
        }
        sum = sum + acc * (0.5 * hw);
    }
    sum
}
