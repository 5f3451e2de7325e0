//! Uniform flattening with Wang's formula (a proven bound).
//!
//! For a degree-n Bézier with M = max_i |P_i − 2P_{i+1} + P_{i+2}|, k uniform
//! chords deviate from the curve by at most n(n−1)·M / (8k²) (Wang 1984; the
//! second derivative is bounded by n(n−1)·M and a chord of a parameter step
//! 1/k deviates by at most max|B''|/(8k²)). So k = ⌈√(n(n−1)·M / (8·tol))⌉.

use super::geom::{Seg, V2};

/// Chord count for a Bézier of degree `pts.len() − 1` at tolerance `tol`.
pub fn wang_count(pts: &[V2], tol: f64) -> usize {
    let n = (pts.len() - 1) as f64;
    let m = pts
        .windows(3)
        .map(|w| (w[0] - w[1] * 2.0 + w[2]).len())
        .fold(0.0, f64::max);
    let k = (n * (n - 1.0) * m / (8.0 * tol)).sqrt().ceil();
    // Bounded output for any finite input: at most 2^16 chords per curve.
    if k.is_finite() {
        (k as usize).clamp(1, 1 << 16)
    } else {
        1
    }
}

fn bezier(pts: &[V2], t: f64) -> V2 {
    // de Casteljau on at most 4 points.
    let mut b = [V2::default(); 4];
    b[..pts.len()].copy_from_slice(pts);
    for r in (1..pts.len()).rev() {
        for i in 0..r {
            b[i] = b[i].lerp(b[i + 1], t);
        }
    }
    b[0]
}

/// Append the chords of a quadratic or cubic Bézier to `out`.
pub fn flatten_bezier(pts: &[V2], tol: f64, out: &mut Vec<Seg>) {
    let k = wang_count(pts, tol);
    let mut prev = pts[0];
    for i in 1..=k {
        let p = if i == k {
            pts[pts.len() - 1]
        } else {
            bezier(pts, i as f64 / k as f64)
        };
        out.push((prev, p));
        prev = p;
    }
}
