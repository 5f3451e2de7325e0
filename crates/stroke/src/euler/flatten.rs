//! Flattening an Euler spiral's parallel curve to lines (paper §2.1, §2.2,
//! §4).
//!
//! The flattening error of a curve piece is estimated as (1/8)(∫√|κ| ds)²
//! (§2.1), so a curve needs about ∫√|κ| ds / √(8 tol) lines, with the
//! vertices spaced evenly in the integral; [`OffsetFlattener`] does the
//! spacing across all the spirals of a source segment, with the safety
//! factor and the crossing check its docs derive. In the segment's normalized units
//! (arc length 1, κ_n(s) = k0 + k1 (s - 1/2), h_n = h / L) the integral in
//! local units is √L times the normalized one.
//!
//! * General case (§4.2, §4.3): the density of the parallel curve at offset h
//!   is √|κ (1 - hκ)| ds and, with u = 2 h_n κ_n - 1, its integral is
//!   (F(u1) - F(u0)) / (4 |h_n|^1.5 |k1|) (derivation in [`super::density`];
//!   `tests/euler_density.rs` re-checks it by quadrature). F is the closed
//!   form; it is inverted by the §4.3 approximation's inverse refined by
//!   Newton steps ([`super::density::espc_int_inv`]), because the
//!   approximation's differences over short ranges are off by up to 5.5%.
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
//! Output is bounded: at most [`MAX_LINES_PER_SEG`] lines per spiral (that many
//! is only reached when L / tol exceeds ~10⁸, beyond f32 resolution of the
//! vertices anyway).

use super::density::{espc_int_exact, espc_int_inv};
use super::error::{check_tol, EulerError};
use super::seg::EulerSeg;
use super::vec2::Vec2;

/// Below this |h κ| the offset is treated as zero for the density.
pub const SMALL_HK: f32 = 1e-2;
/// Relative range of curvature / u below which the density is taken as
/// constant (differences of F or G lose precision in f32 below it).
pub const FLAT_RANGE: f32 = 1e-3;
/// A straight piece whose end tangents have a smaller dot product than
/// this holds a corner (see [`OffsetFlattener`]).
pub const CUSP_PIECE_DOT: f32 = 0.9999;
/// A corner of the offset curve that turns by more than π minus this is
/// taken as a half turn (see `OffsetFlattener::corner`).
pub const HALF_TURN_MARGIN: f32 = 1e-3;
/// Most lines one spiral contributes.
pub const MAX_LINES_PER_SEG: u32 = 1 << 16;
/// The §2.1 estimate (1/8)(∫√|κ| ds)² of a chord's distance from its curve is
/// exact for constant curvature but low where the curvature varies along
/// the chord: over all linear curvature profiles (Euler spirals) the worst
/// is a slight inflection near one end, where the true distance is 1.196×
/// the estimate (`tests/euler_flatten_bound.rs` derives the factor and
/// scans the parallel curves' profiles too). The step is taken for
/// `tol / FLATTEN_SAFETY` so the flattening error stays within `tol`.
pub const FLATTEN_SAFETY: f32 = 1.2;

/// Flatten the parallel curve at signed offset h of `es` (h > 0: left of the
/// direction of travel, along (-dy, dx); h = 0: the spiral itself, for
/// fills) so that the polyline is within `tol` of it. Calls `emit` for each
/// polyline vertex after the start vertex `es.eval_offset(0.0, h)`, in
/// order; the last call is exactly `es.eval_offset(1.0, h)`. Returns the
/// number of lines.
///
/// This is [`OffsetFlattener`] over a chain of one segment.
pub fn flatten_offset(
    es: &EulerSeg,
    h: f32,
    tol: f32,
    emit: &mut impl FnMut(Vec2),
) -> Result<u32, EulerError> {
    let mut f = OffsetFlattener::new(h, tol)?;
    f.push(es, emit);
    Ok(f.finish(emit))
}

