//! Stroked curves that are lines in all but name: the convention of Skia's
//! stroker (and so of tiny-skia, resvg and Chrome), which strokex follows so
//! that its strokes look like theirs.
//!
//! A quadratic or cubic whose control points all lie within a tiny distance
//! of the line through its two farthest-apart points is stroked as straight
//! lines: the curve is split where it turns back along that line (the
//! extrema of its projection onto the line) and each piece becomes a line.
//! Its caps and joins then follow the line's direction instead of the exact
//! end tangents, which for such a curve are set by control points a
//! fraction of a pixel from the end points (`M 20 160 C 20.0001 160 160 20
//! 160.0001 20`: the exact tangent at the start is horizontal, the curve
//! diagonal; Skia draws a diagonal band with square-on ends, and so do we).
//!
//! "Tiny" is Skia's threshold, scale relative: a control point counts as on
//! the line when its squared distance to it is at most 10⁻⁵ · m², where `m`
//! is the largest coordinate difference (max norm) between two of the
//! curve's points, i.e. within about 0.32 % of the curve's extent. The
//! threshold and the split rule are Skia's; this code is written from that
//! description.
//!
//! Fills are unaffected: a line-like curve is within that distance of its
//! lines, and a fill has no tangent-dependent caps or joins.
//!
//! # The pen (issue 16)
//!
//! Skia's rule looks at the centre line only. Under a pen of half-width h
//! the stroke's outline is the centre line moved by h along the normal, and
//! where the shortcut turns the end tangents onto the chord by an angle θ,
//! the outline (and the butt or square cap) moves by up to 2h·sin(θ/2)
//! beside the centre line's own deviation: a curve 0.2 px from straight
//! under a 185 px pen is drawn 1.6 px off. So the shortcut is taken only
//! where the whole outline stays within [`LINE_LIKE_TOL`] device pixels of
//! the curve's exact outline ([`pen_error`] bounds it), and only for curves
//! that do not turn back along the line: a turning point is a cusp of the
//! centre line, whose exact stroke sweeps the pen's whole disc round the tip
//! (the limit of near cusps), which a join of the split lines does not draw;
//! the stroker's cusp handling does. Curves beyond either test are stroked
//! as the curves they are.

/// Squared distance of `p` from the line through `a` and `b` (from `a`
/// when the two coincide).
fn dist2_to_line(p: [f32; 2], a: [f32; 2], b: [f32; 2]) -> f64 {
    let (px, py) = (f64::from(p[0] - a[0]), f64::from(p[1] - a[1]));
    let (dx, dy) = (f64::from(b[0] - a[0]), f64::from(b[1] - a[1]));
    let len2 = dx * dx + dy * dy;
    if len2 == 0.0 {
        return px * px + py * py;
    }
    let cross = px * dy - py * dx;
    cross * cross / len2
}

/// The two points farthest apart in the max norm, and that distance.
fn outer_pair(pts: &[[f32; 2]]) -> (usize, usize, f64) {
    let mut best = (0, 1, -1.0);
    for i in 0..pts.len() {
        for j in i + 1..pts.len() {
            let d = f64::from(
                (pts[j][0] - pts[i][0])
                    .abs()
                    .max((pts[j][1] - pts[i][1]).abs()),
            );
            if d > best.2 {
                best = (i, j, d);
            }
        }
    }
    best
}

/// True when every point of `pts` lies within Skia's slop of the line
/// through the farthest-apart pair (see the module docs).
fn in_line(pts: &[[f32; 2]]) -> bool {
    let (a, b, m) = outer_pair(pts);
    let slop = m * m * 1e-5;
    pts.iter()
        .enumerate()
        .filter(|&(i, _)| i != a && i != b)
        .all(|(_, &p)| dist2_to_line(p, pts[a], pts[b]) <= slop)
}

fn eval(pts: &[[f32; 2]], t: f64) -> [f32; 2] {
    let mut q: Vec<[f64; 2]> = pts
        .iter()
        .map(|p| [f64::from(p[0]), f64::from(p[1])])
        .collect();
    // de Casteljau: exact enough and degree agnostic.
    while q.len() > 1 {
        q = q
            .windows(2)
            .map(|w| {
                [
                    w[0][0] + (w[1][0] - w[0][0]) * t,
                    w[0][1] + (w[1][1] - w[0][1]) * t,
                ]
            })
            .collect();
    }
    [q[0][0] as f32, q[0][1] as f32]
}

