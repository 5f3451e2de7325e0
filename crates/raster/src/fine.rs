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

use crate::bin::{Piece, TILE};
use strokex_encode::FillRule;

/// Pixels per tile.
pub const TILE_PIXELS: usize = (TILE * TILE) as usize;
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

fn ramp_mean(t: f32, lo: f32, hi: f32) -> f32 {
    if t <= lo {
        0.0
    } else if t >= hi {
        t - 0.5 * (lo + hi)
    } else {
        let d = t - lo;
        d * d / (2.0 * (hi - lo))
    }
}

/// Adds `s` × (fraction of each pixel row below `y`) to the row starts: the
/// left-edge term of a piece end on the tile's left edge.
fn add_edge(row_start: &mut [f32; T], s: f32, y: f32) {
    for (r, v) in row_start.iter_mut().enumerate() {
        *v += s * ((r + 1) as f32 - y).clamp(0.0, 1.0);
    }
}

/// Area differences of one piece into `acc` (row-major, 16 × 16).
fn accumulate(p: &Piece, acc: &mut [f32; TILE_PIXELS]) {
    let (sign, top, bot) = if p.p1[1] > p.p0[1] {
        (1.0, p.p0, p.p1)
    } else {
        (-1.0, p.p1, p.p0)
    };
    let x_at = |y: f32| {
        if y <= top[1] {
            top[0]
        } else if y >= bot[1] {
            bot[0]
        } else {
            let x = top[0] + (y - top[1]) * (bot[0] - top[0]) / (bot[1] - top[1]);
            x.clamp(top[0].min(bot[0]), top[0].max(bot[0]))
        }
    };
    let r0 = (top[1].floor().max(0.0) as usize).min(T - 1);
    let r1 = ((bot[1].ceil() as usize).saturating_sub(1)).min(T - 1);
    for r in r0..=r1 {
        let ya = top[1].max(r as f32);
        let yb = bot[1].min((r + 1) as f32);
        if yb <= ya {
            continue;
        }
        let (xa, xb) = (x_at(ya), x_at(yb));
        let dy = sign * (yb - ya);
        let (lo, hi) = (xa.min(xb), xa.max(xb));
        let c0 = lo.floor().max(0.0) as usize;
        let c1 = ((hi.floor() as usize) + 1).min(T - 1);
        let row = &mut acc[r * T..(r + 1) * T];
        let mut prev = 0.0;
        for (c, cell) in row.iter_mut().enumerate().take(c1 + 1).skip(c0) {
            let f = dy * (ramp_mean((c + 1) as f32, lo, hi) - ramp_mean(c as f32, lo, hi));
            *cell += f - prev;
            prev = f;
        }
    }
}

/// Accumulated signed area (winding integrated over each pixel) of a tile,
/// row-major 16 × 16, before folding.
pub fn tile_area(pieces: &[Piece], backdrop: i32, out: &mut [f32; TILE_PIXELS]) {
    let mut acc = [0.0f32; TILE_PIXELS];
    let mut row_start = [backdrop as f32; T];
    for p in pieces {
        if p.p0[0] == 0.0 {
            add_edge(&mut row_start, -1.0, p.p0[1]);
        }
        if p.p1[0] == 0.0 {
            add_edge(&mut row_start, 1.0, p.p1[1]);
        }
        if p.p0[1] != p.p1[1] {
            accumulate(p, &mut acc);
        }
    }
    for r in 0..T {
        let mut a = row_start[r];
        for c in 0..T {
            a += acc[r * T + c];
            out[r * T + c] = a;
        }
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
    if pieces.is_empty() {
        out.fill(fold(backdrop as f32, rule));
        return;
    }
    tile_area(pieces, backdrop, out);
    for v in out.iter_mut() {
        *v = fold(*v, rule);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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
                let got = ramp_mean((c + 1) as f32, lo, hi) - ramp_mean(c as f32, lo, hi);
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

    #[test]
    fn solid_tile_needs_no_pieces() {
        let mut out = [0.0; TILE_PIXELS];
        tile_coverage(&[], -1, FillRule::NonZero, &mut out);
        assert!(out.iter().all(|&v| v == 1.0));
        tile_coverage(&[], 2, FillRule::EvenOdd, &mut out);
        assert!(out.iter().all(|&v| v == 0.0));
    }
}
