//! CPU twin of `shaders/flatten.wgsl`: one call of [`flatten_segment`] is one
//! GPU thread, processing one path tag (paper §8.1, Algorithm 1).
//!
//! * fill: the segment is flattened (offset 0) and its lines emitted; the
//!   closing line of a fill subpath is already in the stream (§8.2);
//! * stroke segment: both parallel curves at ±h (h = width / 2), the left one
//!   forward and the right one with every line reversed, so each subpath's
//!   outline is one consistently oriented closed loop (two for a closed
//!   subpath) under the nonzero rule; then, from tag `ix + 1`: a join with
//!   the next segment, the closing join with the first segment (closed
//!   subpath: the cap marker carries the start point and start tangent), or
//!   the end cap;
//! * stroke cap marker: the start cap of an open subpath, nothing when closed.
//!
//! Offset curves start and end at the canonical points of
//! [`super::tangent::offset_point`], shared bit for bit with the joins and
//! caps of the neighbouring threads.
//!
//! # Tolerance under the transform
//!
//! SVG strokes a transformed path by stroking it in user space and
//! transforming the result (the pen is a circle in user space and an ellipse
//! on screen under non-uniform scale or skew). So all geometry is computed in
//! local space and mapped to device pixels afterwards. An affine map's linear
//! part A stretches any vector by at most σ_max = ‖A‖₂, so a local
//! approximation error e (a distance between the exact and flattened
//! outline) becomes at most σ_max·e in device space. Flattening in local
//! space with tol_local = tol / σ_max therefore meets the device tolerance
//! for every transform, and round arcs use the device radius h·σ_max.
//!
//! Guards: a transform with σ_max ≤ [`MIN_SCALE`] (or non-finite) collapses
//! the path to (almost) a point; the thread draws nothing. A huge σ_max gives
//! a tiny tol_local; it is floored at [`REL_PRECISION`] times the segment's
//! extent relative to its first point (with the half-width), the finest
//! distance the spiral fit and flattener resolve in f32, since they work
//! relative to that point ([`super::curve`], issue 16), so output stays
//! bounded. The output's absolute coordinates are rounded once more (half an
//! ulp of their magnitude); that is reserved from the tolerance first.

use strokex_encode::{Cap, Encoding, Join, PathTag, SegmentIndices, Style, TagMonoid};

use super::cap::{emit_end_cap, emit_start_cap, CapStyle};
use super::curve::{offset_interior, offset_interior_both};
use super::emit::{Chain, Emitter};
use super::join::{emit_join, JoinStyle};
use super::tangent::{end_tangent, offset_point, start_tangent};
use crate::euler::Vec2;
use crate::soup::Line;
use crate::StrokeError;

/// Transforms whose largest singular value is at most this draw nothing.
pub const MIN_SCALE: f32 = 1e-12;

/// Local tolerances are never finer than this fraction of the segment's
/// largest coordinate magnitude (≈ 8 f32 ulps).
pub const REL_PRECISION: f32 = 1e-6;

fn malformed(ix: usize, what: &str) -> StrokeError {
    StrokeError::Malformed(format!("tag {ix}: {what}"))
}

/// The points of segment `ix`: `count + 1` points from `point` (a cap
/// marker reads 3: last point, start point, start tangent).
fn read_points(
    enc: &Encoding,
    ix: usize,
    tag: PathTag,
    point: u32,
) -> Result<&[Vec2], StrokeError> {
    let n = tag.count() as usize;
    if n == 0 {
        return Err(malformed(ix, "coordinate count 0"));
    }
    let s = point as usize;
    enc.path_data
        .get(s..s + n + 1)
        .map(bytemuck::cast_slice)
        .ok_or_else(|| malformed(ix, "path data too short"))
}

fn read_tag(
    enc: &Encoding,
    monoids: &[TagMonoid],
    ix: usize,
) -> Result<(PathTag, SegmentIndices), StrokeError> {
    let tag = *enc
        .path_tags
        .get(ix)
        .ok_or_else(|| malformed(ix, "tag index out of range"))?;
    let m = *monoids
        .get(ix)
        .ok_or_else(|| malformed(ix, "no monoid for tag"))?;
    Ok((tag, SegmentIndices::resolve(tag, m)))
}