/// Parameters in (0, 1) where the curve's projection onto the direction
/// `d` turns back: roots of the derivative of that projection (degree 1
/// for quadratics, 2 for cubics), sorted.
fn turning_points(pts: &[[f32; 2]], d: [f64; 2]) -> Vec<f64> {
    let s: Vec<f64> = pts
        .iter()
        .map(|p| f64::from(p[0]) * d[0] + f64::from(p[1]) * d[1])
        .collect();
    let mut roots = Vec::new();
    match s.len() {
        3 => {
            // s'(t) ∝ (s1 - s0)(1 - t) + (s2 - s1) t
            let (a, b) = (s[1] - s[0], s[2] - s[1]);
            if a != b {
                roots.push(a / (a - b));
            }
        }
        4 => {
            // s'(t) ∝ a(1-t)² + 2b t(1-t) + c t², with a, b, c the
            // differences of consecutive projections.
            let (a, b, c) = (s[1] - s[0], s[2] - s[1], s[3] - s[2]);
            let (qa, qb, qc) = (a - 2.0 * b + c, 2.0 * (b - a), a);
            if qa.abs() < 1e-12 * (a.abs() + b.abs() + c.abs()) {
                if qb != 0.0 {
                    roots.push(-qc / qb);
                }
            } else {
                let disc = qb * qb - 4.0 * qa * qc;
                if disc >= 0.0 {
                    let r = disc.sqrt();
                    roots.push((-qb - r) / (2.0 * qa));
                    roots.push((-qb + r) / (2.0 * qa));
                }
            }
        }
        _ => {}
    }
    roots.retain(|t| *t > 0.0 && *t < 1.0);
    roots.sort_by(f64::total_cmp);
    roots.dedup();
    roots
}

/// Largest distance, in device pixels, by which the shortcut may move a
/// stroke's outline (see the module docs): a tenth of strokex's default
/// tolerance, so that the shortcut stays invisible at every tolerance in
/// use (tolerances below it are met by the stroker, not by the shortcut).
pub const LINE_LIKE_TOL: f64 = 0.01;

/// A bound, in the curve's own units, on how far the outline of the stroke
/// of `pts` with half-width `h` moves when the curve is replaced by its
/// chord, or `None` when the curve turns back along the chord. The curve
/// lies in its control polygon's hull, so its centre line is within `d` (the
/// largest distance of a control point from the chord's line) of the chord;
/// its tangent lies in the cone of the control polygon's edges (the
/// hodograph's control points), so the angle θ between the tangent and the
/// chord is at most the largest edge angle, and the unit normal and tangent
/// each move by at most 2·sin(θ/2): the offset and a square cap's corner
/// (p ± h·n + h·u) move by at most d + 2·h·2·sin(θ/2).
pub fn pen_error(pts: &[[f32; 2]], h: f64) -> Option<f64> {
    let a = pts[0];
    let b = pts[pts.len() - 1];
    let (cx, cy) = (f64::from(b[0] - a[0]), f64::from(b[1] - a[1]));
    let cl = (cx * cx + cy * cy).sqrt();
    if !(cl > 0.0) {
        return None;
    }
    let mut d2 = 0.0f64;
    for &p in &pts[1..pts.len() - 1] {
        d2 = d2.max(dist2_to_line(p, a, b));
    }
    let mut worst = 0.0f64;
    for w in pts.windows(2) {
        let (ex, ey) = (f64::from(w[1][0] - w[0][0]), f64::from(w[1][1] - w[0][1]));
        let el = (ex * ex + ey * ey).sqrt();
        if el == 0.0 {
            continue;
        }
        let cos = (ex * cx + ey * cy) / (el * cl);
        if !(cos > 0.0) {
            return None;
        }
        // 2·sin(θ/2) = √(2(1 − cos θ)).
        worst = worst.max((2.0 * (1.0 - cos.min(1.0))).sqrt());
    }
    Some(d2.sqrt() + 2.0 * h.abs() * worst)
}