/// Flattens the parallel curve of a chain of Euler spiral segments (those
/// of one source segment, in order) as one curve.
///
/// Vertices are spaced by the subdivision-density integral ∫ √|κ_h| ds_h,
/// one step `Δ = √(8 tol / FLATTEN_SAFETY)` per line, with the remainder
/// (`carry`) taken from one spiral into the next. Flattening each spiral on
/// its own would round its line count up once per spiral, and a cubic
/// typically becomes several spirals of a few lines each, so that rounding
/// would be a large share of the output (`tests/oracle_strokex.rs` measures
/// the line count against n_opt; BENCHMARKS.md has the figures).
///
/// Inside one spiral the curvature profile is linear, and the §2.1 estimate
/// is then within [`FLATTEN_SAFETY`] of the true distance. A chord that runs
/// on across spiral boundaries sees a profile pieced from several, for which
/// the estimate has no such bound (curvature concentrated in a short spiral
/// can make it arbitrarily low). Such a chord is accepted in one of two
/// ways:
/// * by its curvature range: for any profile with κ_h within [m, M] the
///   estimate is within (1 + √(M/m))/2 of the truth ([`range_safety`]), so
///   a range with M/m ≤ 1.96 needs nothing more (the common case: adjacent
///   spirals of a smooth curve have similar curvature);
/// * otherwise by a direct check: the curve under it is sampled at the
///   spiral boundaries and at the quarter points (in the integral) of each
///   spiral's portion, and the chord is accepted when the largest sample
///   distance plus the bound on the curve's deviation between neighbouring
///   samples (each gap lies inside one spiral: FLATTEN_SAFETY · I_gap² / 8)
///   is within `tol`. Every curve point is within that deviation of the
///   segment between its two neighbouring samples, and distance to the
///   chord is convex, so this is a bound, not an estimate.
///
/// A chord that fails, or would span more than [`MAX_SPAN`] spirals, ends at
/// every boundary it crossed instead (a vertex at each), which leaves only
/// single-spiral chords.
///
/// Where the offset curve is smooth across a spiral boundary (the source
/// tangent is continuous; `eval_offset` then gives bit-identical points
/// from both sides) no vertex is forced at the boundary. Where it is not (a
/// corner or an exact cusp inside the source segment) the previous end
/// vertex and the next start vertex are both emitted, joined round the
/// corner, and the remainder is reset, so no line spans the corner.
///
/// No allocation and no recursion (a fixed-size portion buffer): the GPU
/// kernel runs the same loop.
#[derive(Clone, Copy, Debug)]
pub struct OffsetFlattener {
    h: f32,
    tol: f32,
    /// Integral per line, local units.
    step: f32,
    /// Integral covered since the last emitted vertex.
    carry: f32,
    /// The last emitted vertex (or the chain's start).
    last: Vec2,
    /// The previous spiral, and where the open chord's portion on it begins.
    prev: Option<Portion>,
    /// Earlier, complete portions of the open chord (each ends at a spiral
    /// boundary).
    portions: [Option<Portion>; MAX_SPAN],
    n_portions: usize,
    /// Whether curve has been covered since the last emitted vertex.
    open: bool,
    lines: u32,
    /// The pen is round ([`Self::set_round`]).
    round: bool,
}

/// The part of one spiral under the open chord: integral fractions x0..x1,
/// arc fractions s0..s1, ending at `end`.
#[derive(Clone, Copy, Debug)]
struct Portion {
    es: EulerSeg,
    plan: Plan,
    total: f32,
    x0: f32,
    x1: f32,
    s0: f32,
    s1: f32,
    end: Vec2,
}

/// Most spirals one chord may span.
pub const MAX_SPAN: usize = 4;
/// Interior samples per portion in the direct check: the quarter points.
pub const PORTION_SAMPLES: usize = 4;

impl OffsetFlattener {
    /// A flattener for signed offset `h` at tolerance `tol` (local units).
    pub fn new(h: f32, tol: f32) -> Result<OffsetFlattener, EulerError> {
        check_tol(tol)?;
        if !h.is_finite() {
            return Err(EulerError::BadOffset(h));
        }
        Ok(OffsetFlattener {
            h,
            tol,
            step: (8.0 * tol / FLATTEN_SAFETY).sqrt(),
            carry: 0.0,
            last: Vec2::ZERO,
            prev: None,
            portions: [None; MAX_SPAN],
            n_portions: 0,
            open: false,
            lines: 0,
            round: false,
        })
    }

