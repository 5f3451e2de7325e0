//! The dash pass (CPU only, before expansion; SVG 2 `stroke-dasharray`,
//! `stroke-dashoffset`).
//!
//! Every dashed path is rewritten into open subpaths, one per dash, which
//! then go through the same per-segment kernel as any stroke; the rewritten
//! scene is a new [`Encoding`] built with [`crate::builder`].
//!
//! * Arc length is measured on the Euler spiral segments of each source
//!   segment ([`crate::euler::for_each_euler`] at [`DASH_TOL_FRACTION`] of the
//!   local tolerance); dash boundaries cut a spiral with
//!   [`crate::euler::EulerSeg::subsegment`], so dash lengths are exact up to
//!   the spiral fit.
//! * Each spiral piece of a dash becomes one segment: a line when the piece
//!   is straight, else the cubic of paper §7.1 with arm lengths
//!   d = 2 / (3 (1 + cos θ)) × chord at both ends (θ the chord-relative end
//!   angle), along the piece's end tangents. Its deviation from the spiral
//!   is the §7.1 estimate 4.6255e-6 |θ0 + θ1|⁵ + 7.5e-3 |θ0 + θ1|² |θ0 − θ1|
//!   (× chord), negligible for the small angles of tolerance-sized pieces.
//! * The pattern (already validated and repeated to even length by the
//!   encoder; re-normalized here with `strokex_encode::normalize_dashes` for
//!   hand-built input: negative values or a zero sum mean solid) restarts at
//!   every subpath, at `dash_offset` modulo the pattern length (negative
//!   offsets wrap), like resvg / tiny-skia.
//! * A closed subpath whose pattern is "on" both at its start and at its end
//!   has its last dash joined with its first (the dash crosses the start
//!   point with a join, not two caps). A closed subpath covered by a single
//!   dash stays closed.
//! * A zero-length dash (a 0 entry in the array) is drawn, for round and
//!   square caps, as a line of length 2⁻¹⁶·max(1, |p|) along the path's
//!   tangent, so its cap is oriented along the path; with butt caps it draws
//!   nothing and is dropped.
//!
//! Bounds: a pattern whose period is below the device tolerance
//! (period · σ_max < tol) cannot be resolved by the flattening anyway and is
//! drawn solid (a documented approximation: the true coverage of such a
//! pattern is partial). Otherwise a path whose dash count, estimated from its
//! control polygon length (≥ arc length), would exceed [`MAX_DASHES`] fails
//! with [`StrokeError::TooManyDashes`].

use strokex_encode::{decode, normalize_dashes, Cap, DecodedSubpath, Encoding, Segment, Style};

use crate::builder::{EncodingBuilder, Seg, Subpath};
use crate::euler::flatten::CUSP_PIECE_DOT;
use crate::euler::{for_each_euler, EulerSeg, Vec2};
use crate::StrokeError;

/// Fraction of the local tolerance used for the arc-length spirals.
pub const DASH_TOL_FRACTION: f32 = 0.1;

/// Most dashes in one path.
pub const MAX_DASHES: usize = 1 << 20;

fn has_dashes(style: &Style) -> bool {
    matches!(style, Style::Stroke(s) if !s.dash_array.is_empty())
}

