//! Dashing: pattern rules (odd arrays, negative offsets, zero sums, invalid
//! values), dash lengths on straight and curved paths (arc length), the wrap
//! of a closed subpath, zero-length dashes, and the dash-count guard.

mod stroke_util;

use std::f64::consts::PI;

use stroke_util::*;
use strokex_encode::{Cap, Join, Transform};
use strokex_stroke::builder::{Seg, Subpath};
use strokex_stroke::{expand_cpu, StrokeError};

const TOL: f32 = 0.05;

fn line_sp(len: f32) -> Vec<Subpath> {
    vec![Subpath::polyline(&[[0.0, 0.0], [len, 0.0]], false)]
}

/// On-length of `pattern` (SVG semantics, independent f64 sampling) over
/// [0, len] with `offset`.
fn on_length(pattern: &[f64], offset: f64, len: f64) -> f64 {
    let mut pat = pattern.to_vec();
    if pat.len() % 2 == 1 {
        pat.extend_from_slice(pattern);
    }
    let period: f64 = pat.iter().sum();
    let n = 200_000;
    let dx = len / n as f64;
    let mut on = 0.0;
    for k in 0..n {
        let x = ((k as f64 + 0.5) * dx + offset).rem_euclid(period);
        let mut acc = 0.0;
        for (i, d) in pat.iter().enumerate() {
            acc += d;
            if x < acc {
                if i % 2 == 0 {
                    on += dx;
                }
                break;
            }
        }
    }
    on
}

fn dashed_lines(
    sp: &[Subpath],
    width: f32,
    cap: Cap,
    dashes: &[f32],
    offset: f32,
) -> (Vec<Vec<strokex_stroke::Line>>, Vec<strokex_stroke::Line>) {
    let enc = one_path(
        Transform::IDENTITY,
        &dashed(width, Join::Miter, cap, dashes, offset),
        sp,
    );
    let lines = expand_cpu(&enc, TOL).unwrap().lines;
    // Per-dash watertightness: expand the dashed encoding thread by thread.
    let d = strokex_stroke::cpu::dash::dash_encoding(&enc, TOL)
        .unwrap()
        .unwrap_or(enc);
    let by_sp = lines_by_subpath(&d, TOL);
    for (i, s) in by_sp.iter().enumerate() {
        watertight(s).unwrap_or_else(|e| panic!("dash {i}: {e}"));
    }
    (by_sp, lines)
}

#[test]
fn straight_line_dash_lengths_match_the_pattern() {
    let w = 2.0;
    for (pattern, offset) in [
        (vec![10.0f32, 5.0], 0.0f32),
        (vec![10.0, 5.0], -5.0),
        (vec![10.0, 5.0], 37.0),
        (vec![3.0, 1.0, 7.0, 2.0], 1.5),
        // Odd array: repeated to [10, 4, 6, 10, 4, 6].
        (vec![10.0, 4.0, 6.0], 0.0),
        (vec![10.0], 2.0),
    ] {
        let (dashes, lines) = dashed_lines(&line_sp(100.0), w, Cap::Butt, &pattern, offset);
        let p64: Vec<f64> = pattern.iter().map(|&d| d as f64).collect();
        let exact = on_length(&p64, offset as f64, 100.0) * w as f64;
        let area = signed_area(&lines).abs();
        assert!(
            (area - exact).abs() < 0.01,
            "{pattern:?} @ {offset}: area {area} vs {exact}"
        );
        assert!(dashes.iter().all(|d| !d.is_empty()));
    }
}

#[test]
fn negative_offset_wraps_modulo_the_period() {
    let (_, a) = dashed_lines(&line_sp(100.0), 2.0, Cap::Butt, &[10.0, 5.0], -5.0);
    let (_, b) = dashed_lines(&line_sp(100.0), 2.0, Cap::Butt, &[10.0, 5.0], 10.0);
    assert_eq!(a, b);
}

