//! Anti-aliased coverage as resvg draws it: tiny-skia's supersampling scan
//! converter, 4 × 4 samples per pixel ([`strokex_encode::Coverage::Sampled`],
//! `--anti-alias resvg`). For output that matches golden images made with
//! resvg; the exact area of [`crate::fine`] stays the default, because it
//! is nearer the true coverage (an edge through a row of sample centres
//! comes out a quarter pixel off).
//!
//! # The rule, from tiny-skia 0.12 (`scan/path_aa.rs`, `edge.rs`, `alpha_runs.rs`)
//!
//! tiny-skia fills an anti-aliased path by scan-converting it at 4× the
//! resolution (`SUPERSAMPLE_SHIFT = 2`) with its aliased walker, then sums
//! each pixel's sub-scanline spans. The walker's rule at exact ties is the
//! one [`crate::aliased`] derives for pixel centres, here at the
//! sub-pixel centres `(c + (i + ½)/4, r + (j + ½)/4)`, `i, j ∈ 0..4`: the
//! sample is inside when the winding there, approached from above and the
//! left, is inside by the fill rule. (`LineEdge::new` takes
//! `round(y)` of each end in sub-scanlines, so sub-scanline `s` takes part
//! when `y0 < s + ½ ≤ y1`; `walk_edges` starts and ends spans at the
//! rounded abscissa, so sub-column `k` is in when `x_left < k + ½ ≤ x_right`.)
//!
//! `SuperBlitter::blit_h` turns one sub-scanline's span into alpha: a
//! pixel the span covers whole (all 4 sub-columns) gets `max_value`, 64,
//! or 63 on the last sub-scanline of the pixel (`64 − ((y & 3) + 1) >> 2`),
//! and a pixel it covers in part gets 16 per sub-column
//! (`coverage_to_partial_alpha`: `n << (8 − 2·2)`). The four sub-scanlines'
//! alphas add up (`AlphaRuns::add`): a covered pixel is
//! `64 + 64 + 64 + 63 = 255`, one covered by 3 sub-columns in every
//! sub-scanline `4 · 48 = 192`. So a pixel's coverage is
//!
//! `Σ_j (n_j = 4 ? (j = 3 ? 63 : 64) : 16 · n_j) / 255`
//!
//! with `n_j` the inside samples of sub-scanline `j` ([`pixel_value`]).
//! (Two spans of one sub-scanline that meet inside a pixel give
//! `16 · 4 = 64` where one span gives 63 or 64: tiny-skia's value differs
//! there by at most 1.)
//!
//! # From a tile's pieces
//!
//! The sample windings are [`crate::aliased`]'s, on the tile's pieces
//! scaled by 4 (exact in binary floating point) over a 64 × 64 grid of
//! sub-pixels: the same products and compares, so the GPU
//! (`sampled_coverage` in `shaders/fine.wgsl`, per pixel, 16 windings
//! summed over the tile's pieces) and this row form (each piece's
//! sub-rows once, a prefix sum along each) give the same integers, and
//! the value `v · (1/255)` is one correctly rounded product on both.
//!
//! What differs from tiny-skia: it snaps coordinates to 1/256 px
//! (`(x · 256) as i32`) and steps `x` in 16.16 fixed point, strokex keeps
//! f32, so a sample within about 1/256 px of an edge can come out the other
//! way; it draws strokes thinner than a pixel as hairlines, and flattens
//! curves its own way.

use crate::aliased::{tile_of_spans_by, winding_inside, winding_rows};
use crate::bin::PathTiles;
use crate::tile::{row_span, Piece, RowSpans, TILE, TILE_PIXELS};
use strokex_encode::FillRule;

const T: usize = TILE as usize;
/// Samples per pixel along each axis (tiny-skia's `SUPERSAMPLE_SHIFT = 2`).
pub const SAMPLES: usize = 4;
/// Sub-pixel rows and columns of a tile.
const N: usize = T * SAMPLES;

/// `1/255` rounded to f32 (`0x3B808081`; `SAMPLED_INV_255` in
/// `fine.wgsl`): coverage is the integer value times this, one correctly
/// rounded product on CPU and GPU alike.
pub const INV_255: f32 = f32::from_bits(0x3B80_8081);

/// tiny-skia's alpha (0..=255) of a pixel whose sub-scanline `j` has
/// `counts[j]` inside samples (module docs).
pub fn pixel_value(counts: [u32; SAMPLES]) -> u32 {
    let mut v = 0;
    for (j, &n) in counts.iter().enumerate() {
        v += if n as usize == SAMPLES {
            if j == SAMPLES - 1 {
                63
            } else {
                64
            }
        } else {
            16 * n
        };
    }
    v
}

/// Sampled coverage of a tile, row-major 16 × 16, and the span of each row
/// outside which it is zero. A tile without pieces is its backdrop's,
/// whole.
pub fn tile_coverage_sampled(
    pieces: &[Piece],
    backdrop: i32,
    rule: FillRule,
    out: &mut [f32; TILE_PIXELS],
    spans: &mut RowSpans,
) {
    // Per sub-row: the winding entering at the left edge, and the change
    // at each sub-column (aliased.rs's row form on the scaled pieces).
    let mut row_start = [backdrop; N];
    let mut steps = [0i32; N * (N + 1)];
    winding_rows(pieces, SAMPLES as f32, N, &mut row_start, &mut steps);
    for r in 0..T {
        let mut counts = [[0u32; SAMPLES]; T];
        for j in 0..SAMPLES {
            let sr = r * SAMPLES + j;
            let mut w = row_start[sr];
            for (c, count) in counts.iter_mut().enumerate() {
                for i in 0..SAMPLES {
                    w += steps[sr * (N + 1) + c * SAMPLES + i];
                    count[j] += u32::from(winding_inside(w, rule));
                }
            }
        }
        let (mut first, mut last) = (T, 0);
        for (c, &count) in counts.iter().enumerate() {
            let v = pixel_value(count);
            out[r * T + c] = v as f32 * INV_255;
            if v > 0 {
                first = first.min(c);
                last = c + 1;
            }
        }
        spans[r] = row_span(first, last);
    }
}

