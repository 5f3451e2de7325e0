//! The degenerate-input table of the CPU stroker, as a test (in the manner
//! of kurbo's degenerate tables): one table of named cases (exact and near
//! cusps, coincident control points, collinear back-tracking, loops, 180°
//! turns, zero-length subpaths, tiny and huge curves, extreme widths and
//! coordinates), every case run against every cap and join at several
//! tolerances.
//!
//! Checks per case and style (weak correctness, paper §1):
//! 1. `expand_cpu` is `Ok` (cases flagged `may_err` may instead fail with
//!    [`StrokeError::Overflow`] / [`StrokeError::TooManyLines`]); a panic
//!    fails the test (the guard below names the case while unwinding);
//! 2. every output coordinate is finite;
//! 3. the line count is bounded (see [`line_bound`]) and ≤ `MAX_LINES`;
//! 4. every subpath is bit-exactly watertight;
//! 5. for the "wide" cases (half-width beyond the minimum radius of
//!    curvature, corners and cusps counting as radius 0), with round caps
//!    and joins, the nonzero region of the outline is compared with the
//!    exact swept area {p : dist(p, path) ≤ h} (see [`compare_area`]).
//!
//! Run with `--nocapture` to see the table.

mod stroke_util;

use stroke_util::*;
use strokex_encode::{Cap, Join, Transform};
use strokex_stroke::builder::{Seg, Subpath};
use strokex_stroke::cpu::flatten::REL_PRECISION;
use strokex_stroke::{expand_cpu, Line, StrokeError, MAX_LINES};

// ---------------------------------------------------------------------------
// The table: `CASES` in `stroke_util/degenerate.rs` (shared with the GPU
// comparison, `gpu_flatten.rs`).

use stroke_util::degenerate::*;

use Seg::{Cubic as C, Line as L, Quad as Q};

const TOLS: [f32; 3] = [0.25, 0.01, 1.0];

// ---------------------------------------------------------------------------
// Geometry in f64 (`segment_points` is in the shared table module).

/// Point, first and second derivative of a Bézier (2, 3 or 4 points).
fn bez(p: &[[f64; 2]], t: f64) -> ([f64; 2], [f64; 2], [f64; 2]) {
    let mt = 1.0 - t;
    let mut b = [[0.0; 2]; 3];
    for k in 0..2 {
        let c: Vec<f64> = p.iter().map(|q| q[k]).collect();
        match c.len() {
            2 => {
                b[0][k] = mt * c[0] + t * c[1];
                b[1][k] = c[1] - c[0];
                b[2][k] = 0.0;
            }
            3 => {
                b[0][k] = mt * mt * c[0] + 2.0 * mt * t * c[1] + t * t * c[2];
                b[1][k] = 2.0 * (mt * (c[1] - c[0]) + t * (c[2] - c[1]));
                b[2][k] = 2.0 * (c[2] - 2.0 * c[1] + c[0]);
            }
            _ => {
                b[0][k] = mt * mt * mt * c[0]
                    + 3.0 * mt * mt * t * c[1]
                    + 3.0 * mt * t * t * c[2]
                    + t * t * t * c[3];
                b[1][k] = 3.0
                    * (mt * mt * (c[1] - c[0])
                        + 2.0 * mt * t * (c[2] - c[1])
                        + t * t * (c[3] - c[2]));
                b[2][k] = 6.0 * (mt * (c[2] - 2.0 * c[1] + c[0]) + t * (c[3] - 2.0 * c[2] + c[1]));
            }
        }
    }
    (b[0], b[1], b[2])
}

/// Dense f64 polyline of the centre line: 4000 points per curved segment,
/// the two end points of a line.
fn centre_polyline(c: &Case) -> Vec<[f64; 2]> {
    let mut out = Vec::new();
    for p in segment_points(c) {
        let n = if p.len() == 2 { 1 } else { 4000 };
        for i in 0..=n {
            out.push(bez(&p, i as f64 / n as f64).0);
        }
    }
    out
}