/// Rewrite every dashed path of `enc` as dashes; `None` when no path is
/// dashed (the caller keeps `enc`). `tol` is the device tolerance.
pub fn dash_encoding(enc: &Encoding, tol: f32) -> Result<Option<Encoding>, StrokeError> {
    if !enc.styles.iter().any(has_dashes) {
        return Ok(None);
    }
    let paths = decode(enc).map_err(|e| StrokeError::Malformed(e.to_string()))?;
    if paths.len() != enc.draws.len() {
        return Err(StrokeError::Malformed(format!(
            "{} decoded paths for {} draws",
            paths.len(),
            enc.draws.len()
        )));
    }
    let mut b = EncodingBuilder::new(enc.width, enc.height);
    for (path_ix, p) in paths.iter().enumerate() {
        let mut style = p.style.clone();
        let mut subpaths: Vec<Subpath> = p.subpaths.iter().map(to_subpath).collect();
        if let Style::Stroke(s) = &mut style {
            let pattern = normalize_dashes(&s.dash_array);
            s.dash_array.clear();
            let sigma = p.transform.max_scale();
            let period: f64 = pattern.iter().map(|&d| d as f64).sum();
            if !pattern.is_empty() && sigma > 0.0 && period * sigma as f64 >= tol as f64 {
                let tol_local = tol / sigma;
                let dot_caps = s.start_cap != Cap::Butt || s.end_cap != Cap::Butt;
                let est = estimate_dashes(&p.subpaths, &pattern, period);
                if est > MAX_DASHES as f64 {
                    return Err(StrokeError::TooManyDashes {
                        path: path_ix,
                        limit: MAX_DASHES,
                    });
                }
                let mut out = Vec::new();
                for sp in &p.subpaths {
                    let finite = dash_subpath(
                        sp,
                        &pattern,
                        s.dash_offset as f64,
                        tol_local,
                        dot_caps,
                        &mut out,
                    )?;
                    if !finite {
                        return Err(StrokeError::Overflow {
                            path: path_ix as u32,
                        });
                    }
                }
                subpaths = out;
            }
        }
        let encoded = b.path(p.transform, &style, enc.draws[path_ix].clone(), &subpaths);
        if !encoded {
            // Keep the path count: a path whose pattern leaves nothing is
            // still a drawn (empty) path. Encode an invisible zero-width
            // stroke of one zero-length line.
            let mut empty = style.clone();
            if let Style::Stroke(s) = &mut empty {
                s.width = 0.0;
            }
            let pt = p
                .subpaths
                .first()
                .and_then(|sp| sp.segments.first())
                .map_or([0.0; 2], |s| s.points()[0]);
            b.path(
                p.transform,
                &empty,
                enc.draws[path_ix].clone(),
                &[Subpath::polyline(&[pt, pt], false)],
            );
        }
    }
    let mut out = b.finish();
    // The paths keep their numbers, so the scene stream stays as it was.
    out.groups = enc.groups.clone();
    out.scene = enc.scene.clone();
    out.images = enc.images.clone();
    out.unsupported = enc.unsupported.clone();
    Ok(Some(out))
}

fn to_subpath(sp: &DecodedSubpath) -> Subpath {
    let start = sp.segments.first().map_or([0.0; 2], |s| s.points()[0]);
    Subpath {
        start,
        segs: sp
            .segments
            .iter()
            .map(|s| match *s {
                Segment::Line([_, p]) => Seg::Line(p),
                Segment::Quad([_, a, p]) => Seg::Quad(a, p),
                Segment::Cubic([_, a, b, p]) => Seg::Cubic(a, b, p),
            })
            .collect(),
        closed: sp.closed,
    }
}

/// Upper bound of the dash count: (control polygon length / period + 1) ×
/// on-entries per subpath.
fn estimate_dashes(subpaths: &[DecodedSubpath], pattern: &[f32], period: f64) -> f64 {
    let per_period = (pattern.len() / 2) as f64;
    subpaths
        .iter()
        .map(|sp| {
            let len: f64 = sp
                .segments
                .iter()
                .map(|s| {
                    s.points()
                        .windows(2)
                        .map(|w| ((w[1][0] - w[0][0]) as f64).hypot((w[1][1] - w[0][1]) as f64))
                        .sum::<f64>()
                })
                .sum();
            (len / period + 1.0) * per_period
        })
        .sum()
}

/// Where in the pattern a subpath starts: entry index and length left in it.
fn pattern_start(pattern: &[f32], offset: f64) -> (usize, f64) {
    let period: f64 = pattern.iter().map(|&d| d as f64).sum();
    let mut pos = offset.rem_euclid(period);
    let mut i = 0;
    // Skip whole entries; stop inside an entry (a dash starting exactly at
    // an entry boundary begins with that entry, so an offset equal to the
    // first dash starts with the gap). The loop ends: every full pattern
    // reduces pos by `period` > pos.
    while pos > 0.0 && (pattern[i] as f64) <= pos {
        pos -= pattern[i] as f64;
        i = (i + 1) % pattern.len();
    }
    (i, pattern[i] as f64 - pos)
}