    fn vertex(&mut self, v: Vec2, emit: &mut impl FnMut(Vec2)) {
        emit(v);
        self.last = v;
        self.lines += 1;
    }

    /// Start a new chord at the last emitted vertex.
    fn reset(&mut self) {
        self.carry = 0.0;
        self.n_portions = 0;
        self.open = false;
    }

    /// End the open chord at every spiral boundary it crossed.
    fn split_at_boundaries(&mut self, emit: &mut impl FnMut(Vec2)) {
        for i in 0..self.n_portions {
            if let Some(p) = self.portions[i] {
                self.vertex(p.end, emit);
            }
        }
        self.reset();
    }

    /// Store the previous spiral's portion (up to its end) as part of the
    /// open chord. False when there is no room.
    fn store_prev(&mut self, p: Portion) -> bool {
        if self.n_portions >= MAX_SPAN {
            return false;
        }
        self.portions[self.n_portions] = Some(p);
        self.n_portions += 1;
        true
    }

    /// Parallel-curve curvature at arc fraction s of `es`, and the sign of
    /// 1 - hκ there (the parallel curve's cusp is where it changes).
    fn k_h(&self, es: &EulerSeg, s: f32) -> (f32, bool) {
        if es.is_straight() {
            return (0.0, true);
        }
        let k = es.curvature(s);
        let d = 1.0 - self.h * k;
        (k / d, d > 0.0)
    }

    /// Whether the chord from the last vertex to `end` stays within
    /// tolerance of the stored portions and the closing portion `c`.
    fn chord_ok(&self, c: &Portion, end: Vec2) -> bool {
        let all = self.portions[..self.n_portions]
            .iter()
            .flatten()
            .chain(core::iter::once(c));
        // By the curvature range.
        let (mut lo, mut hi) = (f32::INFINITY, f32::NEG_INFINITY);
        let mut regular = true;
        for p in all.clone() {
            for s in [p.s0, p.s1] {
                let (k, side) = self.k_h(&p.es, s);
                lo = lo.min(k);
                hi = hi.max(k);
                regular &= side;
            }
        }
        if regular && range_safety(lo, hi) <= FLATTEN_SAFETY {
            return true;
        }
        // Directly.
        let mut max_gap = 0.0f32;
        let mut worst = 0.0f32;
        for p in all {
            max_gap = max_gap.max((p.x1 - p.x0) * p.total / PORTION_SAMPLES as f32);
            for i in 1..PORTION_SAMPLES {
                let x = p.x0 + (p.x1 - p.x0) * (i as f32 / PORTION_SAMPLES as f32);
                let q = p.es.eval_offset(p.plan.param(x.clamp(0.0, 1.0)), self.h);
                worst = worst.max(dist_to_segment(q, self.last, end));
            }
            worst = worst.max(dist_to_segment(p.end, self.last, end));
        }
        let margin = FLATTEN_SAFETY * max_gap * max_gap / 8.0;
        worst <= self.tol - margin
    }

    /// Go round a corner of the offset curve at centre `c`, from `a` (already
    /// emitted) to `b` (emitted last), `t_in` being the direction of travel
    /// into the corner. On the outer side of the turn this is a round join
    /// (the stroke of an exact cusp is the limit of near cusps, whose
    /// parallel curves sweep round the tip); on the inner side a line, as
    /// for any join. At a 180° turn both sides are outer and go round the
    /// front of the tip, through c + |h|·t_in; the left side (h > 0) then
    /// goes once more round the whole circle, in the same sense. The limit
    /// of near cusps sweeps the pen's whole disc (the normal turns by π, so
    /// p + h·n and p − h·n sweep the two half circles): where the curve
    /// runs back less than h behind the tip, the back half of that disc is
    /// not covered by the two sides, and the extra turn covers it. It turns
    /// the way the rest of the outline does (both sides' arcs run clockwise
    /// in the outline's orientation, the right side being reversed), so its
    /// winding adds to the outline's and opens no hole under nonzero.
    ///
    /// Both sides go round (issue 16): a corner inside a source segment is
    /// where the normal turns at a point (a cusp, or a tiny curve kept in
    /// one piece), and the exact parallel curves p ± h·n then sweep two
    /// opposite arcs, the inner one winding against the outline; the stroke
    /// of a tiny curve under a wide butt pen is that fan. Under a round pen
    /// ([`Self::set_round`]) the outer side adds the whole disc, which the
    /// stroke under a round pen holds round every point of the curve.
    fn corner(&mut self, c: Vec2, a: Vec2, b: Vec2, t_in: Vec2, emit: &mut impl FnMut(Vec2)) {
        self.turn(c, a, b, t_in, true, self.round, emit);
    }

