//! Exact coverage where a path's edges overlap inside a pixel.
//!
//! The fine stage ([`crate::fine`]) integrates the winding number over a
//! pixel and folds the integral: exact while the pixel's winding takes two
//! adjacent values (one edge through it, or one chain of edges), but not
//! where the winding takes three or more values or mixed signs: two strokes
//! of a thin self-crossing polyline in one pixel (winding 0, 1, 2) gave
//! up to +118/255 too much ink. Such pixels are found while the areas are
//! accumulated and recomputed here, on both backends (`overlap_coverage`
//! in `shaders/fine.wgsl` evaluates the same expressions).
//!
//! # Which pixels
//!
//! A piece *touches* pixel `(c, r)` when its part in row `r` has positive
//! height and reaches into the open column `(c, c + 1)`, or it is a
//! horizontal piece strictly inside the row that reaches into the column
//! (it carries no area, but the winding changes across it) ([`touch_range`];
//! a vertical piece on the column's left edge that spans the whole row only
//! adds a constant to the pixel's winding and does not count). The
//! accumulated value is exact for both rules wherever the pixel's winding
//! takes at most two adjacent values (the fold is linear between adjacent
//! integers), so a pixel is *complex* ([`RowCache::is_complex`]) unless one of these
//! proves it does:
//!
//! * at most one piece touches it;
//! * its touching pieces all span the whole row without meeting in it
//!   (strictly ordered at the row's top and bottom) and alternate in
//!   direction from left to right ([`spanning_segs`]): they cut the pixel
//!   into strips whose windings step by `±1` and back, the common case of
//!   thin strokes and parallel edges, decided by one sort (where such
//!   pieces do not alternate, the pixel is complex);
//! * its touching pieces all run across its column (from left of the
//!   pixel to right of it inside the row) without meeting in it (strictly
//!   ordered at both column lines) and alternate in horizontal direction
//!   from top to bottom ([`across_segs`]): the same strips turned a
//!   quarter, the near-horizontal sides of thin strokes;
//! * its touching pieces (at most [`MAX_SMALL`]) form one chain or loop
//!   (each shared end point inside the closed pixel, no two pieces sharing
//!   a start or an end, no two that are not neighbours meeting): the chain
//!   cuts the pixel in two;
//! * its touching pieces (at most [`MAX_TOUCH`]) are chords of the pixel
//!   (each runs through it from edge to edge, with no end inside) that do
//!   not cross (their ends along the pixel's boundary nest like
//!   parentheses, which for straight chords of a convex cell is the same),
//!   and the windings along the boundary, stepped at each chord end, span
//!   at most two adjacent values (every region of such chords reaches the
//!   boundary): the many parallel sides of thin strokes drawn close
//!   together, in one linear pass after sorting;
//! * its touching pieces (at most [`MAX_SMALL`]) meet only where one ends
//!   and the next starts, and the windings sampled on both sides of each
//!   piece's middle (the regions they bound, each next to some piece;
//!   relative windings counted as signed crossings along the segment from
//!   one sample to the others) span at most two adjacent values: the two
//!   sides of a thin stroke (`w`, `w ± 1`, `w`), parallel edges of
//!   neighbouring strokes.
//!
//! # Finding them cheaply (CPU twin)
//!
//! The GPU decides per pixel, one thread each, from the tile's pieces.
//! The CPU twin reaches the same decision per pixel with less work: while
//! a tile's areas accumulate, each row keeps one bit per cell that some
//! piece touches and notes when a cell is touched twice (`fine.rs`); only
//! such rows are listed and cut into parts ([`RowCache`], once per row:
//! each piece's frame once per tile, its part and touched cells once per
//! row, per cell a bit set of the parts that touch it), and each candidate
//! pixel reads its pieces off that set. The order in which the tests run
//! and every expression they evaluate are the GPU's, so both give the same
//! bytes.
//!
//! # Exact coverage of a complex pixel
//!
//! Cut the pixel's row at every end point of the relevant pieces (those of
//! the row reaching `x ≥ c` and starting left of `c + 1`) and at every
//! crossing of two of them: inside one slab `[y0, y1]` no relevant piece
//! starts, ends or passes another, and no horizontal piece reaches the
//! column (a horizontal piece carries no area but is a boundary of the
//! winding where it runs), so their left-to-right order is fixed
//! and, at every height, the covered length of the pixel's row is
//!
//! `∫_c^{c+1} f(w(x)) dx = f(W_end) − Σ_j clamp(x_j − c, 0, 1) (f(W_j⁺) − f(W_j⁻))`
//!
//! (integration by parts of the step function `f(w(x))`: `f` is 1 where
//! the rule fills, `W_j⁻`, `W_j⁺` the winding just left and right of piece
//! `j`, `W_end` right of all of them). Integrated over the slab, each piece
//! contributes `J_j = ∫ clamp(x_j(y) − c, 0, 1) dy`, which is exact for a
//! linear `x_j` with the ramp integral of [`crate::fine`]. The winding
//! entering the slab from the left is `W_L(y)` (the tile's backdrop plus
//! its left-edge ends above `y`, the derivation in [`crate::bin`]) plus the
//! pieces that lie wholly left of the column in this row; pieces wholly to
//! the right cannot change the pixel. Pieces that cross left or right of
//! the column still change the order where one of them is inside it, so
//! every crossing of two relevant pieces in the row is a cut.
//!
//! Each term is rounded to fixed point and summed in integers, so the
//! result does not depend on the order of the tile's pieces (which the
//! GPU's binning leaves to thread timing); ties in the left-to-right order
//! are broken by the pieces' coordinates, and only identical pieces, whose
//! terms are equal, fall back to their index.
//!
//! With more than [`MAX_EXACT`] relevant pieces the crossings are not
//! sought: the row is cut at the end points and into [`FALLBACK_SLABS`]
//! equal slabs, which bounds the error by the slabs that hold a crossing.
//! With more than [`MAX_RELEVANT`] the accumulated value stands (a pixel
//! crossed by so many edges of one path is a texture, not an edge).

