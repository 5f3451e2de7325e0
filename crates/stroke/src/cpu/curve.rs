//! The offset curves of one segment (paper §4, §7): the parallel curve at
//! signed distance h, flattened, streamed into a [`Chain`] whose ends are the
//! canonical offset points.
//!
//! A line's parallel curve is a line, so it needs no interior vertex. A
//! quadratic or cubic is converted to Euler spiral segments
//! ([`crate::euler::for_each_euler`], §7) and each spiral's parallel curve is
//! flattened ([`crate::euler::OffsetFlattener`], §4), all the spirals of one
//! segment as one curve, so that the line count is rounded up once per
//! segment rather than once per spiral. The local tolerance is
//! split between the two stages with [`crate::euler::split_tolerance`]: the
//! two errors add (triangle inequality on the Fréchet distance).
//!
//! Where the source curve is smooth, consecutive spirals' offset end points
//! are bit-identical and no vertex is forced there; at a corner or exact cusp
//! inside the source segment they differ, and the chain connects the two
//! with a straight line (the weakly correct inner/bevel connection). The
//! last vertex of the last spiral is replaced by the canonical end point.
//!
//! # Local origin (issue 16)
//!
//! The segment is converted and flattened relative to its first point `o`
//! (its points minus `o`, each vertex plus `o` at the end), so the spiral
//! fit and the flattener work at the magnitude of the segment's extent, not
//! of its absolute coordinates: content near 10⁵ is then as accurate as
//! content near the origin, and only the final vertex (one rounding of
//! `v + o`, half an ulp of the absolute coordinate) sees the magnitude. The
//! caller reserves that rounding in its tolerance.
//!
//! # End fans (issue 16)
//!
//! Where a control point lies within the spiral fit's derivative threshold
//! of its end point (p1 = p0 + 10⁻³, or p1 = p0), the first spiral leaves
//! along the one-sided limit direction of the curve while the caps and
//! joins use the encoded difference p1 − p0 (`super::tangent`), and the two
//! can differ by any angle. The exact stroke is the fan the pen's normal
//! sweeps between them at the end point; a straight line between the two
//! offset points (what the chain would draw) cuts a sliver out of it, or a
//! hole under a round cap. So when the two offset points are further apart
//! than [`FAN_GAP`] of the tolerance (a cheap test that ordinary segments,
//! whose two tangents agree to an ulp, fail at once), both offsets go round
//! the end point ([`OffsetFlattener::end_fan`]), as the exact parallel
//! curves do when the normal turns at a point, and where the pen is round
//! at that end (a round cap, or a round join) the outer side adds the pen's
//! whole disc, which the stroke under a round pen holds there.

use super::emit::{Chain, Emitter};
use super::tangent::{offset_point, unit_normal};
use crate::euler::{for_each_euler, split_tolerance, EulerError, OffsetFlattener, Vec2};
use crate::soup::Line;
use crate::StrokeError;

impl From<EulerError> for StrokeError {
    fn from(e: EulerError) -> StrokeError {
        StrokeError::Malformed(format!("euler spiral core: {e}"))
    }
}

/// Stream the interior vertices of the offset (signed distance `h`, 0 for
/// fills) of the segment with points `pts` (2, 3 or 4 points) into `chain`.
/// The chain itself supplies the canonical end points.
pub fn offset_interior<F: FnMut(Line)>(
    em: &mut Emitter<'_, F>,
    chain: &mut Chain,
    pts: &[Vec2],
    h: f32,
    tol_local: f32,
) -> Result<(), StrokeError> {
    if pts.len() == 2 {
        return Ok(());
    }
    let (es_tol, flat_tol) = split_tolerance(tol_local);
    let mut flat = OffsetFlattener::new(h, flat_tol)?;
    let (q, n, o) = localize(pts);
    for_each_euler(&q[..n], es_tol, &mut |es| {
        flat.push(es, &mut |v: Vec2| chain.push(em, v + o));
    })?;
    flat.finish(&mut |v: Vec2| chain.push(em, v + o));
    Ok(())
}

/// An end fan is drawn where the two offset points at an end are further
/// apart than this fraction of the flattening tolerance (module docs).
pub const FAN_GAP: f32 = 0.05;