#[test]
fn zero_sum_or_negative_values_draw_solid() {
    let (_, solid) = dashed_lines(&line_sp(100.0), 2.0, Cap::Butt, &[], 0.0);
    for pat in [vec![0.0f32, 0.0], vec![5.0, -1.0]] {
        let (_, l) = dashed_lines(&line_sp(100.0), 2.0, Cap::Butt, &pat, 3.0);
        assert_eq!(l, solid, "{pat:?}");
    }
    assert!((signed_area(&solid).abs() - 200.0).abs() < 1e-4);
}

/// Length of a line / quad / cubic given by its points, densely sampled (f64).
fn seg_length(q: &[[f32; 2]]) -> f64 {
    let f = |t: f64| -> [f64; 2] {
        // de Casteljau in f64.
        let mut v: Vec<[f64; 2]> = q.iter().map(|p| [p[0] as f64, p[1] as f64]).collect();
        while v.len() > 1 {
            v = v
                .windows(2)
                .map(|w| {
                    [
                        w[0][0] + t * (w[1][0] - w[0][0]),
                        w[0][1] + t * (w[1][1] - w[0][1]),
                    ]
                })
                .collect();
        }
        v[0]
    };
    let mut len = 0.0;
    let mut prev = f(0.0);
    for k in 1..=400 {
        let p = f(k as f64 / 400.0);
        len += (p[0] - prev[0]).hypot(p[1] - prev[1]);
        prev = p;
    }
    len
}

/// A circle of radius r from four cubics (arm 0.5523), closed.
fn circle(r: f32) -> Vec<Subpath> {
    let k = 0.552_284_8 * r;
    let c = [50.0f32, 50.0];
    let p = |x: f32, y: f32| [c[0] + x, c[1] + y];
    vec![Subpath {
        start: p(r, 0.0),
        segs: vec![
            Seg::Cubic(p(r, k), p(k, r), p(0.0, r)),
            Seg::Cubic(p(-k, r), p(-r, k), p(-r, 0.0)),
            Seg::Cubic(p(-r, -k), p(-k, -r), p(0.0, -r)),
            Seg::Cubic(p(k, -r), p(r, -k), p(r, 0.0)),
        ],
        closed: true,
    }]
}

#[test]
fn circle_dash_lengths_follow_arc_length_and_wrap() {
    let r = 20.0;
    let w = 1.0;
    // The cubic circle's perimeter, measured densely in f64.
    let sp = circle(r);
    let mut perim = 0.0;
    let mut prev = [sp[0].start[0] as f64, sp[0].start[1] as f64];
    let mut cur = sp[0].start;
    for s in &sp[0].segs {
        let Seg::Cubic(a, b, e) = *s else {
            unreachable!()
        };
        let q = [cur, a, b, e];
        for k in 1..=2000 {
            let t = k as f64 / 2000.0;
            let mt = 1.0 - t;
            let f = |i: usize| {
                mt * mt * mt * q[0][i] as f64
                    + 3.0 * mt * mt * t * q[1][i] as f64
                    + 3.0 * mt * t * t * q[2][i] as f64
                    + t * t * t * q[3][i] as f64
            };
            let pt = [f(0), f(1)];
            perim += ((pt[0] - prev[0]).powi(2) + (pt[1] - prev[1]).powi(2)).sqrt();
            prev = pt;
        }
        cur = e;
    }
    assert!((perim - 2.0 * PI * r as f64).abs() < 0.05);
    for (pattern, wraps) in [([5.0f32, 3.0], false), ([7.0, 3.0], true)] {
        let (dashes, lines) = dashed_lines(&sp, w, Cap::Butt, &pattern, 0.0);
        let p64: Vec<f64> = pattern.iter().map(|&d| d as f64).collect();
        let on = on_length(&p64, 0.0, perim);
        // The dashes' own lengths, measured densely on the re-encoded
        // segments: the pattern's on-length along the arc.
        let enc = one_path(
            Transform::IDENTITY,
            &dashed(w, Join::Miter, Cap::Butt, &pattern, 0.0),
            &sp,
        );
        let d = strokex_stroke::cpu::dash::dash_encoding(&enc, TOL)
            .unwrap()
            .unwrap();
        let measured: f64 = strokex_encode::decode(&d).unwrap()[0]
            .subpaths
            .iter()
            .flat_map(|s| s.segments.iter())
            .map(|s| seg_length(s.points()))
            .sum();
        println!("circle {pattern:?}: dash length {measured:.5}, pattern on-length {on:.5}");
        assert!((measured - on).abs() < 2e-3 * on, "{measured} vs {on}");
        // Area of annular pieces = width × centre-line length, up to the
        // flattening: each outline side deviates by at most tol.
        let area = nonzero_area(&lines, 6000);
        println!(
            "circle {pattern:?}: dash area {area:.4}, w·L {:.4} (error {:.2e})",
            on * w as f64,
            area - on * w as f64
        );
        assert!(
            (area - on * w as f64).abs() < 2.0 * on * TOL as f64,
            "{area} vs {}",
            on * w as f64
        );
        let full = (perim / (pattern[0] + pattern[1]) as f64).floor() as usize;
        let n = full + 1 - wraps as usize;
        assert_eq!(
            dashes.iter().filter(|d| !d.is_empty()).count(),
            n,
            "{pattern:?}"
        );
    }
}

