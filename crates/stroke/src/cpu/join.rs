//! Joins between consecutive segments of a stroked subpath (paper §8.1,
//! Algorithm 1 line 17; SVG 2 `stroke-linejoin`).
//!
//! At the pivot P the previous segment ends with unit tangent u0 and the
//! next starts with u1; n = perp(u) are the left normals. The left offset
//! curves meet at a = P + h·n0 and b = P + h·n1 (walked a → b), the right
//! ones at c = P − h·n0 and d = P − h·n1 (walked d → c, the right side is
//! reversed). With cross(u0, u1) < 0 the path turns clockwise and the left
//! side is the outer side; otherwise the right side is. The inner side is a
//! single line (weak correctness, paper §1 and §8.1). A 180° turn
//! (cross = 0, dot < 0) takes the left side as outer.
//!
//! Outer side geometry, with v = ±n the outward normals, cos θ = u0·u1:
//! * bevel: the line between the two offset points;
//! * miter: tip = P + (v0 + v1)·h / (1 + cos θ), which lies on the bisector
//!   at distance h / cos(θ/2) (|v0 + v1| = 2 cos(θ/2) and
//!   1 + cos θ = 2 cos²(θ/2)). SVG's miter ratio is miter length / stroke
//!   width = 1 / sin(φ/2) with φ = π − θ the angle between the segments,
//!   i.e. 1 / cos(θ/2). The limit test `ratio ≤ limit` is evaluated as
//!   `limit²·(1 + cos θ) ≥ 2`, division-free; beyond it the join is a bevel;
//! * miter-clip (SVG 2): within the limit as miter; beyond it the miter is
//!   cut by the line perpendicular to the bisector at distance limit·h from
//!   P. The edge from the offset point o0 runs along u0, whose component
//!   along the bisector is sin(θ/2), and o0 itself sits at h·cos(θ/2), so the
//!   cut is at edge length (limit·h − h·cos(θ/2)) / sin(θ/2), symmetric on
//!   both edges (test `miter_clip_cut_is_at_limit_distance`);
//! * round: the arc of radius h around P through the angle θ = atan2(|cross|,
//!   dot), turning from v0 towards the direction of travel.

use strokex_encode::Join;

use super::arc::{arc_steps, emit_arc};
use super::emit::Emitter;
use super::tangent::{offset_point, unit_normal};
use crate::euler::Vec2;
use crate::soup::Line;

/// Join parameters, in local units except `r_dev`/`tol_dev`.
#[derive(Clone, Copy, Debug)]
pub struct JoinStyle {
    pub join: Join,
    pub miter_limit: f32,
    /// Half the stroke width, local units.
    pub h: f32,
    /// Device-space radius h·σ_max and device tolerance, for round arcs.
    pub r_dev: f32,
    pub tol_dev: f32,
}

/// True when a miter of turn angle θ (given as cos θ) is within the SVG
/// miter limit: 1/cos(θ/2) ≤ limit ⇔ limit²·(1 + cos θ) ≥ 2.
pub fn miter_within_limit(cos_theta: f32, limit: f32) -> bool {
    let one_plus = 1.0 + cos_theta;
    one_plus > 0.0 && limit * limit * one_plus >= 2.0
}

