//! Geometric checks of caps and joins against their exact shapes.

mod stroke_util;

use std::f64::consts::PI;

use stroke_util::*;
use strokex_encode::{Cap, Join, Transform};
use strokex_stroke::builder::Subpath;
use strokex_stroke::expand_cpu;

const TOL: f32 = 0.1;

fn stroke_polyline(
    pts: &[[f32; 2]],
    closed: bool,
    width: f32,
    join: Join,
    cap: Cap,
    limit: f32,
) -> Vec<strokex_stroke::Line> {
    let enc = one_path(
        Transform::IDENTITY,
        &stroke_ml(width, join, cap, limit),
        &[Subpath::polyline(pts, closed)],
    );
    assert_watertight_enc(&enc, TOL, "polyline");
    expand_cpu(&enc, TOL).unwrap().lines
}

#[test]
fn butt_and_square_caps_of_a_horizontal_line() {
    let pts = [[10.0, 10.0], [50.0, 10.0]];
    let butt = stroke_polyline(&pts, false, 4.0, Join::Miter, Cap::Butt, 4.0);
    assert_eq!(bbox(&butt), [10.0, 8.0, 50.0, 12.0]);
    assert!((signed_area(&butt).abs() - 160.0).abs() < 1e-3);
    let sq = stroke_polyline(&pts, false, 4.0, Join::Miter, Cap::Square, 4.0);
    // Square caps extend by h = 2 at both ends.
    assert_eq!(bbox(&sq), [8.0, 8.0, 52.0, 12.0]);
    assert!((signed_area(&sq).abs() - 176.0).abs() < 1e-3);
}

#[test]
fn round_cap_stays_within_tolerance_of_the_circle() {
    let pts = [[10.0, 10.0], [50.0, 10.0]];
    let h = 8.0f64;
    let lines = stroke_polyline(&pts, false, 16.0, Join::Miter, Cap::Round, 4.0);
    let (a, b) = ([10.0, 10.0], [50.0, 10.0]);
    // Every vertex lies on the exact outline (distance h from the segment),
    // and every chord midpoint within tol inside it.
    for l in &lines {
        for p in [l.p0, l.p1] {
            let d = dist_to_segment([p[0] as f64, p[1] as f64], a, b);
            assert!((d - h).abs() < 1e-4, "vertex {p:?} at {d}");
        }
        let m = [
            (l.p0[0] + l.p1[0]) as f64 / 2.0,
            (l.p0[1] + l.p1[1]) as f64 / 2.0,
        ];
        let d = dist_to_segment(m, a, b);
        assert!(
            d <= h + 1e-4 && d >= h - TOL as f64 - 1e-4,
            "chord midpoint {m:?} at {d}"
        );
    }
    let exact = 40.0 * 2.0 * h + PI * h * h;
    let area = signed_area(&lines).abs();
    assert!(
        area <= exact && area > exact - 2.0 * PI * h * TOL as f64,
        "{area} vs {exact}"
    );
    assert!((5..200).contains(&lines.len()), "{}", lines.len());
}

#[test]
fn miter_tip_is_at_the_exact_position() {
    // Left turn in a y-up frame: (1,0) then (0,1); outer side is the right.
    let h = 2.0;
    let lines = stroke_polyline(
        &[[0.0, 0.0], [10.0, 0.0], [10.0, 10.0]],
        false,
        2.0 * h,
        Join::Miter,
        Cap::Butt,
        4.0,
    );
    let tip = [10.0 + h as f64, -h as f64];
    assert!(
        vertices(&lines)
            .iter()
            .any(|p| (p[0] - tip[0]).abs() < 1e-5 && (p[1] - tip[1]).abs() < 1e-5),
        "no vertex at {tip:?}"
    );
    // The covered region is the L-shaped polygon (0,-2) (12,-2) (12,10)
    // (8,10) (8,2) (0,2): 12·12 − 8·8. (The signed area differs: the inner
    // join's small lobe has the opposite winding, still non-zero.)
    let exact = 144.0 - 64.0;
    assert!((nonzero_area(&lines, 2000) - exact).abs() < 0.05);
}

/// Largest distance of any outline vertex from `pivot`.
fn reach(lines: &[strokex_stroke::Line], pivot: [f64; 2]) -> f64 {
    vertices(lines)
        .iter()
        .map(|p| ((p[0] - pivot[0]).powi(2) + (p[1] - pivot[1]).powi(2)).sqrt())
        .fold(0.0, f64::max)
}

