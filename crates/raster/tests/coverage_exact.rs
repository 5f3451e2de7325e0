//! Exact area coverage of single paths.

use strokex_encode::FillRule;
use strokex_raster::{coverage, polygon, LineSeg, PathCoverage};

const NZ: FillRule = FillRule::NonZero;
const EO: FillRule = FillRule::EvenOdd;

fn rect(x0: f32, y0: f32, x1: f32, y1: f32) -> Vec<LineSeg> {
    polygon(&[[x0, y0], [x1, y0], [x1, y1], [x0, y1]])
}

fn reversed(lines: &[LineSeg]) -> Vec<LineSeg> {
    lines
        .iter()
        .rev()
        .map(|l| LineSeg::new(l.p1, l.p0))
        .collect()
}

fn shoelace(pts: &[[f32; 2]]) -> f64 {
    let n = pts.len();
    let mut a = 0.0;
    for i in 0..n {
        let (p, q) = (pts[i], pts[(i + 1) % n]);
        a += f64::from(p[0]) * f64::from(q[1]) - f64::from(q[0]) * f64::from(p[1]);
    }
    0.5 * a
}

/// Overlap of a pixel with an axis-aligned rectangle: the exact answer.
fn rect_pixel_overlap(x: u32, y: u32, r: [f32; 4]) -> f32 {
    let ox = (r[2].min(x as f32 + 1.0) - r[0].max(x as f32)).max(0.0);
    let oy = (r[3].min(y as f32 + 1.0) - r[1].max(y as f32)).max(0.0);
    ox * oy
}

fn assert_matches(cov: &PathCoverage, w: u32, h: u32, want: impl Fn(u32, u32) -> f32, tol: f32) {
    for y in 0..h {
        for x in 0..w {
            let got = cov.get(x, y);
            let exp = want(x, y);
            assert!(
                (got - exp).abs() <= tol,
                "pixel ({x}, {y}): got {got}, want {exp}"
            );
        }
    }
}

fn circle(cx: f32, cy: f32, r: f32, n: usize) -> Vec<[f32; 2]> {
    (0..n)
        .map(|i| {
            let a = std::f64::consts::TAU * i as f64 / n as f64;
            [
                (f64::from(cx) + f64::from(r) * a.cos()) as f32,
                (f64::from(cy) + f64::from(r) * a.sin()) as f32,
            ]
        })
        .collect()
}

#[test]
fn fractional_rectangle_has_exact_pixel_areas() {
    let r = [3.25, 5.5, 37.75, 20.125];
    for lines in [
        rect(r[0], r[1], r[2], r[3]),
        reversed(&rect(r[0], r[1], r[2], r[3])),
    ] {
        for rule in [NZ, EO] {
            let cov = coverage(&lines, rule, 64, 48).unwrap();
            assert_matches(&cov, 64, 48, |x, y| rect_pixel_overlap(x, y, r), 1e-5);
        }
    }
}

#[test]
fn triangle_total_matches_analytic_area() {
    let pts = [[2.3, 1.7], [57.9, 13.2], [20.4, 44.8]];
    let cov = coverage(&polygon(&pts), NZ, 64, 64).unwrap();
    let area = shoelace(&pts).abs();
    assert!(
        (cov.total() - area).abs() < 1e-3,
        "{} vs {area}",
        cov.total()
    );
    assert!(cov.data.iter().all(|&v| (0.0..=1.0).contains(&v)));
}

#[test]
fn triangle_pixels_match_analytic_clipping() {
    // Per-pixel exact area by clipping the triangle against each pixel
    // (Sutherland–Hodgman in f64), independent of the rasterizer.
    let pts = [[2.3f32, 1.7], [27.9, 9.2], [10.4, 30.8]];
    let cov = coverage(&polygon(&pts), NZ, 32, 32).unwrap();
    let poly: Vec<[f64; 2]> = pts
        .iter()
        .map(|p| [f64::from(p[0]), f64::from(p[1])])
        .collect();
    for y in 0..32u32 {
        for x in 0..32u32 {
            let exact = clip_area(&poly, f64::from(x), f64::from(y));
            let got = f64::from(cov.get(x, y));
            assert!((got - exact).abs() < 2e-5, "({x},{y}) {got} vs {exact}");
        }
    }
}

