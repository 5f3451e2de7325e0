//! Euler-spiral geometry core of stroke expansion ("GPU-friendly Stroke
//! Expansion", Levien & Uguray 2024, §2.2, §4, §7). CPU twin of the WGSL
//! kernel's modules `shaders/shared/euler/*.wgsl` (one per file here, of the
//! same name): per-segment functions, f32 arithmetic, no recursion, no heap
//! allocation per segment (output goes through callbacks).
//!
//! # API contract
//! * [`for_each_euler`]`(pts, tol, f)`: a line (2 points), quad (3) or cubic
//!   (4) in local coordinates becomes Euler spiral segments ([`EulerSeg`])
//!   within Fréchet distance `tol`, passed to `f` in order. Consecutive
//!   segments share end points bit-exactly, the first `p0 == pts[0]`, the last
//!   `p1 == *pts.last()`. Returns the segment count; errors only on
//!   non-finite points, a bad point count or a bad tolerance.
//! * [`flatten_offset`]`(es, h, tol, emit)`: the parallel curve at signed
//!   offset `h` (h > 0 is left of travel, along (-dy, dx); h = 0 is the
//!   spiral itself, for fills) as a polyline within `tol`. The start vertex is
//!   `es.eval_offset(0.0, h)` and is *not* emitted; every later vertex is, the
//!   last being exactly `es.eval_offset(1.0, h)`. Returns the line count.
//! * Offset end points use the *source* tangents `tan0`/`tan1`, so where the
//!   source curve is smooth, the end vertex of one segment's offset polyline
//!   equals the start vertex of the next one's bit-exactly. Where the source
//!   has a corner or an exact cusp at a segment boundary, tan1 of one and tan0
//!   of the next differ and the stroker must connect them (a join).
//! * [`EulerSeg`]: `arc_length`, `eval(s)`, `eval_offset(s, h)`,
//!   `tangent(s)`, `curvature(s)`, `subsegment(s0, s1)` with s ∈ [0, 1] the
//!   arc-length fraction; `start_tangent`/`end_tangent`.
//! * [`split_tolerance`] divides a total tolerance between the two stages.

pub mod cubic;
pub mod density;
pub mod error;
pub mod flatten;
pub mod hermite;
pub mod integral;
pub mod seg;
pub mod trig;
pub mod vec2;

pub use cubic::for_each_euler;
pub use error::EulerError;
pub use flatten::{flatten_offset, OffsetFlattener};
pub use seg::EulerSeg;
pub use vec2::Vec2;

/// Fraction of the total tolerance given to the cubic → Euler spiral fit; the
/// rest goes to flattening. The two errors add (triangle inequality), so
/// using `(es_tol, flat_tol)` keeps the total within `tol`.
pub const ES_TOL_FRACTION: f32 = 0.05;

/// Split a total tolerance into (Euler fit tolerance, flattening tolerance).
pub fn split_tolerance(tol: f32) -> (f32, f32) {
    (tol * ES_TOL_FRACTION, tol * (1.0 - ES_TOL_FRACTION))
}

/// A seeded xorshift32 generator of values in [0, 1], for this module's
/// tests (the same cases every run).
#[cfg(test)]
fn xorshift(seed: u32) -> impl FnMut() -> f64 {
    let mut s = seed;
    move || {
        s ^= s << 13;
        s ^= s >> 17;
        s ^= s << 5;
        f64::from(s) / f64::from(u32::MAX)
    }
}
