//! Fine stage: exact area coverage of one path in one 16 × 16 tile.
//!
//! Signed-area accumulation, as in scanline font rasterizers: the winding
//! number integrated over a pixel `[c, c+1] × [r, r+1]` is
//!
//! `A(c, r) = W_L(r) + Σ_pieces s ∫_row clamp(c + 1 − x(y), 0, 1) dy`
//!
//! where a piece of direction `s` (+1 down) at abscissa `x(y)` winds every
//! point to its right, and `W_L(r)` (backdrop plus left-edge terms, see the
//! derivation in [`crate::bin`]) is the winding entering the tile's left
//! edge, integrated over the pixel row.
//!
//! Per pixel row, a piece's sub-segment runs linearly from `x_a` to `x_b`
//! while `y` sweeps a height `dy`, so `x` is uniform on `[lo, hi]` with
//! respect to `y` and the integral is `dy · (H(c+1) − H(c))` with
//! `H(t) = E[max(t − x, 0)]`:
//!
//! * `H(t) = 0` for `t ≤ lo`,
//! * `H(t) = (t − lo)² / (2 (hi − lo))` for `lo < t < hi`,
//! * `H(t) = t − (lo + hi) / 2` for `t ≥ hi`.
//!
//! (`clamp(t − x, 0, 1) = max(t − x, 0) − max(t − 1 − x, 0)`.) These exact
//! trapezoid areas are stored as differences along the row, and a prefix sum
//! along the row yields `A`. Coverage then folds `A` by the fill rule
//! ([`fold`]). No supersampling.
//!
//! # Fixed point
//!
//! Every area term is rounded to an integer number of 2⁻²⁰ px units
//! ([`quantize`]) before it is summed, and the sums are wrapping `i32`
//! additions, which are associative and commutative. So the result does not
//! depend on the order in which a tile's pieces are visited: the GPU twin
//! (`shaders/fine.wgsl`) gets its pieces in the order threads won an atomic,
//! and still produces the same bytes on every run. The backdrop (an integer
//! winding) is kept apart and added at the end ([`area_of`]), so only the
//! area that a tile's own pieces add must stay below 2048 px-windings; the
//! rounding costs at most 2⁻²¹ per term. Each cell of a piece row stores
//! the difference of two rounded areas, so the row prefix sum telescopes to
//! exactly the rounded area of that cell, the value the GPU computes per
//! pixel ([`piece_pixel_area`]).

pub use crate::fixed::AREA_ONE;
use crate::fixed::{floor_i32, quantize};
use crate::overlap::{
    edge_ends, flat_touches, overlap_coverage, touch_range, Frame, RowCache, MAX_TOUCH,
};
use crate::piece::{piece_frame, ramp_mean, x_at};
use crate::tile::{row_span, Piece, RowSpans, TILE, TILE_PIXELS};
use std::cell::RefCell;
use strokex_encode::FillRule;

const T: usize = TILE as usize;

/// Coverage from accumulated signed area `a` (winding integrated over the
/// pixel):
///
/// * nonzero: `min(|a|, 1)`;
/// * even-odd: the triangle wave `1 − |1 − (|a| mod 2)|`, which is `a` for
///   `|a| ≤ 1`, 1 at odd winding, 0 at even winding, and linear between:
///   a pixel half covered by winding 1 and half by winding 2 gets 0.5.
///
/// Both are exact when a pixel's winding takes only the values 0 and ±1
/// (the usual case); where a pixel holds several winding values the
/// accumulated area is folded as a whole, the standard approximation of
/// accumulation rasterizers.
pub fn fold(a: f32, rule: FillRule) -> f32 {
    match rule {
        FillRule::NonZero => a.abs().min(1.0),
        FillRule::EvenOdd => {
            let t = a.abs() % 2.0;
            1.0 - (1.0 - t).abs()
        }
    }
}

/// Left-edge term of a piece end at height `y` on the tile's left edge,
/// for pixel row `r`: `s ×` the fraction of the row below `y`.
#[inline]
pub fn edge_term(s: f32, y: f32, r: usize) -> i32 {
    quantize(s * ((r + 1) as f32 - y).clamp(0.0, 1.0))
}