fn clip_area(poly: &[[f64; 2]], x: f64, y: f64) -> f64 {
    let mut p = poly.to_vec();
    // Four half-planes of the pixel: (axis, bound, keep-greater)
    for (axis, b, ge) in [
        (0, x, true),
        (0, x + 1.0, false),
        (1, y, true),
        (1, y + 1.0, false),
    ] {
        let inside = |q: &[f64; 2]| if ge { q[axis] >= b } else { q[axis] <= b };
        let mut out = Vec::new();
        for i in 0..p.len() {
            let (s, e) = (p[i], p[(i + 1) % p.len()]);
            let (si, ei) = (inside(&s), inside(&e));
            if si {
                out.push(s);
            }
            if si != ei {
                let t = (b - s[axis]) / (e[axis] - s[axis]);
                out.push([s[0] + t * (e[0] - s[0]), s[1] + t * (e[1] - s[1])]);
            }
        }
        p = out;
        if p.is_empty() {
            return 0.0;
        }
    }
    let n = p.len();
    (0..n)
        .map(|i| p[i][0] * p[(i + 1) % n][1] - p[(i + 1) % n][0] * p[i][1])
        .sum::<f64>()
        .abs()
        * 0.5
}

#[test]
fn circle_total_is_pi_r_squared() {
    let (r, n) = (21.3f32, 4096);
    let pts = circle(40.0, 37.0, r, n);
    let cov = coverage(&polygon(&pts), NZ, 80, 80).unwrap();
    // The inscribed polygon's area, exactly, and the circle's within the
    // polygon's deficit (≈ π r² · (2π²/3n²)).
    let poly = shoelace(&pts).abs();
    assert!(
        (cov.total() - poly).abs() < 1e-2,
        "{} vs {poly}",
        cov.total()
    );
    let disc = std::f64::consts::PI * f64::from(r) * f64::from(r);
    assert!((cov.total() - disc).abs() / disc < 1e-5);
}

fn star() -> Vec<[f32; 2]> {
    // Pentagram {5/2}: the centre pentagon has winding 2.
    (0..5)
        .map(|i| {
            let a = -std::f64::consts::FRAC_PI_2 + std::f64::consts::TAU * (2 * i) as f64 / 5.0;
            [
                (32.0 + 28.0 * a.cos()) as f32,
                (32.0 + 28.0 * a.sin()) as f32,
            ]
        })
        .collect()
}

#[test]
fn star_nonzero_fills_centre_even_odd_leaves_it_empty() {
    let lines = polygon(&star());
    let nz = coverage(&lines, NZ, 64, 64).unwrap();
    let eo = coverage(&lines, EO, 64, 64).unwrap();
    // Centre (winding 2), one point tip (winding 1).
    assert_eq!(nz.get(32, 32), 1.0);
    assert_eq!(eo.get(32, 32), 0.0);
    assert_eq!(nz.get(31, 12), eo.get(31, 12));
    assert!(eo.get(31, 12) > 0.99);
    // Totals: nonzero = outer area, even-odd = outer − inner pentagon.
    // Outer star area = 5 tips + pentagon; inner pentagon from its vertices.
    let r_outer = 28.0f64;
    // Inner vertices of a {5/2} star: r_outer · cos(2π/5) / cos(π/5).
    let r_inner =
        r_outer * (2.0 * std::f64::consts::PI / 5.0).cos() / (std::f64::consts::PI / 5.0).cos();
    let pent = 2.5 * r_inner * r_inner * (2.0 * std::f64::consts::PI / 5.0).sin();
    // The star's union area: the decagon through outer and inner vertices.
    let mut dec = Vec::new();
    for i in 0..10 {
        let a = -std::f64::consts::FRAC_PI_2 + std::f64::consts::PI * i as f64 / 5.0;
        let r = if i % 2 == 0 { r_outer } else { r_inner };
        dec.push([(32.0 + r * a.cos()) as f32, (32.0 + r * a.sin()) as f32]);
    }
    // Per pixel the result is exact except where three winding values
    // meet (pixels holding an inner vertex), where folding the summed area
    // is the documented approximation: nonzero = union (decagon), even-odd =
    // union minus the inner pentagon.
    let dec64: Vec<[f64; 2]> = dec
        .iter()
        .map(|p| [f64::from(p[0]), f64::from(p[1])])
        .collect();
    let pent64: Vec<[f64; 2]> = dec64.iter().skip(1).step_by(2).copied().collect();
    let vertex_pixels: Vec<(u32, u32)> = pent64
        .iter()
        .map(|p| (p[0].floor() as u32, p[1].floor() as u32))
        .collect();
    let mut exempt = 0;
    for y in 0..64u32 {
        for x in 0..64u32 {
            let near = vertex_pixels
                .iter()
                .any(|&(vx, vy)| vx.abs_diff(x) <= 1 && vy.abs_diff(y) <= 1);
            if near {
                exempt += 1;
                continue;
            }
            let u = clip_area(&dec64, f64::from(x), f64::from(y));
            let p = clip_area(&pent64, f64::from(x), f64::from(y));
            assert!((f64::from(nz.get(x, y)) - u).abs() < 1e-4, "nz ({x},{y})");
            assert!(
                (f64::from(eo.get(x, y)) - (u - p)).abs() < 1e-4,
                "eo ({x},{y})"
            );
        }
    }
    assert!(exempt <= 45);
    let union = shoelace(&dec).abs();
    let bound = 5.0 * 9.0;
    assert!((nz.total() - union).abs() < bound);
    assert!((eo.total() - (union - pent)).abs() < bound);
}