    /// Whether the pen is round (round caps or joins): the corners inside
    /// the segment then add the pen's disc ([`Self::corner`]).
    pub fn set_round(&mut self, round: bool) {
        self.round = round;
    }

    /// [`Self::corner`] with two options for end fans: `inner_arc` goes
    /// round the inner side of the turn too (the exact parallel curve does,
    /// the normal turning at a point), and `disc` adds one whole turn on the
    /// outer side (the pen's disc, for round caps and joins).
    #[allow(clippy::too_many_arguments)]
    fn turn(
        &mut self,
        c: Vec2,
        a: Vec2,
        b: Vec2,
        t_in: Vec2,
        inner_arc: bool,
        disc: bool,
        emit: &mut impl FnMut(Vec2),
    ) {
        let (va, vb) = (a - c, b - c);
        let mut angle = va.cross(vb).atan2(va.dot(vb));
        let r = self.h.abs();
        let mut looped = false;
        let near_half_turn = angle.abs() > core::f32::consts::PI - HALF_TURN_MARGIN;
        if near_half_turn {
            // Turn towards the front: from va, the rotation whose first
            // step moves along t_in.
            let toward_front = va.perp().dot(t_in) >= 0.0;
            let turn = if self.h > 0.0 {
                angle.abs() + core::f32::consts::TAU
            } else {
                angle.abs()
            };
            angle = if toward_front { turn } else { -turn };
        } else {
            // Inner side: the short arc would pass behind the corner.
            let mid = va.cmul(Vec2::from_angle(0.5 * angle));
            if mid.dot(t_in) < 0.0 {
                if !inner_arc {
                    self.vertex(b, emit);
                    return;
                }
            } else if disc {
                looped = true;
                angle += if angle >= 0.0 {
                    core::f32::consts::TAU
                } else {
                    -core::f32::consts::TAU
                };
            }
        }
        let n = crate::cpu::arc::arc_steps(angle.abs(), r, self.tol);
        // With the disc, the interior vertices go out to the circumscribed
        // polygon (radius r / cos(step / 2), still within the tolerance of
        // the circle): an inscribed disc would leave slivers between its
        // chords and the inner arc's, where that arc's opposite winding
        // cancels the band's.
        let grow = if looped {
            1.0 / Vec2::from_angle(0.5 * angle / n as f32).x
        } else {
            1.0
        };
        for i in 1..n {
            let v = c + va.cmul(Vec2::from_angle(angle * (i as f32 / n as f32))) * grow;
            self.vertex(v, emit);
        }
        self.vertex(b, emit);
    }

    /// The fan at an end of a source segment whose first (or last) spiral
    /// does not leave along the segment's canonical end tangent (a control
    /// point within the derivative threshold of its end point: the spiral
    /// takes the one-sided limit direction, the caps and joins the encoded
    /// difference). The pen's normal turns between the two directions at
    /// the end point `c`, so the offset goes round from `a` to `b` like a
    /// join of the two directions, `t_in` being the direction of travel
    /// into the turn. `a` must be the last vertex (the chain's start, or the
    /// last spiral's end), `b` is emitted last.
    ///
    /// Unlike a join, both sides go round (the parallel curve of the curve
    /// itself turns with the normal on both sides, so this is the exact weak
    /// outline), and with `round` (a round cap or join at this end) the
    /// outer side goes once more round the whole circle: the stroke under a
    /// round pen holds the disc round the end point, which the inner arc's
    /// opposite winding would otherwise cut into; the extra turn winds the
    /// way the outline does (see [`Self::corner`]).
    pub fn end_fan(
        &mut self,
        c: Vec2,
        a: Vec2,
        b: Vec2,
        t_in: Vec2,
        round: bool,
        emit: &mut impl FnMut(Vec2),
    ) {
        self.last = a;
        self.turn(c, a, b, t_in, true, round, emit);
    }

