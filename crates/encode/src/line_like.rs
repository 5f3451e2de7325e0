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

/// For a stroked quadratic or cubic `pts` (start point included: 3 or 4
/// points), the points of the lines to stroke instead when it is line-like
/// (end point last, start point excluded), or `None` to stroke the curve.
pub fn line_like(pts: &[[f32; 2]]) -> Option<Vec<[f32; 2]>> {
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
            assert_eq!(line_like(&c), Some(vec![c[3]]), "{c:?}");
        }
        // control-points-clamping-1: ends with a near-zero handle.
        let c = [[175.0, 15.0], [175.0, 30.0], [175.1, 175.0], [175.0, 175.0]];
        assert_eq!(line_like(&c), Some(vec![[175.0, 175.0]]));
    }

    #[test]
    fn real_curves_stay_curves() {
        let c = [[0.0, 0.0], [30.0, 40.0], [70.0, 40.0], [100.0, 0.0]];
        assert_eq!(line_like(&c), None);
        // 1 % of the extent off the line is a visible bend.
        let c = [[0.0, 0.0], [30.0, 1.0], [70.0, 1.0], [100.0, 0.0]];
        assert_eq!(line_like(&c), None);
        let q = [[0.0, 0.0], [50.0, 2.0], [100.0, 0.0]];
        assert_eq!(line_like(&q), None);
        assert_eq!(line_like(&[[0.0, 0.0], [1.0, 1.0]]), None);
    }

    #[test]
    fn a_collinear_curve_that_turns_back_is_split_where_it_turns() {
        // Goes right to x = 50 + turn, back, then to 50.
        let q = [[0.0, 0.0], [100.0, 0.0], [50.0, 0.0]];
        let lines = line_like(&q).unwrap();
        assert_eq!(lines.len(), 2);
        // s(t) = 200t - 150t², turning at t = 2/3, x = 66.67.
        assert!((lines[0][0] - 200.0 / 3.0).abs() < 1e-3, "{lines:?}");
        assert_eq!(lines[1], [50.0, 0.0]);
        let c = [[0.0, 0.0], [100.0, 0.0], [-50.0, 0.0], [50.0, 0.0]];
        let lines = line_like(&c).unwrap();
        assert_eq!(lines.len(), 3, "{lines:?}");
        assert!(lines[0][0] > 30.0 && lines[1][0] < 20.0, "{lines:?}");
    }

    #[test]
    fn a_curve_collapsed_to_a_point_is_a_zero_length_line() {
        let c = [[5.0, 5.0]; 4];
        assert_eq!(line_like(&c), Some(vec![[5.0, 5.0]]));
    }
}
