//! The §4.2 subdivision-density integral, its §4.3 approximation and
//! inverse, and the derivation of the Euler-spiral → F mapping (the paper's
//! gap), all re-checked numerically.

mod core_util;
use core_util::Rng;
use strokex_stroke::euler::density::{
    espc_int_approx, espc_int_exact, espc_int_inv, espc_int_inv_approx, X1, X2, X3,
};

/// ∫_0^x √|1 - u²| du by composite Simpson in f64, splitting at u = 1 where
/// the integrand has a square-root kink.
fn f_numeric(x: f64) -> f64 {
    fn simpson(a: f64, b: f64, n: usize) -> f64 {
        let h = (b - a) / n as f64;
        let g = |u: f64| (1.0 - u * u).abs().sqrt();
        let mut s = g(a) + g(b);
        for i in 1..n {
            s += g(a + h * i as f64) * if i % 2 == 1 { 4.0 } else { 2.0 };
        }
        s * h / 3.0
    }
    let a = x.abs();
    let v = if a <= 1.0 {
        simpson(0.0, a, 20000)
    } else {
        simpson(0.0, 1.0, 20000) + simpson(1.0, a, 20000)
    };
    v.copysign(x)
}

#[test]
fn closed_form_matches_quadrature() {
    for i in -40..=40 {
        let x = i as f64 * 0.1;
        let exact = espc_int_exact(x as f32) as f64;
        let num = f_numeric(x);
        assert!(
            (exact - num).abs() < 2e-6 * (1.0 + num.abs()),
            "x={x}: {exact} vs {num}"
        );
    }
    // The paper's printed x ≥ 1 case, ½(x√(x²-1) - acosh x + π/4), is off by
    // π/8 at x = 1 (discontinuous); ours is continuous.
    let printed =
        |x: f64| 0.5 * (x * (x * x - 1.0).sqrt() - x.acosh() + std::f64::consts::FRAC_PI_4);
    assert!((printed(1.0) - f_numeric(1.0)).abs() > 0.3);
    let below = espc_int_exact(1.0 - 1e-6);
    let above = espc_int_exact(1.0 + 1e-6);
    assert!((below - above).abs() < 1e-5);
}

/// Measured worst relative error of the approximation over (0, 20]: 1.18%
/// near x = 2.78 (the paper says "approximately 6%"; our measurement with
/// the continuous √8/3 reading of the second piece is smaller).
const APPROX_WORST_REL: f64 = 0.0125;

#[test]
fn approximation_error_and_continuity() {
    let mut worst: f64 = 0.0;
    let mut at = 0.0;
    for i in 1..=4000 {
        let x = i as f64 * 0.005;
        let a = espc_int_approx(x as f32) as f64;
        let e = f_numeric(x.min(20.0));
        let rel = (a - e).abs() / e;
        if rel > worst {
            worst = rel;
            at = x;
        }
        // Odd symmetry.
        assert_eq!(espc_int_approx(-(x as f32)), -espc_int_approx(x as f32));
    }
    println!("worst relative error of the §4.3 approximation: {worst:.4} at x = {at}");
    assert!(worst < APPROX_WORST_REL, "worst {worst} at {at}");
    assert!(worst > 0.01, "suspiciously exact: {worst}");
    for xb in [X1, X2, X3] {
        let lo = espc_int_approx(xb * (1.0 - 1e-6));
        let hi = espc_int_approx(xb);
        assert!((lo - hi).abs() < 2e-5, "jump at {xb}: {lo} vs {hi}");
    }
    // Monotone (so the inverse is well defined).
    let mut last = espc_int_approx(-7.0);
    for i in -6000..=6000 {
        let y = espc_int_approx(i as f32 * 0.001);
        assert!(y >= last, "not monotone at {}", i as f32 * 0.001);
        last = y;
    }
}

#[test]
fn inverse_round_trip() {
    let mut worst: f32 = 0.0;
    for i in -6000..=6000 {
        let x = i as f32 * 0.001;
        let back = espc_int_inv_approx(espc_int_approx(x));
        worst = worst.max((back - x).abs());
    }
    println!("inverse round trip worst |Δx| on [-6, 6]: {worst:e}");
    // Near x = 1 the slope of F is 0, so x is only determined to about
    // (ulp(π/4))^(2/3) ≈ 3e-5 there.
    assert!(worst < 1e-4, "{worst}");
    // Away from the flat point the round trip is ulp-accurate.
    for x in [-3.0f32, -0.5, 0.1, 0.7, 1.6, 2.5, 5.0] {
        let back = espc_int_inv_approx(espc_int_approx(x));
        assert!((back - x).abs() < 2e-6 * x.abs().max(1.0), "{x} -> {back}");
    }
}