    /// A straight piece whose source tangents differ: the subdivision
    /// reached its depth cap on an exact cusp (or a corner) and kept it in
    /// one tiny piece. End the open chord at its start, go round the corner
    /// there, and start afresh at its end.
    fn cusp_piece(&mut self, es: &EulerSeg, start: Vec2, emit: &mut impl FnMut(Vec2)) {
        let h = self.h;
        match self.prev {
            None => self.last = start,
            Some(p) => {
                let prev_end = p.es.eval_offset(1.0, h);
                if start != prev_end {
                    self.split_at_boundaries(emit);
                    self.vertex(prev_end, emit);
                    self.corner(es.p0, prev_end, start, p.es.tan1, emit);
                } else if self.open {
                    let _ = self.store_prev(Portion { end: prev_end, ..p });
                    self.split_at_boundaries(emit);
                    if self.last != start {
                        self.vertex(start, emit);
                    }
                }
            }
        }
        let turned = es.p0 + es.tan1.perp() * h;
        self.corner(es.p0, start, turned, es.tan0, emit);
        self.vertex(es.eval_offset(1.0, h), emit);
        self.reset();
        self.prev = Some(Portion {
            es: *es,
            plan: Plan::Uniform { total: 0.0 },
            total: 0.0,
            x0: 1.0,
            x1: 1.0,
            s0: 1.0,
            s1: 1.0,
            end: es.eval_offset(1.0, h),
        });
    }

