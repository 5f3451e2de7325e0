//! Checks of the f64 oracle itself: the parallel-curve derivation, the
//! sampling bound, the certified Hausdorff distance, the grid index, the
//! n_opt integral and Wang's flattening bound.

mod oracle;

use oracle::cases::{case_from_seed, cases, Rng};
use oracle::exact::{outline, sample_offset, Cap, Cubic};
use oracle::flatten::flatten_bezier;
use oracle::geom::{dist_point_seg, polyline_segs, v2, Seg, V2};
use oracle::hausdorff::{hausdorff, SegIndex};
use oracle::nopt::{integrate, n_opt, sqrt_curvature_integral};

fn quarter_circle(r: f64) -> Cubic {
    // Standard cubic approximation of a quarter circle, k = 4/3·tan(π/8).
    let k = 4.0 / 3.0 * (std::f64::consts::PI / 8.0).tan() * r;
    Cubic::new([v2(r, 0.0), v2(r, k), v2(k, r), v2(0.0, r)])
}

/// κ_h = κ/(1 − hκ) and speed |p'|(1 − hκ), recomputed by central finite
/// differences of the offset points themselves.
#[test]
fn parallel_curve_curvature_matches_finite_differences() {
    for case in cases(7_000, 200) {
        let c = case.cubic;
        for &h in &[case.h, -case.h] {
            for i in 1..20 {
                let t = i as f64 / 20.0;
                // Central differences with one Richardson step (error
                // O(dt^4)), so high-curvature points are resolved too.
                let fd = |dt: f64| {
                    let a = c.offset_point(t - dt, h);
                    let b = c.offset_point(t, h);
                    let d = c.offset_point(t + dt, h);
                    ((d - a) * (0.5 / dt), (d - b * 2.0 + a) * (1.0 / (dt * dt)))
                };
                let (v1, a1) = fd(1e-3);
                let (v2_, a2) = fd(5e-4);
                let v = (v2_ * 4.0 - v1) * (1.0 / 3.0);
                let acc = (a2 * 4.0 - a1) * (1.0 / 3.0);
                let speed_fd = v.len();
                let k_fd = v.cross(acc) / speed_fd.powi(3);
                let k = c.offset_curvature(t, h);
                let s = c.offset_speed(t, h);
                assert!(
                    (s - speed_fd).abs() <= 1e-5 * s.max(1.0),
                    "speed {s} vs fd {speed_fd}: {}",
                    case.describe()
                );
                assert!(
                    (k - k_fd).abs() <= 1e-3 * k.abs().max(1e-2),
                    "curvature {k} vs fd {k_fd} at t={t} h={h}: {}",
                    case.describe()
                );
            }
        }
    }
}

#[test]
fn tangent_uses_limit_direction_where_derivative_vanishes() {
    // p0 = p1: p'(0) = 0, the curve leaves along p2 − p0.
    let c = Cubic::new([v2(0.0, 0.0), v2(0.0, 0.0), v2(10.0, 5.0), v2(20.0, 0.0)]);
    let t = c.tangent(0.0).unwrap();
    let want = v2(10.0, 5.0).normalize();
    assert!((t - want).len() < 1e-12, "{t:?} vs {want:?}");
    // p2 = p3: arrives along p3 − p1.
    let c = Cubic::new([v2(0.0, 0.0), v2(5.0, 8.0), v2(20.0, 0.0), v2(20.0, 0.0)]);
    let t = c.tangent(1.0).unwrap();
    let want = v2(15.0, -8.0).normalize();
    assert!((t - want).len() < 1e-12, "{t:?} vs {want:?}");
    // A point has no direction.
    let p = v2(3.0, 4.0);
    assert!(Cubic::new([p; 4]).tangent(0.5).is_none());
}

