//! Aliased coverage: a pixel is wholly covered or not at all, as resvg
//! draws a path whose `shape-rendering` is `crispEdges` or `optimizeSpeed`
//! (and the glyphs of `text-rendering="optimizeSpeed"`): tiny-skia's scan
//! converter with anti-aliasing off (`Paint::anti_alias = false`). A stroke
//! is its outline filled so, nonzero, as tiny-skia strokes to a path and
//! then fills it (with anti-aliasing off it never takes the hairline path).
//!
//! # The rule, from tiny-skia 0.12 (`scan/path.rs` `walk_edges`, `edge.rs` `LineEdge::new`)
//!
//! Each pixel row `r` is filled between the crossings of its centre line
//! `y = r + ½` with the edges: an edge from `y0` to `y1` (`y0 < y1`) takes
//! part in row `r` when `round(y0) ≤ r < round(y1)`, i.e.
//! `y0 < r + ½ ≤ y1`, and its crossing `x` starts or ends a span at
//! `round(x)`, so it counts for pixel `c` when `round(x) ≤ c`, i.e.
//! `x < c + ½`. Spans open and close where the running winding turns
//! inside or outside by the fill rule. So pixel `(c, r)` is covered exactly
//! when the winding number at its centre, approached from above and from
//! the left (`(c + ½ − ε, r + ½ − ε)`), is nonzero (nonzero rule) or odd
//! (even-odd): a point sample, no area.
//!
//! # From a tile's pieces
//!
//! The winding at a point of a tile is what [`crate::fine`] integrates over
//! a pixel (the integrand of its `A(c, r)`), with [`crate::bin`]'s
//! left-edge rule: at `(cx, cy) = (c + ½, r + ½)`,
//!
//! `w = backdrop + Σ_{piece ends q on x = 0, q.y < cy} ∂(q) + Σ_{pieces with top.y < cy ≤ bot.y crossing y = cy left of cx} s`
//!
//! with `∂ = −1` at a piece's start and `+1` at its end, and `s = +1` for a
//! piece going down. A piece from `top` to `bot` crosses left of `cx` when
//! `(cy − top.y)(bot.x − top.x) < (cx − top.x)(bot.y − top.y)` (its
//! abscissa at `cy` is below `cx`, multiplied out by `bot.y − top.y > 0`):
//! two products and a compare, no division and no sum of products, so the
//! GPU (`shaders/shared/aliased.wgsl`) rounds each step as the CPU does and
//! the windings are the same integers on both. This module computes them
//! row by row (each piece row once, a prefix sum along the row); the WGSL
//! twin per pixel ([`piece_centre_winding`], summed over the tile's
//! pieces); test `per_pixel_form_matches_rows` checks they agree.
//!
//! tiny-skia snaps coordinates to 1/64 px and steps `x` in 16.16 fixed
//! point; here they stay f32, so a pixel whose centre lies within about
//! 1/64 px of an edge can come out the other way.

use crate::bin::PathTiles;
use crate::fixed::floor_i32;
use crate::tile::{row_span, Piece, RowSpans, TILE, TILE_PIXELS};
use strokex_encode::FillRule;

const T: usize = TILE as usize;

/// Whether winding `w` is inside by `rule`.
#[inline]
pub fn winding_inside(w: i32, rule: FillRule) -> bool {
    match rule {
        FillRule::NonZero => w != 0,
        FillRule::EvenOdd => w & 1 != 0,
    }
}

/// A piece's direction (`+1` going down) and its top and bottom ends.
#[inline]
pub(crate) fn frame(p: &Piece) -> (i32, [f32; 2], [f32; 2]) {
    if p.p1[1] > p.p0[1] {
        (1, p.p0, p.p1)
    } else {
        (-1, p.p1, p.p0)
    }
}

/// Whether the piece from `top` to `bot` (`top.y < cy ≤ bot.y`) crosses
/// the line `y = cy` left of `cx` (module docs).
#[inline]
pub fn crosses_left(top: [f32; 2], bot: [f32; 2], cx: f32, cy: f32) -> bool {
    (cy - top[1]) * (bot[0] - top[0]) < (cx - top[0]) * (bot[1] - top[1])
}

/// The winding piece `p` adds at the centre of pixel `(c, r)` of its tile:
/// its left-edge terms and its crossing (module docs). The per-pixel form
/// `fine.wgsl` sums.
pub fn piece_centre_winding(p: &Piece, c: usize, r: usize) -> i32 {
    let (cx, cy) = (c as f32 + 0.5, r as f32 + 0.5);
    let mut w = 0;
    if p.p0[0] == 0.0 && p.p0[1] < cy {
        w -= 1;
    }
    if p.p1[0] == 0.0 && p.p1[1] < cy {
        w += 1;
    }
    let (s, top, bot) = frame(p);
    if top[1] < cy && cy <= bot[1] && crosses_left(top, bot, cx, cy) {
        w += s;
    }
    w
}

