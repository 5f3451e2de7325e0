//! Cubic → Euler spiral conversion: the stack visits a partition of [0, 1]
//! with shared end points, degenerate and extreme input stays finite and
//! bounded, and the spiral chain is within tolerance of the cubic (f64
//! dense-sampling check).

mod core_util;
use core_util::{dist_to_polyline, Rng};
use strokex_stroke::euler::{flatten_offset, for_each_euler, EulerError, EulerSeg, Vec2};

fn v(x: f32, y: f32) -> Vec2 {
    Vec2::new(x, y)
}

fn collect(pts: &[Vec2], tol: f32) -> Vec<EulerSeg> {
    let mut out = Vec::new();
    let n = for_each_euler(pts, tol, &mut |es| out.push(*es)).unwrap();
    assert_eq!(n as usize, out.len());
    out
}

fn seg_finite(es: &EulerSeg) -> bool {
    [
        es.p0.x, es.p0.y, es.p1.x, es.p1.y, es.tan0.x, es.tan0.y, es.tan1.x, es.tan1.y, es.th0,
        es.th1, es.k0, es.k1, es.c, es.frame.x, es.frame.y, es.t0, es.t1,
    ]
    .iter()
    .all(|x| x.is_finite())
}

/// Partition, exact shared end points, finiteness, and flattening of both
/// offsets and the spiral itself: finite, bounded, ending exactly.
fn check_chain(pts: &[Vec2], tol: f32, max_segs: usize, max_lines: u32) -> Vec<EulerSeg> {
    let segs = collect(pts, tol);
    assert!(!segs.is_empty());
    assert!(
        segs.len() <= max_segs,
        "{} segments for {pts:?}",
        segs.len()
    );
    assert_eq!(segs[0].p0, pts[0]);
    assert_eq!(segs.last().unwrap().p1, *pts.last().unwrap());
    assert_eq!(segs[0].t0, 0.0);
    assert_eq!(segs.last().unwrap().t1, 1.0);
    for w in segs.windows(2) {
        assert_eq!(w[0].p1, w[1].p0, "shared end point");
        assert_eq!(w[0].t1, w[1].t0, "partition");
        assert!(w[0].t1 > w[0].t0);
    }
    for es in &segs {
        assert!(seg_finite(es), "{es:?}");
        assert!((es.tan0.length() - 1.0).abs() < 1e-5, "{es:?}");
        for h in [0.0, 2.0, -2.0] {
            let mut last = None;
            let mut count = 0;
            let n = flatten_offset(es, h, tol, &mut |p| {
                assert!(p.is_finite());
                count += 1;
                last = Some(p);
            })
            .unwrap();
            assert_eq!(n, count);
            assert!(n <= max_lines, "{n} lines for {es:?}");
            assert_eq!(last, Some(es.eval_offset(1.0, h)));
        }
    }
    segs
}

#[test]
fn exact_cusp() {
    let pts = [v(0.0, 0.0), v(1.0, 1.0), v(0.0, 1.0), v(1.0, 0.0)];
    for s in [1.0f32, 100.0] {
        let p: Vec<Vec2> = pts.iter().map(|&q| q * s).collect();
        let segs = check_chain(&p, 0.25 * s / 100.0, 64, 2000);
        // The cusp (t = 1/2) is a segment boundary; the tangents on either
        // side point in opposite directions (the stroker joins there).
        let b = segs
            .iter()
            .position(|e| e.t1 == 0.5)
            .expect("boundary at the cusp");
        assert!(segs[b].tan1.dot(segs[b + 1].tan0) < -0.99);
    }
}

#[test]
fn degenerate_inputs() {
    let cases: Vec<Vec<Vec2>> = vec![
        vec![v(3.0, 4.0); 4],
        vec![v(3.0, 4.0); 2],
        vec![v(3.0, 4.0); 3],
        vec![v(0.0, 0.0), v(0.0, 0.0), v(10.0, 5.0), v(20.0, 0.0)],
        vec![v(0.0, 0.0), v(10.0, 5.0), v(20.0, 0.0), v(20.0, 0.0)],
        vec![v(0.0, 0.0), v(0.0, 0.0), v(0.0, 0.0), v(20.0, 0.0)],
        vec![v(0.0, 0.0), v(20.0, 0.0), v(20.0, 0.0), v(20.0, 0.0)],
        // Collinear back-tracking.
        vec![v(0.0, 0.0), v(2.0, 0.0), v(-1.0, 0.0), v(1.0, 0.0)],
        vec![v(0.0, 0.0), v(200.0, 0.0), v(-100.0, 0.0), v(100.0, 0.0)],
        // Loop (self-intersecting), and a closed loop (p0 = p3).
        vec![v(0.0, 0.0), v(100.0, 100.0), v(0.0, 100.0), v(100.0, 0.0)],
        vec![v(0.0, 0.0), v(150.0, 100.0), v(-50.0, 100.0), v(0.0, 0.0)],
        vec![v(0.0, 0.0), v(100.0, 0.0), v(0.0, 0.0)],
        // Near cusp.
        vec![v(0.0, 0.0), v(100.0, 100.0), v(0.0, 100.0), v(100.001, 0.0)],
    ];
    for pts in &cases {
        for tol in [0.25f32, 0.01] {
            check_chain(pts, tol, 256, 5000);
        }
    }
    let line = collect(&[v(1.0, 2.0), v(5.0, 2.0)], 0.1);
    assert_eq!(line.len(), 1);
    assert!(line[0].is_straight());
    let mut n = 0;
    flatten_offset(&line[0], 1.0, 0.1, &mut |_| n += 1).unwrap();
    assert_eq!(n, 1, "a line flattens to one line");
}

