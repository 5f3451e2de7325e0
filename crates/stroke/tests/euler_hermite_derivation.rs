//! Derivation of the geometric Hermite polynomial (paper §7.2 gives none).
//!
//! Problem: on the unit-arc-length spiral θ(u) = c + k0 u + k1 u²/2,
//! u ∈ [-1/2, 1/2], find k0, k1, c with θ(-1/2) = -th0, θ(1/2) = th1 and
//! the chord ∫ exp(iθ) du parallel to the x axis (the chord direction).
//! k0 = th0 + th1 and c = th1 - k0/2 - k1/8 follow exactly; k1 solves
//! g(k1) = Im ∫ exp(iθ) du = 0, done here in f64 by Newton with a numeric
//! derivative and a 5-point Gauss–Legendre integral on 64 pieces. The exact
//! k1 is then fitted by least squares to d · Σ a_ij σ^(2i) d^(2j),
//! 2i + 2j ≤ 6 (σ = th0 + th1, d = th1 - th0; the symmetries make all other
//! terms vanish, which the test also checks), and the result must equal the
//! constants in `strokex_stroke::euler::hermite::K1_COEFFS`.

use strokex_stroke::euler::cubic::CHORD_TO_ARC_MAX;
use strokex_stroke::euler::hermite::{self, ANGLE_FIT_MAX, K1_COEFFS};
use strokex_stroke::euler::integral::spiral_integral;

const GL_X: [f64; 5] = [
    -0.906_179_845_938_664,
    -0.538_469_310_105_683,
    0.0,
    0.538_469_310_105_683,
    0.906_179_845_938_664,
];
const GL_W: [f64; 5] = [
    0.236_926_885_056_189,
    0.478_628_670_499_366,
    0.568_888_888_888_889,
    0.478_628_670_499_366,
    0.236_926_885_056_189,
];

/// ∫_{-1/2}^{1/2} exp(i(c + k0 u + k1 u²/2)) du in f64.
fn integ64(c: f64, k0: f64, k1: f64) -> (f64, f64) {
    let n = 64;
    let h = 1.0 / n as f64;
    let (mut x, mut y) = (0.0, 0.0);
    for p in 0..n {
        let mid = -0.5 + h * (p as f64 + 0.5);
        for i in 0..5 {
            let u = mid + 0.5 * h * GL_X[i];
            let th = c + k0 * u + 0.5 * k1 * u * u;
            x += 0.5 * h * GL_W[i] * th.cos();
            y += 0.5 * h * GL_W[i] * th.sin();
        }
    }
    (x, y)
}

fn chord_angle(th0: f64, th1: f64, k1: f64) -> f64 {
    let k0 = th0 + th1;
    let c = th1 - 0.5 * k0 - 0.125 * k1;
    let (x, y) = integ64(c, k0, k1);
    y.atan2(x)
}

/// Exact k1 by Newton from the linear guess 6 d.
fn solve_k1(th0: f64, th1: f64) -> f64 {
    let mut k1 = 6.0 * (th1 - th0);
    for _ in 0..30 {
        let g = chord_angle(th0, th1, k1);
        let e = 1e-6;
        let dg = (chord_angle(th0, th1, k1 + e) - chord_angle(th0, th1, k1 - e)) / (2.0 * e);
        let step = g / dg;
        k1 -= step;
        if step.abs() < 1e-14 {
            break;
        }
    }
    assert!(
        chord_angle(th0, th1, k1).abs() < 1e-12,
        "Newton failed at {th0} {th1}"
    );
    k1
}

/// The basis in the order of K1_COEFFS (without the common factor d).
fn basis(s: f64, d: f64) -> [f64; 10] {
    let (s2, d2) = (s * s, d * d);
    [
        1.0,
        s2,
        d2,
        s2 * s2,
        s2 * d2,
        d2 * d2,
        s2 * s2 * s2,
        s2 * s2 * d2,
        s2 * d2 * d2,
        d2 * d2 * d2,
    ]
}

/// Solve the symmetric positive definite system by Gaussian elimination with
/// partial pivoting.
fn solve(mut a: Vec<Vec<f64>>, mut b: Vec<f64>) -> Vec<f64> {
    let n = b.len();
    for col in 0..n {
        let piv = (col..n)
            .max_by(|&i, &j| a[i][col].abs().total_cmp(&a[j][col].abs()))
            .unwrap();
        a.swap(col, piv);
        b.swap(col, piv);
        for r in col + 1..n {
            let f = a[r][col] / a[col][col];
            let (upper, lower) = a.split_at_mut(r);
            for (x, &p) in lower[0][col..n].iter_mut().zip(&upper[col][col..n]) {
                *x -= f * p;
            }
            b[r] -= f * b[col];
        }
    }
    let mut x = vec![0.0; n];
    for r in (0..n).rev() {
        let mut s = b[r];
        for c in r + 1..n {
            s -= a[r][c] * x[c];
        }
        x[r] = s / a[r][r];
    }
    x
}