use crate::fixed::{floor_i32, quantize};
use crate::piece::{piece_frame, ramp_mean, x_at};
use crate::tile::{Piece, TILE};
use strokex_encode::FillRule;

/// Touching pieces up to which a pixel is tested as a chain or by sampled
/// windings (both cost the square of the count).
pub const MAX_SMALL: usize = 6;
/// Touching pieces up to which a pixel is tested at all: past that the
/// accumulated value stands (as [`overlap_coverage`] would leave it).
pub const MAX_TOUCH: usize = MAX_RELEVANT;
/// Relevant pieces up to which every crossing is a cut (exact result).
pub const MAX_EXACT: usize = 8;
/// Relevant pieces up to which a complex pixel is recomputed at all.
pub const MAX_RELEVANT: usize = 16;
/// Equal slabs of the fallback for more than [`MAX_EXACT`] pieces.
pub const FALLBACK_SLABS: usize = 16;
/// Cut heights a pixel can have: its row's two edges, two ends per
/// relevant piece, either the crossings of [`MAX_EXACT`] pieces or the
/// fallback's slabs, and the horizontal pieces through the column (what
/// room is left; past that the accumulated value stands).
pub const MAX_CUTS: usize = 80;
/// Offset of the winding samples from a piece's middle, in pixels.
pub const SAMPLE_OFFSET: f32 = 1.0 / 1024.0;

const T: usize = TILE as usize;

/// The part of a piece in pixel row `r`: direction, ends, slope, and the
/// abscissas it spans there.
#[derive(Clone, Copy, Debug, Default)]
pub struct RowSeg {
    sign: f32,
    top: [f32; 2],
    bot: [f32; 2],
    slope: f32,
    /// Heights of the part in the row.
    ya: f32,
    yb: f32,
    /// Abscissas at `ya` and `yb`.
    xa: f32,
    xb: f32,
    lo: f32,
    hi: f32,
}

/// A piece's frame: direction, top and bottom ends, `dx/dy`
/// ([`piece_frame`]).
pub type Frame = (f32, [f32; 2], [f32; 2], f32);

#[inline]
fn row_seg(p: &Piece, r: usize) -> Option<RowSeg> {
    if p.p0[1] == p.p1[1] {
        return None;
    }
    row_seg_of(&piece_frame(p), r)
}

/// [`row_seg`] of a non-horizontal piece from its frame.
#[inline]
fn row_seg_of(frame: &Frame, r: usize) -> Option<RowSeg> {
    let &(sign, top, bot, slope) = frame;
    let ya = top[1].max(r as f32);
    let yb = bot[1].min((r + 1) as f32);
    if yb <= ya {
        return None;
    }
    let xa = x_at(top, bot, slope, ya);
    let xb = x_at(top, bot, slope, yb);
    Some(RowSeg {
        sign,
        top,
        bot,
        slope,
        ya,
        yb,
        xa,
        xb,
        lo: xa.min(xb),
        hi: xa.max(xb),
    })
}

/// The cells `[first, last]` of its row that a piece's part in the row
/// (abscissas `lo ≤ hi`, spanning the whole row when `full`) touches, as
/// the module docs define it; `None` when it touches none of the tile's.
#[inline]
pub fn touch_range(lo: f32, hi: f32, full: bool) -> Option<(usize, usize)> {
    let first = floor_i32(lo);
    let last = if hi > lo {
        -floor_i32(-hi) - 1
    } else if full && lo == first as f32 {
        // A vertical piece on a column edge through the whole row.
        return None;
    } else {
        first
    };
    let first = first.max(0);
    let last = last.min(T as i32 - 1);
    (first <= last).then_some((first as usize, last as usize))
}

/// The touch range of piece `p` in row `r` (see [`touch_range`]). A
/// horizontal piece strictly inside the row touches the cells it runs
/// through: it carries no area, but the winding changes across it.
#[inline]
pub fn piece_touches(p: &Piece, r: usize) -> Option<(usize, usize)> {
    if p.p0[1] == p.p1[1] {
        return flat_touches(p, r);
    }
    seg_touches(&row_seg(p, r)?, r)
}

/// [`piece_touches`] of a non-horizontal piece's part in row `r`.
#[inline]
fn seg_touches(s: &RowSeg, r: usize) -> Option<(usize, usize)> {
    touch_range(s.lo, s.hi, s.ya == r as f32 && s.yb == (r + 1) as f32)
}

/// [`piece_touches`] of a horizontal piece.
#[inline]
pub fn flat_touches(p: &Piece, r: usize) -> Option<(usize, usize)> {
    let y = p.p0[1];
    if !(y > r as f32 && y < (r + 1) as f32) {
        return None;
    }
    touch_range(p.p0[0].min(p.p1[0]), p.p0[0].max(p.p1[0]), false)
}

fn in_box(q: [f32; 2], c: usize, r: usize) -> bool {
    let (c, r) = (c as f32, r as f32);
    q[0] >= c && q[0] <= c + 1.0 && q[1] >= r && q[1] <= r + 1.0
}

