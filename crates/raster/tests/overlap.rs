//! Coverage where a path's edges overlap inside a pixel
//! (`strokex_raster::overlap`), against an independent measure: the exact
//! covered length of 1024 sub-scanlines per pixel row (crossings sorted,
//! winding swept, in f64), averaged. That truth is within about 1/1024 of
//! the area wherever edges are straight across a sub-scanline.
//!
//! Shapes: a soup like the stroke expander's (one outline per segment of a
//! thin zig-zag polyline, all wound the same way, so the winding is 2
//! where they overlap), thin strokes of a pentagram, the filled pentagram
//! (winding 2 in its centre) under both rules, and seeded random thin bars.
//! Asserted: every pixel within 1/64 of the truth.

use strokex_encode::FillRule;
use strokex_raster::{coverage, polygon, LineSeg};

const SUB: usize = 1024;

/// The covered share of pixel `(px, py)` by sub-scanlines.
fn truth(lines: &[LineSeg], rule: FillRule, px: u32, py: u32) -> f64 {
    let mut total = 0.0;
    let mut xs: Vec<(f64, i32)> = Vec::new();
    for k in 0..SUB {
        let y = f64::from(py) + (k as f64 + 0.5) / SUB as f64;
        xs.clear();
        for l in lines {
            let (y0, y1) = (f64::from(l.p0[1]), f64::from(l.p1[1]));
            let (lo, hi, s) = if y1 > y0 { (y0, y1, 1) } else { (y1, y0, -1) };
            if y < lo || y >= hi {
                continue;
            }
            let t = (y - y0) / (y1 - y0);
            let x = f64::from(l.p0[0]) + t * (f64::from(l.p1[0]) - f64::from(l.p0[0]));
            xs.push((x, s));
        }
        xs.sort_by(|a, b| a.0.total_cmp(&b.0));
        let (x0, x1) = (f64::from(px), f64::from(px) + 1.0);
        let mut w = 0;
        let mut len = 0.0;
        for i in 0..xs.len() {
            w += xs[i].1;
            let on = match rule {
                FillRule::NonZero => w != 0,
                FillRule::EvenOdd => w % 2 != 0,
            };
            if on {
                let a = xs[i].0.clamp(x0, x1);
                let b = xs.get(i + 1).map_or(x1, |n| n.0).clamp(x0, x1);
                len += b - a;
            }
        }
        total += len;
    }
    total / SUB as f64
}

/// Worst pixel error of strokex's coverage against [`truth`], and where.
fn worst(lines: &[LineSeg], rule: FillRule, w: u32, h: u32) -> (f64, u32, u32) {
    let cov = coverage(lines, rule, w, h).unwrap();
    let mut worst = (0.0, 0, 0);
    for y in 0..h {
        for x in 0..w {
            let e = (f64::from(cov.get(x, y)) - truth(lines, rule, x, y)).abs();
            if e > worst.0 {
                worst = (e, x, y);
            }
        }
    }
    worst
}

/// The outline of segment `a`–`b` widened by `hw` each side, wound
/// clockwise on screen whatever the direction of the segment.
fn bar(a: [f32; 2], b: [f32; 2], hw: f32) -> Vec<LineSeg> {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let len = (dx * dx + dy * dy).sqrt();
    let (nx, ny) = (-dy / len * hw, dx / len * hw);
    let mut pts = vec![
        [a[0] + nx, a[1] + ny],
        [b[0] + nx, b[1] + ny],
        [b[0] - nx, b[1] - ny],
        [a[0] - nx, a[1] - ny],
    ];
    let area: f32 = (0..4)
        .map(|i| {
            let (p, q) = (pts[i], pts[(i + 1) % 4]);
            p[0] * q[1] - q[0] * p[1]
        })
        .sum();
    if area < 0.0 {
        pts.reverse();
    }
    polygon(&pts)
}

fn polyline_soup(pts: &[[f32; 2]], hw: f32) -> Vec<LineSeg> {
    pts.windows(2).flat_map(|w| bar(w[0], w[1], hw)).collect()
}

