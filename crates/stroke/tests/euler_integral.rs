//! The f32 Euler-spiral position integral (composite Gauss–Legendre) and
//! segment evaluation against f64 adaptive Simpson quadrature.

mod core_util;
use core_util::Rng;
use strokex_stroke::euler::integral::spiral_integral;
use strokex_stroke::euler::{EulerSeg, Vec2};

fn simpson64(c: f64, k0: f64, k1: f64, a: f64, b: f64) -> (f64, f64) {
    let n = 4000;
    let h = (b - a) / n as f64;
    let f = |u: f64| {
        let th = c + k0 * u + 0.5 * k1 * u * u;
        (th.cos(), th.sin())
    };
    let (mut x, mut y) = (0.0, 0.0);
    for i in 0..=n {
        let w = if i == 0 || i == n {
            1.0
        } else if i % 2 == 1 {
            4.0
        } else {
            2.0
        };
        let (cx, cy) = f(a + h * i as f64);
        x += w * cx;
        y += w * cy;
    }
    (x * h / 3.0, y * h / 3.0)
}

#[test]
fn integral_matches_quadrature() {
    let mut rng = Rng(99);
    let mut worst: f64 = 0.0;
    for _ in 0..500 {
        // The whole range the code can produce: |k0| <= 2π and |k1| up to
        // the Hermite polynomial's value at |th| = π (about 60).
        let c = rng.range(-3.0, 3.0);
        let k0 = rng.range(-6.3, 6.3);
        let k1 = rng.range(-60.0, 60.0);
        let a = rng.range(-0.5, 0.5);
        let b = rng.range(a, 0.5);
        let v = spiral_integral(c as f32, k0 as f32, k1 as f32, a as f32, b as f32);
        let (x, y) = simpson64(c, k0, k1, a, b);
        let err = (v.x as f64 - x).hypot(v.y as f64 - y);
        worst = worst.max(err);
    }
    println!("worst |Δ| of the f32 spiral integral: {worst:e}");
    // f32 rounding of a sum of up to 80 terms of magnitude ≤ 1/80.
    assert!(worst < 2e-6, "{worst:e}");
}

#[test]
fn segment_eval_matches_quadrature() {
    let mut rng = Rng(7);
    for _ in 0..200 {
        let p0 = Vec2::new(
            rng.range(-100.0, 100.0) as f32,
            rng.range(-100.0, 100.0) as f32,
        );
        let p1 = Vec2::new(
            rng.range(-100.0, 100.0) as f32,
            rng.range(-100.0, 100.0) as f32,
        );
        let chord = p1 - p0;
        let ca = chord.atan2();
        let th0 = rng.range(-1.4, 1.4) as f32;
        let th1 = rng.range(-1.4, 1.4) as f32;
        let tan0 = Vec2::from_angle(ca - th0);
        let tan1 = Vec2::from_angle(ca + th1);
        let es = EulerSeg::from_tangents(p0, p1, tan0, tan1, 0.0, 1.0);
        let len = es.arc_length() as f64;
        assert!(len >= chord.length() as f64 * 0.999);
        // Independent f64 evaluation: normalized angle from the stored k0,
        // k1, c; map through the frame.
        let (c, k0, k1) = (es.c as f64, es.k0 as f64, es.k1 as f64);
        let (fx, fy) = (es.frame.x as f64, es.frame.y as f64);
        for i in 0..=10 {
            let s = i as f64 / 10.0;
            let (ix, iy) = simpson64(c, k0, k1, -0.5, s - 0.5);
            let ex = p0.x as f64 + fx * ix - fy * iy;
            let ey = p0.y as f64 + fx * iy + fy * ix;
            let q = es.eval(s as f32);
            let err = (q.x as f64 - ex).hypot(q.y as f64 - ey);
            assert!(err < 2e-5 * len.max(1.0), "s={s}: {err}");
        }
        assert_eq!(es.eval(0.0), p0);
        assert_eq!(es.eval(1.0), p1);
        // The spiral's own end tangents match the requested ones (Hermite
        // residual ≤ 2e-6 rad plus f32 rounding).
        let t0 = es.tangent(1e-7);
        let t1 = es.tangent(1.0 - 1e-7);
        assert!(t0.cross(tan0).abs() < 1e-4 && t0.dot(tan0) > 0.0);
        assert!(t1.cross(tan1).abs() < 1e-4 && t1.dot(tan1) > 0.0);
        // Arc length: polyline length of the f64 curve.
        let mut poly = 0.0;
        let mut last = (p0.x as f64, p0.y as f64);
        for i in 1..=200 {
            let q = es.eval(i as f32 / 200.0);
            poly += (q.x as f64 - last.0).hypot(q.y as f64 - last.1);
            last = (q.x as f64, q.y as f64);
        }
        assert!((poly - len).abs() < 1e-3 * len, "poly {poly} vs {len}");
        // Subsegment: same curve.
        let sub = es.subsegment(0.25, 0.75);
        for i in 0..=8 {
            let s = i as f32 / 8.0;
            let a = sub.eval(s);
            let b = es.eval(0.25 + 0.5 * s);
            assert!((a - b).length() < 1e-4 * len.max(1.0) as f32, "sub at {s}");
        }
        assert!((sub.arc_length() as f64 - 0.5 * len).abs() < 1e-4 * len);
    }
}