#[test]
fn closed_square_dash_across_the_start_gets_a_join() {
    let sq = vec![Subpath::polyline(
        &[[0.0, 0.0], [40.0, 0.0], [40.0, 40.0], [0.0, 40.0]],
        true,
    )];
    // Offset 20 with [30, 10]: dashes [0,10] [20,50] [60,90] [100,130]
    // [140,160]; the last and first merge through the corner at (0, 0).
    let (dashes, lines) = dashed_lines(&sq, 2.0, Cap::Butt, &[30.0, 10.0], 20.0);
    assert_eq!(dashes.iter().filter(|d| !d.is_empty()).count(), 4);
    // The miter corner square outside (0, 0) is covered only by a join.
    assert_ne!(winding(&lines, [-0.5, -0.5]), 0);
    // And the covered area: 4 dashes of length 30, each turning one corner
    // (at 40, 80, 120 and the merged one at 0), width 2: an L of legs a, b
    // covers 2a + 2b − 1 (overlap at the inner corner) + 1 (outer miter
    // square) = 60. Scanline sampling error: ≤ row height per unit of
    // horizontal edge length.
    let area = nonzero_area(&lines, 4000);
    assert!((area - 4.0 * 60.0).abs() < 0.5, "{area}");
}

#[test]
fn zero_length_dashes_draw_round_dots() {
    let h = 1.0;
    let (dashes, lines) = dashed_lines(
        &line_sp(100.0),
        2.0 * h as f32,
        Cap::Round,
        &[0.0, 10.0],
        0.0,
    );
    assert_eq!(dashes.iter().filter(|d| !d.is_empty()).count(), 11);
    let area = nonzero_area(&lines, 4000);
    let exact = 11.0 * PI * h * h;
    assert!(
        (area - exact).abs() < 11.0 * 2.0 * PI * h * TOL as f64,
        "{area} vs {exact}"
    );
    // Square caps on a diagonal line: squares oriented along the path.
    let diag = vec![Subpath::polyline(&[[0.0, 0.0], [60.0, 60.0]], false)];
    let (_, sq) = dashed_lines(&diag, 2.0, Cap::Square, &[0.0, 20.0], 0.0);
    let b = bbox(&sq);
    // A 2×2 square rotated 45° at the origin reaches √2 from its centre.
    assert!((b[0] + 2f64.sqrt()).abs() < 1e-3, "{b:?}");
    // Butt caps: nothing.
    let (_, butt) = dashed_lines(&line_sp(100.0), 2.0, Cap::Butt, &[0.0, 10.0], 0.0);
    assert!(butt.is_empty());
}