/// The sampled parallel curve is within eps of a 100× finer sampling.
#[test]
fn sampling_error_is_within_eps() {
    for case in cases(8_000, 60) {
        for &eps in &[0.0025, 0.0005] {
            for &h in &[case.h, -case.h] {
                let coarse = sample_offset(&case.cubic, h, eps);
                let fine = sample_offset(&case.cubic, h, eps / 100.0);
                assert_eq!(coarse.forced, 0, "{}", case.describe());
                assert_eq!(fine.forced, 0, "{}", case.describe());
                let hd = hausdorff(
                    &polyline_segs(&coarse.pts),
                    &polyline_segs(&fine.pts),
                    eps / 100.0,
                );
                assert!(
                    hd.lower() <= eps * 1.011,
                    "sampling error {} > eps {eps}: {}",
                    hd.lower(),
                    case.describe()
                );
            }
        }
    }
}

/// An inscribed regular n-gon is at Hausdorff distance exactly the sagitta
/// r(1 − cos(π/n)) from its circle.
#[test]
fn hausdorff_of_inscribed_polygon_is_the_sagitta() {
    let poly = |n: usize, r: f64, phase: f64| -> Vec<Seg> {
        let pts: Vec<V2> = (0..=n)
            .map(|i| {
                let a = phase + std::f64::consts::TAU * i as f64 / n as f64;
                v2(r * a.cos(), r * a.sin())
            })
            .collect();
        polyline_segs(&pts)
    };
    for &(n, r) in &[(12usize, 10.0), (40, 50.0), (7, 3.0)] {
        // The circle, as a 20000-gon: itself within r(1 − cos(π/20000)).
        let circle = poly(20_000, r, 0.0);
        let fine_err = r * (1.0 - (std::f64::consts::PI / 20_000.0).cos());
        let want = r * (1.0 - (std::f64::consts::PI / n as f64).cos());
        let eps = 1e-4;
        let hd = hausdorff(&poly(n, r, 0.3), &circle, eps);
        assert!(hd.lower() <= want + fine_err + 1e-9, "{hd:?} want {want}");
        assert!(hd.upper() + fine_err >= want - 1e-9, "{hd:?} want {want}");
        assert!(hd.upper() - hd.lower() <= eps + 1e-12, "{hd:?}");
        // The polygon lies inside: every polygon point is within the sagitta;
        // circle points near vertices are 0 away, midpoints-of-arc are `want`.
        assert!((hd.exact_to_soup.lower - want).abs() <= fine_err + eps);
    }
}

/// A soup missing a piece of the outline is far from it in the
/// exact → soup direction only; a stray segment only in the other.
#[test]
fn hausdorff_sees_both_directions() {
    let c = quarter_circle(40.0);
    let out = outline(&c, 5.0, Cap::Butt, 1e-3);
    let mut missing = out.segs.clone();
    let removed = missing.remove(missing.len() / 4);
    let hd = hausdorff(&missing, &out.segs, 1e-4);
    assert!(hd.soup_to_exact.upper < 1e-9, "{hd:?}");
    // The gap's midpoint is half the removed segment's length from the rest.
    let half = 0.5 * (removed.1 - removed.0).len();
    assert!(
        (hd.exact_to_soup.lower - half).abs() < 1e-3 * half + 1e-4,
        "{hd:?} {half}"
    );
    let mut stray = out.segs.clone();
    stray.push((v2(100.0, 100.0), v2(101.0, 100.0)));
    let hd = hausdorff(&stray, &out.segs, 1e-4);
    assert!(hd.exact_to_soup.upper < 1e-9, "{hd:?}");
    assert!(hd.soup_to_exact.lower > 50.0, "{hd:?}");
}