/// A dash under construction.
struct Dash {
    start: [f32; 2],
    segs: Vec<Seg>,
    /// Tangent at the start (for zero-length dashes).
    tan: Vec2,
}

/// The dashes of one subpath, appended to `out`. `Ok(false)` when a spiral's
/// arc length overflows f32 (control points near `f32::MAX`): the walk
/// along it would never reach its end, so the path cannot be dashed.
fn dash_subpath(
    sp: &DecodedSubpath,
    pattern: &[f32],
    offset: f64,
    tol_local: f32,
    dot_caps: bool,
    out: &mut Vec<Subpath>,
) -> Result<bool, StrokeError> {
    let first_out = out.len();
    let (mut i, mut left) = pattern_start(pattern, offset);
    let starts_on = i % 2 == 0;
    let mut toggled = false;
    let mut cur: Option<Dash> = None;
    if starts_on {
        let p0 = sp.segments.first().map_or([0.0; 2], |s| s.points()[0]);
        cur = Some(Dash {
            start: p0,
            segs: Vec::new(),
            tan: Vec2::new(1.0, 0.0),
        });
    }
    let es_tol = tol_local * DASH_TOL_FRACTION;
    let mut overflow = false;
    for seg in &sp.segments {
        // The segment's 2 to 4 points, without a heap allocation per segment.
        let mut buf = [Vec2::ZERO; 4];
        let n = seg.points().len().min(4);
        for (b, &p) in buf.iter_mut().zip(seg.points()) {
            *b = Vec2::from_array(p);
        }
        for_each_euler(&buf[..n], es_tol, &mut |es: &EulerSeg| {
            let len = es.arc_length() as f64;
            // An infinite or NaN length never satisfies `left > avail`
            // below: the loop would not end.
            if overflow || !len.is_finite() {
                overflow = true;
                return;
            }
            let mut s = 0.0f64;
            loop {
                let avail = len - s;
                if left > avail {
                    if let Some(d) = &mut cur {
                        push_piece(d, es, s, len, len);
                    }
                    left -= avail;
                    break;
                }
                let s_end = s + left;
                if let Some(mut d) = cur.take() {
                    push_piece(&mut d, es, s, s_end, len);
                    finish_dash(d, dot_caps, out);
                } else {
                    let f = frac(s_end, len);
                    cur = Some(Dash {
                        start: es.eval(f).to_array(),
                        segs: Vec::new(),
                        tan: es.tangent(f),
                    });
                }
                toggled = true;
                i = (i + 1) % pattern.len();
                left = pattern[i] as f64;
                s = s_end;
            }
        })?;
        if overflow {
            return Ok(false);
        }
    }
    let ends_on = cur.is_some();
    if let Some(d) = cur {
        if sp.closed && !toggled {
            // One dash covers the whole closed subpath: keep it closed.
            out.push(to_subpath(sp));
            return Ok(true);
        }
        if sp.closed && starts_on && ends_on && out.len() > first_out {
            // Join the last dash with the first across the start point.
            let first = out.remove(first_out);
            let mut segs = d.segs;
            segs.extend(first.segs);
            out.push(Subpath {
                start: d.start,
                segs,
                closed: false,
            });
            return Ok(true);
        }
        finish_dash(d, dot_caps, out);
    }
    Ok(true)
}

fn frac(s: f64, len: f64) -> f32 {
    if len > 0.0 {
        (s / len) as f32
    } else {
        0.0
    }
}