#[test]
fn nested_same_direction_squares() {
    let mut lines = rect(4.0, 4.0, 60.0, 60.0);
    lines.extend(rect(20.0, 20.0, 44.0, 44.0));
    let nz = coverage(&lines, NZ, 64, 64).unwrap();
    let eo = coverage(&lines, EO, 64, 64).unwrap();
    assert_eq!(nz.get(30, 30), 1.0);
    assert_eq!(eo.get(30, 30), 0.0);
    assert_eq!(eo.get(10, 10), 1.0);
    assert!((nz.total() - 56.0 * 56.0).abs() < 1e-3);
    assert!((eo.total() - (56.0 * 56.0 - 24.0 * 24.0)).abs() < 1e-3);
}

#[test]
fn opposite_orientation_is_a_hole_under_both_rules() {
    let mut lines = rect(4.0, 4.0, 60.0, 60.0);
    lines.extend(reversed(&rect(20.5, 20.5, 44.5, 44.5)));
    for rule in [NZ, EO] {
        let c = coverage(&lines, rule, 64, 64).unwrap();
        assert_eq!(c.get(30, 30), 0.0);
        assert!((c.total() - (56.0 * 56.0 - 24.0 * 24.0)).abs() < 1e-3);
        assert!((c.get(20, 30) - 0.5).abs() < 1e-6);
    }
}

#[test]
fn edges_on_tile_and_pixel_boundaries() {
    // Edges at x = 16, 48 and y = 32 (tile boundaries), y = 7 (pixel).
    let r = [16.0, 7.0, 48.0, 32.0];
    let cov = coverage(&rect(r[0], r[1], r[2], r[3]), NZ, 64, 64).unwrap();
    assert_matches(&cov, 64, 64, |x, y| rect_pixel_overlap(x, y, r), 0.0);
    // A diagonal passing exactly through tile corners (0,0), (16,16), ...
    let tri = [[0.0, 0.0], [64.0, 64.0], [0.0, 64.0]];
    let c = coverage(&polygon(&tri), NZ, 64, 64).unwrap();
    assert!((c.total() - 2048.0).abs() < 1e-3);
    for i in 0..64 {
        assert!((c.get(i, i) - 0.5).abs() < 1e-6, "diagonal pixel {i}");
        if i > 0 {
            assert_eq!(c.get(i - 1, i), 1.0);
        }
        if i < 63 {
            assert_eq!(c.get(i + 1, i), 0.0);
        }
    }
}

#[test]
fn horizontal_edges_on_tile_rows_and_zero_length_lines() {
    // A polygon with horizontal runs on y = 16 and a vertical run on x = 32,
    // plus a repeated vertex (zero-length line).
    let pts = [
        [5.0, 16.0],
        [32.0, 16.0],
        [32.0, 16.0],
        [32.0, 40.0],
        [50.0, 40.0],
        [50.0, 50.0],
        [5.0, 50.0],
    ];
    let cov = coverage(&polygon(&pts), NZ, 64, 64).unwrap();
    assert!((cov.total() - shoelace(&pts).abs()).abs() < 1e-3);
    assert_eq!(cov.get(10, 20), 1.0);
    assert_eq!(cov.get(40, 20), 0.0);
    assert_eq!(cov.get(40, 45), 1.0);
    assert_eq!(cov.get(40, 15), 0.0);
}