fn cross(o: [f32; 2], a: [f32; 2], b: [f32; 2]) -> f32 {
    (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
}

/// Whether two segments meet (touching and collinear overlap included: the
/// test is used to prove that pieces do not meet).
fn segments_meet(a: &Piece, b: &Piece) -> bool {
    let d1 = cross(b.p0, b.p1, a.p0);
    let d2 = cross(b.p0, b.p1, a.p1);
    let d3 = cross(a.p0, a.p1, b.p0);
    let d4 = cross(a.p0, a.p1, b.p1);
    d1 * d2 <= 0.0 && d3 * d4 <= 0.0
}

/// The parameters `t0 ≤ t1` of the part of `p` inside pixel `(c, r)`
/// (Liang–Barsky clipping), each with the pixel edge that cut it (0 left,
/// 1 right, 2 top, 3 bottom; `usize::MAX` where the piece's own end point
/// lies inside), if it has such a part.
fn clip_params(p: &Piece, c: usize, r: usize) -> Option<(f32, usize, f32, usize)> {
    let d = [p.p1[0] - p.p0[0], p.p1[1] - p.p0[1]];
    let (mut t0, mut t1) = (0.0f32, 1.0f32);
    let (mut e0, mut e1) = (usize::MAX, usize::MAX);
    let bounds = [
        (-d[0], p.p0[0] - c as f32),
        (d[0], c as f32 + 1.0 - p.p0[0]),
        (-d[1], p.p0[1] - r as f32),
        (d[1], r as f32 + 1.0 - p.p0[1]),
    ];
    for (e, (den, num)) in bounds.into_iter().enumerate() {
        if den == 0.0 {
            if num < 0.0 {
                return None;
            }
        } else {
            let t = num / den;
            if den < 0.0 {
                if t > t0 {
                    (t0, e0) = (t, e);
                }
            } else if t < t1 {
                (t1, e1) = (t, e);
            }
        }
    }
    (t0 <= t1).then_some((t0, e0, t1, e1))
}

/// The midpoint of the part of `p` inside pixel `(c, r)`, if it has one.
fn mid_in_pixel(p: &Piece, c: usize, r: usize) -> Option<[f32; 2]> {
    let (t0, _, t1, _) = clip_params(p, c, r)?;
    let t = 0.5 * (t0 + t1);
    Some([
        p.p0[0] + t * (p.p1[0] - p.p0[0]),
        p.p0[1] + t * (p.p1[1] - p.p0[1]),
    ])
}

/// The rest of [`RowCache::is_complex`] where [`spanning_segs`] did not decide:
/// a chain, nested chords, sampled windings.
fn complex_past_strips(ps: &[&Piece], c: usize, r: usize) -> bool {
    let n = ps.len();
    if n <= MAX_SMALL && is_chain(ps, c, r) {
        return false;
    }
    match nested_chords(ps, c, r) {
        Some(simple) => !simple,
        None => !(n <= MAX_SMALL && windings_adjacent(ps, c, r)),
    }
}

/// The pixel's decision where every touching piece spans its whole row
/// and no two of them meet inside the row (strictly ordered at the row's
/// top and at its bottom): the pieces cut the pixel into strips, the
/// windings step by each piece's sign from left to right, and they span
/// at most two adjacent values exactly when consecutive pieces have
/// opposite signs. `Some(complex)` there, `None` where the pieces are not
/// so (a horizontal piece, an end inside the row, a meeting). The answer
/// is the one [`nested_chords`] gives for the same pieces (such pieces are
/// chords with distinct boundary points; every strip reaches the
/// boundary), found without clipping: the common case of thin strokes and
/// parallel edges, decided by one sort.
/// Read off the row parts already found (a part spans the row when its
/// heights are the row's; its abscissas there are `xa`, `xb`).
fn spanning_segs(segs: &[&RowSeg], r: usize) -> Option<bool> {
    let (top, bot) = (r as f32, (r + 1) as f32);
    let mut xs = [(0f32, 0f32, 0f32); MAX_TOUCH];
    for (x, s) in xs.iter_mut().zip(segs) {
        if s.ya != top || s.yb != bot {
            return None;
        }
        *x = (s.xa, s.xb, s.sign);
    }
    strips_order(&mut xs[..segs.len()])
}

/// The strips test on `(x at the row's top, x at its bottom, sign)` of each
/// piece: sorted by the top abscissa, strictly ordered at both edges, and
/// complex where two neighbours share a sign.
fn strips_order(xs: &mut [(f32, f32, f32)]) -> Option<bool> {
    let n = xs.len();
    for i in 1..n {
        let mut j = i;
        while j > 0 && xs[j - 1].0 > xs[j].0 {
            xs.swap(j - 1, j);
            j -= 1;
        }
    }
    let mut complex = false;
    for w in xs.windows(2) {
        if !(w[0].0 < w[1].0 && w[0].1 < w[1].1) {
            return None;
        }
        complex |= w[0].2 == w[1].2;
    }
    Some(complex)
}

/// The strips test turned a quarter ([`spanning_segs`] for pieces across
/// the pixel's column): where every touching piece's part in the row runs
/// from left of column `c` to right of it (`lo < c`, `hi > c + 1`: it
/// enters through the pixel's left edge and leaves through its right one,
/// strictly inside the row) and the parts are strictly ordered by height
/// at both column lines, they cut the pixel into strips stacked top to
/// bottom, and the windings span at most two adjacent values exactly when
/// consecutive pieces run in opposite horizontal directions.
/// `Some(complex)` there, `None` where the pieces are not so. The
/// near-horizontal sides of thin strokes, whose row parts end inside the
/// row (short flattened pieces) so that [`spanning_segs`] cannot decide
/// them, are decided here by one sort instead of the boundary walk; the
/// answer is [`nested_chords`]'s for the same pieces (test
/// `across_segs_agrees_with_nested_chords`).
fn across_segs(segs: &[&RowSeg], c: usize) -> Option<bool> {
    let (left, right) = (c as f32, (c + 1) as f32);
    let mut ys = [(0f32, 0f32, 0f32); MAX_TOUCH];
    for (y, s) in ys.iter_mut().zip(segs) {
        if !(s.lo < left && s.hi > right) {
            return None;
        }
        // The piece's height at an abscissa inside its part (`slope` is
        // dx/dy, nonzero here since the part is not vertical).
        let at = |x: f32| s.top[1] + (x - s.top[0]) / s.slope;
        let dir = if s.bot[0] > s.top[0] { s.sign } else { -s.sign };
        *y = (at(left), at(right), dir);
    }
    strips_order(&mut ys[..segs.len()])
}

/// Where a chord meets the boundary of pixel `(c, r)`: the position along
/// the boundary (clockwise from the top-left corner, one unit per edge)
/// and the step of the winding there as the walk crosses the chord
/// (direction `d`); `None` where the point is not on the boundary or the
/// walk runs along the chord.
fn boundary_point(q: [f32; 2], edge: usize, d: [f32; 2], c: usize, r: usize) -> Option<(f32, i32)> {
    let (cf, rf) = (c as f32, r as f32);
    // Edges: 0 left (walked upwards), 1 right (down), 2 top (rightwards),
    // 3 bottom (leftwards).
    let (u, t) = match edge {
        0 => (3.0 + (rf + 1.0 - q[1]).clamp(0.0, 1.0), [0.0, -1.0]),
        1 => (1.0 + (q[1] - rf).clamp(0.0, 1.0), [0.0, 1.0]),
        2 => ((q[0] - cf).clamp(0.0, 1.0), [1.0, 0.0]),
        _ => (2.0 + (cf + 1.0 - q[0]).clamp(0.0, 1.0), [-1.0, 0.0]),
    };
    let k = d[0] * t[1] - d[1] * t[0];
    if k == 0.0 {
        return None;
    }
    Some((u, if k > 0.0 { 1 } else { -1 }))
}

/// The edge of pixel `(c, r)` an end point of a piece lies on exactly, if
/// any (0 left, 1 right, 2 top, 3 bottom).
fn edge_of(q: [f32; 2], c: usize, r: usize) -> Option<usize> {
    let (cf, rf) = (c as f32, r as f32);
    if q[0] == cf {
        Some(0)
    } else if q[0] == cf + 1.0 {
        Some(1)
    } else if q[1] == rf {
        Some(2)
    } else if q[1] == rf + 1.0 {
        Some(3)
    } else {
        None
    }
}

/// Whether the pieces, all chords of the pixel, bound windings of at most
/// two adjacent values (module docs): `Some(false)` where they cross or the
/// boundary windings span more (either makes the pixel complex), `None`
/// where some piece is not a chord or the boundary walk is degenerate.
fn nested_chords(ps: &[&Piece], c: usize, r: usize) -> Option<bool> {
    // Each chord end as one sort key: its position along the boundary in
    // the high 32 bits (non-negative, so its bits order as the numbers do;
    // `+ 0.0` makes a negative zero positive) and its place in the list in
    // the low ones, so that the sort is the stable sort by position; its
    // winding step stays in place. One array sorted by shifting (three
    // swapped in step stalled on store forwarding).
    let mut keys = [0u64; 2 * MAX_TOUCH];
    let mut steps = [0i8; 2 * MAX_TOUCH];
    let n = ps.len();
    for (j, p) in ps.iter().enumerate() {
        let ((q0, e0), (q1, e1)) = clip_to_pixel(p, c, r)?;
        let d = [p.p1[0] - p.p0[0], p.p1[1] - p.p0[1]];
        for (k, (q, e)) in [(2 * j, (q0, e0)), (2 * j + 1, (q1, e1))] {
            let (u, step) = boundary_point(q, e, d, c, r)?;
            keys[k] = (u64::from((u + 0.0).to_bits()) << 32) | k as u64;
            steps[k] = step as i8;
        }
    }
    let m = 2 * n;
    for i in 1..m {
        let k = keys[i];
        let mut j = i;
        while j > 0 && keys[j - 1] > k {
            keys[j] = keys[j - 1];
            j -= 1;
        }
        keys[j] = k;
    }
    let mut stack = [0u8; MAX_TOUCH];
    let mut depth = 0;
    let mut open = 0u32;
    let (mut w, mut lo, mut hi) = (0i32, 0i32, 0i32);
    for i in 0..m {
        if i > 0 && keys[i] >> 32 == keys[i - 1] >> 32 {
            return None;
        }
        let k = (keys[i] & 0xff) as usize;
        let (j, step) = ((k / 2) as u8, i32::from(steps[k]));
        if open & (1 << j) != 0 {
            if depth == 0 || stack[depth - 1] != j {
                // Interleaved ends: two chords cross.
                return Some(false);
            }
            depth -= 1;
        } else {
            open |= 1 << j;
            stack[depth] = j;
            depth += 1;
        }
        w += step;
        lo = lo.min(w);
        hi = hi.max(w);
    }
    Some(hi - lo <= 1)
}

/// An end of a chord: the point and the pixel edge it lies on.
type ChordEnd = ([f32; 2], usize);

/// The part of `p` in pixel `(c, r)` as a chord: its two ends on the
/// boundary with their edges, or `None` where an end lies strictly inside
/// or the piece misses the pixel (Liang–Barsky, remembering which edge cut
/// each end).
fn clip_to_pixel(p: &Piece, c: usize, r: usize) -> Option<(ChordEnd, ChordEnd)> {
    let (t0, e0, t1, e1) = clip_params(p, c, r)?;
    if t0 >= t1 {
        return None;
    }
    let d = [p.p1[0] - p.p0[0], p.p1[1] - p.p0[1]];
    let q0 = [p.p0[0] + t0 * d[0], p.p0[1] + t0 * d[1]];
    let q1 = [p.p0[0] + t1 * d[0], p.p0[1] + t1 * d[1]];
    let e0 = if e0 == usize::MAX {
        edge_of(p.p0, c, r)?
    } else {
        e0
    };
    let e1 = if e1 == usize::MAX {
        edge_of(p.p1, c, r)?
    } else {
        e1
    };
    Some(((q0, e0), (q1, e1)))
}

fn linked(a: &Piece, b: &Piece) -> bool {
    a.p1 == b.p0 || b.p1 == a.p0
}

/// One chain or loop (module docs).
fn is_chain(ps: &[&Piece], c: usize, r: usize) -> bool {
    let n = ps.len();
    let mut links = 0;
    for a in 0..n {
        for b in 0..n {
            if a == b {
                continue;
            }
            if ps[a].p0 == ps[b].p0 || ps[a].p1 == ps[b].p1 {
                return false;
            }
            if ps[a].p1 == ps[b].p0 {
                if !in_box(ps[a].p1, c, r) {
                    return false;
                }
                links += 1;
            }
        }
    }
    if links + 1 < n {
        return false;
    }
    for a in 0..n {
        for b in a + 1..n {
            if !linked(ps[a], ps[b]) && segments_meet(ps[a], ps[b]) {
                return false;
            }
        }
    }
    true
}

/// The windings of the regions the pieces bound span at most two adjacent
/// values (module docs); false where that cannot be shown robustly (a
/// sample segment through an end point or along a piece).
fn windings_adjacent(ps: &[&Piece], c: usize, r: usize) -> bool {
    let n = ps.len();
    for a in 0..n {
        for b in a + 1..n {
            if !linked(ps[a], ps[b]) && segments_meet(ps[a], ps[b]) {
                return false;
            }
        }
    }
    let mut samples = [[0f32; 2]; 2 * MAX_TOUCH];
    for (j, p) in ps.iter().enumerate() {
        let Some(m) = mid_in_pixel(p, c, r) else {
            return false;
        };
        let d = [p.p1[0] - p.p0[0], p.p1[1] - p.p0[1]];
        let k = SAMPLE_OFFSET / d[0].abs().max(d[1].abs());
        let off = [-d[1] * k, d[0] * k];
        samples[2 * j] = [m[0] + off[0], m[1] + off[1]];
        samples[2 * j + 1] = [m[0] - off[0], m[1] - off[1]];
    }
    let q = samples[0];
    let (mut lo, mut hi) = (0i32, 0i32);
    for &p in &samples[1..2 * n] {
        let mut w = 0i32;
        for piece in ps {
            let o1 = cross(piece.p0, piece.p1, q);
            let o2 = cross(piece.p0, piece.p1, p);
            let o3 = cross(q, p, piece.p0);
            let o4 = cross(q, p, piece.p1);
            if o1 == 0.0 || o2 == 0.0 || o3 == 0.0 || o4 == 0.0 {
                return false;
            }
            if (o1 > 0.0) != (o2 > 0.0) && (o3 > 0.0) != (o4 > 0.0) {
                w += if o2 > 0.0 { 1 } else { -1 };
            }
        }
        lo = lo.min(w);
        hi = hi.max(w);
    }
    hi - lo <= 1
}

/// Whether the fill rule fills winding `w`, as 0 or 1.
#[inline]
fn fills(w: i32, rule: FillRule) -> f32 {
    let on = match rule {
        FillRule::NonZero => w != 0,
        FillRule::EvenOdd => w & 1 != 0,
    };
    if on {
        1.0
    } else {
        0.0
    }
}

/// `J = ∫_{y0}^{y1} clamp(x(y) − c, 0, 1) dy` of a piece over a slab.
#[inline]
fn column_integral(s: &RowSeg, y0: f32, y1: f32, c: f32) -> f32 {
    let xa = x_at(s.top, s.bot, s.slope, y0);
    let xb = x_at(s.top, s.bot, s.slope, y1);
    let (lo, hi) = (xa.min(xb), xa.max(xb));
    let inv2w = 1.0 / (2.0 * (hi - lo));
    let h = y1 - y0;
    h - h * (ramp_mean(c + 1.0, lo, hi, inv2w) - ramp_mean(c, lo, hi, inv2w))
}

/// The order of two pieces by their geometry: slope, then ends, then
/// direction (`Less` where `a` comes first). Equal only for pieces that
/// are the same in every coordinate.
#[inline]
fn key_order(a: &RowSeg, b: &RowSeg) -> std::cmp::Ordering {
    let ka = [a.slope, a.top[0], a.top[1], a.bot[0], a.bot[1], a.sign];
    let kb = [b.slope, b.top[0], b.top[1], b.bot[0], b.bot[1], b.sign];
    for (u, v) in ka.iter().zip(&kb) {
        if u < v {
            return std::cmp::Ordering::Less;
        }
        if u > v {
            return std::cmp::Ordering::Greater;
        }
    }
    std::cmp::Ordering::Equal
}

/// Whether piece `a` comes before piece `b` (left to right) at the height
/// where `a` is at `xa` and `b` at `xb`: by abscissa, then by geometry;
/// `ia`, `ib` (indices) decide only between identical pieces, whose terms
/// are equal.
#[inline]
fn before(a: &RowSeg, xa: f32, ia: u32, b: &RowSeg, xb: f32, ib: u32) -> bool {
    if xa != xb {
        return xa < xb;
    }
    match key_order(a, b) {
        std::cmp::Ordering::Less => true,
        std::cmp::Ordering::Greater => false,
        std::cmp::Ordering::Equal => ia < ib,
    }
}

/// The height at which two row parts cross strictly inside both, if any.
/// Evaluated with the pair in geometric order, so that it does not depend
/// on which comes first in the tile.
#[inline]
fn crossing(a: &RowSeg, b: &RowSeg) -> Option<f32> {
    let (a, b) = if key_order(a, b) == std::cmp::Ordering::Greater {
        (b, a)
    } else {
        (a, b)
    };
    let den = a.slope - b.slope;
    if den == 0.0 {
        return None;
    }
    let y = (b.top[0] - a.top[0] + a.top[1] * a.slope - b.top[1] * b.slope) / den;
    let (lo, hi) = (a.ya.max(b.ya), a.yb.min(b.yb));
    (y > lo && y < hi).then_some(y)
}

/// One tile row's pieces, as [`overlap_coverage`] reads them: found once
/// for all the pixels of the row, and kept (with its capacity) from row to
/// row.
#[derive(Debug, Default)]
pub struct RowCache {
    /// The row's non-horizontal parts, with their piece index.
    segs: Vec<(u32, RowSeg)>,
    /// The cells each part of `segs` touches ([`seg_touches`]), if any.
    seg_cells: Vec<Option<(u8, u8)>>,
    /// Horizontal pieces strictly inside the row: height, abscissas and
    /// piece index.
    flats: Vec<(f32, f32, f32, u32)>,
    /// The cells each of `flats` touches ([`touch_range`]), if any.
    flat_cells: Vec<Option<(u8, u8)>>,
    /// The tile's piece ends on its left edge: height and `∂` (−1 at a
    /// start, +1 at an end).
    edge_ends: Vec<(f32, i32)>,
    /// How many pieces touch each cell of the row (saturating).
    counts: [u8; T],
    /// Per cell, which of the first 64 parts of `segs` touch it (one bit
    /// each), so that a pixel's pieces are found without a scan of the row.
    cell_segs: [u64; T],
    r: usize,
}

impl RowCache {
    /// Makes this the row `r` of a tile whose pieces are `pieces` (with
    /// their frames `frames`), from the pieces `list` that may have a part
    /// in the row (every piece that does must be listed; others are
    /// skipped), keeping the left-edge ends it holds (set them with
    /// [`RowCache::set_edge_ends`] once per tile).
    pub fn fill(&mut self, pieces: &[Piece], frames: &[Frame], list: &[u32], r: usize) {
        self.segs.clear();
        self.seg_cells.clear();
        self.flats.clear();
        self.flat_cells.clear();
        self.counts = [0; T];
        self.cell_segs = [0; T];
        self.r = r;
        let mut steps = [0i32; T + 1];
        let mut add = |cells: Option<(usize, usize)>| {
            if let Some((a, b)) = cells {
                steps[a] += 1;
                steps[b + 1] -= 1;
            }
            cells.map(|(a, b)| (a as u8, b as u8))
        };
        for &i in list {
            let p = &pieces[i as usize];
            if p.p0[1] == p.p1[1] {
                let y = p.p0[1];
                if y > r as f32 && y < (r + 1) as f32 {
                    let (lo, hi) = (p.p0[0].min(p.p1[0]), p.p0[0].max(p.p1[0]));
                    self.flats.push((y, lo, hi, i));
                    self.flat_cells.push(add(touch_range(lo, hi, false)));
                }
            } else if let Some(s) = row_seg_of(&frames[i as usize], r) {
                let cells = add(seg_touches(&s, r));
                if let (Some((a, b)), true) = (cells, self.segs.len() < 64) {
                    let bit = 1u64 << self.segs.len();
                    for m in &mut self.cell_segs[a as usize..=b as usize] {
                        *m |= bit;
                    }
                }
                self.segs.push((i, s));
                self.seg_cells.push(cells);
            }
        }
        let mut n = 0i32;
        for (count, step) in self.counts.iter_mut().zip(steps) {
            n += step;
            *count = n.min(255) as u8;
        }
    }

    /// Sets the tile's left-edge ends (`edge_ends` of its pieces).
    pub fn set_edge_ends(&mut self, ends: impl Iterator<Item = (f32, i32)>) {
        self.edge_ends.clear();
        self.edge_ends.extend(ends);
    }

    /// How many pieces touch cell `c` of the row (at most 255).
    pub fn count(&self, c: usize) -> usize {
        self.counts[c] as usize
    }

    /// Whether pixel `c` of the row needs [`overlap_coverage`] (module
    /// docs, "Which pixels"): the decision of `is_complex` in `fine.wgsl`,
    /// which evaluates the same expressions from the tile's pieces. The
    /// answer does not depend on the order of the pixel's pieces.
    pub fn is_complex(&self, pieces: &[Piece], c: usize) -> bool {
        let r = self.r;
        let n = self.count(c);
        if n <= 1 {
            return false;
        }
        if n > MAX_TOUCH {
            return true;
        }
        const NONE: RowSeg = RowSeg {
            sign: 0.0,
            top: [0.0; 2],
            bot: [0.0; 2],
            slope: 0.0,
            ya: 0.0,
            yb: 0.0,
            xa: 0.0,
            xb: 0.0,
            lo: 0.0,
            hi: 0.0,
        };
        let mut segs = [&NONE; MAX_TOUCH];
        let mut ps = [&pieces[0]; MAX_TOUCH];
        let mut k = 0;
        let mut flat = false;
        let mut bits = self.cell_segs[c];
        let far = self.segs.iter().zip(&self.seg_cells).skip(64);
        let far =
            far.filter(|(_, cells)| cells.is_some_and(|(a, b)| a as usize <= c && c <= b as usize));
        let near = std::iter::from_fn(|| {
            (bits != 0).then(|| {
                let j = bits.trailing_zeros() as usize;
                bits &= bits - 1;
                &self.segs[j]
            })
        });
        for (i, s) in near.chain(far.map(|(seg, _)| seg)) {
            segs[k] = s;
            ps[k] = &pieces[*i as usize];
            k += 1;
        }
        for (f, cells) in self.flats.iter().zip(&self.flat_cells) {
            if cells.is_some_and(|(a, b)| a as usize <= c && c <= b as usize) {
                ps[k] = &pieces[f.3 as usize];
                k += 1;
                flat = true;
            }
        }
        debug_assert_eq!(k, n);
        if !flat {
            if let Some(complex) = spanning_segs(&segs[..n], r) {
                return complex;
            }
            if let Some(complex) = across_segs(&segs[..n], c) {
                return complex;
            }
        }
        complex_past_strips(&ps[..n], c, r)
    }
}

/// The ends of a tile's pieces on its left edge: height and `∂` (−1 at a
/// start, +1 at an end).
pub fn edge_ends(pieces: &[Piece]) -> impl Iterator<Item = (f32, i32)> + '_ {
    pieces.iter().flat_map(|p| {
        let a = (p.p0[0] == 0.0).then_some((p.p0[1], -1));
        let b = (p.p1[0] == 0.0).then_some((p.p1[1], 1));
        a.into_iter().chain(b)
    })
}

