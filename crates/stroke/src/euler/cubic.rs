//! Source segments (line, quadratic, cubic) to Euler spiral segments (paper
//! §7): adaptive subdivision driven by the closed-form error estimate of §7.1,
//! geometric Hermite interpolation (§7.2, [`super::hermite`]), the two-word
//! explicit stack of §7.3 and the perturbed derivatives of §7.4.
//!
//! # Error estimate (§7.1)
//! For the sub-cubic q0..q3 over [t0, t1], with chord c = q3 - q0 and
//! chord-relative end angles th0, th1 (σ = th0 + th1, δ = th1 - th0) and arm
//! ratios d0 = |q1 - q0|/|c|, d1 = |q3 - q2|/|c|, the estimated Fréchet
//! distance to the Hermite spiral is |c| times
//!
//! ```text
//!   4.6255e-6 |σ|⁵ + 7.5e-3 σ² |δ|                 (spiral vs its cubic fit)
//! + 1.55 |A(d0, d1) - A(d̄0, d̄1)|                   (area difference)
//! + (0.005 |σ| + 0.07 |δ|) √((d̄0 - d0)² + (d̄1 - d1)²)   (imbalance)
//! with d̄ = 2 / (3 (1 + cos th)) the spiral's cubic-fit arms and
//! A = 3/20 (2 d0 sin th0 + 2 d1 sin th1 - d0 d1 sin(th0 + th1)),
//! ```
//!
//! multiplied by [`ESTIMATE_SAFETY`] because we use it beyond the range the
//! paper validated.
//!
//! The estimate is only used where it is meaningful: both |th| ≤
//! [`ANGLE_FIT_MAX`] (where the Hermite polynomial is accurate) and a chord
//! that is not negligible against the control polygon. It is also capped by a
//! trivial bound: every point of the sub-cubic lies within its control-polygon
//! length `hull` of q0, and every point of the spiral within its arc length
//! (≤ |c| · [`CHORD_TO_ARC_MAX`]) of q0, so the Fréchet distance is at most
//! hull + |c| · CHORD_TO_ARC_MAX. That bound is what lets the exact cusp
//! terminate early (its segments shrink like dt² while the §7.1 estimate only
//! shrinks like dt). Outside the trusted range only the bound applies, and an
//! accepted piece is then emitted as a straight segment (distance ≤ hull).
//!
//! # Termination and bounded output (§7.3)
//! The range is dt · [k, k + 1] with dt = 2^-depth; subdividing doubles k and
//! increments depth; after accepting, k += 1 and the trailing zeros of k are
//! popped at once (count-trailing-zeros). Depth is capped at [`MAX_DEPTH`]:
//! a piece at the cap is accepted whatever its error, so at most
//! 2^MAX_DEPTH segments come out of one source segment, all finite (every
//! value is built from finite input by bounded operations; spirals whose
//! chord/arc ratio is below `MIN_CHORD_RATIO` are replaced by lines). t = k·dt
//! is exact in f32 (k < 2^24), so neighbours evaluate the curve at the
//! bit-identical t and share end points exactly.
//!
//! # Cusps (§7.4)
//! |B'| ≤ 3 · L with L the control-polygon length, and B' is computed with an
//! absolute rounding error of a few ulp of L. When |B'(t)| < [`DERIV_THRESH`]
//! · 3L its direction is noise (error ≈ 1.2e-7 / 1e-4 ≈ 1e-3 rad at the
//! threshold), so the derivative is re-sampled at t ± [`DERIV_EPS`] (toward
//! the inside of the piece: + at a start, - at an end). Near a cusp B' ≈
//! B''(t - tc), so the perturbed sample has the one-sided limit direction.
//! If that too is below the threshold (p0 = p1 = p2 and similar coincidences),
//! the direction falls back to the first non-zero of the chords from the
//! curve end (the one-sided limit of higher-order contact), then (1, 0).

use super::error::{check_tol, EulerError};
use super::hermite::ANGLE_FIT_MAX;
use super::seg::EulerSeg;
use super::vec2::Vec2;

/// Deepest subdivision: dt ≥ 2^-16.
pub const MAX_DEPTH: u32 = 16;
/// |B'| below this fraction of 3 × control-polygon length is treated as zero.
pub const DERIV_THRESH: f32 = 1e-4;
/// Parameter perturbation for resampling a near-zero derivative.
pub const DERIV_EPS: f32 = 1e-3;
/// A chord shorter than this fraction of the control polygon is treated as
/// closed (angles meaningless); only the hull bound applies.
pub const MIN_CHORD_FRAC: f32 = 1e-5;
/// Safety factor on the §7.1 estimate. The paper validates it as
/// conservative for |th| ≤ 0.5 and arm ratios ≤ 0.6; we use it up to
/// |th| ≤ 1.5, where `tests/euler_cubic.rs` measured the true distance of
/// accepted spirals up to 1.14 × the estimate (dense f64 sampling).
pub const ESTIMATE_SAFETY: f32 = 1.25;
/// Upper bound of arc length / chord for Hermite spirals with |th| ≤
/// ANGLE_FIT_MAX (checked in `tests/euler_hermite_derivation.rs`).
pub const CHORD_TO_ARC_MAX: f32 = 1.55;