#[test]
fn astronomically_many_dashes_are_bounded() {
    // A period far below the tolerance is drawn solid.
    let (_, solid) = dashed_lines(&line_sp(1e6), 2.0, Cap::Butt, &[], 0.0);
    let enc = one_path(
        Transform::IDENTITY,
        &dashed(2.0, Join::Miter, Cap::Butt, &[1e-6, 1e-6], 0.0),
        &line_sp(1e6),
    );
    assert_eq!(expand_cpu(&enc, 0.25).unwrap().lines, solid);
    // A resolvable period with too many dashes is an error, not an
    // allocation of millions of subpaths.
    let enc = one_path(
        Transform::IDENTITY,
        &dashed(2.0, Join::Miter, Cap::Butt, &[0.2, 0.2], 0.0),
        &line_sp(1e6),
    );
    assert!(matches!(
        expand_cpu(&enc, 0.25),
        Err(StrokeError::TooManyDashes { .. })
    ));
}

/// Dashes over the degenerate curves of issue 16 (collinear back-tracking,
/// a control point 10⁻³ from its end) with round caps: each dash is a piece
/// of the curve stroked with its own round caps, so with gaps far below the
/// tolerance the dashes together are the undashed stroke, the Minkowski sum
/// of the curve and the pen's disc. Every point within 0.9·h of the curve
/// must be covered (nonzero), and the dashed area must match the undashed
/// one within the tolerance band T·(2·length + 2π·h) (both measured by
/// rows, exactly in x).
#[test]
fn dashes_over_degenerate_curves_keep_the_round_pen() {
    use stroke_util::degenerate::{segment_points, ISSUE16};
    for c in ISSUE16 {
        let pts = &segment_points(&c)[0];
        let h = 0.5 * c.width as f64;
        // Dense centre polyline and its length.
        let n = 4000;
        let poly: Vec<[f64; 2]> = (0..=n)
            .map(|i| {
                let t = i as f64 / n as f64;
                let mt = 1.0 - t;
                let w = [mt * mt * mt, 3.0 * mt * mt * t, 3.0 * mt * t * t, t * t * t];
                let mut q = [0.0; 2];
                for (k, wk) in w.iter().enumerate() {
                    q[0] += wk * pts[k][0];
                    q[1] += wk * pts[k][1];
                }
                q
            })
            .collect();
        let len: f64 = poly
            .windows(2)
            .map(|w| (w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1]))
            .sum();
        let sp = subpaths_of(&c);
        let dash = (len / 5.0) as f32;
        let (_, dashed) = dashed_lines(&sp, c.width, Cap::Round, &[dash, 1e-4], 0.0);
        let solid = expand_cpu(
            &one_path(
                Transform::IDENTITY,
                &stroke(c.width, Join::Round, Cap::Round),
                &sp,
            ),
            TOL,
        )
        .unwrap()
        .lines;
        // Deep coverage on a grid over the bounding box.
        let b = bbox(&solid);
        let steps = 120;
        let mut missed = 0;
        for i in 0..=steps {
            for j in 0..=steps {
                let p = [
                    b[0] + (b[2] - b[0]) * i as f64 / steps as f64,
                    b[1] + (b[3] - b[1]) * j as f64 / steps as f64,
                ];
                let d = poly
                    .windows(2)
                    .map(|w| dist_to_segment(p, w[0], w[1]))
                    .fold(f64::INFINITY, f64::min);
                if d <= 0.9 * h && winding(&dashed, p) == 0 {
                    missed += 1;
                }
            }
        }
        assert_eq!(
            missed, 0,
            "{}: {missed} grid points within 0.9 h uncovered",
            c.name
        );
        let band = TOL as f64 * (2.0 * len + 2.0 * PI * h);
        let (ad, as_) = (nonzero_area(&dashed, 4000), nonzero_area(&solid, 4000));
        assert!(
            (ad - as_).abs() <= band,
            "{}: dashed area {ad} vs solid {as_} (band {band})",
            c.name
        );
    }
}

fn subpaths_of(c: &stroke_util::degenerate::Case) -> Vec<Subpath> {
    stroke_util::degenerate::subpaths(c)
}
