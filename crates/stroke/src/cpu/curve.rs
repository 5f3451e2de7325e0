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

use super::emit::{Chain, Emitter};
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
    for_each_euler(pts, es_tol, &mut |es| {
        flat.push(es, &mut |v: Vec2| chain.push(em, v));
    })?;
    flat.finish(&mut |v: Vec2| chain.push(em, v));
    Ok(())
}

/// [`offset_interior`] for both sides at once (offsets `h` and `-h` into
/// `chains[0]` and `chains[1]`), converting the segment to Euler spirals
/// only once. The two sides' lines interleave in the output; each side's
/// stay in order.
pub fn offset_interior_both<F: FnMut(Line)>(
    em: &mut Emitter<'_, F>,
    chains: [&mut Chain; 2],
    pts: &[Vec2],
    h: f32,
    tol_local: f32,
) -> Result<(), StrokeError> {
    if pts.len() == 2 {
        return Ok(());
    }
    let (es_tol, flat_tol) = split_tolerance(tol_local);
    let [left, right] = chains;
    let mut fl = OffsetFlattener::new(h, flat_tol)?;
    let mut fr = OffsetFlattener::new(-h, flat_tol)?;
    for_each_euler(pts, es_tol, &mut |es| {
        fl.push(es, &mut |v: Vec2| left.push(em, v));
        fr.push(es, &mut |v: Vec2| right.push(em, v));
    })?;
    fl.finish(&mut |v: Vec2| left.push(em, v));
    fr.finish(&mut |v: Vec2| right.push(em, v));
    Ok(())
}