#[test]
fn grid_nearest_matches_brute_force() {
    let mut rng = Rng::new(42);
    for round in 0..20 {
        let n = 1 + (rng.next_u64() % 300) as usize;
        let span = if round % 2 == 0 { 100.0 } else { 3.0 };
        let segs: Vec<Seg> = (0..n)
            .map(|_| {
                let a = v2(rng.range(0.0, span), rng.range(0.0, span));
                let l = rng.range(0.0, span * if round % 3 == 0 { 1.0 } else { 0.05 });
                let ang = rng.range(0.0, 6.3);
                (a, a + v2(ang.cos(), ang.sin()) * l)
            })
            .collect();
        let idx = SegIndex::new(&segs);
        for _ in 0..200 {
            // Include points far outside the grid.
            let p = v2(rng.range(-span, 2.0 * span), rng.range(-span, 2.0 * span));
            let brute = segs
                .iter()
                .map(|&s| dist_point_seg(p, s))
                .fold(f64::INFINITY, f64::min);
            let (d, i) = idx.nearest(p);
            assert_eq!(d, brute, "round {round} p {p:?}");
            assert_eq!(dist_point_seg(p, segs[i]), d);
        }
    }
}

/// The derivation behind n_opt (§2.1): for an arc, the exact chord count
/// sκ / (2·acos(1 − dκ)) is approached from below by the small-angle count
/// s·√(κ/(8d)), which is conservative (never smaller), ratio → 1 as d → 0.
#[test]
fn small_angle_line_count_is_conservative_and_tight() {
    let s = 10.0f64;
    for &k in &[0.01f64, 0.1, 1.0] {
        let mut prev = f64::INFINITY;
        for &d in &[0.5f64, 0.1, 0.01, 1e-4, 1e-6] {
            if d * k >= 1.0 {
                continue;
            }
            let exact = s * k / (2.0 * (1.0 - d * k).acos());
            let approx = s * (k / (8.0 * d)).sqrt();
            let ratio = approx / exact;
            assert!(ratio >= 1.0 - 1e-12, "k={k} d={d} ratio {ratio}");
            assert!(ratio <= prev + 1e-12, "ratio should decrease toward 1");
            prev = ratio;
        }
        assert!(prev - 1.0 < 1e-3, "k={k}: ratio at small d {prev}");
    }
}

/// n_opt of a quarter circle of radius R at offsets ±h: each side is an arc
/// of radius R ± h, angle π/2, so ∫√κ ds = (π/2)·√(R ± h).
#[test]
fn n_opt_of_quarter_circle_matches_closed_form() {
    let (r, h, tol) = (50.0f64, 8.0f64, 0.25f64);
    let c = quarter_circle(r);
    let want = std::f64::consts::FRAC_PI_2 * ((r + h).sqrt() + (r - h).sqrt()) / (8.0 * tol).sqrt();
    let got = n_opt(&c, h, tol);
    // The cubic's radius deviates from R by < 3e-4 relative.
    assert!((got - want).abs() < 1e-3 * want, "{got} vs {want}");
}

#[test]
fn n_opt_integral_converges() {
    assert!((integrate(|t| t.powi(8), 4) - 1.0 / 9.0).abs() < 1e-12);
    for case in cases(9_000, 100) {
        for &h in &[case.h, -case.h] {
            let a = sqrt_curvature_integral(&case.cubic, h, 256);
            let b = sqrt_curvature_integral(&case.cubic, h, 2048);
            assert!(
                (a - b).abs() <= 1e-4 * b.max(1.0),
                "{a} vs {b}: {}",
                case.describe()
            );
        }
    }
}

/// Wang-flattened cubics are within tol of the curve (h = 0 "offset").
#[test]
fn wang_flattening_is_within_tolerance() {
    for case in cases(10_000, 100) {
        for &tol in &[1.0, 0.25, 0.05] {
            let mut soup = Vec::new();
            flatten_bezier(&case.cubic.p, tol, &mut soup);
            let exact = sample_offset(&case.cubic, 0.0, tol / 100.0);
            let hd = hausdorff(&soup, &polyline_segs(&exact.pts), tol / 100.0);
            assert!(
                hd.upper() + tol / 100.0 <= tol,
                "{hd:?} at tol {tol}: {}",
                case.describe()
            );
        }
    }
}