/// Minimum radius of curvature of the path: |B'|³ / |B' × B''| sampled at
/// 4000 interior parameters per segment; 0 where the derivative reverses
/// between samples (exact or 1D cusp) or at a corner between segments;
/// infinity for straight or fully degenerate (all points equal) segments.
fn min_radius(c: &Case) -> f64 {
    let segs = segment_points(c);
    let mut r = f64::INFINITY;
    let mut prev_end_tan: Option<[f64; 2]> = None;
    for p in &segs {
        if p.iter().all(|q| q == &p[0]) {
            continue;
        }
        let n = 4000;
        let mut last_d: Option<[f64; 2]> = None;
        let mut first_d = None;
        for i in 0..n {
            let t = (i as f64 + 0.5) / n as f64;
            let (_, d, dd) = bez(p, t);
            let cr = d[0] * dd[1] - d[1] * dd[0];
            let sp = d[0].hypot(d[1]);
            if cr != 0.0 {
                r = r.min(sp.powi(3) / cr.abs());
            }
            if let Some(l) = last_d {
                if l[0] * d[0] + l[1] * d[1] < 0.0 {
                    r = 0.0;
                }
            }
            first_d.get_or_insert(d);
            last_d = Some(d);
        }
        if let (Some(a), Some(b)) = (prev_end_tan, first_d) {
            let cr = a[0] * b[1] - a[1] * b[0];
            let dt = a[0] * b[0] + a[1] * b[1];
            if cr.abs() > 1e-9 * a[0].hypot(a[1]) * b[0].hypot(b[1]) || dt < 0.0 {
                r = 0.0;
            }
        }
        prev_end_tan = last_d;
    }
    r
}

// ---------------------------------------------------------------------------
// Area comparison, exact in x along each of `ROWS` horizontal sample rows.

const ROWS: usize = 1000;

/// The interval where the horizontal line at `y` meets the capsule (segment
/// a–b ⊕ disc of radius h): the capsule is convex and is the union of the
/// two end discs and the rectangle a ± h·n, b ± h·n, so its intersection
/// with the line is the hull of the three pieces' intersections.
fn capsule_row(a: [f64; 2], b: [f64; 2], h: f64, y: f64) -> Option<(f64, f64)> {
    if y < a[1].min(b[1]) - h || y > a[1].max(b[1]) + h {
        return None;
    }
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for p in [a, b] {
        let dy = y - p[1];
        if dy.abs() <= h {
            let w = (h * h - dy * dy).sqrt();
            lo = lo.min(p[0] - w);
            hi = hi.max(p[0] + w);
        }
    }
    let d = [b[0] - a[0], b[1] - a[1]];
    let len = d[0].hypot(d[1]);
    if len > 0.0 {
        let n = [-d[1] / len * h, d[0] / len * h];
        let q = [
            [a[0] + n[0], a[1] + n[1]],
            [b[0] + n[0], b[1] + n[1]],
            [b[0] - n[0], b[1] - n[1]],
            [a[0] - n[0], a[1] - n[1]],
        ];
        for i in 0..4 {
            let (p0, p1) = (q[i], q[(i + 1) % 4]);
            if (p0[1] <= y) != (p1[1] <= y) {
                let x = p0[0] + (y - p0[1]) / (p1[1] - p0[1]) * (p1[0] - p0[0]);
                lo = lo.min(x);
                hi = hi.max(x);
            }
        }
    }
    (lo <= hi).then_some((lo, hi))
}

fn merge(mut v: Vec<(f64, f64)>) -> Vec<(f64, f64)> {
    v.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut out: Vec<(f64, f64)> = Vec::new();
    for (lo, hi) in v {
        match out.last_mut() {
            Some(l) if lo <= l.1 => l.1 = l.1.max(hi),
            _ => out.push((lo, hi)),
        }
    }
    out
}