/// One row of one piece, as [`piece_row`] finds it.
#[derive(Clone, Copy)]
struct PieceRow {
    /// Signed height (+ for a piece going down).
    dy: f32,
    lo: f32,
    hi: f32,
    /// `1 / (2 (hi − lo))`.
    inv2w: f32,
    /// First and last cell whose area the row changes.
    c0: usize,
    c1: usize,
}

/// The part of a piece in pixel row `r`, if any. Shared by the CPU
/// accumulation and its WGSL twin's per-pixel form (`piece_pixel_area` in
/// `fine.wgsl`), which evaluate the same expressions.
#[inline]
fn piece_row(frame: &(f32, [f32; 2], [f32; 2], f32), r: usize) -> Option<PieceRow> {
    let &(sign, top, bot, slope) = frame;
    let x_at = |y: f32| x_at(top, bot, slope, y);
    let ya = top[1].max(r as f32);
    let yb = bot[1].min((r + 1) as f32);
    if yb <= ya {
        return None;
    }
    let (xa, xb) = (x_at(ya), x_at(yb));
    let dy = sign * (yb - ya);
    let (lo, hi) = (xa.min(xb), xa.max(xb));
    let c0 = floor_i32(lo).max(0) as usize;
    let c1 = ((floor_i32(hi) + 1).max(0) as usize).min(T - 1);
    Some(PieceRow {
        dy,
        lo,
        hi,
        inv2w: 1.0 / (2.0 * (hi - lo)),
        c0,
        c1,
    })
}

/// The area a piece row adds to cell `c` (for `c0 ≤ c ≤ c1`; cells right of
/// `c1` get the value at `c1`, cells left of `c0` nothing), in fixed point.
#[inline]
fn cell_area(w: &PieceRow, c: usize) -> i32 {
    quantize(
        w.dy * (ramp_mean((c + 1) as f32, w.lo, w.hi, w.inv2w)
            - ramp_mean(c as f32, w.lo, w.hi, w.inv2w)),
    )
}

/// Pixel rows a piece can touch: `⌊top⌋ ..= ⌈bottom⌉ − 1`, within the tile.
#[inline]
fn piece_rows(p: &Piece) -> (usize, usize) {
    let (top, bot) = (p.p0[1].min(p.p1[1]), p.p0[1].max(p.p1[1]));
    let r0 = (floor_i32(top).max(0) as usize).min(T - 1);
    let r1 = ((-floor_i32(-bot)).max(1) as usize - 1).min(T - 1);
    (r0, r1)
}

/// Area differences of one piece into `acc` (row-major, 16 × 16): cell `c0`
/// gets its area, each later cell up to `c1` the change from its left
/// neighbour, so the row prefix sum gives every cell its area (telescoping,
/// exact in integers). `touched[r]` widens to the cells written in row `r`.
fn accumulate(p: &Piece, frame: &Frame, s: &mut TileSums) {
    let (r0, r1) = piece_rows(p);
    for r in r0..=r1 {
        let Some(w) = piece_row(frame, r) else {
            continue;
        };
        let (c0, c1) = (w.c0, w.c1);
        if c0 > c1 {
            continue;
        }
        let t = &mut s.touched[r];
        *t = (t.0.min(c0 as u8), t.1.max(c1 as u8 + 1));
        if let Some((first, last)) = touch_range(w.lo, w.hi, w.dy.abs() == 1.0) {
            s.touch(r, first, last);
        }
        let row = &mut s.acc[r * T..(r + 1) * T];
        let mut prev = 0i32;
        // `ramp_mean(c + 1)` of one cell is `ramp_mean(c)` of the next: the
        // same value `cell_area` would compute again.
        let mut left = ramp_mean(c0 as f32, w.lo, w.hi, w.inv2w);
        for (c, cell) in row.iter_mut().enumerate().take(c1 + 1).skip(c0) {
            let right = ramp_mean((c + 1) as f32, w.lo, w.hi, w.inv2w);
            let f = quantize(w.dy * (right - left));
            left = right;
            *cell = cell.wrapping_add(f.wrapping_sub(prev));
            prev = f;
        }
    }
}