/// Sampled coverage of tile `(tx, ty)` of a binned path into `out`, and its
/// row spans; false (leaving both untouched) when the path covers nothing
/// there (the sampled [`crate::coverage::tile_of_spans`]).
pub fn tile_of_spans(
    tiles: &PathTiles,
    tx: u32,
    ty: u32,
    rule: FillRule,
    out: &mut [f32; TILE_PIXELS],
    spans: &mut RowSpans,
) -> bool {
    tile_of_spans_by(tile_coverage_sampled, tiles, tx, ty, rule, out, spans)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::aliased::{piece_centre_winding, random_pieces};

    /// A piece scaled to the tile's sub-pixel grid (exact: a power of two).
    fn scaled(p: &Piece) -> Piece {
        let s = SAMPLES as f32;
        Piece {
            p0: [p.p0[0] * s, p.p0[1] * s],
            p1: [p.p1[0] * s, p.p1[1] * s],
        }
    }

    /// The GPU's per-pixel form (16 windings, each the sum over the tile's
    /// scaled pieces of aliased.rs's per-sample terms) gives the row form's
    /// coverage exactly.
    #[test]
    fn per_pixel_form_matches_rows() {
        for seed in 0..200u64 {
            let pieces = random_pieces(seed, 1 + (seed as usize % 23), SAMPLES as u64);
            let backdrop = (seed % 5) as i32 - 2;
            for rule in [FillRule::NonZero, FillRule::EvenOdd] {
                let mut out = [0.0f32; TILE_PIXELS];
                let mut spans = [(0, 0); T];
                tile_coverage_sampled(&pieces, backdrop, rule, &mut out, &mut spans);
                let sc: Vec<Piece> = pieces.iter().map(scaled).collect();
                for r in 0..T {
                    for c in 0..T {
                        let mut counts = [0u32; SAMPLES];
                        for (j, count) in counts.iter_mut().enumerate() {
                            for i in 0..SAMPLES {
                                let w: i32 = backdrop
                                    + sc.iter()
                                        .map(|p| {
                                            piece_centre_winding(
                                                p,
                                                c * SAMPLES + i,
                                                r * SAMPLES + j,
                                            )
                                        })
                                        .sum::<i32>();
                                *count += u32::from(winding_inside(w, rule));
                            }
                        }
                        let want = pixel_value(counts) as f32 * INV_255;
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

    fn rect(x0: f32, y0: f32, x1: f32, y1: f32) -> Vec<Piece> {
        let pts = [[x0, y0], [x1, y0], [x1, y1], [x0, y1], [x0, y0]];
        pts.windows(2)
            .map(|w| Piece { p0: w[0], p1: w[1] })
            .collect()
    }

    /// tiny-skia's values where edges fall on sub-pixel centres, as resvg
    /// draws the suite's frame (`<rect stroke-width="1">` at scale 3.75:
    /// edges at 1.875 and 5.625): a top edge on the last sample row of its
    /// pixel leaves the pixel empty (exact area: 1/8), a bottom edge there
    /// takes three sub-scanlines whole, 192 (exact: 5/8, 159). A pixel
    /// covered whole is 255, and 1/255 is the smallest step.
    #[test]
    fn tiny_skia_values_at_ties() {
        let mut out = [0.0f32; TILE_PIXELS];
        let mut spans = [(0, 0); T];
        tile_coverage_sampled(
            &rect(0.5, 1.875, 12.0, 5.625),
            0,
            FillRule::NonZero,
            &mut out,
            &mut spans,
        );
        let at = |c: usize, r: usize| (out[r * T + c] * 255.0).round() as u32;
        assert_eq!(at(4, 1), 0, "top edge on a sample row");
        assert_eq!(at(4, 2), 255);
        assert_eq!(at(4, 5), 192, "bottom edge on a sample row");
        assert_eq!(at(4, 6), 0);
        // Left edge at 0.5: sub-columns 2 and 3 of pixel 0 (centres 0.625,
        // 0.875) in every sub-scanline: 4 · 32.
        assert_eq!(at(0, 3), 128);
        // Right edge at 12.0 (a pixel boundary): pixel 11 whole, 12 empty.
        assert_eq!(at(11, 3), 255);
        assert_eq!(at(12, 3), 0);
        assert_eq!(spans[1], (0, 0));
        assert_eq!(spans[3], (0, 12));
        assert_eq!(pixel_value([4, 4, 4, 4]), 255);
        assert_eq!(pixel_value([3, 3, 3, 3]), 192);
        assert_eq!(pixel_value([4, 4, 4, 3]), 240);
        assert_eq!(INV_255, 1.0 / 255.0);
        // A tile inside with no pieces is filled with 1.0 without the grid
        // (`aliased::tile_of_spans_by`): the same value.
        assert_eq!(pixel_value([4, 4, 4, 4]) as f32 * INV_255, 1.0);
    }
}
