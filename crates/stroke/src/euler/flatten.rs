//! Flattening an Euler spiral's parallel curve to lines (paper §2.1, §2.2,
//! §4).
//!
//! The flattening error of a curve piece is estimated as (1/8)(∫√|κ| ds)²
//! (§2.1), so a curve needs n = ⌈∫√|κ| ds / √(8 tol)⌉ lines, with the
//! vertices spaced evenly in the integral. In the segment's normalized units
//! (arc length 1, κ_n(s) = k0 + k1 (s - 1/2), h_n = h / L) the integral in
//! local units is √L times the normalized one.
//!
//! * General case (§4.2, §4.3): the density of the parallel curve at offset h
//!   is √|κ (1 - hκ)| ds and, with u = 2 h_n κ_n - 1, its integral is
//!   (F(u1) - F(u0)) / (4 |h_n|^1.5 |k1|) (derivation in [`super::density`];
//!   `tests/euler_density.rs` re-checks it by quadrature). F is the §4.3
//!   approximation, so the even spacing inverts it exactly.
//! * Small offset (|h_n κ_n| < [`SMALL_HK`] on the whole segment, and fills
//!   with h = 0): the u map degenerates (u ≈ -1), so the spiral's own
//!   density √|κ| is used (§2.2): ∫ √|κ| ds = (2/3)(G(κ1) - G(κ0)) / k1 with
//!   G(κ) = sgn κ |κ|^1.5, inverted by κ = sgn G |G|^(2/3). The parallel
//!   curve's density is at most √(1 + |hκ|) times that, which is multiplied
//!   into the count so it never undercounts.
//! * Nearly constant curvature (the curvature or u range too small for the
//!   differences of F or G to be accurate in f32): the density is nearly
//!   constant; the largest of its values at both ends and the middle is used
//!   and vertices are evenly spaced in arc length (exact for arcs, §2.1).
//! * Straight segments (k0 = k1 = 0) and zero-length ones: one line.
//!
//! Output is bounded: at most [`MAX_LINES_PER_SEG`] lines per call (that many
//! is only reached when L / tol exceeds ~10⁸, beyond f32 resolution of the
//! vertices anyway).

use super::density::{espc_int_approx, espc_int_inv_approx};
use super::error::{check_tol, EulerError};
use super::seg::EulerSeg;
use super::vec2::Vec2;

/// Below this |h κ| the offset is treated as zero for the density.
pub const SMALL_HK: f32 = 1e-2;
/// Relative range of curvature / u below which the density is taken as
/// constant (differences of F or G lose precision in f32 below it).
pub const FLAT_RANGE: f32 = 1e-3;
/// Most lines one call emits.
pub const MAX_LINES_PER_SEG: u32 = 1 << 16;

/// Flatten the parallel curve at signed offset h of `es` (h > 0: left of the
/// direction of travel, along (-dy, dx); h = 0: the spiral itself, for
/// fills) so that the polyline is within `tol` of it. Calls `emit` for each
/// polyline vertex after the start vertex `es.eval_offset(0.0, h)`, in
/// order; the last call is exactly `es.eval_offset(1.0, h)`. Returns the
/// number of lines.
pub fn flatten_offset(
    es: &EulerSeg,
    h: f32,
    tol: f32,
    emit: &mut impl FnMut(Vec2),
) -> Result<u32, EulerError> {
    check_tol(tol)?;
    if !h.is_finite() {
        return Err(EulerError::BadOffset(h));
    }
    let len = es.arc_length();
    if es.is_straight() || !(len > 0.0) {
        emit(es.eval_offset(1.0, h));
        return Ok(1);
    }
    let plan = plan(es.k0, es.k1, h / len);
    let scale = (len / (8.0 * tol)).sqrt();
    let n_f = (plan.integral() * scale).ceil();
    let n = if n_f >= MAX_LINES_PER_SEG as f32 {
        MAX_LINES_PER_SEG
    } else {
        (n_f as u32).max(1)
    };
    let mut last_s = 0.0f32;
    for i in 1..n {
        let s = plan.param(i as f32 / n as f32).clamp(last_s, 1.0);
        last_s = s;
        emit(es.eval_offset(s, h));
    }
    emit(es.eval_offset(1.0, h));
    Ok(n)
}