fn total(v: &[(f64, f64)]) -> f64 {
    v.iter().map(|(a, b)| b - a).sum()
}

fn intersection(a: &[(f64, f64)], b: &[(f64, f64)]) -> f64 {
    let (mut i, mut j, mut s) = (0, 0, 0.0);
    while i < a.len() && j < b.len() {
        let lo = a[i].0.max(b[j].0);
        let hi = a[i].1.min(b[j].1);
        if hi > lo {
            s += hi - lo;
        }
        if a[i].1 < b[j].1 {
            i += 1;
        } else {
            j += 1;
        }
    }
    s
}

/// Where the nonzero winding number of `lines` is non-zero along the row y.
fn nonzero_row(lines: &[Line], y: f64) -> Vec<(f64, f64)> {
    merge(stroke_util::nonzero_row(lines, y))
}

#[derive(Clone, Copy, Debug)]
struct AreaCmp {
    exact: f64,
    outline: f64,
    /// Swept area the outline misses.
    missing: f64,
    /// Outline area outside the swept area.
    extra: f64,
    /// Area at distance ≤ h − margin from the path that the outline misses.
    missing_deep: f64,
}

/// Exact swept area of the dense centre polyline (the union of capsules
/// around its pieces; the polyline is within (L/4000)²·κ/8 of the curve)
/// against the outline's nonzero region, both measured on the same
/// `ROWS` rows, exactly in x (equivalent to a grid infinitely fine in x).
fn compare_area(lines: &[Line], poly: &[[f64; 2]], h: f64, margin: f64) -> AreaCmp {
    let mut y0 = f64::INFINITY;
    let mut y1 = f64::NEG_INFINITY;
    for p in poly {
        y0 = y0.min(p[1] - h);
        y1 = y1.max(p[1] + h);
    }
    let b = bbox(lines);
    y0 = y0.min(b[1]);
    y1 = y1.max(b[3]);
    let dy = (y1 - y0) / ROWS as f64;
    let mut r = AreaCmp {
        exact: 0.0,
        outline: 0.0,
        missing: 0.0,
        extra: 0.0,
        missing_deep: 0.0,
    };
    let capsules = |r: f64, y: f64| {
        merge(
            poly.windows(2)
                .filter_map(|w| capsule_row(w[0], w[1], r, y))
                .chain(poly.first().and_then(|&p| capsule_row(p, p, r, y)))
                .collect(),
        )
    };
    for k in 0..ROWS {
        let y = y0 + (k as f64 + 0.5) * dy;
        let ex = capsules(h, y);
        let ou = nonzero_row(lines, y);
        if margin < h {
            let deep = capsules(h - margin, y);
            let miss = total(&deep) - intersection(&deep, &ou);
            if miss > 0.0 && std::env::var("DEG_DEBUG").is_ok() {
                println!("deep miss at y {y}: {miss} (deep {deep:?}, outline {ou:?})");
            }
            r.missing_deep += miss * dy;
        }
        let (te, to, ti) = (total(&ex), total(&ou), intersection(&ex, &ou));
        r.exact += te * dy;
        r.outline += to * dy;
        r.missing += (te - ti) * dy;
        r.extra += (to - ti) * dy;
    }
    r
}

fn outline_length(lines: &[Line]) -> f64 {
    lines
        .iter()
        .map(|l| ((l.p1[0] - l.p0[0]) as f64).hypot((l.p1[1] - l.p0[1]) as f64))
        .sum()
}

/// Largest coordinate magnitude of the input, with the half-width: the
/// stroker floors its local tolerance at `REL_PRECISION` times this.
fn magnitude(c: &Case) -> f32 {
    segment_points(c)
        .iter()
        .flatten()
        .fold(0.5 * c.width, |m, p| {
            m.max(p[0].abs() as f32).max(p[1].abs() as f32)
        })
}

// ---------------------------------------------------------------------------
// Per-case checks.