/// Coverage in `0..=1` of pixel `(c, r)` of a tile whose backdrop is
/// `backdrop` and whose row `r` is `row` (module docs), or `None` when
/// more than [`MAX_RELEVANT`] pieces reach the pixel's column (or more
/// horizontal pieces cross it than [`MAX_CUTS`] leaves room for).
pub fn overlap_coverage(
    row: &RowCache,
    backdrop: i32,
    c: usize,
    r: usize,
    rule: FillRule,
) -> Option<f32> {
    let cf = c as f32;
    let mut rel = [0u32; MAX_RELEVANT];
    let mut segs = [RowSeg::default(); MAX_RELEVANT];
    let mut n = 0;
    for &(i, s) in &row.segs {
        if s.hi >= cf && s.lo < cf + 1.0 {
            if n == MAX_RELEVANT {
                return None;
            }
            rel[n] = i;
            segs[n] = s;
            n += 1;
        }
    }
    let segs = &segs[..n];
    let mut cuts = [0f32; MAX_CUTS];
    let mut m = 0;
    cuts[m] = r as f32;
    cuts[m + 1] = (r + 1) as f32;
    m += 2;
    for s in segs {
        cuts[m] = s.ya;
        cuts[m + 1] = s.yb;
        m += 2;
    }
    // A horizontal piece that reaches the column is a boundary of the
    // winding across it (the pieces at its ends may lie outside the
    // pixel): it cuts too, in the room the crossings or the fallback's
    // slabs leave.
    let room =
        MAX_CUTS - 2 - 2 * MAX_RELEVANT - (MAX_EXACT * (MAX_EXACT - 1) / 2).max(FALLBACK_SLABS);
    let mut flat = 0;
    for &(y, lo, hi, _) in &row.flats {
        if hi >= cf && lo < cf + 1.0 {
            if flat == room {
                return None;
            }
            cuts[m] = y;
            m += 1;
            flat += 1;
        }
    }
    if n <= MAX_EXACT {
        for a in 0..n {
            for b in a + 1..n {
                if let Some(y) = crossing(&segs[a], &segs[b]) {
                    cuts[m] = y;
                    m += 1;
                }
            }
        }
    } else {
        for k in 1..FALLBACK_SLABS {
            cuts[m] = r as f32 + k as f32 / FALLBACK_SLABS as f32;
            m += 1;
        }
    }
    let cuts = &mut cuts[..m];
    // Insertion sort: the order of equal heights does not matter.
    for i in 1..cuts.len() {
        let mut j = i;
        while j > 0 && cuts[j - 1] > cuts[j] {
            cuts.swap(j - 1, j);
            j -= 1;
        }
    }
    let mut acc = 0i32;
    let mut xm = [0f32; MAX_RELEVANT];
    // Each slab's midpoint (they do not decrease: rounding is monotone),
    // and the winding left of the column at each as a running sum.
    let slabs = cuts.len() - 1;
    let mut mids = [0f32; MAX_CUTS];
    for (m, w) in mids.iter_mut().zip(cuts.windows(2)) {
        *m = 0.5 * (w[0] + w[1]);
    }
    let mut dw = [0i32; MAX_CUTS];
    let mut w_left = left_windings(row, backdrop, cf, r, &mids[..slabs], &mut dw);
    // The active pieces in their left-to-right order, kept from slab to
    // slab: the next slab's order differs by the pieces that start or end
    // and the pairs that cross, so the insertion sort starts nearly done.
    let mut order = [0u8; MAX_RELEVANT];
    let mut na = 0;
    for k in 0..slabs {
        w_left += dw[k];
        let (y0, y1) = (cuts[k], cuts[k + 1]);
        if y1 <= y0 {
            continue;
        }
        let ym = mids[k];
        let mut w_end = w_left;
        let active = |s: &RowSeg| s.top[1] < ym && s.bot[1] > ym;
        let mut listed = [false; MAX_RELEVANT];
        let mut kept = 0;
        for i in 0..na {
            let j = order[i] as usize;
            if active(&segs[j]) {
                order[kept] = j as u8;
                listed[j] = true;
                kept += 1;
            }
        }
        na = kept;
        for (j, s) in segs.iter().enumerate() {
            if active(s) {
                xm[j] = x_at(s.top, s.bot, s.slope, ym);
                w_end += s.sign as i32;
                if !listed[j] {
                    order[na] = j as u8;
                    na += 1;
                }
            }
        }
        acc = acc.wrapping_add(quantize((y1 - y0) * fills(w_end, rule)));
        // Sorted by `before`, a strict total order (abscissa, then
        // geometry, then index): the one order whatever the start, so
        // that the winding before each piece is a running sum, the same
        // integers as counting, for each piece, the pieces before it
        // (`fine.wgsl`).
        for i in 1..na {
            let j = order[i] as usize;
            let mut at = i;
            while at > 0 {
                let k2 = order[at - 1] as usize;
                if before(&segs[k2], xm[k2], rel[k2], &segs[j], xm[j], rel[j]) {
                    break;
                }
                order[at] = order[at - 1];
                at -= 1;
            }
            order[at] = j as u8;
        }
        let mut w_before = w_left;
        for &j in &order[..na] {
            let sj = &segs[j as usize];
            let df = fills(w_before + sj.sign as i32, rule) - fills(w_before, rule);
            if df != 0.0 {
                let jj = column_integral(sj, y0, y1, cf);
                acc = acc.wrapping_sub(quantize(jj * df));
            }
            w_before += sj.sign as i32;
        }
    }
    Some((acc as f32 * (1.0 / crate::fixed::AREA_ONE)).clamp(0.0, 1.0))
}