fn pentagram(cx: f32, cy: f32, r: f32) -> Vec<[f32; 2]> {
    (0..5)
        .map(|i| {
            let t = std::f32::consts::PI * (-0.5 + 0.8 * i as f32);
            [cx + r * t.cos(), cy + r * t.sin()]
        })
        .collect()
}

fn check(name: &str, lines: &[LineSeg], rule: FillRule, w: u32, h: u32) {
    let (e, x, y) = worst(lines, rule, w, h);
    assert!(
        e <= 1.0 / 64.0,
        "{name} ({rule:?}): pixel ({x}, {y}) off by {e:.4} ({:.1}/255)",
        e * 255.0
    );
}

#[test]
fn the_zigzag_soup_of_the_issue() {
    // `M10 10 L90 12 L10 14 L90 16 L10 18`, stroke-width 3: each segment's
    // outline on its own, as the stroke expander's soup has them.
    let pts = [
        [10.0, 10.0],
        [90.0, 12.0],
        [10.0, 14.0],
        [90.0, 16.0],
        [10.0, 18.0],
    ];
    let lines = polyline_soup(&pts, 1.5);
    check("zigzag", &lines, FillRule::NonZero, 100, 24);
}

#[test]
fn thin_strokes_of_a_star() {
    let mut star = pentagram(24.0, 24.0, 20.0);
    star.push(star[0]);
    for hw in [0.15, 0.4, 0.8] {
        let order: Vec<[f32; 2]> = (0..6).map(|i| star[(i * 2) % 5]).collect();
        let lines = polyline_soup(&order, hw);
        check(
            &format!("star strokes hw {hw}"),
            &lines,
            FillRule::NonZero,
            48,
            48,
        );
    }
}

#[test]
fn a_filled_pentagram_under_both_rules() {
    let star = pentagram(16.3, 15.7, 14.0);
    let order: Vec<[f32; 2]> = (0..5).map(|i| star[(i * 2) % 5]).collect();
    let lines = polygon(&order);
    check("pentagram", &lines, FillRule::NonZero, 32, 32);
    check("pentagram", &lines, FillRule::EvenOdd, 32, 32);
}

/// A zero-width spike (out along an edge and back) beside a vertex that
/// lies on a tile's left edge, at the middle height of a pixel row: the
/// spike's two pieces make pixel (60, 44) complex, its only slab's middle
/// is 44.5, where the two edges left of the column meet at (48, 44.5). The
/// winding left of the column counted neither there and filled the pixel
/// (1 instead of 0). Found by `prop_coverage` (a polygon its `is_simple`
/// should have rejected).
#[test]
fn a_spike_beside_a_vertex_at_a_slab_middle() {
    let pts = [
        [62.5, 37.0],
        [62.0, 37.5],
        [61.5, 38.0],
        [59.0, 50.5],
        [61.5, 38.0],
        [58.5, 46.5],
        [48.0, 44.5],
        [55.5, 36.5],
        [61.0, 36.5],
        [61.0, 36.0],
        [61.5, 35.5],
        [56.5, 27.5],
        [61.5, 34.5],
        [62.5, 35.5],
        [67.0, 28.0],
        [62.5, 36.0],
        [63.0, 36.5],
    ];
    let lines = polygon(&pts);
    check("spike", &lines, FillRule::NonZero, 96, 96);
    check("spike", &lines, FillRule::EvenOdd, 96, 96);
}

#[test]
fn seeded_random_thin_bars() {
    let mut seed = 0x2545_f491_u32;
    let mut rnd = || {
        seed ^= seed << 13;
        seed ^= seed >> 17;
        seed ^= seed << 5;
        f64::from(seed) as f32 / u32::MAX as f32
    };
    for case in 0..6 {
        let mut lines = Vec::new();
        for _ in 0..8 {
            let a = [2.0 + 28.0 * rnd(), 2.0 + 28.0 * rnd()];
            let b = [2.0 + 28.0 * rnd(), 2.0 + 28.0 * rnd()];
            if (a[0] - b[0]).abs() + (a[1] - b[1]).abs() < 1.0 {
                continue;
            }
            let mut bar = bar(a, b, 0.1 + 0.6 * rnd());
            if rnd() < 0.5 {
                // Some bars wound the other way: windings of both signs.
                bar = bar.iter().rev().map(|l| LineSeg::new(l.p1, l.p0)).collect();
            }
            lines.extend(bar);
        }
        for rule in [FillRule::NonZero, FillRule::EvenOdd] {
            check(&format!("random case {case}"), &lines, rule, 32, 32);
        }
    }
}