/// Names the case on stderr when a panic unwinds through a check.
struct Guard(String);

impl Drop for Guard {
    fn drop(&mut self) {
        if std::thread::panicking() {
            eprintln!("panic while checking: {}", self.0);
        }
    }
}

/// Outcome of one case × style × tolerance.
struct Run {
    lines: usize,
    area: Option<AreaCmp>,
}

/// Run the checks 1–5 on one case; failures go to `fails`.
fn check(c: &Case, join: Join, cap: Cap, tol: f32, fails: &mut Vec<String>) -> Option<Run> {
    let what = format!("{} (w {}) {join:?} {cap:?} tol {tol}", c.name, c.width);
    let _g = Guard(what.clone());
    let sps = subpaths(c);
    let enc = one_path(Transform::IDENTITY, &stroke(c.width, join, cap), &sps);
    // 1. Ok, or a clear error for out-of-range input only.
    let soup = match expand_cpu(&enc, tol) {
        Ok(s) => s,
        Err(e @ (StrokeError::Overflow { .. } | StrokeError::TooManyLines { .. })) if c.may_err => {
            let _ = e;
            return None;
        }
        Err(e) => {
            fails.push(format!("{what}: expand_cpu failed: {e}"));
            return None;
        }
    };
    let lines = &soup.lines;
    // 2. Finite.
    if !all_finite(lines) {
        fails.push(format!("{what}: non-finite output"));
        return None;
    }
    // 3. Bounded count.
    let bound = line_bound(c.segs.len(), lines, tol);
    if lines.len() as f64 > bound || lines.len() > MAX_LINES {
        fails.push(format!("{what}: {} lines > bound {bound:.0}", lines.len()));
    }
    // Something is drawn unless the subpath has zero length with butt caps.
    let must_draw = !(is_zero_length(c) && cap == Cap::Butt);
    if must_draw && lines.is_empty() {
        fails.push(format!("{what}: no output"));
    }
    // 4. Watertight, per subpath; the per-subpath lines are the soup.
    let by_sp = lines_by_subpath(&enc, tol);
    let n_sp: usize = by_sp.iter().map(|v| v.len()).sum();
    if n_sp != lines.len() {
        fails.push(format!(
            "{what}: {n_sp} lines by subpath vs {} in the soup",
            lines.len()
        ));
    }
    for (i, sp) in by_sp.iter().enumerate() {
        if let Err(e) = watertight(sp) {
            fails.push(format!("{what}: subpath {i} not watertight: {e}"));
        }
    }
    // 5. Swept area, wide cases with round caps and joins.
    let mut area = None;
    if c.wide && join == Join::Round && cap == Cap::Round {
        let h = 0.5 * c.width as f64;
        let poly = centre_polyline(c);
        // tol_eff: the stroker's tolerance after its f32 precision floor.
        let tol_eff = tol.max(REL_PRECISION * magnitude(c)) as f64;
        // Deep coverage: every point at distance ≤ h − margin from the path
        // is inside the swept area by more than the tolerance, so a weakly
        // correct outline (within tol_eff of the parallel curves, caps and
        // round joins) must cover it.
        let margin = (0.2 * h).max(4.0 * tol_eff);
        let a = compare_area(lines, &poly, h, margin);
        // Area bound: the output boundary is within tol_eff of the exact
        // one, so the two enclose at most tol_eff × (boundary length) of
        // area on each side (×2 for safety; the exact boundary is at most
        // 2·(centre length) + 2πh), plus 2% for row sampling and polyline.
        let centre_len: f64 = poly
            .windows(2)
            .map(|w| (w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1]))
            .sum();
        let len = outline_length(lines).max(2.0 * centre_len + std::f64::consts::TAU * h);
        let allowed = 0.02 * a.exact + 2.0 * tol_eff * len;
        let area_fails = &mut *fails;
        if a.missing_deep > 1e-9 * a.exact {
            area_fails.push(format!(
                "{what}: {:.3}% of the area deeper than {margin:.3} inside the swept area is not covered (exact input: start {:?}, segs {:?})",
                100.0 * a.missing_deep / a.exact,
                c.start,
                c.segs
            ));
        }
        if a.missing > allowed || a.extra > allowed {
            area_fails.push(format!(
                "{what}: area vs swept: exact {:.6e}, outline {:.6e}, missing {:.3}%, extra {:.3}% (allowed {:.3}%)",
                a.exact,
                a.outline,
                100.0 * a.missing / a.exact,
                100.0 * a.extra / a.exact,
                100.0 * allowed / a.exact
            ));
        }
        // Self-check of the row measure against the shared helper.
        let na = nonzero_area(lines, 4 * ROWS);
        if (na - a.outline).abs() > 0.01 * a.outline + 1e-9 * a.exact {
            fails.push(format!(
                "{what}: nonzero_area {na:.6e} vs row measure {:.6e}",
                a.outline
            ));
        }
        area = Some(a);
    }
    Some(Run {
        lines: lines.len(),
        area,
    })
}