/// The winding just left of column `c` at each slab's midpoint `mids[k]`
/// (strictly inside the row, not decreasing): the returned base plus the
/// running sum of `dw` up to slab `k`. Its terms: the tile's backdrop, its
/// left-edge ends at or above the midpoint ([`crate::bin`]), and the
/// pieces that lie wholly left of the column in the row and span it, each
/// counted half-open (an end where `y ≤ ym`, a piece where
/// `top ≤ ym < bottom`): the winding just past `ym`. The slabs are cut at
/// the relevant pieces' ends, not at these terms', so a midpoint can be
/// the height where two left pieces meet; an open interval there counted
/// neither and was one off for the slab. What holds for the whole row
/// goes into the base; a term with an end inside the row is a step up at
/// the first slab it counts at and down after the last, found by a binary
/// search (`left_windings` in `fine.wgsl`: the same integers).
fn left_windings(
    row: &RowCache,
    backdrop: i32,
    c: f32,
    r: usize,
    mids: &[f32],
    dw: &mut [i32; MAX_CUTS],
) -> i32 {
    let (top, bot) = (r as f32, (r + 1) as f32);
    let mut base = backdrop;
    // The first slab whose midpoint reaches `y`.
    let first = |y: f32| mids.partition_point(|&m| m < y);
    let mut step = |k: usize, d: i32| {
        if k < mids.len() {
            dw[k] += d;
        }
    };
    for &(y, d) in &row.edge_ends {
        if y <= top {
            base += d;
        } else if y < bot {
            step(first(y), d);
        }
    }
    for (_, s) in &row.segs {
        if s.hi < c {
            let d = s.sign as i32;
            if s.top[1] <= top && s.bot[1] >= bot {
                base += d;
            } else {
                step(first(s.top[1]), d);
                step(first(s.bot[1]), -d);
            }
        }
    }
    base
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A tiny seeded generator, so the test draws the same cases every run.
    struct Lcg(u64);
    impl Lcg {
        fn next(&mut self) -> f32 {
            self.0 = self
                .0
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            (self.0 >> 40) as f32 / (1u64 << 24) as f32
        }
    }

    /// Draws 20,000 random pixels' pieces (`n` of them, each from `piece`),
    /// keeps those that touch pixel `(c, r)`, and checks that `decide`'s
    /// answer, wherever it gives one, is the boundary walk's of
    /// `nested_chords`, and that it decides enough cases of both kinds.
    fn agrees_with_nested_chords(
        seed: u64,
        mut piece: impl FnMut(&mut Lcg, usize, usize) -> ([f32; 2], [f32; 2]),
        decide: impl Fn(&[&RowSeg], usize, usize) -> Option<bool>,
    ) {
        let mut g = Lcg(seed);
        let (c, r) = (5usize, 7usize);
        let (mut decided, mut complex, mut simple) = (0, 0, 0);
        for _ in 0..20_000 {
            let n = 2 + (g.next() * 5.0) as usize;
            let mut ps = Vec::new();
            for _ in 0..n {
                let (p0, p1) = piece(&mut g, c, r);
                ps.push(if g.next() < 0.5 {
                    Piece { p0, p1 }
                } else {
                    Piece { p0: p1, p1: p0 }
                });
            }
            let ps: Vec<&Piece> = ps
                .iter()
                .filter(|p| piece_touches(p, r).is_some_and(|(a, b)| a <= c && c <= b))
                .collect();
            if ps.len() < 2 {
                continue;
            }
            let Some(segs) = ps.iter().map(|p| row_seg(p, r)).collect::<Option<Vec<_>>>() else {
                continue;
            };
            let segs: Vec<&RowSeg> = segs.iter().collect();
            let Some(is_cx) = decide(&segs, c, r) else {
                continue;
            };
            decided += 1;
            if is_cx {
                complex += 1;
            } else {
                simple += 1;
            }
            assert_eq!(
                nested_chords(&ps, c, r),
                Some(!is_cx),
                "pieces {ps:?} at ({c}, {r})"
            );
        }
        assert!(
            decided > 2_000 && complex > 500 && simple > 500,
            "{decided} {complex} {simple}"
        );
    }

    /// On pieces that span the row, the one-sort decision of
    /// `spanning_segs` is the boundary walk's of `nested_chords` wherever
    /// it decides, and it decides cases of both kinds.
    #[test]
    fn spanning_segs_agrees_with_nested_chords() {
        agrees_with_nested_chords(
            0x5eed_0013,
            |g, c, r| {
                // Ends above and below the row (or on its edges), abscissas
                // around the pixel.
                let y0 = r as f32 - (g.next() * 2.0).floor() * g.next();
                let y1 = (r + 1) as f32 + (g.next() * 2.0).floor() * g.next();
                let x0 = c as f32 - 1.0 + 3.0 * g.next();
                let x1 = c as f32 - 1.0 + 3.0 * g.next();
                ([x0, y0], [x1, y1])
            },
            |segs, _, r| spanning_segs(segs, r),
        );
    }

    /// The same for pieces across the pixel's column and `across_segs`.
    #[test]
    fn across_segs_agrees_with_nested_chords() {
        agrees_with_nested_chords(
            0x5eed_0017,
            |g, c, r| {
                // Ends left and right of the column, heights around the
                // row, some ends inside it (short pieces).
                let x0 = c as f32 - 0.01 - 3.0 * g.next();
                let x1 = (c + 1) as f32 + 0.01 + 3.0 * g.next();
                let y0 = r as f32 - 0.5 + 2.0 * g.next();
                let y1 = r as f32 - 0.5 + 2.0 * g.next();
                ([x0, y0], [x1, y1])
            },
            |segs, c, _| across_segs(segs, c),
        );
    }
}