#[test]
fn miter_limit_switches_to_bevel_exactly_at_the_svg_threshold() {
    // Two segments of length 100 meeting at the origin with interior angle φ.
    // SVG: miter drawn iff 1/sin(φ/2) <= limit.
    let h = 1.0f64;
    for limit in [1.5f32, 4.0, 10.0] {
        let phi_star = 2.0 * (1.0 / limit as f64).asin();
        for (dphi, expect_miter) in [(1e-3, true), (-1e-3, false)] {
            let phi = phi_star + dphi;
            let a = [100.0f32, 0.0];
            let c = [(100.0 * phi.cos()) as f32, (100.0 * phi.sin()) as f32];
            let pts = [a, [0.0, 0.0], c];
            let lines = stroke_polyline(&pts, false, 2.0, Join::Miter, Cap::Butt, limit);
            // The pivot's neighbourhood: vertices within 20 of the origin.
            let near: Vec<_> = lines
                .iter()
                .copied()
                .filter(|l| (l.p0[0].hypot(l.p0[1]) < 20.0) && (l.p1[0].hypot(l.p1[1]) < 20.0))
                .collect();
            let r = reach(&near, [0.0, 0.0]);
            let miter_len = h / (phi / 2.0).sin();
            if expect_miter {
                assert!(
                    (r - miter_len).abs() < 1e-3 * miter_len,
                    "limit {limit} φ {phi}: reach {r} vs {miter_len}"
                );
            } else {
                assert!(
                    r < h + 1e-4,
                    "limit {limit} φ {phi}: reach {r}, expected bevel"
                );
            }
        }
    }
}

#[test]
fn miter_clip_is_cut_at_half_limit_times_width() {
    let limit = 2.0f32;
    let phi = 0.3f64; // ratio 1/sin(0.15) ≈ 6.7 > 2
    let pts = [
        [100.0f32, 0.0],
        [0.0, 0.0],
        [(100.0 * phi.cos()) as f32, (100.0 * phi.sin()) as f32],
    ];
    let h = 1.5f64;
    let lines = stroke_polyline(
        &pts,
        false,
        2.0 * h as f32,
        Join::MiterClip,
        Cap::Butt,
        limit,
    );
    // Bisector direction (pointing away from the segments) at angle π + φ/2.
    let m = [-(phi / 2.0).cos(), -(phi / 2.0).sin()];
    let far = vertices(&lines)
        .iter()
        .map(|p| p[0] * m[0] + p[1] * m[1])
        .fold(f64::MIN, f64::max);
    assert!((far - limit as f64 * h).abs() < 1e-4, "{far}");
}

#[test]
fn round_join_vertices_lie_on_the_circle() {
    let h = 5.0f64;
    let lines = stroke_polyline(
        &[[0.0, 0.0], [30.0, 0.0], [30.0, 30.0]],
        false,
        10.0,
        Join::Round,
        Cap::Butt,
        4.0,
    );
    let pivot = [30.0, 0.0];
    let mut on_arc = 0;
    for p in vertices(&lines) {
        let d = ((p[0] - pivot[0]).powi(2) + (p[1] - pivot[1]).powi(2)).sqrt();
        // Outer quadrant (x > 30, y < 0): vertices exactly on the circle.
        if p[0] > 30.0 + 1e-3 && p[1] < -1e-3 {
            assert!((d - h).abs() < 1e-4, "{p:?}");
            on_arc += 1;
        }
    }
    assert!(on_arc >= 2, "{on_arc}");
    // Two 30×10 bars overlapping in a 5×5 square, plus the quarter disc.
    let exact = 300.0 + 300.0 - 25.0 + PI * h * h / 4.0;
    let area = nonzero_area(&lines, 4000);
    assert!(
        (area - exact).abs() < 2.0 * h * TOL as f64 + 0.05,
        "{area} vs {exact}"
    );
}

#[test]
fn zero_length_subpath_draws_dot_square_or_nothing() {
    let h = 3.0f64;
    let pts = [[5.0f32, 5.0], [5.0, 5.0]];
    let round = stroke_polyline(&pts, false, 6.0, Join::Miter, Cap::Round, 4.0);
    let a = signed_area(&round).abs();
    assert!(
        a <= PI * h * h && a > PI * h * h - 2.0 * PI * h * TOL as f64,
        "dot area {a}"
    );
    let sq = stroke_polyline(&pts, false, 6.0, Join::Miter, Cap::Square, 4.0);
    assert!((signed_area(&sq).abs() - 36.0).abs() < 1e-4);
    // Oriented along +x: the square is axis-aligned.
    assert_eq!(bbox(&sq), [2.0, 2.0, 8.0, 8.0]);
    let butt = stroke_polyline(&pts, false, 6.0, Join::Miter, Cap::Butt, 4.0);
    assert_eq!(signed_area(&butt), 0.0);
    assert_eq!(nonzero_area(&butt, 100), 0.0);
}

#[test]
fn zero_width_draws_no_lines() {
    for cap in CAPS {
        let lines = stroke_polyline(
            &[[0.0, 0.0], [10.0, 3.0], [4.0, 9.0]],
            true,
            0.0,
            Join::Round,
            cap,
            4.0,
        );
        assert!(lines.is_empty());
    }
}