/// The fixed-point area one piece adds to pixel `(c, r)`: what
/// [`accumulate`] adds to that pixel after the row prefix sum, computed for
/// the one pixel (the form `fine.wgsl` uses, one thread per pixel).
/// Test `per_pixel_form_matches_accumulation` checks the two agree.
pub fn piece_pixel_area(p: &Piece, c: usize, r: usize) -> i32 {
    let mut a = 0i32;
    if p.p0[0] == 0.0 {
        a = a.wrapping_add(edge_term(-1.0, p.p0[1], r));
    }
    if p.p1[0] == 0.0 {
        a = a.wrapping_add(edge_term(1.0, p.p1[1], r));
    }
    if p.p0[1] != p.p1[1] {
        let (r0, r1) = piece_rows(p);
        if r >= r0 && r <= r1 {
            if let Some(w) = piece_row(&piece_frame(p), r) {
                if c >= w.c0 && w.c0 <= w.c1 {
                    a = a.wrapping_add(cell_area(&w, c.min(w.c1)));
                }
            }
        }
    }
    a
}

/// Folds a tile pixel's integer backdrop and fixed-point area into the
/// signed area (winding integrated over the pixel).
#[inline]
pub fn area_of(backdrop: i32, fixed: i32) -> f32 {
    backdrop as f32 + fixed as f32 * (1.0 / AREA_ONE)
}

/// The integer sums of a tile before the row prefix: per-cell area
/// differences, the left-edge terms of each row, and per row the cells
/// `[lo, hi)` that pieces wrote. Cells left of `lo` all have the row start's
/// value and cells from `hi` on the row's last value (they add nothing), so
/// they are filled as runs with the same bits the cell-by-cell prefix sum
/// gives.
struct TileSums {
    acc: [i32; TILE_PIXELS],
    row_start: [i32; T],
    touched: [(u8, u8); T],
    /// Per row, the cells some piece touches ([`crate::overlap`]), one bit
    /// each, and whether a cell is touched twice or more (the rows the
    /// overlap fix looks at, where [`RowCache`] counts the pieces per cell).
    touch_bits: [u16; T],
    shared: [bool; T],
}

impl TileSums {
    /// A piece touches cells `first..=last` of row `r`.
    #[inline]
    fn touch(&mut self, r: usize, first: usize, last: usize) {
        let bits = (u16::MAX >> (T - 1 - last)) & (u16::MAX << first);
        self.shared[r] |= self.touch_bits[r] & bits != 0;
        self.touch_bits[r] |= bits;
    }
}

/// What the overlap fix ([`crate::overlap`]) reads of a tile, kept per
/// thread so that its vectors keep their capacity from tile to tile.
#[derive(Default)]
struct OverlapScratch {
    /// Each piece's frame.
    frames: Vec<Frame>,
    /// Per pixel row, the pieces that may have a part in it (horizontal
    /// ones only in the row strictly holding them).
    rows: [Vec<u32>; T],
    /// Whether `frames` and `rows` hold the current tile's.
    listed: bool,
    row: RowCache,
}

impl OverlapScratch {
    /// Starts a tile: its frames and row lists are made when a row first
    /// needs them.
    fn start(&mut self, pieces: &[Piece]) {
        self.listed = false;
        self.row.set_edge_ends(edge_ends(pieces));
    }

    /// The row cache of row `r`, made from the tile's row lists (listed at
    /// the first call of the tile).
    fn row_cache(&mut self, pieces: &[Piece], r: usize) -> &RowCache {
        if !self.listed {
            self.frames.clear();
            for row in &mut self.rows {
                row.clear();
            }
            for (ix, p) in pieces.iter().enumerate() {
                self.frames.push(piece_frame(p));
                list_rows(p, ix as u32, &mut self.rows);
            }
            self.listed = true;
        }
        self.row.fill(pieces, &self.frames, &self.rows[r], r);
        &self.row
    }
}

thread_local! {
    static SCRATCH: RefCell<OverlapScratch> = RefCell::default();
}