/// The first column `c` in `0..n` whose centre the piece (active at `cy`)
/// crosses left of, or `n` if none: the crossing test is monotone in `c`,
/// so a guess from the abscissa is corrected by the test itself, and the
/// result is exactly the per-pixel form's. (`n` is 16 here, 64 for the
/// sub-sample columns of [`crate::sampled`].)
pub(crate) fn first_column(top: [f32; 2], bot: [f32; 2], cy: f32, n: usize) -> usize {
    let x = top[0] + (cy - top[1]) * (bot[0] - top[0]) / (bot[1] - top[1]);
    let mut c = if x.is_finite() {
        floor_i32(x + 0.5).clamp(0, n as i32) as usize
    } else {
        0
    };
    while c > 0 && crosses_left(top, bot, (c - 1) as f32 + 0.5, cy) {
        c -= 1;
    }
    while c < n && !crosses_left(top, bot, c as f32 + 0.5, cy) {
        c += 1;
    }
    c
}

/// The row form of the windings at the centres of an `n × n` grid over a
/// tile: per grid row, the winding entering at the tile's left edge
/// (`row_start`, `n` entries, holding the backdrop on entry) and its change
/// at each column (`steps`, row-major `n × (n + 1)`, zero on entry), for the
/// tile's pieces scaled by `scale` (1 here, the 4 of [`crate::sampled`]'s
/// sub-pixels: a power of two, so the scaled pieces are exact). The winding
/// at column `c` of row `r` is `row_start[r] + Σ_{k ≤ c} steps[r][k]`.
pub(crate) fn winding_rows(
    pieces: &[Piece],
    scale: f32,
    n: usize,
    row_start: &mut [i32],
    steps: &mut [i32],
) {
    for p in pieces {
        let p = Piece {
            p0: [p.p0[0] * scale, p.p0[1] * scale],
            p1: [p.p1[0] * scale, p.p1[1] * scale],
        };
        for (q, d) in [(p.p0, -1), (p.p1, 1)] {
            if q[0] == 0.0 {
                for (r, w) in row_start.iter_mut().enumerate() {
                    if q[1] < r as f32 + 0.5 {
                        *w += d;
                    }
                }
            }
        }
        let (s, top, bot) = frame(&p);
        if top[1] == bot[1] {
            continue;
        }
        // Rows whose centre can lie in (top.y, bot.y]: ⌊top⌋ ..= ⌈bot⌉ − 1.
        let r0 = floor_i32(top[1]).clamp(0, n as i32 - 1) as usize;
        let r1 = (-floor_i32(-bot[1]) - 1).clamp(0, n as i32 - 1) as usize;
        for r in r0..=r1 {
            let cy = r as f32 + 0.5;
            if top[1] < cy && cy <= bot[1] {
                steps[r * (n + 1) + first_column(top, bot, cy, n)] += s;
            }
        }
    }
}

/// Aliased coverage (0 or 1) of a tile, row-major 16 × 16, and the span of
/// each row outside which it is zero. A tile without pieces is its
/// backdrop's, whole.
pub fn tile_coverage_aliased(
    pieces: &[Piece],
    backdrop: i32,
    rule: FillRule,
    out: &mut [f32; TILE_PIXELS],
    spans: &mut RowSpans,
) {
    let mut row_start = [backdrop; T];
    let mut steps = [0i32; T * (T + 1)];
    winding_rows(pieces, 1.0, T, &mut row_start, &mut steps);
    for r in 0..T {
        let mut w = row_start[r];
        let (mut first, mut last) = (T, 0);
        for c in 0..T {
            w += steps[r * (T + 1) + c];
            let k = winding_inside(w, rule);
            out[r * T + c] = if k { 1.0 } else { 0.0 };
            if k {
                first = first.min(c);
                last = c + 1;
            }
        }
        spans[r] = row_span(first, last);
    }
}

/// A winding-based coverage of a tile from its pieces, backdrop and rule
/// ([`tile_coverage_aliased`], [`crate::sampled::tile_coverage_sampled`]).
pub(crate) type TileCoverage = fn(&[Piece], i32, FillRule, &mut [f32; TILE_PIXELS], &mut RowSpans);

