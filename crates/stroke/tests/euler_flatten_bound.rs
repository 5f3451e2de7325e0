//! Derives [`FLATTEN_SAFETY`]: how far the §2.1 estimate of a chord's
//! distance from its curve, (1/8)(∫ √|κ| ds)², can fall short of the truth
//! on the curves the flattener meets.
//!
//! For a chord much shorter than the radius of curvature the curve is the
//! graph y(s) over the chord with y'' = κ(s) and y(0) = y(L) = 0, so the
//! true distance is max |y|. For constant curvature this gives κL²/8, the
//! estimate exactly. An Euler spiral has linear curvature: with L = 1 and
//! κ(s) = κ0 (1 - a s): curvature falling to zero at the end (a = 1) gives
//! y = κ0 (s²/2 - s³/6 - s/3), peaking at s = 1 - 1/√3 at 0.06415 κ0
//! against the estimate (2/3)² κ0 / 8 = 0.05556 κ0, a ratio of 1.1547; a
//! slight inflection near the end (a ≈ 1.09) is worse, 1.196, found by the
//! scan below; a strong one makes the estimate pessimistic. The parallel
//! curve at offset h has
//! κ_h = κ / (1 - hκ) in its own arc length ds_h = (1 - hκ) ds; within the
//! stroke's regular range (|hκ| ≤ 0.9) that bends the profile, and the test
//! scans it too. Every ratio found must stay below `FLATTEN_SAFETY`, and
//! the worst Euler spiral profile must be close to it (the constant is not
//! loose).

use strokex_stroke::euler::flatten::FLATTEN_SAFETY;

/// (true distance, estimate) for curvature `k(s)` on arc length [0, 1],
/// integrated in the small-angle limit with `n` steps.
fn ratio(k: impl Fn(f64) -> f64, n: usize) -> f64 {
    let ds = 1.0 / n as f64;
    // y'' = k with y(0) = 0, y'(0) = 0, then subtract the chord line.
    let mut y = vec![0.0f64; n + 1];
    let mut dy = 0.0;
    let mut sqrt_int = 0.0;
    for i in 0..n {
        let s = (i as f64 + 0.5) * ds;
        let kk = k(s);
        sqrt_int += kk.abs().sqrt() * ds;
        // Exact for piecewise constant curvature on the step.
        y[i + 1] = y[i] + dy * ds + 0.5 * kk * ds * ds;
        dy += kk * ds;
    }
    let end = y[n];
    let dev = (0..=n)
        .map(|i| (y[i] - end * i as f64 / n as f64).abs())
        .fold(0.0, f64::max);
    dev / (sqrt_int * sqrt_int / 8.0)
}

#[test]
fn constant_curvature_is_exact() {
    let r = ratio(|_| 0.3, 4000);
    assert!((r - 1.0).abs() < 1e-4, "{r}");
}

#[test]
fn euler_spiral_worst_case_sets_the_safety_factor() {
    // Falling to zero at the end (a = 1), in closed form: y = κ0 (s²/2 -
    // s³/6 - s/3) peaks at s = 1 - 1/√3.
    let s = 1.0 - 1.0 / 3f64.sqrt();
    let ymax = (s * s / 2.0 - s * s * s / 6.0 - s / 3.0).abs();
    let exact = ymax / ((2.0f64 / 3.0).powi(2) / 8.0);
    assert!((exact - 1.1547).abs() < 1e-4, "{exact}");
    assert!((ratio(|s| 1.0 - s, 4000) - exact).abs() < 1e-3);
    // All linear profiles: a ∈ [0, 2] (a > 1 inflects inside the chord).
    let mut worst = (0.0, 0.0);
    for i in 0..=2000 {
        let a = 2.0 * i as f64 / 2000.0;
        let r = ratio(|s| 1.0 - a * s, 4000);
        if r > worst.0 {
            worst = (r, a);
        }
    }
    println!("worst ratio {:.5} at a = {:.3}", worst.0, worst.1);
    // A slight inflection near the end is worse than none: the small
    // negative lobe adds little to ∫√|κ| but keeps bending the curve away.
    assert!(worst.1 > 1.0 && worst.1 < 1.2, "worst at a = {}", worst.1);
    assert!(
        worst.0 <= FLATTEN_SAFETY as f64,
        "{} > {FLATTEN_SAFETY}",
        worst.0
    );
    assert!(
        FLATTEN_SAFETY as f64 - worst.0 < 0.01,
        "FLATTEN_SAFETY is loose"
    );
}

