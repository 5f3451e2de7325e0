//! The tolerance holds in device space under the path's transform:
//! non-uniform scale, skew and rotation included. strokex flattens in local
//! space at tol / σ_max (`cpu/flatten.rs` explains why that bounds the
//! device error); this checks it end to end. The exact outline is built in
//! local space by the oracle and mapped by the same affine transform (an
//! affine map takes the exact stroke's outline to the transformed stroke's
//! outline, the pen becoming an ellipse), its sampling error scaled by
//! σ_max; the Hausdorff distance to strokex's device-space soup must be
//! within tol, certified.

mod oracle;

use oracle::cases::cases;
use oracle::exact::{outline, Cap};
use oracle::geom::{v2, Seg, V2};
use oracle::hausdorff::hausdorff;
use oracle::measure::{rounded, ORACLE_EPS_FRACTIONS};
use strokex_encode::{Join, Stroke, Style, Transform};
use strokex_stroke::builder::{black_draw, EncodingBuilder, Seg as BSeg, Subpath};
use strokex_stroke::expand_cpu;

const SEED_BASE: u64 = 0x7A55_0000;

fn apply(t: &[f64; 6], p: V2) -> V2 {
    v2(
        t[0] * p.x + t[2] * p.y + t[4],
        t[1] * p.x + t[3] * p.y + t[5],
    )
}

/// Largest singular value of the linear part.
fn sigma_max(t: &[f64; 6]) -> f64 {
    let (a, b, c, d) = (t[0], t[1], t[2], t[3]);
    let s = a * a + b * b + c * c + d * d;
    let det = a * d - b * c;
    (0.5 * (s + (s * s - 4.0 * det * det).max(0.0).sqrt())).sqrt()
}

fn sx_cap(cap: Cap) -> strokex_encode::Cap {
    match cap {
        Cap::Butt => strokex_encode::Cap::Butt,
        Cap::Square => strokex_encode::Cap::Square,
        Cap::Round => strokex_encode::Cap::Round,
    }
}

#[test]
fn device_tolerance_holds_under_skew_and_non_uniform_scale() {
    let transforms: [(&str, [f64; 6]); 3] = [
        ("scale 3 x 0.5", [3.0, 0.0, 0.0, 0.5, 10.0, 20.0]),
        ("skew x 0.8", [1.0, 0.0, 0.8, 1.0, 5.0, 0.0]),
        ("rotate 30 scale 2 x 0.7", {
            let (s, c) = (30f64.to_radians().sin(), 30f64.to_radians().cos());
            [2.0 * c, 2.0 * s, -0.7 * s, 0.7 * c, 40.0, 30.0]
        }),
    ];
    let tol = 0.25;
    let mut failures = Vec::new();
    let mut worst: f64 = 0.0;
    let mut n = 0;
    for (name, t) in transforms {
        let sigma = sigma_max(&t);
        for case in cases(SEED_BASE, 300) {
            let case = rounded(&case);
            let p = case.cubic.p.map(|q| [q.x as f32, q.y as f32]);
            let style = Style::Stroke(Stroke {
                width: case.width() as f32,
                join: Join::Round,
                start_cap: sx_cap(case.cap),
                end_cap: sx_cap(case.cap),
                miter_limit: 4.0,
                dash_array: Vec::new(),
                dash_offset: 0.0,
            });
            let mut b = EncodingBuilder::new(0, 0);
            b.path(
                Transform(t.map(|v| v as f32)),
                &style,
                black_draw(""),
                &[Subpath {
                    start: p[0],
                    segs: vec![BSeg::Cubic(p[1], p[2], p[3])],
                    closed: false,
                }],
            );
            let soup: Vec<Seg> = expand_cpu(&b.finish(), tol as f32)
                .unwrap()
                .lines
                .iter()
                .map(|l| {
                    (
                        v2(l.p0[0] as f64, l.p0[1] as f64),
                        v2(l.p1[0] as f64, l.p1[1] as f64),
                    )
                })
                .collect();
            // Refine the oracle until the bracket decides.
            let mut verdict = None;
            for frac in ORACLE_EPS_FRACTIONS {
                let eps = frac * tol;
                let out = outline(&case.cubic, case.h, case.cap, eps / sigma);
                let exact: Vec<Seg> = out
                    .segs
                    .iter()
                    .map(|&(a, b)| (apply(&t, a), apply(&t, b)))
                    .collect();
                let hd = hausdorff(&soup, &exact, eps);
                let (lower, upper) = ((hd.lower() - eps).max(0.0), hd.upper() + eps);
                verdict = Some((lower, upper));
                if upper <= tol || lower > tol {
                    break;
                }
            }
            let (lower, upper) = verdict.unwrap();
            worst = worst.max(upper / tol);
            n += 1;
            if upper > tol {
                failures.push(format!(
                    "{name}: hausdorff in [{lower:.6}, {upper:.6}] > {tol}: {}",
                    case.describe()
                ));
            }
        }
    }
    println!("{n} transformed cubics at tol {tol}: worst certified error {worst:.4} × tol");
    assert!(
        failures.is_empty(),
        "{} of {n} beyond tolerance; first: {}",
        failures.len(),
        failures[0]
    );
}