/// Process tag `ix` of `enc` with its exclusive monoid prefixes `monoids`
/// (from [`super::pathtag_scan::pathtag_scan`]), device tolerance `tol`,
/// emitting device-space lines to `out`. Errors only for malformed streams.
pub fn flatten_segment(
    enc: &Encoding,
    monoids: &[TagMonoid],
    ix: usize,
    tol: f32,
    out: &mut impl FnMut(Line),
) -> Result<(), StrokeError> {
    let (tag, idx) = read_tag(enc, monoids, ix)?;
    let style = enc
        .styles
        .get(idx.style as usize)
        .ok_or_else(|| malformed(ix, "style index out of range"))?;
    let transform = *enc
        .transforms
        .get(idx.transform as usize)
        .ok_or_else(|| malformed(ix, "transform index out of range"))?;
    let sigma = transform.max_scale();
    if !(sigma > MIN_SCALE) || !sigma.is_finite() {
        return Ok(());
    }
    let pts = read_points(enc, ix, tag, idx.point)?;
    let mut em = Emitter {
        transform,
        path_ix: idx.path,
        out,
    };
    let h_style = match style {
        Style::Stroke(s) => 0.5 * s.width.abs(),
        Style::Fill(_) => 0.0,
    };
    let mag = pts
        .iter()
        .fold(h_style, |m, p| m.max(p.x.abs()).max(p.y.abs()));
    // The extent the curve code computes at (relative to the first point).
    let rel_mag = pts.iter().fold(h_style, |m, p| {
        m.max((p.x - pts[0].x).abs()).max((p.y - pts[0].y).abs())
    });
    // The output vertices are rounded to f32 in device space, which moves
    // them by up to half an ulp of the device coordinates per coordinate
    // (and the transform adds a few more roundings): keep that much of the
    // tolerance in reserve so the rounded output still meets it.
    let [_, _, _, _, tx, ty] = transform.0;
    let dev_mag = tx.abs().max(ty.abs()) + sigma * (mag + h_style);
    let tol = (tol - 4.0 * f32::EPSILON * dev_mag).max(0.5 * tol);
    // Local tolerance (module docs), floored at what f32 can resolve.
    let tol_local = (tol / sigma).max(rel_mag * REL_PRECISION);
    match style {
        Style::Fill(_) => {
            let mut chain = Chain::new(pts[0], false);
            offset_interior(&mut em, &mut chain, pts, 0.0, tol_local)?;
            chain.finish(&mut em, pts[pts.len() - 1]);
            Ok(())
        }
        Style::Stroke(s) => {
            let h = 0.5 * s.width;
            if !(h > 0.0) {
                return Ok(());
            }
            let r_dev = h * sigma;
            let cap_style = |cap| CapStyle {
                cap,
                h,
                r_dev,
                tol_dev: tol,
            };
            if tag.is_subpath_end() {
                // Stroke cap marker: [last point, start point, start tangent].
                if !tag.is_closed() {
                    emit_start_cap(&mut em, pts[1], pts[2], &cap_style(s.start_cap));
                }
                return Ok(());
            }
            let p0 = pts[0];
            let p3 = pts[pts.len() - 1];
            let (next, next_idx) = read_tag(enc, monoids, ix + 1)?;
            let next_pts = read_points(enc, ix + 1, next, next_idx.point)?;
            // Whether the pen is round at each end (a round cap, or a round
            // join), for the end fans of `offset_interior_both`. A segment
            // after a subpath end starts its subpath: its start cap decides
            // (a closed subpath's closing join is taken as that cap).
            let first = ix == 0 || enc.path_tags[ix - 1].is_subpath_end();
            let start_round = if first {
                s.start_cap == Cap::Round
            } else {
                s.join == Join::Round
            };
            let end_round = if next.is_subpath_end() && !next.is_closed() {
                s.end_cap == Cap::Round
            } else {
                s.join == Join::Round
            };
            let t_first = start_tangent(pts);
            let t_last = end_tangent(pts);
            // Both parallel curves from one Euler spiral conversion; the
            // right side's lines are reversed so the outline has one
            // orientation.
            let mut left = Chain::new(offset_point(p0, t_first, h), false);
            let mut right = Chain::new(offset_point(p0, t_first, -h), true);
            offset_interior_both(
                &mut em,
                [&mut left, &mut right],
                pts,
                h,
                tol_local,
                [t_first, t_last],
                [start_round, end_round],
            )?;
            left.finish(&mut em, offset_point(p3, t_last, h));
            right.finish(&mut em, offset_point(p3, t_last, -h));
            let join_style = JoinStyle {
                join: s.join,
                miter_limit: s.miter_limit,
                h,
                r_dev,
                tol_dev: tol,
            };
            if !next.is_subpath_end() {
                emit_join(
                    &mut em,
                    p3,
                    t_last,
                    next_pts[0],
                    start_tangent(next_pts),
                    &join_style,
                );
            } else if next.is_closed() {
                emit_join(&mut em, p3, t_last, next_pts[1], next_pts[2], &join_style);
            } else {
                emit_end_cap(&mut em, p3, t_last, &cap_style(s.end_cap));
            }
            Ok(())
        }
    }
}