/// Append the spiral piece between arc lengths `s0` and `s1` to the dash.
fn push_piece(d: &mut Dash, es: &EulerSeg, s0: f64, s1: f64, len: f64) {
    let (f0, f1) = (frac(s0, len), frac(s1, len));
    if d.segs.is_empty() {
        d.tan = es.tangent(f0);
    }
    if !(f1 > f0) {
        return;
    }
    let sub = es.subsegment(f0, f1);
    let p1 = sub.p1.to_array();
    let chord = (sub.p1 - sub.p0).length();
    if sub.is_straight() {
        if sub.tan0.dot(sub.tan1) < CUSP_PIECE_DOT {
            // A cusp piece (the tangent reverses in it, issue 16): as a
            // line it would meet its neighbours with the path's join, not
            // the cusp's sweep round the tip. A tiny cubic leaving along
            // tan0 and arriving along tan1 turns back the same way, and the
            // stroker draws it as the cusp it is.
            let m = sub.p0.x.abs().max(sub.p0.y.abs()).max(1.0);
            let l = chord.max(m * (1.0 / 65536.0));
            let c1 = sub.p0 + sub.tan0 * l;
            let c2 = sub.p1 - sub.tan1 * l;
            d.segs.push(Seg::Cubic(c1.to_array(), c2.to_array(), p1));
        } else {
            d.segs.push(Seg::Line(p1));
        }
        return;
    }
    let arm = |th: f32| 2.0 / (3.0 * (1.0 + th.cos())) * chord;
    let c1 = sub.p0 + sub.tan0 * arm(sub.th0);
    let c2 = sub.p1 - sub.tan1 * arm(sub.th1);
    if !(c1.is_finite() && c2.is_finite()) {
        // An end angle of ±π (1 + cos θ = 0), or a NaN one, has no §7.1
        // cubic: keep the piece as its chord rather than a NaN control
        // point, which the flattener would reject as malformed.
        d.segs.push(Seg::Line(p1));
        return;
    }
    d.segs.push(Seg::Cubic(c1.to_array(), c2.to_array(), p1));
}

fn finish_dash(d: Dash, dot_caps: bool, out: &mut Vec<Subpath>) {
    if !d.segs.is_empty() {
        out.push(Subpath {
            start: d.start,
            segs: d.segs,
            closed: false,
        });
    } else if dot_caps {
        let p = d.start;
        let eps = 2f32.powi(-16) * p[0].abs().max(p[1].abs()).max(1.0);
        let q = [p[0] + d.tan.x * eps, p[1] + d.tan.y * eps];
        out.push(Subpath::polyline(&[p, q], false));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pattern_start_wraps_negative_offsets() {
        let pat = [3.0f32, 2.0];
        assert_eq!(pattern_start(&pat, 0.0), (0, 3.0));
        assert_eq!(pattern_start(&pat, 1.0), (0, 2.0));
        assert_eq!(pattern_start(&pat, 3.0), (1, 2.0));
        assert_eq!(pattern_start(&pat, 4.0), (1, 1.0));
        // -1 ≡ 4 (mod 5).
        assert_eq!(pattern_start(&pat, -1.0), (1, 1.0));
        assert_eq!(pattern_start(&pat, -6.0), (1, 1.0));
        // A leading zero-length dash at offset 0 is kept (a dot at the start).
        assert_eq!(pattern_start(&[0.0, 4.0], 0.0), (0, 0.0));
    }

    /// Found by the CLI's fuzz harness: control points near `f32::MAX` make
    /// a spiral's arc length infinite, and with dash entries long enough
    /// to pass the dash-count bound, the walk along the spiral never ended
    /// (and grew its dash without bound). Now an overflow error.
    #[test]
    fn an_infinite_arc_length_is_an_overflow_not_a_hang() {
        use crate::builder::{black_draw, EncodingBuilder};
        use strokex_encode::{Join, Stroke, Transform};
        let style = Style::Stroke(Stroke {
            width: 1.0,
            join: Join::Miter,
            start_cap: Cap::Butt,
            end_cap: Cap::Butt,
            miter_limit: 4.0,
            dash_array: vec![1e38, 15.24, 26.62],
            dash_offset: 0.0,
        });
        let mut b = EncodingBuilder::new(64, 64);
        b.path(
            Transform::IDENTITY,
            &style,
            black_draw(""),
            &[Subpath {
                start: [0.0, 1e38],
                segs: vec![Seg::Cubic([0.0, 1e38], [3.4e38, 0.0], [48.0, 54.5])],
                closed: false,
            }],
        );
        let r = dash_encoding(&b.finish(), 0.25);
        assert!(
            matches!(r, Err(StrokeError::Overflow { path: 0 })),
            "{:?}",
            r.map(|e| e.map(|e| e.path_tags.len()))
        );
    }
}