/// `pts` relative to its first point, and that point (module docs).
fn localize(pts: &[Vec2]) -> ([Vec2; 4], usize, Vec2) {
    let o = pts[0];
    let mut q = [Vec2::ZERO; 4];
    for (d, p) in q.iter_mut().zip(pts) {
        *d = *p - o;
    }
    (q, pts.len().min(4), o)
}

/// Whether the offsets at distance `h` along the normals of the canonical
/// tangent `t` (any length) and the unit spiral tangent `u` are more than
/// about `gap` apart: the angle θ between them is over π/2, or
/// |h·sin θ| > gap/√2 (|h|·|n(t) − n(u)| = 2|h|·sin(θ/2) lies between
/// |h·sin θ| and √2·|h·sin θ| below π/2). No root, no division: ordinary
/// segments, whose two tangents agree to an ulp, pay a few products.
pub fn fan_needed(t: Vec2, u: Vec2, h: f32, gap: f32) -> bool {
    let c = t.cross(u);
    !(t.dot(u) > 0.0) || h * h * (c * c) > 0.5 * (gap * gap) * t.dot(t)
}

/// [`offset_interior`] for both sides at once (offsets `h` and `-h` into
/// `chains[0]` and `chains[1]`), converting the segment to Euler spirals
/// only once. The two sides' lines interleave in the output; each side's
/// stay in order. `ends` are the segment's canonical start and end
/// tangents (the chains' end points are the offsets along them); where the
/// spirals leave along other directions the offsets go round an end fan
/// (module docs).
pub fn offset_interior_both<F: FnMut(Line)>(
    em: &mut Emitter<'_, F>,
    chains: [&mut Chain; 2],
    pts: &[Vec2],
    h: f32,
    tol_local: f32,
    ends: [Vec2; 2],
    round: [bool; 2],
) -> Result<(), StrokeError> {
    if pts.len() == 2 {
        return Ok(());
    }
    let (es_tol, flat_tol) = split_tolerance(tol_local);
    let [left, right] = chains;
    let mut fl = OffsetFlattener::new(h, flat_tol)?;
    let mut fr = OffsetFlattener::new(-h, flat_tol)?;
    fl.set_round(round[0] || round[1]);
    fr.set_round(round[0] || round[1]);
    let (q, n, o) = localize(pts);
    let gap = FAN_GAP * flat_tol;
    let [t_first, t_last] = ends;
    let mut first = true;
    let mut tan_end = Vec2::ZERO;
    for_each_euler(&q[..n], es_tol, &mut |es| {
        if first {
            first = false;
            if fan_needed(t_first, es.tan0, h, gap) {
                let a = offset_point(Vec2::ZERO, t_first, h);
                let b = es.eval_offset(0.0, h);
                fl.end_fan(Vec2::ZERO, a, b, t_first, round[0], &mut |v: Vec2| {
                    left.push(em, v + o)
                });
                fr.end_fan(
                    Vec2::ZERO,
                    offset_point(Vec2::ZERO, t_first, -h),
                    es.eval_offset(0.0, -h),
                    t_first,
                    round[0],
                    &mut |v: Vec2| right.push(em, v + o),
                );
            }
        }
        fl.push(es, &mut |v: Vec2| left.push(em, v + o));
        fr.push(es, &mut |v: Vec2| right.push(em, v + o));
        tan_end = es.tan1;
    })?;
    fl.finish(&mut |v: Vec2| left.push(em, v + o));
    fr.finish(&mut |v: Vec2| right.push(em, v + o));
    if fan_needed(t_last, tan_end, h, gap) {
        let p3 = q[n - 1];
        let e = |s: f32| p3 + unit_normal(tan_end) * s;
        let (a, b) = (e(h), offset_point(p3, t_last, h));
        fl.end_fan(p3, a, b, tan_end, round[1], &mut |v: Vec2| {
            left.push(em, v + o)
        });
        let (a, b) = (e(-h), offset_point(p3, t_last, -h));
        fr.end_fan(p3, a, b, tan_end, round[1], &mut |v: Vec2| {
            right.push(em, v + o)
        });
    }
    Ok(())
}