/// The rows piece `p` may have a part in, for [`OverlapScratch::rows`].
fn list_rows(p: &Piece, ix: u32, rows: &mut [Vec<u32>; T]) {
    if p.p0[1] == p.p1[1] {
        let y = p.p0[1];
        let r = floor_i32(y);
        if (0..T as i32).contains(&r) && y > r as f32 {
            rows[r as usize].push(ix);
        }
        return;
    }
    let (r0, r1) = piece_rows(p);
    for row in &mut rows[r0..=r1] {
        row.push(ix);
    }
}

fn tile_sums(pieces: &[Piece]) -> TileSums {
    let mut s = TileSums {
        acc: [0i32; TILE_PIXELS],
        row_start: [0i32; T],
        touched: [(T as u8, 0u8); T],
        touch_bits: [0u16; T],
        shared: [false; T],
    };
    // Left-edge terms: `edge_term(s, y, r)` is 0 for rows with `r + 1 ≤ y`,
    // the quantized fraction in row `⌊y⌋` (y is tile-local, in [0, 16]),
    // and exactly the quantized `±1` in every row after it (f32
    // subtraction is monotone, so `(r + 1) − y ≥ 1` there). Those full rows
    // are added as one step into `tail`, summed down once: the same
    // integers as adding `edge_term` row by row (test
    // `edge_steps_match_edge_terms`).
    let mut tail = [0i32; T + 1];
    for p in pieces {
        for (q, sign) in [(p.p0, -1.0f32), (p.p1, 1.0f32)] {
            if q[0] == 0.0 {
                let y = q[1];
                let r = (floor_i32(y).max(0) as usize).min(T);
                if r < T {
                    if (r + 1) as f32 - y >= 1.0 {
                        tail[r] = tail[r].wrapping_add(quantize(sign));
                    } else {
                        s.row_start[r] = s.row_start[r].wrapping_add(edge_term(sign, y, r));
                        tail[r + 1] = tail[r + 1].wrapping_add(quantize(sign));
                    }
                }
            }
        }
        if p.p0[1] == p.p1[1] {
            let r = (floor_i32(p.p0[1]).max(0) as usize).min(T - 1);
            if let Some((first, last)) = flat_touches(p, r) {
                s.touch(r, first, last);
                // The cells are visited one by one, so that an overlap
                // there is found.
                let t = &mut s.touched[r];
                *t = (t.0.min(first as u8), t.1.max(last as u8 + 1));
            }
        } else {
            accumulate(p, &piece_frame(p), &mut s);
        }
    }
    let mut run = 0i32;
    for (v, t) in s.row_start.iter_mut().zip(&tail) {
        run = run.wrapping_add(*t);
        *v = v.wrapping_add(run);
    }
    s
}

/// The coverage of pixel `c` of the scratch's row where two or more
/// pieces touch it and the accumulated value may be wrong
/// ([`crate::overlap`]); `None` where it stands.
fn overlap_fix(
    pieces: &[Piece],
    backdrop: i32,
    rule: FillRule,
    row: &RowCache,
    c: usize,
    r: usize,
) -> Option<f32> {
    let n = row.count(c);
    if !(2..=MAX_TOUCH).contains(&n) {
        // One piece: exact. More than `overlap_coverage` takes: the
        // accumulated value stands.
        return None;
    }
    if !row.is_complex(pieces, c) {
        return None;
    }
    overlap_coverage(row, backdrop, c, r, rule)
}

/// Coverage in `0..=1` of a tile, row-major 16 × 16, and the span of each
/// row outside which it is zero. A tile without pieces is filled with
/// `fold(backdrop)` without touching any line.
pub fn tile_coverage_spans(
    pieces: &[Piece],
    backdrop: i32,
    rule: FillRule,
    out: &mut [f32; TILE_PIXELS],
    spans: &mut RowSpans,
) {
    tile_coverage_with(pieces, backdrop, rule, out, spans, true);
}