#[test]
fn u_turn_joins_stay_finite() {
    let h = 2.0f64;
    let pts = [[0.0f32, 0.0], [10.0, 0.0], [0.0, 0.0]];
    for join in JOINS {
        let lines = stroke_polyline(&pts, false, 2.0 * h as f32, join, Cap::Butt, 4.0);
        assert!(all_finite(&lines));
        // Lines near the turn (the caps are at x = 0).
        let near: Vec<_> = lines
            .iter()
            .copied()
            .filter(|l| l.p0[0] > 5.0 && l.p1[0] > 5.0)
            .collect();
        let r = reach(&near, [10.0, 0.0]);
        match join {
            // Half disc around the turn.
            Join::Round => assert!((r - h).abs() < 1e-4, "{r}"),
            // The miter ratio is infinite: bevel.
            Join::Miter | Join::Bevel => assert!(r <= h + 1e-4, "{join:?} {r}"),
            // Clipped at limit·h beyond the pivot.
            Join::MiterClip => assert!((r - (4.0 * 4.0 + 1.0f64).sqrt() * h).abs() < 1e-3, "{r}"),
        }
        if join == Join::Round {
            let exact = 2.0 * h * 10.0 + PI * h * h / 2.0;
            let area = nonzero_area(&lines, 4000);
            // Chords lose at most arc length × tol of the half disc.
            assert!(
                area <= exact + 0.01 && exact - area < PI * h * TOL as f64,
                "{area} vs {exact}"
            );
        }
    }
}

#[test]
fn closed_square_is_an_annulus() {
    let h = 1.0;
    let pts = [[0.0f32, 0.0], [10.0, 0.0], [10.0, 10.0], [0.0, 10.0]];
    let lines = stroke_polyline(&pts, true, 2.0 * h, Join::Miter, Cap::Round, 4.0);
    // Outer 12×12 minus inner 8×8, miters at all four corners including the
    // closing one.
    let area = nonzero_area(&lines, 4000);
    assert!((area - (144.0 - 64.0)).abs() < 0.05, "{area}");
    assert_eq!(winding(&lines, [5.0, 5.0]), 0);
    assert_ne!(winding(&lines, [0.0, 5.0]), 0);
    assert_eq!(bbox(&lines), [-1.0, -1.0, 11.0, 11.0]);
}

#[test]
fn non_uniform_transform_maps_the_pen_to_an_ellipse() {
    // Round cap of a zero-length subpath under scale (4, 1): the dot becomes
    // an ellipse with semi-axes 4h, h; every vertex on it, chords within tol.
    let h = 2.0f64;
    let t = Transform([4.0, 0.0, 0.0, 1.0, 50.0, 50.0]);
    let enc = one_path(
        t,
        &stroke(2.0 * h as f32, Join::Round, Cap::Round),
        &[Subpath::polyline(&[[0.0, 0.0], [0.0, 0.0]], false)],
    );
    assert_watertight_enc(&enc, TOL, "ellipse");
    let lines = expand_cpu(&enc, TOL).unwrap().lines;
    for p in vertices(&lines) {
        let e = ((p[0] - 50.0) / (4.0 * h)).powi(2) + ((p[1] - 50.0) / h).powi(2);
        assert!((e - 1.0).abs() < 1e-4, "{p:?} {e}");
    }
    let exact = PI * 4.0 * h * h;
    let area = signed_area(&lines).abs();
    assert!(
        area <= exact && exact - area < 2.0 * PI * 4.0 * h * TOL as f64,
        "{area} vs {exact}"
    );
    // The tolerance holds in device space: chord sagitta against the
    // ellipse, sampled densely, is below tol.
    for l in &lines {
        for k in 1..8 {
            let s = k as f64 / 8.0;
            let q = [
                l.p0[0] as f64 + s * (l.p1[0] - l.p0[0]) as f64,
                l.p0[1] as f64 + s * (l.p1[1] - l.p0[1]) as f64,
            ];
            // Radial distance to the ellipse along the ray from the centre.
            let (dx, dy) = (q[0] - 50.0, q[1] - 50.0);
            let scale = 1.0 / ((dx / (4.0 * h)).powi(2) + (dy / h).powi(2)).sqrt();
            let gap = ((dx * scale - dx).powi(2) + (dy * scale - dy).powi(2)).sqrt();
            assert!(gap <= TOL as f64 * 1.01, "gap {gap}");
        }
    }
}

#[test]
fn fill_emits_the_source_polygon() {
    let enc = one_path(
        Transform::IDENTITY,
        &fill(),
        &[Subpath::polyline(
            &[[0.0, 0.0], [10.0, 0.0], [10.0, 5.0]],
            false,
        )],
    );
    let lines = expand_cpu(&enc, TOL).unwrap().lines;
    assert_eq!(lines.len(), 3);
    assert!((signed_area(&lines) - 25.0).abs() < 1e-6);
    assert_watertight_enc(&enc, TOL, "fill");
}
