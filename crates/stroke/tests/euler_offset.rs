//! Flattened parallel curves of random cubics against a densely sampled
//! exact (f64) offset, and the line count against the optimal bound
//! n_opt = ∫ √(|κ_h| / (8 tol)) ds_h over both parallel curves.
//! The full 10,000-case oracle lives in `tests/oracle*`; this is a quick
//! check of the geometry core alone.

mod core_util;
use core_util::{dist_to_polyline, Rng};
use strokex_stroke::euler::{for_each_euler, split_tolerance, OffsetFlattener, Vec2};

type P = (f64, f64);

fn cubic64(c: &[Vec2], t: f64) -> (P, P, P) {
    let q: Vec<P> = c.iter().map(|p| (p.x as f64, p.y as f64)).collect();
    let mt = 1.0 - t;
    let w = [mt * mt * mt, 3.0 * mt * mt * t, 3.0 * mt * t * t, t * t * t];
    let dw = [
        -3.0 * mt * mt,
        3.0 * mt * mt - 6.0 * mt * t,
        6.0 * mt * t - 3.0 * t * t,
        3.0 * t * t,
    ];
    let ddw = [6.0 * mt, 6.0 * t - 12.0 * mt, 6.0 * mt - 12.0 * t, 6.0 * t];
    let mut r = [(0.0, 0.0); 3];
    for i in 0..4 {
        for (k, ww) in [w, dw, ddw].iter().enumerate() {
            r[k].0 += ww[i] * q[i].0;
            r[k].1 += ww[i] * q[i].1;
        }
    }
    (r[0], r[1], r[2])
}

/// ∫ √|κ| ds of a dense polyline (turning angle × length at each vertex).
fn sqrt_curvature_integral(poly: &[P]) -> f64 {
    let mut acc = 0.0;
    for i in 1..poly.len() - 1 {
        let (p0, p1, p2) = (poly[i - 1], poly[i], poly[i + 1]);
        let d1 = (p1.0 - p0.0, p1.1 - p0.1);
        let d2 = (p2.0 - p1.0, p2.1 - p1.1);
        let turn = (d1.0 * d2.1 - d1.1 * d2.0)
            .atan2(d1.0 * d2.0 + d1.1 * d2.1)
            .abs();
        acc += (turn * 0.5 * (d1.0.hypot(d1.1) + d2.0.hypot(d2.1))).sqrt();
    }
    acc
}

struct Case {
    err_ratio: f64,
    count_ratio: f64,
}

/// One random cubic, stroked at half-width h below its smallest radius of
/// curvature, both sides.
fn run_case(rng: &mut Rng, tol: f32) -> Option<Case> {
    let c: Vec<Vec2> = (0..4)
        .map(|_| Vec2::new(rng.range(0.0, 100.0) as f32, rng.range(0.0, 100.0) as f32))
        .collect();
    let n = 3000;
    let mut min_r = f64::INFINITY;
    let mut samples = Vec::with_capacity(n + 1);
    for i in 0..=n {
        let (p, d, dd) = cubic64(&c, i as f64 / n as f64);
        let l = d.0.hypot(d.1);
        if l < 1e-6 {
            return None;
        }
        let k = (d.0 * dd.1 - d.1 * dd.0).abs() / (l * l * l);
        min_r = min_r.min(1.0 / k);
        samples.push((p, (-d.1 / l, d.0 / l)));
    }
    if min_r < 1.0 {
        return None;
    }
    let h = rng.range(0.2, (0.9 * min_r).min(30.0));
    let (es_tol, flat_tol) = split_tolerance(tol);
    let mut segs = Vec::new();
    for_each_euler(&c, es_tol, &mut |es| segs.push(*es)).unwrap();
    let mut worst: f64 = 0.0;
    let mut lines = 0u32;
    let mut opt = 0.0;
    for side in [1.0f64, -1.0] {
        let hs = (h * side) as f32;
        let exact: Vec<P> = samples
            .iter()
            .map(|&(p, nrm)| (p.0 + h * side * nrm.0, p.1 + h * side * nrm.1))
            .collect();
        opt += sqrt_curvature_integral(&exact) / (8.0 * tol as f64).sqrt();
        let mut poly: Vec<P> = Vec::new();
        let start = segs[0].eval_offset(0.0, hs);
        poly.push((start.x as f64, start.y as f64));
        // All spirals of the cubic flattened as one curve, as the stroker
        // does.
        let mut flat = OffsetFlattener::new(hs, flat_tol).unwrap();
        let mut push = |p: Vec2| poly.push((p.x as f64, p.y as f64));
        for (i, es) in segs.iter().enumerate() {
            if i > 0 {
                // Smooth cubic: consecutive offset polylines meet exactly.
                assert_eq!(es.eval_offset(0.0, hs), segs[i - 1].eval_offset(1.0, hs));
            }
            flat.push(es, &mut push);
        }
        lines += flat.finish(&mut push);
        let d1 = poly
            .iter()
            .map(|&p| dist_to_polyline(p, &exact))
            .fold(0.0, f64::max);
        let mids: Vec<P> = poly
            .windows(2)
            .map(|w| (0.5 * (w[0].0 + w[1].0), 0.5 * (w[0].1 + w[1].1)))
            .collect();
        let d1m = mids
            .iter()
            .map(|&p| dist_to_polyline(p, &exact))
            .fold(0.0, f64::max);
        let d2 = exact
            .iter()
            .step_by(2)
            .map(|&p| dist_to_polyline(p, &poly))
            .fold(0.0, f64::max);
        worst = worst.max(d1).max(d1m).max(d2);
    }
    Some(Case {
        err_ratio: worst / tol as f64,
        count_ratio: lines as f64 / opt,
    })
}

#[test]
fn offset_polylines_within_tolerance_and_near_optimal() {
    let mut rng = Rng(2024);
    let tol = 0.25;
    let mut cases = Vec::new();
    while cases.len() < 200 {
        if let Some(c) = run_case(&mut rng, tol) {
            cases.push(c);
        }
    }
    let worst = cases.iter().map(|c| c.err_ratio).fold(0.0, f64::max);
    let mut ratios: Vec<f64> = cases.iter().map(|c| c.count_ratio).collect();
    ratios.sort_by(f64::total_cmp);
    let median = ratios[ratios.len() / 2];
    println!(
        "{} cubics, tol {tol}: worst Hausdorff / tol {worst:.3}; lines / n_opt median {median:.3}, p10 {:.3}, p90 {:.3}, max {:.3}",
        cases.len(),
        ratios[ratios.len() / 10],
        ratios[ratios.len() * 9 / 10],
        ratios[ratios.len() - 1]
    );
    assert!(worst <= 1.0, "worst error {worst} × tol");
    assert!(median <= 1.25, "median count ratio {median}");
    // Never below the bound by much: the estimate is near-optimal, not
    // under-sampling.
    assert!(ratios[0] >= 0.9, "min count ratio {}", ratios[0]);
}