/// Convert one segment (line: 2 points, quad: 3, cubic: 4, local coords) into
/// Euler spiral segments within Fréchet distance `tol` (local units), calling
/// `f` for each in order. Consecutive segments share end points bit-exactly;
/// the first p0 is `pts[0]` and the last p1 is `pts.last()`, exactly. A fully
/// degenerate segment (all points equal) gives one zero-length segment with
/// tangent (1, 0). Returns the number of segments emitted.
pub fn for_each_euler(
    pts: &[Vec2],
    tol: f32,
    f: &mut impl FnMut(&EulerSeg),
) -> Result<u32, EulerError> {
    check_tol(tol)?;
    for (index, p) in pts.iter().enumerate() {
        if !p.is_finite() {
            return Err(EulerError::NonFinitePoint {
                index,
                x: p.x,
                y: p.y,
            });
        }
    }
    let c = match *pts {
        [p0, p1] => {
            f(&EulerSeg::line(p0, p1, 0.0, 1.0));
            return Ok(1);
        }
        // Degree elevation is exact: the quad is this cubic.
        [p0, p1, p2] => [
            p0,
            p0 + (p1 - p0) * (2.0 / 3.0),
            p2 + (p1 - p2) * (2.0 / 3.0),
            p2,
        ],
        [p0, p1, p2, p3] => [p0, p1, p2, p3],
        _ => return Err(EulerError::PointCount(pts.len())),
    };
    Ok(cubic_to_euler(&c, tol, f))
}

fn eval_cubic(c: &[Vec2; 4], t: f32) -> Vec2 {
    if t <= 0.0 {
        return c[0];
    }
    if t >= 1.0 {
        return c[3];
    }
    let mt = 1.0 - t;
    c[0] * (mt * mt * mt) + (c[1] * (mt * mt * 3.0) + (c[2] * (mt * 3.0) + c[3] * t) * t) * t
}

fn deriv_cubic(c: &[Vec2; 4], t: f32) -> Vec2 {
    let mt = 1.0 - t;
    let d0 = c[1] - c[0];
    let d1 = c[2] - c[1];
    let d2 = c[3] - c[2];
    (d0 * (mt * mt) + d1 * (2.0 * mt * t) + d2 * (t * t)) * 3.0
}

/// Unit tangent at t, one-sided: `dir` = +1 for the start of a piece (limit
/// from above), -1 for its end (limit from below). Also returns |B'(t)|.
fn tangent_at(c: &[Vec2; 4], t: f32, dir: f32, thresh: f32) -> (Vec2, f32) {
    let d = deriv_cubic(c, t);
    let mag = d.length();
    if mag >= thresh {
        return (d * (1.0 / mag), mag);
    }
    let mut tp = t + dir * DERIV_EPS;
    if !(0.0..=1.0).contains(&tp) {
        tp = t - dir * DERIV_EPS;
    }
    let dp = deriv_cubic(c, tp);
    let lp = dp.length();
    if lp >= thresh {
        return (dp * (1.0 / lp), mag);
    }
    // Higher-order contact at a curve end: the chord to the first distinct
    // control point has the limiting direction.
    let cands = if t < 0.5 {
        [c[1] - c[0], c[2] - c[0], c[3] - c[0]]
    } else {
        [c[3] - c[2], c[3] - c[1], c[3] - c[0]]
    };
    for v in cands {
        let l = v.length();
        if l > 0.0 {
            return (v * (1.0 / l), mag);
        }
    }
    (Vec2::new(1.0, 0.0), mag)
}

/// Coefficients of the §7.1 estimate (module docs): the spiral against its
/// own cubic fit (σ⁵ and σ²|δ| terms), the weight of the area difference
/// and of the arm imbalance (σ and δ terms), and the 3/20 of the fit area.
pub const FIT_SIGMA5: f32 = 4.6255e-6;
pub const FIT_SIGMA2_DELTA: f32 = 7.5e-3;
pub const AREA_WEIGHT: f32 = 1.55;
pub const IMBALANCE_SIGMA: f32 = 0.005;
pub const IMBALANCE_DELTA: f32 = 0.07;
pub const FIT_AREA_FACTOR: f32 = 0.15;

/// Cubic-fit area (§7.1) of a unit-chord cubic with arms d0, d1 at the
/// chord-relative angles th0, th1.
fn fit_area(d0: f32, d1: f32, th0: f32, th1: f32) -> f32 {
    FIT_AREA_FACTOR * (2.0 * d0 * th0.sin() + 2.0 * d1 * th1.sin() - d0 * d1 * (th0 + th1).sin())
}

