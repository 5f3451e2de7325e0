//! Property tests: random polygons.

use proptest::prelude::*;
use strokex_encode::FillRule;
use strokex_raster::{coverage, polygon};

fn shoelace(pts: &[[f32; 2]]) -> f64 {
    let n = pts.len();
    (0..n)
        .map(|i| {
            let (p, q) = (pts[i], pts[(i + 1) % n]);
            f64::from(p[0]) * f64::from(q[1]) - f64::from(q[0]) * f64::from(p[1])
        })
        .sum::<f64>()
        * 0.5
}

fn orient(a: [f32; 2], b: [f32; 2], c: [f32; 2]) -> f64 {
    let [ax, ay] = a.map(f64::from);
    let [bx, by] = b.map(f64::from);
    let [cx, cy] = c.map(f64::from);
    let v = (bx - ax) * (cy - ay) - (by - ay) * (cx - ax);
    // Not `signum`, which is 1 for +0: collinear points must give 0.
    if v > 0.0 {
        1.0
    } else if v < 0.0 {
        -1.0
    } else {
        0.0
    }
}

/// True when no two non-adjacent edges touch or cross (exact for the
/// 0.5 px grid and conservative otherwise: collinear touching counts).
fn is_simple(pts: &[[f32; 2]]) -> bool {
    let n = pts.len();
    for i in 0..n {
        let (a, b) = (pts[i], pts[(i + 1) % n]);
        if a == b {
            return false;
        }
        for j in i + 1..n {
            if j == i + 1 || (i == 0 && j == n - 1) {
                continue;
            }
            let (c, d) = (pts[j], pts[(j + 1) % n]);
            let (o1, o2) = (orient(a, b, c), orient(a, b, d));
            let (o3, o4) = (orient(c, d, a), orient(c, d, b));
            if o1 != o2 && o3 != o4 {
                return false;
            }
            let on = |p: [f32; 2], q: [f32; 2], r: [f32; 2]| {
                orient(p, q, r) == 0.0
                    && r[0] >= p[0].min(q[0])
                    && r[0] <= p[0].max(q[0])
                    && r[1] >= p[1].min(q[1])
                    && r[1] <= p[1].max(q[1])
            };
            if on(a, b, c) || on(a, b, d) || on(c, d, a) || on(c, d, b) {
                return false;
            }
        }
    }
    true
}

/// A simple (non-self-intersecting) polygon: vertices at increasing angles
/// around a centre (star-shaped), either orientation, optionally snapped to
/// a 0.5 px grid so that edges land on pixel and tile boundaries (snapping
/// can make it self-intersecting: tests reject those with [`is_simple`]).
fn simple_polygon() -> impl Strategy<Value = Vec<[f32; 2]>> {
    (
        3usize..24,
        32.0f64..64.0,
        32.0f64..64.0,
        any::<bool>(),
        any::<bool>(),
        prop::collection::vec((0.05f64..1.0, 1.0f64..30.0), 24),
    )
        .prop_map(|(n, cx, cy, ccw, snap, raw)| {
            let total: f64 = raw[..n].iter().map(|r| r.0).sum();
            let mut a = 0.0;
            let mut pts = Vec::with_capacity(n);
            for &(step, r) in &raw[..n] {
                a += step / total * std::f64::consts::TAU;
                let (mut x, mut y) = (cx + r * a.cos(), cy + r * a.sin());
                if snap {
                    x = (x * 2.0).round() / 2.0;
                    y = (y * 2.0).round() / 2.0;
                }
                pts.push([x as f32, y as f32]);
            }
            if ccw {
                pts.reverse();
            }
            pts
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    /// Coverage of a simple polygon (inside the 96 x 96 image: centre in
    /// [32, 64], radius below 30) sums to its absolute signed area, under
    /// both rules.
    #[test]
    fn total_equals_signed_area(pts in simple_polygon()) {
        prop_assume!(is_simple(&pts));
        let lines = polygon(&pts);
        let area = shoelace(&pts).abs();
        for rule in [FillRule::NonZero, FillRule::EvenOdd] {
            let c = coverage(&lines, rule, 96, 96).unwrap();
            prop_assert!(c.data.iter().all(|v| (0.0..=1.0).contains(v)));
            let tol = 1e-3 + 2e-6 * area;
            prop_assert!((c.total() - area).abs() < tol, "{} vs {area}", c.total());
        }
    }

    /// Any polygon, self-intersecting or not, anywhere (also far outside
    /// the image): coverage stays in [0, 1] and is finite.
    #[test]
    fn coverage_in_unit_range(
        pts in prop::collection::vec((-200.0f32..300.0, -200.0f32..300.0), 3..20)
    ) {
        let pts: Vec<[f32; 2]> = pts.into_iter().map(|(x, y)| [x, y]).collect();
        let lines = polygon(&pts);
        for rule in [FillRule::NonZero, FillRule::EvenOdd] {
            let c = coverage(&lines, rule, 80, 60).unwrap();
            prop_assert!(c.data.iter().all(|v| v.is_finite() && (0.0..=1.0).contains(v)));
        }
    }

    /// Translating a shape by whole tiles moves its coverage (up to the
    /// rounding of cut points, computed in image coordinates). Vertices are
    /// snapped to 1/256 px so that the translation itself is exact in f32.
    #[test]
    fn tile_translation_invariance(pts in simple_polygon()) {
        let pts: Vec<[f32; 2]> = pts
            .iter()
            .map(|p| [(p[0] * 256.0).round() / 256.0, (p[1] * 256.0).round() / 256.0])
            .collect();
        let lines = polygon(&pts);
        let moved: Vec<[f32; 2]> = pts.iter().map(|p| [p[0] + 32.0, p[1] + 16.0]).collect();
        let a = coverage(&lines, FillRule::NonZero, 96, 96).unwrap();
        let b = coverage(&polygon(&moved), FillRule::NonZero, 128, 112).unwrap();
        for y in 0..96 {
            for x in 0..96 {
                prop_assert!((a.get(x, y) - b.get(x + 32, y + 16)).abs() < 1e-5);
            }
        }
    }
}