    /// Add the next spiral of the chain, emitting the vertices that fall on
    /// it (the start vertex of the first spiral is not emitted).
    pub fn push(&mut self, es: &EulerSeg, emit: &mut impl FnMut(Vec2)) {
        let h = self.h;
        let len = es.arc_length();
        let curved = !es.is_straight() && len > 0.0;
        let plan = plan(es.k0, es.k1, if curved { h / len } else { 0.0 });
        // ∫ √|κ_h| ds_h in local units is √L times the normalized integral.
        let total = if curved {
            plan.integral() * len.sqrt()
        } else {
            0.0
        };
        let total = if total > 0.0 && total.is_finite() {
            total
        } else {
            0.0
        };
        let start = es.eval_offset(0.0, h);
        let step = self.step;
        if !curved && es.tan0.dot(es.tan1) < CUSP_PIECE_DOT {
            self.cusp_piece(es, start, emit);
            return;
        }
        // The portion of this spiral from its start, up to fraction x1.
        let head = |x1: f32, s1: f32, end: Vec2| Portion {
            es: *es,
            plan,
            total,
            x0: 0.0,
            x1,
            s0: 0.0,
            s1,
            end,
        };
        // Integral into this spiral at which the next vertex goes.
        let mut first = step;
        if let Some(p) = self.prev {
            let prev_end = p.es.eval_offset(1.0, h);
            if start != prev_end {
                // Corner (an exact cusp) inside the source segment: end this
                // run here and go round the corner.
                self.split_at_boundaries(emit);
                self.vertex(prev_end, emit);
                self.corner(es.p0, prev_end, start, p.es.tan1, emit);
                self.reset();
            } else if self.open {
                // The open chord runs on into this spiral.
                let whole_prev = Portion {
                    x1: 1.0,
                    s1: 1.0,
                    end: prev_end,
                    ..p
                };
                if !self.store_prev(whole_prev) {
                    self.split_at_boundaries(emit);
                    self.vertex(prev_end, emit);
                    self.reset();
                } else if self.carry + total < step {
                    // ...and covers it whole: checked where it ends.
                    self.carry += total;
                    self.prev = Some(head(0.0, 0.0, start));
                    return;
                } else {
                    let into = step - self.carry;
                    let x1 = into / total;
                    let s1 = plan.param(x1);
                    let end = es.eval_offset(s1, h);
                    if self.chord_ok(&head(x1, s1, end), end) {
                        first = into;
                    } else {
                        self.split_at_boundaries(emit);
                    }
                }
            }
        } else {
            self.last = start;
        }
        if first >= total {
            // Nothing ends here: a chord starts at this spiral's start and
            // covers it whole.
            self.carry += total;
            self.open = true;
            self.prev = Some(head(0.0, 0.0, start));
            return;
        }
        // Vertices at integral first, first + step, ... from this spiral's
        // start (x in (0, 1) of its total).
        let n_f = ((total - first) / step).floor() + 1.0;
        let n = if n_f >= MAX_LINES_PER_SEG as f32 {
            MAX_LINES_PER_SEG
        } else {
            n_f as u32
        };
        // Their arc-length fractions a chunk at a time, then the chunk's
        // points as one batch on vector lanes (`eval_offset_batch`: the
        // same bits as `eval_offset` one by one).
        const CHUNK: usize = 16;
        let mut last_s = 0.0f32;
        let mut at = first;
        let mut j = 0;
        let mut past_end = false;
        while j < n && !past_end {
            let mut ss = [0f32; CHUNK];
            let mut m = 0;
            while m < CHUNK && j < n {
                let x = (first + j as f32 * step) / total;
                if !(x < 1.0) {
                    past_end = true;
                    break;
                }
                at = first + j as f32 * step;
                let s = plan.param(x).clamp(last_s, 1.0);
                last_s = s;
                ss[m] = s;
                m += 1;
                j += 1;
            }
            let mut pts = [Vec2::ZERO; CHUNK];
            es.eval_offset_batch(&ss[..m], h, &mut pts[..m]);
            for &v in &pts[..m] {
                self.vertex(v, emit);
            }
        }
        self.reset();
        // A vertex skipped at x = 1 leaves carry = step: the next spiral
        // then starts a chord on the shared end point, which the emitter
        // drops as a zero-length line.
        self.carry = (total - at).clamp(0.0, step);
        self.open = true;
        self.prev = Some(Portion {
            x0: (at / total).min(1.0),
            s0: last_s,
            ..head(1.0, 1.0, start)
        });
    }

    /// Emit the end vertex of the last spiral (exactly its
    /// `eval_offset(1.0, h)`) and return the number of lines.
    pub fn finish(&mut self, emit: &mut impl FnMut(Vec2)) -> u32 {
        if let Some(p) = self.prev.take() {
            let end = p.es.eval_offset(1.0, self.h);
            if self.open && self.n_portions > 0 {
                // The last chord spans spirals: check it like any other.
                // (One within a single spiral is shorter than a step.)
                let tail = Portion {
                    x1: 1.0,
                    s1: 1.0,
                    end,
                    ..p
                };
                if !self.chord_ok(&tail, end) {
                    self.split_at_boundaries(emit);
                }
            }
            self.vertex(end, emit);
        }
        self.lines
    }
}

/// How far the §2.1 estimate may fall short of the true distance for a
/// chord whose curvature lies in [lo, hi], whatever the profile: for
/// curvature within [m, M], R = M/m, the worst profile is M on a middle
/// band of width 1/(1 + √R) and m elsewhere, off by (1 + √R)/2
/// (`tests/euler_flatten_bound.rs` derives it). A range that contains 0 is
/// unbounded (infinity).
pub fn range_safety(lo: f32, hi: f32) -> f32 {
    let (lo_a, hi_a) = if lo > 0.0 {
        (lo, hi)
    } else if hi < 0.0 {
        (-hi, -lo)
    } else {
        return f32::INFINITY;
    };
    let r = hi_a / lo_a;
    if !r.is_finite() {
        return f32::INFINITY;
    }
    0.5 * (1.0 + r.sqrt())
}