/// Sample grid over |th0|, |th1| <= ANGLE_FIT_MAX.
fn grid(n: i32) -> Vec<(f64, f64)> {
    let r = ANGLE_FIT_MAX as f64;
    let mut v = Vec::new();
    for i in -n..=n {
        for j in -n..=n {
            v.push((r * i as f64 / n as f64, r * j as f64 / n as f64));
        }
    }
    v
}

fn fit() -> Vec<f64> {
    let mut ata = vec![vec![0.0; 10]; 10];
    let mut atb = vec![0.0; 10];
    for (th0, th1) in grid(12) {
        let d = th1 - th0;
        if d == 0.0 {
            continue;
        }
        let s = th0 + th1;
        let k1 = solve_k1(th0, th1);
        // Fit k1 = d · poly: rows are d · basis.
        let row: Vec<f64> = basis(s, d).iter().map(|b| b * d).collect();
        for i in 0..10 {
            for j in 0..10 {
                ata[i][j] += row[i] * row[j];
            }
            atb[i] += row[i] * k1;
        }
    }
    solve(ata, atb)
}

#[test]
fn symmetries_of_the_exact_solution() {
    // k1 is odd in d (swap th0, th1) and even in σ (negate both + swap).
    for &(a, b) in &[(0.3, -0.7), (0.9, 0.2), (-0.4, 0.8)] {
        let k = solve_k1(a, b);
        assert!((solve_k1(b, a) + k).abs() < 1e-10);
        assert!((solve_k1(-a, -b) + k).abs() < 1e-10);
        assert!((solve_k1(-b, -a) - k).abs() < 1e-10);
    }
    // First order: k1 / d -> 6.
    let k = solve_k1(-1e-4, 1e-4);
    assert!((k / 2e-4 - 6.0).abs() < 1e-6, "k1/d = {}", k / 2e-4);
}

#[test]
fn fitted_coefficients_match_the_source() {
    let c = fit();
    println!("fitted K1 coefficients: {c:?}");
    for (i, (&got, &have)) in c.iter().zip(K1_COEFFS.iter()).enumerate() {
        let diff = (got - have as f64).abs();
        assert!(
            diff <= 1e-6 * got.abs().max(1e-3),
            "coefficient {i}: derived {got:e}, source {have:e}"
        );
    }
}

/// Stated accuracy of the polynomial: the spiral's actual end tangents miss
/// the requested ones by the residual chord angle; over |th| <= ANGLE_FIT_MAX
/// it stays below HERMITE_MAX_ANGLE_ERR (f64 evaluation of the polynomial).
const HERMITE_MAX_ANGLE_ERR: f64 = 2e-6;

#[test]
fn polynomial_end_tangent_accuracy() {
    let mut worst: f64 = 0.0;
    for (th0, th1) in grid(40) {
        let s = th0 + th1;
        let d = th1 - th0;
        let poly: f64 = basis(s, d)
            .iter()
            .zip(K1_COEFFS.iter())
            .map(|(b, &k)| b * k as f64)
            .sum();
        let err = chord_angle(th0, th1, d * poly).abs();
        worst = worst.max(err);
    }
    println!("max |Δθ| of the Hermite polynomial over |th| <= {ANGLE_FIT_MAX}: {worst:e} rad");
    assert!(worst < HERMITE_MAX_ANGLE_ERR, "worst {worst:e}");
}

/// The f32 code path (hermite::from_angles + integral::spiral_integral) has
/// the same residual, up to f32 rounding.
#[test]
fn f32_code_path_residual() {
    let mut worst: f32 = 0.0;
    for (th0, th1) in grid(20) {
        let (k0, k1, c) = hermite::from_angles(th0 as f32, th1 as f32);
        assert!((k0 as f64 - (th0 + th1)).abs() < 1e-6);
        let v = spiral_integral(c, k0, k1, -0.5, 0.5);
        worst = worst.max(v.y.atan2(v.x).abs());
    }
    println!("f32 path max residual chord angle: {worst:e}");
    assert!((worst as f64) < HERMITE_MAX_ANGLE_ERR + 1e-5);
}

/// CHORD_TO_ARC_MAX bounds arc length / chord = 1 / |V| over the fit range.
#[test]
fn chord_to_arc_bound() {
    let mut worst: f64 = 0.0;
    for (th0, th1) in grid(40) {
        let k1 = solve_k1(th0, th1);
        let k0 = th0 + th1;
        let c = th1 - 0.5 * k0 - 0.125 * k1;
        let (x, y) = integ64(c, k0, k1);
        worst = worst.max(1.0 / x.hypot(y));
    }
    println!("max arc/chord over the fit range: {worst}");
    assert!(
        worst <= CHORD_TO_ARC_MAX as f64,
        "{worst} > {CHORD_TO_ARC_MAX}"
    );
}