#[test]
fn shape_extending_past_the_left_and_top_edges() {
    // Visible part of the rectangle [-30.5, 70.5] x [-10.25, 20.25] in a
    // 48 x 40 image: x in [0, 48], y in [0, 20.25].
    let r = [-30.5, -10.25, 70.5, 20.25];
    let vis = [0.0, 0.0, 48.0, 20.25];
    let cov = coverage(&rect(r[0], r[1], r[2], r[3]), NZ, 48, 40).unwrap();
    assert_matches(&cov, 48, 40, |x, y| rect_pixel_overlap(x, y, vis), 1e-6);
    // A triangle whose apex is far left: backdrop from the clamped part.
    let tri = [[-100.0, 10.0], [30.0, 2.0], [30.0, 30.0]];
    let c = coverage(&polygon(&tri), NZ, 40, 40).unwrap();
    let visible = {
        let poly: Vec<[f64; 2]> = tri
            .iter()
            .map(|p| [f64::from(p[0]), f64::from(p[1])])
            .collect();
        let mut s = 0.0;
        for y in 0..40 {
            for x in 0..40 {
                s += clip_area(&poly, f64::from(x), f64::from(y));
            }
        }
        s
    };
    assert!(
        (c.total() - visible).abs() < 1e-3,
        "{} vs {visible}",
        c.total()
    );
}

#[test]
fn huge_shape_fills_interior_tiles_without_line_work() {
    let big = 1.0e7f32;
    let lines = rect(-big, -big, big, big);
    let cov = coverage(&lines, NZ, 100, 70).unwrap();
    assert!(cov.data.iter().all(|&v| v == 1.0));
    assert_eq!(cov.data.len(), 100 * 70);
    // 7 x 5 tiles; only columns 0 and 6 hold pieces (the left and right
    // edges projected onto x = 0 and x = 100); every other tile is solid.
    let s = cov.stats;
    assert_eq!(s.bbox_tiles, 35);
    assert_eq!(s.tiles_with_pieces, 10);
    assert_eq!(s.solid_tiles, 25);
    assert_eq!(s.pieces, 10);
    // A shape covering the image but with its left edge inside: the tiles
    // right of the edge column have no pieces.
    let lines = rect(3.5, -big, big, big);
    let t = strokex_raster::bin::bin_path(&lines, strokex_raster::Grid::new(100, 70)).unwrap();
    for ty in 0..5 {
        assert!(t.tile(0, ty).unwrap().count > 0);
        for tx in 1..6 {
            let e = t.tile(tx, ty).unwrap();
            assert_eq!(e.count, 0, "tile ({tx},{ty})");
            assert_eq!(e.backdrop.abs(), 1);
        }
    }
}

#[test]
fn empty_and_outside_inputs_give_empty_coverage() {
    let c = coverage::<LineSeg>(&[], NZ, 50, 50).unwrap();
    assert!(c.data.is_empty());
    assert_eq!(c.stats.pieces, 0);
    // Entirely right of / below the image.
    let c = coverage(&rect(60.0, 5.0, 70.0, 10.0), NZ, 50, 50).unwrap();
    assert_eq!(c.total(), 0.0);
    let c = coverage(&rect(5.0, 60.0, 10.0, 70.0), NZ, 50, 50).unwrap();
    assert_eq!(c.total(), 0.0);
    // Zero-sized image.
    let c = coverage(&rect(0.0, 0.0, 10.0, 10.0), NZ, 0, 0).unwrap();
    assert!(c.data.is_empty());
    // Degenerate: all lines horizontal.
    let c = coverage(&polygon(&[[1.0, 5.0], [20.0, 5.0]]), NZ, 32, 32).unwrap();
    assert_eq!(c.total(), 0.0);
}

#[test]
fn non_finite_input_is_an_error() {
    let mut lines = rect(1.0, 1.0, 5.0, 5.0);
    lines[2].p1[0] = f32::NAN;
    let e = coverage(&lines, NZ, 10, 10).unwrap_err();
    assert_eq!(e, strokex_raster::RasterError::NonFinite { line: 2 });
    lines[2].p1[0] = f32::INFINITY;
    assert!(coverage(&lines, NZ, 10, 10).is_err());
}

#[test]
fn huge_finite_coordinates_stay_bounded() {
    let m = f32::MAX;
    let tri = [[-m, -m], [m, 0.0], [0.0, m]];
    let c = coverage(&polygon(&tri), NZ, 40, 40).unwrap();
    assert!(c
        .data
        .iter()
        .all(|v| v.is_finite() && (0.0..=1.0).contains(v)));
    // Pieces are bounded by the image's tiles, not by the coordinates.
    assert!(c.stats.pieces <= 3 * (3 + 3 + 2) * 2);
}