/// Distance from `p` to the segment a–b.
fn dist_to_segment(p: Vec2, a: Vec2, b: Vec2) -> f32 {
    let ab = b - a;
    let l2 = ab.length_squared();
    let t = if l2 > 0.0 {
        ((p - a).dot(ab) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (p - (a + ab * t)).length()
}

/// ∫ √|κ_h| ds_h over the parallel curve of `es` at signed offset `h`, in
/// local units (the quantity the flattener spaces its vertices by).
pub fn offset_integral(es: &EulerSeg, h: f32) -> f32 {
    let len = es.arc_length();
    if es.is_straight() || !(len > 0.0) {
        return 0.0;
    }
    plan(es.k0, es.k1, h / len).integral() * len.sqrt()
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
                // |g|^(2/3) as cbrt² (cheaper than powf).
                let c = g.abs().cbrt();
                let k = (c * c).copysign(g);
                (k - ka) / k1
            }
            Plan::Offset { f0, f1, ka, k1, h } => {
                let u = espc_int_inv(f0 + (f1 - f0) * x);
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
        f0: espc_int_exact(ua),
        f1: espc_int_exact(ub),
        ka,
        k1,
        h,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// ∫_0^1 √|κ (1 - hκ)| ds for κ = k0 + k1 (s - 1/2), by the midpoint
    /// rule in f64 (normalized units).
    fn integral_numeric(k0: f32, k1: f32, h: f32) -> f64 {
        let n = 20000;
        (0..n)
            .map(|i| {
                let s = (i as f64 + 0.5) / n as f64;
                let k = k0 as f64 + k1 as f64 * (s - 0.5);
                (k * (1.0 - h as f64 * k)).abs().sqrt() / n as f64
            })
            .sum()
    }

    /// Each degenerate regime takes its fallback plan, whose integral stays
    /// close to the true one (never far below it: the count must not drop)
    /// and whose vertex map is monotone from 0 to 1.
    #[test]
    fn fallback_plans_match_the_integral() {
        // (k0, k1, h, expected plan, allowed relative error)
        let cases: [(f32, f32, f32, &str, f64); 7] = [
            // Near-zero curvature variation: uniform in arc length.
            (1.5, 1e-5, 0.2, "Uniform", 1e-3),
            (-0.7, 2e-4, -0.5, "Uniform", 1e-3),
            // Offset near zero (and fills, h = 0): the spiral's own density.
            (0.3, 2.0, 1e-4, "Spiral", 1e-2),
            (0.3, 2.0, 0.0, "Spiral", 1e-4),
            // Large curvature with little relative variation and a tiny
            // offset: the spiral plan, with |G| ~ 3·10⁴ in f32 (the ends
            // of its vertex map are then good to ~10⁻⁴ of the arc only).
            (1e3, 2.0, 1e-9, "Spiral", 1e-2),
            // Relative u range below FLAT_RANGE: uniform.
            (1.0, 1.5e-3, 0.3, "Uniform", 1e-3),
            // General case for comparison.
            (1.0, 1.5, 0.3, "Offset", 1e-4),
        ];
        for (k0, k1, h, want, rel) in cases {
            let p = plan(k0, k1, h);
            let name = match p {
                Plan::Uniform { .. } => "Uniform",
                Plan::Spiral { .. } => "Spiral",
                Plan::Offset { .. } => "Offset",
            };
            assert_eq!(name, want, "k0 {k0} k1 {k1} h {h}");
            let got = p.integral() as f64;
            let exact = integral_numeric(k0, k1, h);
            assert!(
                got >= exact * (1.0 - 1e-4) && got <= exact * (1.0 + rel),
                "{want}: integral {got} vs {exact} (k0 {k0} k1 {k1} h {h})"
            );
            let mut last = -1e-6f32;
            for i in 0..=64 {
                let s = p.param(i as f32 / 64.0);
                assert!(
                    s.is_finite() && s >= last - 1e-5,
                    "{want}: {s} after {last}"
                );
                last = s;
            }
            let (a, b) = (p.param(0.0), p.param(1.0));
            assert!(
                a.abs() < 1e-3 && (b - 1.0).abs() < 1e-3,
                "{want}: ends at {a}, {b} (k0 {k0} k1 {k1} h {h})"
            );
        }
    }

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