/// [`tile_coverage_spans`], with the overlap fix ([`crate::overlap`]) or
/// without it (`exact_overlaps` false: the folded accumulated area alone,
/// a continuous function of the geometry, which tests comparing two soups
/// of one outline use).
pub fn tile_coverage_with(
    pieces: &[Piece],
    backdrop: i32,
    rule: FillRule,
    out: &mut [f32; TILE_PIXELS],
    spans: &mut RowSpans,
    exact_overlaps: bool,
) {
    if pieces.is_empty() {
        let k = fold(backdrop as f32, rule);
        out.fill(k);
        *spans = [if k > 0.0 { (0, T as u8) } else { (0, 0) }; T];
        return;
    }
    if !exact_overlaps {
        let s = tile_sums(pieces);
        coverage_rows(pieces, backdrop, rule, &s, None, out, spans);
        return;
    }
    SCRATCH.with(|cell| {
        let mut scratch = cell.borrow_mut();
        let x = &mut *scratch;
        let s = tile_sums(pieces);
        x.start(pieces);
        coverage_rows(pieces, backdrop, rule, &s, Some(x), out, spans);
    });
}

/// The rows of [`tile_coverage_with`] from the tile's sums, with the
/// overlap fix where `scratch` is given.
fn coverage_rows(
    pieces: &[Piece],
    backdrop: i32,
    rule: FillRule,
    s: &TileSums,
    mut scratch: Option<&mut OverlapScratch>,
    out: &mut [f32; TILE_PIXELS],
    spans: &mut RowSpans,
) {
    for r in 0..T {
        let mut a = s.row_start[r];
        let (lo, hi) = (s.touched[r].0 as usize, s.touched[r].1 as usize);
        let row = &mut out[r * T..(r + 1) * T];
        let k_left = fold(area_of(backdrop, a), rule);
        if lo >= hi {
            row.fill(k_left);
            spans[r] = if k_left > 0.0 { (0, T as u8) } else { (0, 0) };
            continue;
        }
        // The row's pieces for the overlap fix, where two of them may
        // share a pixel.
        let cache = match scratch.as_deref_mut() {
            Some(x) if s.shared[r] => Some(x.row_cache(pieces, r)),
            _ => None,
        };
        row[..lo].fill(k_left);
        let (mut first, mut last) = (if k_left > 0.0 { 0 } else { T }, 0);
        for (c, (cell, d)) in row
            .iter_mut()
            .zip(&s.acc[r * T..(r + 1) * T])
            .enumerate()
            .take(hi)
            .skip(lo)
        {
            a = a.wrapping_add(*d);
            let mut k = fold(area_of(backdrop, a), rule);
            if let Some(rc) = cache {
                k = overlap_fix(pieces, backdrop, rule, rc, c, r).unwrap_or(k);
            }
            *cell = k;
            if k > 0.0 {
                first = first.min(c);
                last = c + 1;
            }
        }
        let k_right = fold(area_of(backdrop, a), rule);
        row[hi..].fill(k_right);
        if k_left > 0.0 {
            last = last.max(lo);
        }
        if k_right > 0.0 && hi < T {
            first = first.min(hi);
            last = T;
        }
        spans[r] = row_span(first, last);
    }
}