#[test]
fn cases_respect_radius_of_curvature_and_reproduce() {
    for case in cases(11_000, 300) {
        assert!(case.h < case.r_min, "{}", case.describe());
        assert!(case.h > 0.0 && case.h <= 25.0);
        let again = case_from_seed(case.seed);
        assert_eq!(again.cubic, case.cubic);
        assert_eq!(again.h, case.h);
        // Sampled offset curvature stays bounded: no cusp on either side.
        for i in 0..=200 {
            let t = i as f64 / 200.0;
            let k = case.cubic.curvature(t);
            assert!(1.0 - case.h * k.abs() > 0.0, "{}", case.describe());
        }
    }
}

/// The branch-and-bound bracket agrees with brute force: dense samples of
/// both soups (spacing tol/50) against each other's segments, exhaustively.
#[test]
fn bracket_matches_brute_force_on_a_peer_soup() {
    use oracle::peers::kurbo_cubic;
    let tol = 0.25;
    for case in cases(12_000, 4) {
        let soup = kurbo_cubic(&case.cubic, case.width(), case.cap, tol);
        let eps = tol / 100.0;
        let exact = outline(&case.cubic, case.h, case.cap, eps);
        let hd = hausdorff(&soup, &exact.segs, eps);
        let step = tol / 50.0;
        let brute_dir = |from: &[Seg], to: &[Seg]| {
            let mut worst = 0.0f64;
            for &(a, b) in from {
                let n = ((b - a).len() / step).ceil().max(1.0) as usize;
                for i in 0..=n {
                    let p = a.lerp(b, i as f64 / n as f64);
                    let d = to
                        .iter()
                        .map(|&s| dist_point_seg(p, s))
                        .fold(f64::INFINITY, f64::min);
                    worst = worst.max(d);
                }
            }
            worst
        };
        let b1 = brute_dir(&soup, &exact.segs);
        let b2 = brute_dir(&exact.segs, &soup);
        // Brute force samples are real distances (≤ the true sup, so ≤ upper)
        // and miss the sup by at most step/2 (Lipschitz), so ≥ lower − step/2.
        for (b, br, name) in [
            (hd.soup_to_exact, b1, "soup→exact"),
            (hd.exact_to_soup, b2, "exact→soup"),
        ] {
            assert!(
                br <= b.upper + 1e-12,
                "{name}: brute {br} > {b:?}: {}",
                case.describe()
            );
            assert!(
                br >= b.lower - step / 2.0 - 1e-12,
                "{name}: brute {br} < {b:?}: {}",
                case.describe()
            );
        }
    }
}

/// n_opt is the right yardstick: a greedy chord flattening of the exact
/// parallel curves (longest chord whose sagitta over the dense samples is
/// ≤ tol; greedy is optimal for chords on convex pieces) needs about n_opt
/// lines — the small-angle count is conservative, and each side adds at most
/// one partial line per convex piece.
#[test]
fn greedy_chord_flattening_needs_about_n_opt_lines() {
    let tol = 0.25;
    let mut ratios = Vec::new();
    for case in cases(13_000, 200) {
        let nopt = n_opt(&case.cubic, case.h, tol);
        if nopt < 4.0 {
            continue;
        }
        let mut count = 0usize;
        for &h in &[case.h, -case.h] {
            let pts = sample_offset(&case.cubic, h, tol / 200.0).pts;
            let mut i = 0;
            while i + 1 < pts.len() {
                let mut j = i + 1;
                while j + 1 < pts.len() {
                    let chord = (pts[i], pts[j + 1]);
                    if pts[i + 1..=j]
                        .iter()
                        .any(|&p| dist_point_seg(p, chord) > tol)
                    {
                        break;
                    }
                    j += 1;
                }
                count += 1;
                i = j;
            }
        }
        ratios.push(count as f64 / nopt);
    }
    let s = oracle::stats::summarize(&ratios).unwrap();
    println!("greedy chord lines / n_opt (n_opt >= 4): {s}");
    assert!(s.median >= 0.9 && s.median <= 1.15, "{s}");
    assert!(s.min >= 0.75, "{s}");
}