#[test]
fn a_horizontal_edge_through_the_crossings_of_a_star() {
    // The pentagram's horizontal edge passes through two of its crossings,
    // and the pieces at its ends lie tiles away: the pixels there hold one
    // slanted piece and the horizontal one, which carries no area but
    // bounds the winding.
    let pts: Vec<[f32; 2]> = vec![
        [75.0, 5.0],
        [86.756, 41.180],
        [55.979, 18.820],
        [94.021, 18.820],
        [63.244, 41.180],
    ];
    let lines = polygon(&pts);
    check(
        "star with a horizontal edge",
        &lines,
        FillRule::EvenOdd,
        100,
        48,
    );
    check(
        "star with a horizontal edge",
        &lines,
        FillRule::NonZero,
        100,
        48,
    );
}

#[test]
fn overlapping_axis_aligned_bars() {
    // Thin rectangles wound the same way over each other, with their
    // horizontal edges inside pixel rows.
    let mut lines = Vec::new();
    for (i, x) in [3.3f32, 3.6, 10.1, 10.45].iter().enumerate() {
        let y = 2.2 + i as f32 * 0.35;
        lines.extend(polygon(&[
            [*x, y],
            [x + 14.0, y],
            [x + 14.0, y + 0.6],
            [*x, y + 0.6],
        ]));
        lines.extend(polygon(&[
            [y + 4.0, *x],
            [y + 4.7, *x],
            [y + 4.7, x + 12.0],
            [y + 4.0, x + 12.0],
        ]));
    }
    check("bars", &lines, FillRule::NonZero, 32, 32);
    check("bars", &lines, FillRule::EvenOdd, 32, 32);
}

#[test]
fn bundles_of_parallel_thin_strokes() {
    // Thin strokes close together (as in engraving-like drawings): apart,
    // their sides alternate (pixels the chord test proves exact);
    // overlapping, the windings reach 2 and more. Where the two bundles
    // cross, a pixel holds up to 8 edges (the exact limit, `MAX_EXACT`).
    for (spacing, hw) in [(0.6f32, 0.07f32), (0.45, 0.15)] {
        let mut lines = Vec::new();
        for k in 0..14 {
            let o = k as f32 * spacing;
            lines.extend(bar([1.3, 6.0 + o], [30.7, 19.0 + o], hw));
            lines.extend(bar([4.0 + o, 30.2], [9.0 + 0.5 * o, 1.1], hw));
        }
        for rule in [FillRule::NonZero, FillRule::EvenOdd] {
            check(&format!("bundle spacing {spacing}"), &lines, rule, 32, 32);
        }
    }
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(48))]

    /// Any polygon of up to 8 vertices on a quarter-pixel grid across four
    /// tiles, self-crossing and self-touching ones included (shared
    /// heights, vertices on tile edges and at the middles of pixel rows,
    /// spikes along an edge and back): every pixel within 1/64 of the
    /// truth under both rules (at most 8 pieces reach any pixel, so every
    /// complex pixel is cut at all its crossings).
    #[test]
    fn random_grid_polygons_stay_within_1_64(
        pts in proptest::collection::vec((24u32..136, 24u32..136), 3..=8)
    ) {
        let pts: Vec<[f32; 2]> =
            pts.into_iter().map(|(x, y)| [x as f32 / 4.0, y as f32 / 4.0]).collect();
        let lines = polygon(&pts);
        for rule in [FillRule::NonZero, FillRule::EvenOdd] {
            let (e, x, y) = worst(&lines, rule, 40, 40);
            proptest::prop_assert!(
                e <= 1.0 / 64.0,
                "{rule:?}: pixel ({x}, {y}) off by {e:.4}"
            );
        }
    }
}