/// Coverage in `0..=1` of a tile, row-major 16 × 16. A tile without pieces
/// is filled with `fold(backdrop)` without touching any line.
pub fn tile_coverage(
    pieces: &[Piece],
    backdrop: i32,
    rule: FillRule,
    out: &mut [f32; TILE_PIXELS],
) {
    let mut spans = [(0, 0); T];
    tile_coverage_spans(pieces, backdrop, rule, out, &mut spans);
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Accumulated signed area (winding integrated over each pixel) of a tile,
    /// row-major 16 × 16, before folding: the row prefix of
    /// [`tile_coverage_spans`] without the fold, which the tests compare.
    fn tile_area(pieces: &[Piece], backdrop: i32, out: &mut [f32; TILE_PIXELS]) {
        let s = tile_sums(pieces);
        for r in 0..T {
            let mut a = s.row_start[r];
            let (lo, hi) = (s.touched[r].0 as usize, s.touched[r].1 as usize);
            let row = &mut out[r * T..(r + 1) * T];
            if lo >= hi {
                row.fill(area_of(backdrop, a));
                continue;
            }
            row[..lo].fill(area_of(backdrop, a));
            for (cell, d) in row[lo..hi].iter_mut().zip(&s.acc[r * T + lo..r * T + hi]) {
                a = a.wrapping_add(*d);
                *cell = area_of(backdrop, a);
            }
            row[hi..].fill(area_of(backdrop, a));
        }
    }

    #[test]
    fn fold_rules() {
        for (a, nz, eo) in [
            (0.0, 0.0, 0.0),
            (0.25, 0.25, 0.25),
            (-0.25, 0.25, 0.25),
            (1.0, 1.0, 1.0),
            (-1.0, 1.0, 1.0),
            (1.5, 1.0, 0.5),
            (2.0, 1.0, 0.0),
            (-2.0, 1.0, 0.0),
            (2.75, 1.0, 0.75),
            (3.0, 1.0, 1.0),
        ] {
            assert_eq!(fold(a, FillRule::NonZero), nz, "nonzero {a}");
            assert_eq!(fold(a, FillRule::EvenOdd), eo, "even-odd {a}");
        }
    }

    /// `H(c+1) − H(c)` is the mean of `clamp(c + 1 − x, 0, 1)` over
    /// `x ∈ [lo, hi]`: recomputed by numeric integration.
    #[test]
    fn ramp_mean_difference_is_the_pixel_overlap() {
        for (lo, hi) in [(0.2f32, 0.9f32), (0.3, 3.7), (2.0, 2.0), (1.5, 9.25)] {
            for c in 0..12 {
                let inv2w = 1.0 / (2.0 * (hi - lo));
                let got =
                    ramp_mean((c + 1) as f32, lo, hi, inv2w) - ramp_mean(c as f32, lo, hi, inv2w);
                let n = 20000;
                let mut s = 0.0f64;
                for i in 0..n {
                    let x = f64::from(lo)
                        + (f64::from(hi) - f64::from(lo)) * (i as f64 + 0.5) / n as f64;
                    s += (f64::from(c + 1) - x).clamp(0.0, 1.0);
                }
                let want = s / n as f64;
                assert!(
                    (f64::from(got) - want).abs() < 1e-4,
                    "lo {lo} hi {hi} c {c}: {got} vs {want}"
                );
            }
        }
    }

    fn random_pieces(seed: u64, n: usize) -> Vec<Piece> {
        let mut x = seed;
        let mut next = || {
            x = x
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let v = ((x >> 40) as f32) / (1u64 << 24) as f32;
            // A third of the coordinates on tile edges, as the binner makes.
            match (x >> 20) % 6 {
                0 => 0.0,
                1 => 16.0,
                _ => v * 16.0,
            }
        };
        (0..n)
            .map(|_| Piece {
                p0: [next(), next()],
                p1: [next(), next()],
            })
            .collect()
    }

    /// The GPU's per-pixel form (`piece_pixel_area`, summed over pieces)
    /// gives exactly the integers of the CPU's difference-and-prefix form,
    /// and the CPU's result does not depend on the piece order.
    #[test]
    fn per_pixel_form_matches_accumulation() {
        for seed in 0..200u64 {
            let pieces = random_pieces(seed, 1 + (seed as usize % 23));
            let backdrop = (seed % 5) as i32 - 2;
            let mut cpu = [0.0f32; TILE_PIXELS];
            tile_area(&pieces, backdrop, &mut cpu);
            for r in 0..T {
                for c in 0..T {
                    let mut a = 0i32;
                    for p in pieces.iter().rev() {
                        a = a.wrapping_add(piece_pixel_area(p, c, r));
                    }
                    let got = area_of(backdrop, a);
                    assert_eq!(
                        got.to_bits(),
                        cpu[r * T + c].to_bits(),
                        "seed {seed} pixel ({c},{r})"
                    );
                }
            }
            let mut shuffled = pieces.clone();
            shuffled.rotate_left(pieces.len() / 2);
            shuffled.reverse();
            let mut again = [0.0f32; TILE_PIXELS];
            tile_area(&shuffled, backdrop, &mut again);
            assert_eq!(
                cpu.map(f32::to_bits),
                again.map(f32::to_bits),
                "seed {seed}: order changed the area"
            );
        }
    }

    /// Fixed point against plain f64 accumulation: a closed square's area
    /// is exact to the rounding bound (2⁻²¹ per term).
    #[test]
    fn fixed_point_area_is_close_to_exact() {
        // Square (2.3, 1.7)–(9.6, 12.2) as four pieces, clockwise (y down).
        let (x0, y0, x1, y1) = (2.3f32, 1.7f32, 9.6f32, 12.2f32);
        let pieces = [
            Piece {
                p0: [x0, y0],
                p1: [x1, y0],
            },
            Piece {
                p0: [x1, y0],
                p1: [x1, y1],
            },
            Piece {
                p0: [x1, y1],
                p1: [x0, y1],
            },
            Piece {
                p0: [x0, y1],
                p1: [x0, y0],
            },
        ];
        let mut out = [0.0f32; TILE_PIXELS];
        tile_area(&pieces, 0, &mut out);
        let total: f64 = out.iter().map(|&v| f64::from(v)).sum();
        let want = f64::from(x1 - x0) * f64::from(y1 - y0);
        assert!((total.abs() - want).abs() < 1e-4, "{total} vs {want}");
    }

    /// The step form of the left-edge terms in `tile_sums` gives exactly
    /// the row-by-row `edge_term` integers.
    #[test]
    fn edge_steps_match_edge_terms() {
        let ys = [
            0.0f32, 0.1, 0.5, 0.9999999, 1.0, 3.0000002, 7.25, 15.5, 15.999999, 16.0,
        ];
        for &y in &ys {
            for sign in [-1.0f32, 1.0] {
                let p = if sign > 0.0 {
                    Piece {
                        p0: [5.0, 3.0],
                        p1: [0.0, y],
                    }
                } else {
                    Piece {
                        p0: [0.0, y],
                        p1: [5.0, 3.0],
                    }
                };
                let got = tile_sums(&[p]).row_start;
                for (r, &g) in got.iter().enumerate() {
                    assert_eq!(g, edge_term(sign, y, r), "y {y} sign {sign} row {r}");
                }
            }
        }
    }

    #[test]
    fn quantize_is_the_floor_of_the_f32_sum() {
        let mut x = 0x1234_5678u32;
        for _ in 0..100_000 {
            x ^= x << 13;
            x ^= x >> 17;
            x ^= x << 5;
            let v = (x as f32 / u32::MAX as f32) * 4.0 - 2.0;
            let want = (v * AREA_ONE + 0.5).floor() as i32;
            assert_eq!(quantize(v), want, "{v}");
        }
        for v in [
            -2.0f32,
            -1.0,
            -0.5 / AREA_ONE,
            -0.0,
            0.0,
            0.5 / AREA_ONE,
            1.0,
            2.0,
        ] {
            assert_eq!(quantize(v), (v * AREA_ONE + 0.5).floor() as i32, "{v}");
        }
    }

    #[test]
    fn floor_matches_libm() {
        for v in [
            -3.5f32,
            -3.0,
            -2.5,
            -0.5,
            -0.25,
            -0.0,
            0.0,
            0.25,
            0.5,
            1.0,
            1.5,
            2.5,
            15.999,
            16.0,
            1e9,
            -1e9,
            2147483520.0,
            -2147483648.0,
        ] {
            assert_eq!(floor_i32(v), v.floor() as i32, "{v}");
        }
        let mut x = 0x9e37_79b9u32;
        for _ in 0..100_000 {
            x ^= x << 13;
            x ^= x >> 17;
            x ^= x << 5;
            let v = f32::from_bits(x & 0x4fff_ffff) * if x & 1 == 0 { 1.0 } else { -1.0 };
            if v.abs() < 2.0e9 {
                assert_eq!(floor_i32(v), v.floor() as i32, "{v}");
            }
        }
    }

    #[test]
    fn solid_tile_needs_no_pieces() {
        let mut out = [0.0; TILE_PIXELS];
        tile_coverage(&[], -1, FillRule::NonZero, &mut out);
        assert!(out.iter().all(|&v| v == 1.0));
        tile_coverage(&[], 2, FillRule::EvenOdd, &mut out);
        assert!(out.iter().all(|&v| v == 0.0));
    }
}