/// The chord-normalized §7.1 estimate.
pub fn es_fit_error_normalized(th0: f32, th1: f32, d0: f32, d1: f32) -> f32 {
    let s = (th0 + th1).abs();
    let dd = (th1 - th0).abs();
    let fit = FIT_SIGMA5 * s.powi(5) + FIT_SIGMA2_DELTA * s * s * dd;
    let db0 = 2.0 / (3.0 * (1.0 + th0.cos()));
    let db1 = 2.0 / (3.0 * (1.0 + th1.cos()));
    let area = AREA_WEIGHT * (fit_area(d0, d1, th0, th1) - fit_area(db0, db1, th0, th1)).abs();
    let imb = (IMBALANCE_SIGMA * s + IMBALANCE_DELTA * dd) * ((db0 - d0).hypot(db1 - d1));
    fit + area + imb
}

fn cubic_to_euler(c: &[Vec2; 4], tol: f32, f: &mut impl FnMut(&EulerSeg)) -> u32 {
    let poly = (c[1] - c[0]).length() + (c[2] - c[1]).length() + (c[3] - c[2]).length();
    if poly == 0.0 {
        f(&EulerSeg::line(c[0], c[3], 0.0, 1.0));
        return 1;
    }
    let thresh = DERIV_THRESH * 3.0 * poly;
    let mut count = 0u32;
    let mut depth = 0u32;
    let mut k = 0u32;
    loop {
        let dt = (-(depth as i32) as f32).exp2();
        let t0 = k as f32 * dt;
        let t1 = (k + 1) as f32 * dt;
        let q0 = eval_cubic(c, t0);
        let q3 = eval_cubic(c, t1);
        let (tan0, m0) = tangent_at(c, t0, 1.0, thresh);
        let (tan1, m1) = tangent_at(c, t1, -1.0, thresh);
        let arm0 = m0 * dt * (1.0 / 3.0);
        let arm1 = m1 * dt * (1.0 / 3.0);
        let q1 = q0 + tan0 * arm0;
        let q2 = q3 - tan1 * arm1;
        let hull = arm0 + (q2 - q1).length() + arm1;
        let chord = q3 - q0;
        let cl = chord.length();
        let th0 = -chord.cross(tan0).atan2(chord.dot(tan0));
        let th1 = chord.cross(tan1).atan2(chord.dot(tan1));
        let trusted = cl > MIN_CHORD_FRAC * hull
            && th0.abs() <= ANGLE_FIT_MAX
            && th1.abs() <= ANGLE_FIT_MAX
            && !runs_back(chord, q1 - q0, q2 - q1, q3 - q2);
        let bound = hull + cl * CHORD_TO_ARC_MAX;
        let err = if trusted {
            (ESTIMATE_SAFETY * es_fit_error_normalized(th0, th1, arm0 / cl, arm1 / cl) * cl)
                .min(bound)
        } else {
            hull
        };
        if err <= tol || depth >= MAX_DEPTH {
            let es = if trusted || hermite_ok(th0, th1) {
                EulerSeg::from_tangents(q0, q3, tan0, tan1, t0, t1)
            } else {
                let mut s = EulerSeg::line(q0, q3, t0, t1);
                s.tan0 = tan0;
                s.tan1 = tan1;
                s
            };
            f(&es);
            count += 1;
            k += 1;
            let tz = k.trailing_zeros().min(depth);
            k >>= tz;
            depth -= tz;
            if depth == 0 {
                break;
            }
        } else {
            k *= 2;
            depth += 1;
        }
    }
    count
}

/// Whether the sub-cubic with control polygon edges `e0`, `e1`, `e2` runs
/// back along its chord somewhere (issue 16): its projection onto the chord
/// has derivative ∝ a(1−t)² + 2b·t(1−t) + c·t² with a, b, c the edges'
/// projections, which dips below zero iff b < 0 and b² > a·c (a, c > 0 here:
/// both end angles are below π/2). The §7.1 estimate sees only the end
/// angles and arm lengths, and with both angles near 0 it is near 0 however
/// far the curve overshoots its ends (a collinear cubic that backtracks
/// would become its chord); such a piece is not trusted, so it is split
/// until no piece turns back, and the turning point becomes a cusp piece.
fn runs_back(chord: Vec2, e0: Vec2, e1: Vec2, e2: Vec2) -> bool {
    let b = e1.dot(chord);
    b < 0.0 && b * b > e0.dot(chord) * e2.dot(chord)
}

fn hermite_ok(th0: f32, th1: f32) -> bool {
    th0.abs() <= ANGLE_FIT_MAX && th1.abs() <= ANGLE_FIT_MAX
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stack_partitions_unit_interval() {
        let c = [
            Vec2::new(0.0, 0.0),
            Vec2::new(30.0, 100.0),
            Vec2::new(70.0, -100.0),
            Vec2::new(100.0, 0.0),
        ];
        let mut last = 0.0;
        let n = cubic_to_euler(&c, 0.01, &mut |es| {
            assert_eq!(es.t0, last);
            assert!(es.t1 > es.t0);
            last = es.t1;
        });
        assert_eq!(last, 1.0);
        assert!(n > 1);
    }
}