#[test]
fn degenerate_table_every_cap_join_and_tolerance() {
    let t0 = std::time::Instant::now();
    let mut fails = Vec::new();
    let mut runs = 0;
    println!(
        "{:<36} {:>8} {:>5} {:>15} {:>40}",
        "case", "width", "wide", "lines@0.25", "round/round area err % (tol .25/.01/1)"
    );
    for c in CASES {
        let (mut lo, mut hi) = (usize::MAX, 0);
        let mut errs: Vec<String> = Vec::new();
        for tol in TOLS {
            for join in JOINS {
                for cap in CAPS {
                    let Some(r) = check(c, join, cap, tol, &mut fails) else {
                        continue;
                    };
                    runs += 1;
                    if tol == 0.25 {
                        lo = lo.min(r.lines);
                        hi = hi.max(r.lines);
                    }
                    if let Some(a) = r.area {
                        errs.push(format!(
                            "{:+.3} (-{:.3} +{:.3})",
                            100.0 * (a.outline - a.exact) / a.exact,
                            100.0 * a.missing / a.exact,
                            100.0 * a.extra / a.exact
                        ));
                    }
                }
            }
        }
        let count = if hi == 0 && lo == usize::MAX {
            "err".to_string()
        } else {
            format!("{lo}..{hi}")
        };
        println!(
            "{:<36} {:>8.0e} {:>5} {:>15}  {}",
            c.name,
            c.width,
            c.wide,
            count,
            errs.join(" | "),
        );
    }
    println!("{runs} runs in {:.2} s", t0.elapsed().as_secs_f64());
    assert!(runs > CASES.len() * 12, "too few runs: {runs}");
    assert!(
        fails.is_empty(),
        "{} failures:\n{}",
        fails.len(),
        fails.join("\n")
    );
}

#[test]
fn wide_flags_match_the_geometry() {
    for c in CASES {
        let r = min_radius(c);
        let h = 0.5 * c.width as f64;
        assert_eq!(
            c.wide,
            h > r,
            "{}: h {h}, min radius of curvature {r}",
            c.name
        );
    }
}