/// The mapping derivation: for κ(s) = a s + b on [0, L] and offset h along
/// the left normal, ∫ √|κ_h| ds_h over the parallel curve equals
/// |F(u1) - F(u0)| / (4 |h|^1.5 |a|) with u = 2hκ - 1. The left side is
/// measured directly on a densely sampled parallel curve (turning angle and
/// length of its polyline), not from the formula κ_h = κ/(1 - hκ).
#[test]
fn offset_density_mapping_matches_direct_integration() {
    let mut rng = Rng(0x1234_5678_9abc_def1);
    for case in 0..40 {
        let len = rng.range(0.5, 3.0);
        let a = rng.range(-2.0, 2.0);
        let b = rng.range(-1.5, 1.5);
        let h = rng.range(-1.2, 1.2);
        if a.abs() < 0.05 || h.abs() < 0.05 {
            continue;
        }
        // Dense parallel curve polyline: integrate the spiral (midpoint rule
        // on the angle, fine steps) and offset along (-sin φ, cos φ).
        let n = 40000;
        let ds = len / n as f64;
        let (mut x, mut y) = (0.0f64, 0.0f64);
        let mut pts = Vec::with_capacity(n + 1);
        for i in 0..=n {
            let s = i as f64 * ds;
            let phi = 0.5 * a * s * s + b * s;
            pts.push((x - h * phi.sin(), y + h * phi.cos()));
            let sm = s + 0.5 * ds;
            let pm = 0.5 * a * sm * sm + b * sm;
            x += ds * pm.cos();
            y += ds * pm.sin();
        }
        let mut direct = 0.0;
        for i in 1..n {
            let (p0, p1, p2) = (pts[i - 1], pts[i], pts[i + 1]);
            let d1 = (p1.0 - p0.0, p1.1 - p0.1);
            let d2 = (p2.0 - p1.0, p2.1 - p1.1);
            let l1 = d1.0.hypot(d1.1);
            let l2 = d2.0.hypot(d2.1);
            if l1 == 0.0 || l2 == 0.0 {
                continue;
            }
            let mut turn = (d1.0 * d2.1 - d1.1 * d2.0)
                .atan2(d1.0 * d2.0 + d1.1 * d2.1)
                .abs();
            // At the parallel curve's cusp the polyline reverses: that is a
            // turn of π concentrated in a point, which the smooth density
            // does not count (it is a measure-zero point of the integral).
            if turn > 3.0 {
                turn = 0.0;
            }
            direct += (turn * 0.5 * (l1 + l2)).sqrt();
        }
        let k0 = b;
        let k1 = a * len + b;
        let u0 = 2.0 * h * k0 - 1.0;
        let u1 = 2.0 * h * k1 - 1.0;
        let closed = (f_numeric(u1) - f_numeric(u0)).abs() / (4.0 * h.abs().powf(1.5) * a.abs());
        let rel = (direct - closed).abs() / closed.max(1e-9);
        assert!(
            rel < 0.01,
            "case {case}: L={len} a={a} b={b} h={h}: direct {direct} closed {closed}"
        );
    }
}

/// Why the flattener inverts the closed form rather than the approximation:
/// over short ranges the approximation's differences are off by several
/// percent (the chords would cover that much more integral than planned),
/// while `espc_int_inv` (approximate inverse + Newton on the closed form)
/// recovers the closed form's inverse.
#[test]
fn differences_of_the_approximation_and_the_refined_inverse() {
    let mut worst: (f64, f64) = (1.0, 0.0);
    for i in 0..6000 {
        let a = i as f64 / 1000.0;
        let b = a + 0.05;
        let exact = f_numeric(b) - f_numeric(a);
        let approx = (espc_int_approx(b as f32) - espc_int_approx(a as f32)) as f64;
        if approx > 1e-6 {
            let r = exact / approx;
            if r > worst.0 {
                worst = (r, a);
            }
        }
    }
    println!(
        "worst (exact / approximate) integral over a 0.05 window: {:.4} at x = {:.3}",
        worst.0, worst.1
    );
    assert!(
        worst.0 > 1.03,
        "the approximation is better than expected: {worst:?}"
    );
    let mut worst_inv: f32 = 0.0;
    for i in -6000..=6000 {
        let x = i as f32 / 1000.0;
        let back = espc_int_inv(espc_int_exact(x));
        // Near |x| = 1 F is flat (F' → 0), so x is ill-conditioned in y;
        // compare in y there instead.
        let err = if (x.abs() - 1.0).abs() < 0.05 {
            (espc_int_exact(back) - espc_int_exact(x)).abs()
        } else {
            (back - x).abs() / x.abs().max(1.0)
        };
        worst_inv = worst_inv.max(err);
    }
    println!("espc_int_inv round trip worst error {worst_inv:e}");
    assert!(worst_inv < 2e-5, "{worst_inv}");
}