/// For a stroked quadratic or cubic `pts` (start point included: 3 or 4
/// points) with half-width `h` (local units) drawn at most `scale` device
/// pixels per local unit, the points of the lines to stroke instead when it
/// is line-like and the pen keeps it so (end point last, start point
/// excluded), or `None` to stroke the curve.
pub fn line_like(pts: &[[f32; 2]], h: f32, scale: f32) -> Option<Vec<[f32; 2]>> {
    let kept = line_like_centre(pts)?;
    if kept.len() == 1 && pts.iter().all(|&p| p == pts[0]) {
        // A curve collapsed to a point: a zero-length line keeps the caps.
        return Some(kept);
    }
    let err = pen_error(pts, f64::from(h))?;
    (kept.len() == 1 && f64::from(scale) * err <= LINE_LIKE_TOL).then_some(kept)
}

/// Skia's rule on the centre line alone (the module docs): the lines'
/// points when `pts` is within its slop of a line, split where it turns
/// back.
pub fn line_like_centre(pts: &[[f32; 2]]) -> Option<Vec<[f32; 2]>> {
    if !(pts.len() == 3 || pts.len() == 4) || !in_line(pts) {
        return None;
    }
    let (a, b, m) = outer_pair(pts);
    let end = pts[pts.len() - 1];
    if m == 0.0 {
        // Every point is the same: a zero-length line keeps the caps.
        return Some(vec![end]);
    }
    let (dx, dy) = (
        f64::from(pts[b][0] - pts[a][0]),
        f64::from(pts[b][1] - pts[a][1]),
    );
    let len = (dx * dx + dy * dy).sqrt();
    // Turning points, without repeats of the start, of each other or of
    // the end (a turning point at an end adds nothing); then the end.
    let mut kept = Vec::with_capacity(3);
    let mut prev = pts[0];
    for p in turning_points(pts, [dx / len, dy / len])
        .into_iter()
        .map(|t| eval(pts, t))
    {
        if p != prev && p != end {
            kept.push(p);
            prev = p;
        }
    }
    kept.push(end);
    Some(kept)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_corpus_line_as_curve_cubics_are_lines() {
        // resvg's painting/stroke/line-as-curve-1 and -2.
        for c in [
            [
                [20.0, 160.0],
                [20.0001, 160.0],
                [160.0, 20.0],
                [160.0001, 20.0],
            ],
            [[20.0, 160.0], [20.1, 160.0], [160.0, 20.0], [160.1, 20.0]],
        ] {
            assert_eq!(line_like_centre(&c), Some(vec![c[3]]), "{c:?}");
        }
        // control-points-clamping-1: ends with a near-zero handle.
        let c = [[175.0, 15.0], [175.0, 30.0], [175.1, 175.0], [175.0, 175.0]];
        assert_eq!(line_like_centre(&c), Some(vec![[175.0, 175.0]]));
    }

    #[test]
    fn the_pen_decides_whether_a_near_line_is_a_line() {
        // 0.2 px off a 100 px chord: within Skia's slop.
        let c = [[0.0, 0.0], [30.0, 0.2], [70.0, 0.2], [100.0, 0.0]];
        assert!(line_like_centre(&c).is_some());
        // The end tangents are 0.38° off the chord: a 185 px pen moves the
        // outline by ~1.2 px, a hairline by ~0.2 px: both stay curves.
        assert_eq!(line_like(&c, 92.5, 1.0), None);
        assert_eq!(line_like(&c, 0.5, 1.0), None);
        // 10⁻⁴ px off: a 2 px pen keeps the outline within 0.01 px.
        let c = [[0.0, 0.0], [30.0, 1e-4], [70.0, 1e-4], [100.0, 0.0]];
        assert_eq!(line_like(&c, 1.0, 1.0), Some(vec![[100.0, 0.0]]));
        // ...and at 100× zoom it does not.
        assert_eq!(line_like(&c, 1.0, 100.0), None);
        // The corpus line-as-curve cubic: its start tangent is horizontal,
        // 45° off the chord, so any pen shows it.
        let c = [
            [20.0, 160.0],
            [20.0001, 160.0],
            [160.0, 20.0],
            [160.0001, 20.0],
        ];
        assert_eq!(line_like(&c, 0.5, 1.0), None);
        // An exact line drawn as a cubic is a line under any pen.
        let c = [[0.0, 0.0], [25.0, 25.0], [50.0, 50.0], [100.0, 100.0]];
        assert_eq!(line_like(&c, 500.0, 10.0), Some(vec![[100.0, 100.0]]));
    }

    #[test]
    fn pen_error_bounds_the_outline_of_the_curve() {
        // Sample the curve's offsets at ±h and the square cap corners, and
        // check their distance to the chord's offsets and cap corners.
        let c = [[0.0f32, 0.0], [30.0, 0.3], [80.0, -0.2], [100.0, 0.0]];
        let h = 40.0f64;
        let bound = pen_error(&c, h).unwrap();
        let p = |t: f64| -> [f64; 2] {
            let mt = 1.0 - t;
            let w = [mt * mt * mt, 3.0 * mt * mt * t, 3.0 * mt * t * t, t * t * t];
            let mut q = [0.0; 2];
            for (k, wk) in w.iter().enumerate() {
                q[0] += wk * f64::from(c[k][0]);
                q[1] += wk * f64::from(c[k][1]);
            }
            q
        };
        let mut worst = 0.0f64;
        for i in 0..=1000 {
            let t = i as f64 / 1000.0;
            let (a, b) = (p((t - 1e-6).max(0.0)), p((t + 1e-6).min(1.0)));
            let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
            let l = dx.hypot(dy);
            let (ux, uy) = (dx / l, dy / l);
            let q = p(t);
            for s in [-1.0, 1.0] {
                // Offset point and square-cap corner against the chord's
                // (the chord is the x axis from 0 to 100).
                let o = [q[0] - s * h * uy, q[1] + s * h * ux];
                let lo = [o[0].clamp(0.0, 100.0), s * h];
                worst = worst.max((o[0] - lo[0]).hypot(o[1] - lo[1]));
                let k = [o[0] + h * ux, o[1] + h * uy];
                let kc = [lo[0] + h, s * h];
                if t == 1.0 {
                    worst = worst.max((k[0] - kc[0]).hypot(k[1] - kc[1]));
                }
            }
        }
        assert!(worst <= bound, "{worst} > {bound}");
        assert!(worst > 0.25 * bound, "bound {bound} far above {worst}");
    }

    #[test]
    fn real_curves_stay_curves() {
        let c = [[0.0, 0.0], [30.0, 40.0], [70.0, 40.0], [100.0, 0.0]];
        assert_eq!(line_like_centre(&c), None);
        // 1 % of the extent off the line is a visible bend.
        let c = [[0.0, 0.0], [30.0, 1.0], [70.0, 1.0], [100.0, 0.0]];
        assert_eq!(line_like_centre(&c), None);
        let q = [[0.0, 0.0], [50.0, 2.0], [100.0, 0.0]];
        assert_eq!(line_like_centre(&q), None);
        assert_eq!(line_like_centre(&[[0.0, 0.0], [1.0, 1.0]]), None);
    }

    #[test]
    fn a_collinear_curve_that_turns_back_is_split_where_it_turns() {
        // Goes right to x = 50 + turn, back, then to 50.
        let q = [[0.0, 0.0], [100.0, 0.0], [50.0, 0.0]];
        let lines = line_like_centre(&q).unwrap();
        assert_eq!(lines.len(), 2);
        // s(t) = 200t - 150t², turning at t = 2/3, x = 66.67.
        assert!((lines[0][0] - 200.0 / 3.0).abs() < 1e-3, "{lines:?}");
        assert_eq!(lines[1], [50.0, 0.0]);
        let c = [[0.0, 0.0], [100.0, 0.0], [-50.0, 0.0], [50.0, 0.0]];
        let lines = line_like_centre(&c).unwrap();
        assert_eq!(lines.len(), 3, "{lines:?}");
        assert!(lines[0][0] > 30.0 && lines[1][0] < 20.0, "{lines:?}");
        // Stroked, it stays a curve: its turning points are cusps.
        assert_eq!(line_like(&c, 1.0, 1.0), None);
        assert_eq!(line_like(&q, 1.0, 1.0), None);
    }

    #[test]
    fn a_curve_collapsed_to_a_point_is_a_zero_length_line() {
        let c = [[5.0, 5.0]; 4];
        assert_eq!(line_like_centre(&c), Some(vec![[5.0, 5.0]]));
        assert_eq!(line_like(&c, 10.0, 1.0), Some(vec![[5.0, 5.0]]));
    }
}