#[test]
fn tiny_and_huge() {
    let base = [v(0.0, 0.0), v(30.0, 80.0), v(90.0, -40.0), v(100.0, 10.0)];
    for (scale, tol) in [(1e-5f32, 0.25f32), (1e-3, 1e-4), (1e4, 0.25), (1e4, 0.25)] {
        let p: Vec<Vec2> = base.iter().map(|&q| q * scale).collect();
        check_chain(&p, tol, 256, 20000);
    }
    let off = v(1e6, -1e6);
    let p: Vec<Vec2> = base.iter().map(|&q| q * 1e4 + off).collect();
    check_chain(&p, 0.25, 256, 20000);
}

#[test]
fn bad_input_is_an_error() {
    let good = [v(0.0, 0.0), v(1.0, 1.0), v(2.0, 0.0), v(3.0, 1.0)];
    let mut f = |_: &EulerSeg| panic!("no output on error");
    assert_eq!(
        for_each_euler(&good[..1], 0.1, &mut f),
        Err(EulerError::PointCount(1))
    );
    assert!(matches!(
        for_each_euler(&good, 0.0, &mut f),
        Err(EulerError::BadTolerance(_))
    ));
    assert!(matches!(
        for_each_euler(&good, f32::NAN, &mut f),
        Err(EulerError::BadTolerance(_))
    ));
    let mut bad = good;
    bad[2].y = f32::INFINITY;
    assert!(matches!(
        for_each_euler(&bad, 0.1, &mut f),
        Err(EulerError::NonFinitePoint { index: 2, .. })
    ));
    let es = collect(&good, 0.1)[0];
    assert!(matches!(
        flatten_offset(&es, f32::NAN, 0.1, &mut |_| {}),
        Err(EulerError::BadOffset(_))
    ));
    assert!(matches!(
        flatten_offset(&es, 1.0, -1.0, &mut |_| {}),
        Err(EulerError::BadTolerance(_))
    ));
}

fn cubic64(c: &[Vec2], t: f64) -> (f64, f64) {
    let mt = 1.0 - t;
    let w = [mt * mt * mt, 3.0 * mt * mt * t, 3.0 * mt * t * t, t * t * t];
    let mut p = (0.0, 0.0);
    for i in 0..4 {
        p.0 += w[i] * c[i].x as f64;
        p.1 += w[i] * c[i].y as f64;
    }
    p
}

/// Spiral chain vs cubic: two-sided Hausdorff distance by dense sampling
/// stays within the Euler-fit tolerance.
#[test]
fn spiral_chain_within_tolerance_of_cubic() {
    let mut rng = Rng(42);
    let mut worst_ratio: f64 = 0.0;
    for _ in 0..150 {
        let c: Vec<Vec2> = (0..4)
            .map(|_| v(rng.range(0.0, 100.0) as f32, rng.range(0.0, 100.0) as f32))
            .collect();
        let tol = [0.05f32, 0.25, 1.0][(rng.next() * 3.0) as usize];
        let segs = collect(&c, tol);
        let cubic: Vec<(f64, f64)> = (0..=3000).map(|i| cubic64(&c, i as f64 / 3000.0)).collect();
        let mut spiral = Vec::new();
        for es in &segs {
            for i in 0..=40 {
                let p = es.eval(i as f32 / 40.0);
                spiral.push((p.x as f64, p.y as f64));
            }
        }
        let d1 = spiral
            .iter()
            .map(|&p| dist_to_polyline(p, &cubic))
            .fold(0.0, f64::max);
        let d2 = cubic
            .iter()
            .step_by(3)
            .map(|&p| dist_to_polyline(p, &spiral))
            .fold(0.0, f64::max);
        let r = d1.max(d2) / tol as f64;
        if r > 0.8 {
            let mth = segs
                .iter()
                .map(|e| e.th0.abs().max(e.th1.abs()))
                .fold(0.0, f32::max);
            println!(
                "ratio {r:.3} tol {tol} segs {} max th {mth:.3} {c:?}",
                segs.len()
            );
        }
        worst_ratio = worst_ratio.max(r);
    }
    println!("worst spiral-chain distance / tol: {worst_ratio:.3}");
    assert!(worst_ratio <= 1.0, "{worst_ratio}");
}