/// Emit the join at the end of a segment ending at `p0` with end tangent
/// `t0`, continuing with a segment starting at `p1` (normally `p0`) with
/// start tangent `t1`.
pub fn emit_join<F: FnMut(Line)>(
    em: &mut Emitter<'_, F>,
    p0: Vec2,
    t0: Vec2,
    p1: Vec2,
    t1: Vec2,
    st: &JoinStyle,
) {
    let h = st.h;
    let a = offset_point(p0, t0, h);
    let b = offset_point(p1, t1, h);
    let c = offset_point(p0, t0, -h);
    let d = offset_point(p1, t1, -h);
    let u0 = t0.normalize();
    let u1 = t1.normalize();
    let cr = u0.cross(u1);
    let cos_theta = u0.dot(u1);
    if cr == 0.0 && cos_theta > 0.0 {
        // Collinear, same direction: the offset points coincide up to
        // rounding; connect them.
        em.line(a, b);
        em.line(d, c);
        return;
    }
    let left_outer = cr <= 0.0;
    // Outer side points o0 -> o1 and outward normals.
    let (o0, o1, sgn) = if left_outer {
        (a, b, 1.0)
    } else {
        (c, d, -1.0)
    };
    let v0 = unit_normal(t0) * sgn;
    let v1 = unit_normal(t1) * sgn;
    // Inner side: one line.
    if left_outer {
        em.line(d, c);
    } else {
        em.line(a, b);
    }
    // The outer polyline is built from o0 to o1; the right side is walked
    // backwards, so it is emitted reversed.
    let rev = !left_outer;
    match st.join {
        Join::Bevel => outer_polyline(em, &[o0, o1], rev),
        Join::Miter | Join::MiterClip => {
            if miter_within_limit(cos_theta, st.miter_limit) {
                let tip = p0 + (v0 + v1) * (h / (1.0 + cos_theta));
                outer_polyline(em, &[o0, tip, o1], rev);
            } else if st.join == Join::MiterClip {
                let cos_half = ((1.0 + cos_theta) * 0.5).max(0.0).sqrt();
                let sin_half = ((1.0 - cos_theta) * 0.5).max(0.0).sqrt();
                if sin_half > 0.0 {
                    let len = (st.miter_limit * h - h * cos_half) / sin_half;
                    let q0 = o0 + u0 * len;
                    let q1 = o1 + u1 * -len;
                    outer_polyline(em, &[o0, q0, q1, o1], rev);
                } else {
                    outer_polyline(em, &[o0, o1], rev);
                }
            } else {
                outer_polyline(em, &[o0, o1], rev);
            }
        }
        Join::Round => {
            let theta = cr.abs().atan2(cos_theta);
            let n = arc_steps(theta, st.r_dev, st.tol_dev);
            // Turning from v0 towards the direction of travel: clockwise
            // (negative angle) on the left side, counter-clockwise on the
            // right.
            let angle = -sgn * theta;
            emit_arc(em, p0, h, v0, angle, n, o0, o1, rev);
        }
    }
}

fn outer_polyline<F: FnMut(Line)>(em: &mut Emitter<'_, F>, pts: &[Vec2], reversed: bool) {
    em.polyline(pts, reversed);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn miter_limit_test_is_the_svg_ratio() {
        // Recompute the SVG ratio 1/sin(φ/2) in f64 for interior angles φ
        // and compare the decision away from the exact threshold.
        for deg in (2..180).step_by(7) {
            let phi = (deg as f64).to_radians();
            let theta = std::f64::consts::PI - phi;
            let ratio = 1.0 / (phi / 2.0).sin();
            for limit in [1.0f64, 1.5, 2.0, 4.0, 10.0] {
                if (ratio - limit).abs() < 1e-4 {
                    continue;
                }
                assert_eq!(
                    miter_within_limit(theta.cos() as f32, limit as f32),
                    ratio <= limit,
                    "phi {deg}° limit {limit}"
                );
            }
        }
    }

    #[test]
    fn miter_clip_cut_is_at_limit_distance() {
        // Derivation check: the cut points project onto the bisector at
        // limit·h, recomputed in f64 from the emitted points.
        let h = 3.0f32;
        let limit = 1.5f32;
        let t0 = Vec2::new(1.0, 0.0);
        let t1 = Vec2::new(-0.9, -0.2); // a sharp clockwise turn
        let mut lines = Vec::new();
        let mut out = |l: Line| lines.push(l);
        let mut em = Emitter {
            transform: strokex_encode::Transform::IDENTITY,
            path_ix: 0,
            out: &mut out,
        };
        let st = JoinStyle {
            join: Join::MiterClip,
            miter_limit: limit,
            h,
            r_dev: h,
            tol_dev: 0.25,
        };
        emit_join(&mut em, Vec2::ZERO, t0, Vec2::ZERO, t1, &st);
        // Outer side is the left side; its polyline has 3 lines.
        let n0 = unit_normal(t0);
        let n1 = unit_normal(t1);
        let m = (n0 + n1).normalize();
        let far: Vec<f64> = lines
            .iter()
            .flat_map(|l| [l.p0, l.p1])
            .map(|p| p[0] as f64 * m.x as f64 + p[1] as f64 * m.y as f64)
            .collect();
        let max = far.iter().cloned().fold(f64::MIN, f64::max);
        assert!((max - (limit * h) as f64).abs() < 1e-4, "{max}");
        assert_eq!(lines.len(), 4, "{lines:?}");
    }
}