#[test]
fn zero_length_subpaths_draw_dots_and_squares() {
    // SVG 2: a zero-length subpath with round caps draws a disc of radius
    // h, with square caps an axis-aligned square of side 2h (oriented along
    // +x), with butt caps nothing.
    let dots: [(&str, Vec<Seg>); 3] = [
        ("line", vec![L([50.0, 40.0])]),
        ("cubic", vec![C([50.0, 40.0], [50.0, 40.0], [50.0, 40.0])]),
        ("quad", vec![Q([50.0, 40.0], [50.0, 40.0])]),
    ];
    for (name, segs) in dots {
        for width in [1.0f32, 10.0, 1e3] {
            for join in JOINS {
                for tol in TOLS {
                    let h = 0.5 * width as f64;
                    let sp = [Subpath {
                        start: [50.0, 40.0],
                        segs: segs.clone(),
                        closed: false,
                    }];
                    for (cap, want) in [
                        (Cap::Round, std::f64::consts::PI * h * h),
                        (Cap::Square, 4.0 * h * h),
                        (Cap::Butt, 0.0),
                    ] {
                        let what = format!("dot {name} w{width} {join:?} {cap:?} tol {tol}");
                        let enc = one_path(Transform::IDENTITY, &stroke(width, join, cap), &sp);
                        let lines = expand_cpu(&enc, tol).unwrap().lines;
                        assert!(all_finite(&lines), "{what}");
                        assert_watertight_enc(&enc, tol, &what);
                        let a = nonzero_area(&lines, 2000);
                        if cap == Cap::Butt {
                            assert!(a <= 1e-6 * h * h, "{what}: area {a}");
                        } else {
                            // The round dot's chords cut at most tol deep
                            // (area ≤ 2πh·tol); 2% as asked, plus that.
                            let slack = if cap == Cap::Round {
                                2.0 * std::f64::consts::PI * h * tol as f64
                            } else {
                                0.0
                            };
                            assert!(
                                (a - want).abs() <= 0.02 * want + slack,
                                "{what}: area {a} want {want}"
                            );
                            // With tol < h every semicircle has ≥ 2 chords,
                            // so the polygon contains the centre.
                            if (tol as f64) < h {
                                let c = [50.0, 40.0];
                                assert_ne!(winding(&lines, c), 0, "{what}: centre not covered");
                            }
                        }
                    }
                }
            }
        }
    }
}

#[test]
fn zero_width_draws_nothing() {
    for c in CASES.iter().filter(|c| !c.may_err) {
        for join in JOINS {
            for cap in CAPS {
                let enc = one_path(Transform::IDENTITY, &stroke(0.0, join, cap), &subpaths(c));
                let soup = expand_cpu(&enc, 0.25).unwrap();
                assert_eq!(
                    soup.lines.len(),
                    0,
                    "{} {join:?} {cap:?}: zero width drew lines",
                    c.name
                );
            }
        }
    }
}

#[test]
fn turn_of_180_degrees_between_lines_every_join() {
    // M0 0 L100 0 L0 0: the outline must cover the rectangle
    // [0,100]×[−h,h] (caps aside) and the turn's outer side must stay within
    // the join's reach: bevel/miter (miter falls back to bevel at 180°)
    // add nothing beyond x = 100, round reaches 100 + h, miter-clip is cut
    // at limit·h = 4h.
    let h = 5.0f64;
    let sp = [Subpath::polyline(
        &[[0.0, 0.0], [100.0, 0.0], [0.0, 0.0]],
        false,
    )];
    for join in JOINS {
        for cap in CAPS {
            let what = format!("180 turn {join:?} {cap:?}");
            let enc = one_path(Transform::IDENTITY, &stroke(2.0 * h as f32, join, cap), &sp);
            let lines = expand_cpu(&enc, 0.25).unwrap().lines;
            assert!(all_finite(&lines), "{what}");
            assert_watertight_enc(&enc, 0.25, &what);
            for x in [1.0, 50.0, 99.0] {
                for y in [-0.9 * h, 0.0, 0.9 * h] {
                    assert_ne!(winding(&lines, [x, y]), 0, "{what}: ({x}, {y}) not covered");
                }
            }
            let b = bbox(&lines);
            let reach = match join {
                Join::Bevel | Join::Miter => 100.0,
                Join::Round => 100.0 + h,
                Join::MiterClip => 100.0 + 4.0 * h,
            };
            // Round: the arc's chords stay within tol inside the circle.
            let slack = if join == Join::Round { 0.25 } else { 0.0 };
            assert!(
                b[2] <= reach + 1e-3 && b[2] >= reach - slack - 1e-3,
                "{what}: right end {} want {reach}",
                b[2]
            );
            assert!(b[1] >= -h - 1e-3 && b[3] <= h + 1e-3, "{what}: bbox {b:?}");
        }
    }
}