#[test]
fn parallel_curve_profiles_stay_within_the_safety_factor() {
    // κ(s) = 1 - a s on the spiral; offset with h κ(0) = b. In the offset's
    // own arc length the curvature is κ/(1 - hκ); resample it on a uniform
    // s_h grid.
    let mut worst: (f64, f64, f64) = (0.0, 0.0, 0.0);
    for ia in 0..=40 {
        let a = ia as f64 / 20.0;
        for ib in -18..=18 {
            let b = ib as f64 * 0.05;
            let n = 4000;
            // s_h(s) = ∫ (1 - b(1 - a s)) ds
            let sh = |s: f64| s - b * (s - a * s * s / 2.0);
            let total = sh(1.0);
            let kh = |t: f64| {
                // invert s_h(s) = t·total by bisection
                let (mut lo, mut hi) = (0.0, 1.0);
                for _ in 0..60 {
                    let m = 0.5 * (lo + hi);
                    if sh(m) < t * total {
                        lo = m
                    } else {
                        hi = m
                    }
                }
                let k = 1.0 - a * lo;
                k / (1.0 - b * k) * total
            };
            let r = ratio(kh, n);
            if r > worst.0 {
                worst = (r, a, b);
            }
        }
    }
    println!(
        "worst parallel-curve ratio {:.5} at a = {}, h·κ0 = {}",
        worst.0, worst.1, worst.2
    );
    assert!(worst.0 <= FLATTEN_SAFETY as f64, "{worst:?}");
}

/// The range bound of `range_safety`: for curvature within [1, R] the worst
/// profile is R on a centred band of width w and 1 elsewhere. At the
/// centre the true distance is (1 + (R - 1)(2w - w²))/8 and the estimate
/// (1 + w(√R - 1))²/8; their ratio peaks at w = 1/(1 + √R), where it is
/// exactly (1 + √R)/2. Checked against a numeric scan of band profiles
/// (width and position), and against random piecewise-linear profiles in
/// [1, R], none of which may exceed it.
#[test]
fn range_bound_is_the_band_profile() {
    use strokex_stroke::euler::flatten::range_safety;
    for r in [1.2f64, 1.5, 1.96, 2.0, 4.0, 8.0, 32.0] {
        let formula = 0.5 * (1.0 + r.sqrt());
        assert!((range_safety(1.0, r as f32) as f64 - formula).abs() < 1e-5);
        assert!((range_safety(-(r as f32), -1.0) as f64 - formula).abs() < 1e-5);
        let mut best: f64 = 0.0;
        for wi in 1..40 {
            let w = wi as f64 / 40.0;
            for ci in 0..=10 {
                let c = w / 2.0 + (1.0 - w) * ci as f64 / 10.0;
                let k = |s: f64| if (s - c).abs() <= w / 2.0 { r } else { 1.0 };
                best = best.max(ratio(k, 2000));
            }
        }
        assert!(
            best <= formula * (1.0 + 2e-3),
            "R {r}: scan {best} > {formula}"
        );
        assert!(
            best >= formula * 0.98,
            "R {r}: scan {best} well below {formula}"
        );
        // Random piecewise-linear profiles (4 knots) within [1, R].
        let mut seed = 0x9E37_79B9_7F4A_7C15u64 ^ r.to_bits();
        let mut rnd = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        for _ in 0..200 {
            let knots: Vec<f64> = (0..5).map(|_| 1.0 + (r - 1.0) * rnd()).collect();
            let k = |s: f64| {
                let x = s * 4.0;
                let i = (x.floor() as usize).min(3);
                let f = x - i as f64;
                knots[i] * (1.0 - f) + knots[i + 1] * f
            };
            let got = ratio(k, 1000);
            assert!(
                got <= formula * (1.0 + 2e-3),
                "R {r}: {got} > {formula} for {knots:?}"
            );
        }
    }
    assert!(range_safety(-1.0, 1.0).is_infinite());
    assert!(range_safety(0.0, 1.0).is_infinite());
    // The acceptance threshold used by the flattener: R ≤ 1.96.
    assert!(range_safety(1.0, 1.96) <= FLATTEN_SAFETY);
}
