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

/// The pieces of [`spiral_integral`] on `[a, b]` and their width.
#[inline]
fn pieces(k0: f32, k1: f32, a: f32, b: f32) -> (usize, f32) {
    let w = b - a;
    // Max |θ'| on [a, b] is at an end (θ' is linear in u).
    let slope = (k0 + k1 * a).abs().max((k0 + k1 * b).abs());
    let spread = slope * w.abs();
    let pieces = ((spread / MAX_PHASE_PER_PIECE).ceil() as u32).clamp(1, MAX_PIECES);
    (pieces as usize, w / pieces as f32)
}

/// The phase at node `i` of piece `p`.
#[inline]
fn phase(c: f32, k0: f32, k1: f32, a: f32, hw: f32, p: usize, i: usize) -> f32 {
    let mid = a + hw * (p as f32 + 0.5);
    let u = mid + 0.5 * hw * GL_X[i];
    c + u * (k0 + 0.5 * k1 * u)
}

/// Calls `f` with the phase of each node of [`spiral_integral`] on
/// `[a, b]` (5 per piece, pieces in order); returns the piece count and
/// width.
#[inline]
fn for_each_phase(
    c: f32,
    k0: f32,
    k1: f32,
    a: f32,
    b: f32,
    mut f: impl FnMut(f32),
) -> (usize, f32) {
    let (pieces, hw) = pieces(k0, k1, a, b);
    for p in 0..pieces {
        for i in 0..5 {
            f(phase(c, k0, k1, a, hw, p, i));
        }
    }
    (pieces, hw)
}

/// The phases of [`spiral_integral`]'s nodes on `[a, b]`, appended to
/// `out` (5 per piece, pieces in order), and the width of a piece: the
/// first half of the batched evaluation, [`spiral_sum`] the second.
pub fn spiral_phases(c: f32, k0: f32, k1: f32, a: f32, b: f32, out: &mut Vec<f32>) -> f32 {
    for_each_phase(c, k0, k1, a, b, |t| out.push(t)).1
}

/// The integral from the sines and cosines of its nodes' phases (as many
/// as [`spiral_phases`] gave, 5 per piece) and the piece width `hw`,
/// summed in the order of `spiral_integral_serial` (the tests' reference).
pub fn spiral_sum(hw: f32, sin: &[f32], cos: &[f32]) -> Vec2 {
    let mut sum = Vec2::ZERO;
    for (s, c) in sin.chunks_exact(5).zip(cos.chunks_exact(5)) {
        let mut acc = Vec2::ZERO;
        for ((s, c), w) in s.iter().zip(c).zip(&GL_W) {
            acc = acc + Vec2::new(*c, *s) * *w;
        }
        sum = sum + acc * (0.5 * hw);
    }
    sum
}

/// ∫_a^b (cos θ(u), sin θ(u)) du with θ(u) = c + k0 u + k1 u² / 2.
///
/// The phases of all nodes are found first and their sines and cosines
/// taken as one batch on vector lanes ([`super::trig::sin_cos_batch`]);
/// the weighted sums then run in the order of `spiral_integral_serial`,
/// whose bits this is (test `batched_integral_is_the_serial_bits`).
pub fn spiral_integral(c: f32, k0: f32, k1: f32, a: f32, b: f32) -> Vec2 {
    const N: usize = 5 * MAX_PIECES as usize;
    let mut th = [0f32; N];
    let mut n = 0;
    let (_, hw) = for_each_phase(c, k0, k1, a, b, |t| {
        th[n] = t;
        n += 1;
    });
    let (mut sin, mut cos) = ([0f32; N], [0f32; N]);
    super::trig::sin_cos_batch(&th[..n], &mut sin[..n], &mut cos[..n]);
    spiral_sum(hw, &sin[..n], &cos[..n])
}

/// [`spiral_integral`] one node at a time: the reference its batch is
/// checked against.
#[cfg(test)]
fn spiral_integral_serial(c: f32, k0: f32, k1: f32, a: f32, b: f32) -> Vec2 {
    let (pieces, hw) = pieces(k0, k1, a, b);
    let mut sum = Vec2::ZERO;
    for p in 0..pieces {
        let mut acc = Vec2::ZERO;
        for (i, w) in GL_W.iter().enumerate() {
            acc = acc + Vec2::from_angle(phase(c, k0, k1, a, hw, p, i)) * *w;
        }
        sum = sum + acc * (0.5 * hw);
    }
    sum
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The batch on vector lanes gives the serial evaluation's bits, over
    /// every piece count (phases up to 16 radians per half segment).
    #[test]
    fn batched_integral_is_the_serial_bits() {
        let mut next = super::super::xorshift(0x9e37_79b9);
        let mut counts = [0usize; MAX_PIECES as usize + 1];
        for _ in 0..50_000 {
            let c = ((next() - 0.5) * 8.0) as f32;
            let k0 = ((next() - 0.5) * 36.0) as f32;
            let k1 = ((next() - 0.5) * 60.0) as f32;
            let a = -0.5f32;
            let b = (next() - 0.5) as f32;
            counts[pieces(k0, k1, a, b).0] += 1;
            let (x, y) = (
                spiral_integral(c, k0, k1, a, b),
                spiral_integral_serial(c, k0, k1, a, b),
            );
            assert_eq!(
                (x.x.to_bits(), x.y.to_bits()),
                (y.x.to_bits(), y.y.to_bits()),
                "c {c} k0 {k0} k1 {k1} b {b}"
            );
        }
        assert!(counts[1..].iter().all(|&n| n > 0), "{counts:?}");
    }
}
