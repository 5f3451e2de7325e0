//! Caps of open stroked subpaths (paper §8.1, Algorithm 1 lines 8 and 19;
//! SVG 2 `stroke-linecap`).
//!
//! With unit tangent u and left normal n at the endpoint P:
//! * end cap: from the left offset point P + h·n to the right one P − h·n;
//! * start cap: from P − h·n to P + h·n (the right side is walked backwards,
//!   so the loop left-forward, end cap, right-backward, start cap closes).
//!
//! Shapes: butt is the straight line; square extends both offset points by
//! h along the outward tangent (+u at the end, −u at the start); round is the
//! half circle of radius h around P turning clockwise (negative angle, y-up
//! frame) by π from the start offset direction, which passes through
//! P + h·u at the end and P − h·u at the start.

use std::f32::consts::PI;

use strokex_encode::Cap;

use super::arc::{arc_steps, emit_arc};
use super::emit::Emitter;
use super::tangent::{offset_point, unit_normal};
use crate::euler::Vec2;
use crate::soup::Line;

/// Cap parameters, in local units except `r_dev`/`tol_dev`.
#[derive(Clone, Copy, Debug)]
pub struct CapStyle {
    pub cap: Cap,
    pub h: f32,
    pub r_dev: f32,
    pub tol_dev: f32,
}

/// The cap at the end of a subpath ending at `p` with end tangent `t`.
pub fn emit_end_cap<F: FnMut(Line)>(em: &mut Emitter<'_, F>, p: Vec2, t: Vec2, st: &CapStyle) {
    let a = offset_point(p, t, st.h);
    let c = offset_point(p, t, -st.h);
    cap_shape(em, p, t.normalize(), unit_normal(t), a, c, st);
}

/// The cap at the start of a subpath starting at `p` with start tangent `t`.
pub fn emit_start_cap<F: FnMut(Line)>(em: &mut Emitter<'_, F>, p: Vec2, t: Vec2, st: &CapStyle) {
    let a = offset_point(p, t, st.h);
    let c = offset_point(p, t, -st.h);
    // Mirror of the end cap: outward direction −u, starting normal −n.
    let u = t.normalize();
    let n = unit_normal(t);
    cap_shape(em, p, u * -1.0, n * -1.0, c, a, st);
}

/// Cap from `from` (= p + h·v) to `to` (= p − h·v) bulging along `out`.
fn cap_shape<F: FnMut(Line)>(
    em: &mut Emitter<'_, F>,
    p: Vec2,
    out: Vec2,
    v: Vec2,
    from: Vec2,
    to: Vec2,
    st: &CapStyle,
) {
    match st.cap {
        Cap::Butt => em.line(from, to),
        Cap::Square => {
            let e = out * st.h;
            em.polyline(&[from, from + e, to + e, to], false);
        }
        Cap::Round => {
            let n = arc_steps(PI, st.r_dev, st.tol_dev);
            emit_arc(em, p, st.h, v, -PI, n, from, to, false);
        }
    }
}