// ---------------------------------------------------------------------------
// Regressions: two defects this table found, kept with their exact inputs.

/// Winding numbers at 16 points on the circle of radius `r` around `c`.
fn windings_around(lines: &[Line], c: [f64; 2], r: f64) -> Vec<i32> {
    (0..16)
        .map(|k| {
            let a = k as f64 * std::f64::consts::TAU / 16.0;
            winding(lines, [c[0] + r * a.cos(), c[1] + r * a.sin()])
        })
        .collect()
}

#[test]
fn cusp_tip_is_covered() {
    // The cubic (0,0),(100,100),(0,100),(100,0) has an exact cusp at t = ½,
    // at (50, 75); the perturbed ones have near cusps there (the paper,
    // §7.4: a cusp renders like a near cusp, whose parallel curve sweeps
    // around the tip). Every point within 0.8·h of the tip is in the swept
    // area, 0.2·h = 1 px ≫ tol inside it, so a weakly correct outline must
    // cover it. The defect: the outline ran straight through the cusp
    // (… (45.0, 75.01) -> (55.0, 75.01) …), leaving the half disc above the
    // tip at winding 0; corners inside a segment now get a round join on
    // their outer side (`OffsetFlattener`).
    let h = 5.0f64;
    let mut bad = Vec::new();
    for p2x in [0.0f32, 1e-3, -1e-3, 1e-6, -1e-6] {
        let sp = [Subpath {
            start: [0.0, 0.0],
            segs: vec![C([100.0, 100.0], [p2x, 100.0], [100.0, 0.0])],
            closed: false,
        }];
        for tol in TOLS {
            let enc = one_path(
                Transform::IDENTITY,
                &stroke(2.0 * h as f32, Join::Round, Cap::Round),
                &sp,
            );
            let lines = expand_cpu(&enc, tol).unwrap().lines;
            let w = windings_around(&lines, [50.0, 75.0], 0.8 * h);
            if w.contains(&0) {
                bad.push(format!(
                    "p2 = ({p2x}, 100) tol {tol}: windings around the tip {w:?}"
                ));
            }
        }
    }
    assert!(bad.is_empty(), "cusp tip not covered:\n{}", bad.join("\n"));
}

#[test]
fn collinear_quad_overshoot_is_covered() {
    // The quad (0,0),(100,0),(50,0) runs along the x axis to x = 200/3 at
    // t = ⅔ and back to 50. Its swept area is [−5, 71.7] × [−5, 5] (w 10,
    // round caps); every centre-line point must be covered. The defect: the
    // two offset "curves" came out as the straight lines (0,5)->(50,−5) and
    // (50,5)->(0,−5): the straight spirals were spanned by one chord, which
    // skipped the cusp squeezed into a tiny piece at t = ⅔.
    let sp = [Subpath {
        start: [0.0, 0.0],
        segs: vec![Q([100.0, 0.0], [50.0, 0.0])],
        closed: false,
    }];
    let mut bad = Vec::new();
    for join in JOINS {
        for cap in CAPS {
            let enc = one_path(Transform::IDENTITY, &stroke(10.0, join, cap), &sp);
            let lines = expand_cpu(&enc, 0.25).unwrap().lines;
            for x in [10.0, 25.0, 40.0, 55.0, 60.0, 66.0] {
                for y in [-3.0, 0.5, 3.0] {
                    if winding(&lines, [x, y]) == 0 {
                        bad.push(format!("{join:?} {cap:?}: ({x}, {y})"));
                    }
                }
            }
        }
    }
    let first: Vec<&String> = bad.iter().take(12).collect();
    assert!(
        bad.is_empty(),
        "{} uncovered points inside the stroke, first: {first:?}",
        bad.len()
    );
}