/// `coverage` of tile `(tx, ty)` of a binned path into `out`, and its row
/// spans; false (leaving both untouched) when the path covers nothing there:
/// no tile, or no pieces and a backdrop outside by the rule.
pub(crate) fn tile_of_spans_by(
    coverage: TileCoverage,
    tiles: &PathTiles,
    tx: u32,
    ty: u32,
    rule: FillRule,
    out: &mut [f32; TILE_PIXELS],
    spans: &mut RowSpans,
) -> bool {
    let Some(t) = tiles.tile(tx, ty) else {
        return false;
    };
    if t.count == 0 {
        if !winding_inside(t.backdrop, rule) {
            return false;
        }
        // Covered whole: every sample inside (1.0 is also the sampled
        // value 255 · INV_255, rounded), without walking the grid.
        out.fill(1.0);
        spans.fill((0, TILE as u8));
        return true;
    }
    coverage(tiles.tile_pieces(t), t.backdrop, rule, out, spans);
    true
}

/// Aliased coverage of tile `(tx, ty)` of a binned path into `out`, and its
/// row spans; false (leaving both untouched) when the path covers nothing
/// there (the aliased [`crate::coverage::tile_of_spans`]).
pub fn tile_of_spans(
    tiles: &PathTiles,
    tx: u32,
    ty: u32,
    rule: FillRule,
    out: &mut [f32; TILE_PIXELS],
    spans: &mut RowSpans,
) -> bool {
    tile_of_spans_by(tile_coverage_aliased, tiles, tx, ty, rule, out, spans)
}

/// Random tile-local pieces for the tests of the winding-based coverages:
/// many coordinates on tile edges, on the centres and on the lines of a
/// grid of `g × g` cells per pixel, the rest anywhere.
#[cfg(test)]
pub(crate) fn random_pieces(seed: u64, n: usize, g: u64) -> Vec<Piece> {
    let mut x = seed.wrapping_mul(0x9e37_79b9_7f4a_7c15) | 1;
    let cell = 1.0 / g as f32;
    let mut next = || {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        let v = ((x >> 40) as f32) / (1u64 << 24) as f32;
        match (x >> 20) % 8 {
            0 => 0.0,
            1 => 16.0,
            2 => ((x >> 8) % (16 * g)) as f32 * cell + 0.5 * cell,
            3 => ((x >> 8) % (16 * g + 1)) as f32 * cell,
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

#[cfg(test)]
mod tests {
    use super::*;

    /// The GPU's per-pixel sum gives the row form's coverage exactly, for
    /// pieces on tile edges, pixel centres and grid lines.
    #[test]
    fn per_pixel_form_matches_rows() {
        for seed in 0..300u64 {
            let pieces = random_pieces(seed, 1 + (seed as usize % 19), 1);
            let backdrop = (seed % 5) as i32 - 2;
            for rule in [FillRule::NonZero, FillRule::EvenOdd] {
                let mut out = [0.0f32; TILE_PIXELS];
                let mut spans = [(0, 0); T];
                tile_coverage_aliased(&pieces, backdrop, rule, &mut out, &mut spans);
                for r in 0..T {
                    for c in 0..T {
                        let w: i32 = backdrop
                            + pieces
                                .iter()
                                .map(|p| piece_centre_winding(p, c, r))
                                .sum::<i32>();
                        let want = if winding_inside(w, rule) { 1.0 } else { 0.0 };
                        assert_eq!(out[r * T + c], want, "seed {seed} {rule:?} ({c},{r})");
                        let (a, b) = spans[r];
                        if want > 0.0 {
                            assert!(a as usize <= c && c < b as usize, "seed {seed} span");
                        }
                    }
                }
            }
        }
    }

    /// The crossing rule is tiny-skia's at exact ties: an edge through a
    /// pixel centre counts for the pixel only when it lies left of it, and
    /// a row whose centre is an edge's bottom end takes part, its top end
    /// not. A square from (2.5, 3.5) to (6.5, 7.5) covers columns 3..=6,
    /// rows 4..=7.
    #[test]
    fn half_open_at_centres() {
        let sq = [
            [2.5f32, 3.5],
            [6.5, 3.5],
            [6.5, 7.5],
            [2.5, 7.5],
            [2.5, 3.5],
        ];
        let pieces: Vec<Piece> = sq
            .windows(2)
            .map(|w| Piece { p0: w[0], p1: w[1] })
            .collect();
        let mut out = [0.0f32; TILE_PIXELS];
        let mut spans = [(0, 0); T];
        tile_coverage_aliased(&pieces, 0, FillRule::NonZero, &mut out, &mut spans);
        for r in 0..T {
            for c in 0..T {
                let want = (3..=6).contains(&c) && (4..=7).contains(&r);
                assert_eq!(out[r * T + c] == 1.0, want, "({c},{r})");
            }
        }
        assert_eq!(spans[4], (3, 7));
        assert_eq!(spans[3], (0, 0));
    }
}