/// How the vertices of one segment are placed (normalized units).
#[derive(Clone, Copy, Debug)]
enum Plan {
    /// Density constant: integral `total`, vertices even in s.
    Uniform { total: f32 },
    /// h ≈ 0: G(κ) = sgn κ |κ|^1.5 from `g0` to `g1`; `factor` scales the
    /// integral (2/3)|Δg/k1| for the offset's extra density.
    Spiral {
        g0: f32,
        g1: f32,
        ka: f32,
        k1: f32,
        factor: f32,
    },
    /// General: F(u) from `f0` to `f1`, u = 2 h κ - 1.
    Offset {
        f0: f32,
        f1: f32,
        ka: f32,
        k1: f32,
        h: f32,
    },
}

impl Plan {
    fn integral(&self) -> f32 {
        match *self {
            Plan::Uniform { total } => total,
            Plan::Spiral {
                g0, g1, k1, factor, ..
            } => (2.0 / 3.0) * ((g1 - g0) / k1).abs() * factor,
            Plan::Offset { f0, f1, k1, h, .. } => {
                (f1 - f0).abs() / (4.0 * h.abs() * h.abs().sqrt() * k1.abs())
            }
        }
    }

    /// Arc-length fraction where the integral reaches fraction `x` of its
    /// total.
    fn param(&self, x: f32) -> f32 {
        match *self {
            Plan::Uniform { .. } => x,
            Plan::Spiral { g0, g1, ka, k1, .. } => {
                let g = g0 + (g1 - g0) * x;
                let k = g.abs().powf(2.0 / 3.0).copysign(g);
                (k - ka) / k1
            }
            Plan::Offset { f0, f1, ka, k1, h } => {
                let u = espc_int_inv_approx(f0 + (f1 - f0) * x);
                let k = (u + 1.0) / (2.0 * h);
                (k - ka) / k1
            }
        }
    }
}

/// Density √|κ (1 - hκ)| at normalized curvature k.
fn density(k: f32, h: f32) -> f32 {
    (k * (1.0 - h * k)).abs().sqrt()
}

fn plan(k0: f32, k1: f32, h: f32) -> Plan {
    let ka = k0 - 0.5 * k1;
    let kb = k0 + 0.5 * k1;
    let kmax = ka.abs().max(kb.abs());
    let uniform = || Plan::Uniform {
        total: density(ka, h).max(density(k0, h)).max(density(kb, h)),
    };
    if k1.abs() <= FLAT_RANGE * kmax {
        return uniform();
    }
    let hk = h.abs() * kmax;
    if hk < SMALL_HK {
        let g = |k: f32| k.abs() * k.abs().sqrt() * k.signum();
        return Plan::Spiral {
            g0: g(ka),
            g1: g(kb),
            ka,
            k1,
            factor: (1.0 + hk).sqrt(),
        };
    }
    let ua = 2.0 * h * ka - 1.0;
    let ub = 2.0 * h * kb - 1.0;
    if (ub - ua).abs() <= FLAT_RANGE * ua.abs().max(ub.abs()).max(1.0) {
        return uniform();
    }
    Plan::Offset {
        f0: espc_int_approx(ua),
        f1: espc_int_approx(ub),
        ka,
        k1,
        h,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn arc_count_matches_section_2_1() {
        // Normalized arc with turning angle 2 (k0 = 2, k1 = 0), h = 0: the
        // density is √2 and the integral √2.
        match plan(2.0, 0.0, 0.0) {
            Plan::Uniform { total } => assert!((total - 2f32.sqrt()).abs() < 1e-6),
            p => panic!("{p:?}"),
        }
    }

    #[test]
    fn spiral_plan_param_is_monotone_through_inflection() {
        let p = plan(0.3, 2.0, 0.0);
        let mut last = -1.0;
        for i in 0..=20 {
            let s = p.param(i as f32 / 20.0);
            assert!(s >= last - 1e-6, "{s} after {last}");
            last = s;
        }
        assert!(p.param(0.0).abs() < 1e-5 && (p.param(1.0) - 1.0).abs() < 1e-5);
    }
}
