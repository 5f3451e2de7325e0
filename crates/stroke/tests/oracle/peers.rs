//! Peer stroke expanders, flattened to line soups at the same overall
//! tolerance `tol` as strokex.
//!
//! Tolerance budget (the triangle inequality adds the two stages' errors):
//! * tiny-skia 0.12: its stroker approximates the offset with quads and checks
//!   the approximation against the true offset to within `inv_res_scale` =
//!   1/(4·res_scale) (Skia's SkStroke). We pass res_scale = 1/(2·tol), i.e. a
//!   nominal stroker tolerance of tol/2, then flatten its quads/cubics with
//!   Wang's formula at tol/2 (`flatten`). tiny-skia works in f32.
//! * kurbo 0.13: `kurbo::stroke` at tolerance tol/2 (cubic fits of the
//!   offset, error-checked), then `kurbo::flatten` at tol/2.

use super::exact::{Cap, Cubic};
use super::flatten::flatten_bezier;
use super::geom::{v2, Seg, V2};

pub fn ts_cap(cap: Cap) -> tiny_skia::LineCap {
    match cap {
        Cap::Butt => tiny_skia::LineCap::Butt,
        Cap::Square => tiny_skia::LineCap::Square,
        Cap::Round => tiny_skia::LineCap::Round,
    }
}

pub fn kurbo_cap(cap: Cap) -> kurbo::Cap {
    match cap {
        Cap::Butt => kurbo::Cap::Butt,
        Cap::Square => kurbo::Cap::Square,
        Cap::Round => kurbo::Cap::Round,
    }
}

fn tp(p: tiny_skia::Point) -> V2 {
    v2(p.x as f64, p.y as f64)
}

/// Flatten a tiny-skia path (lines, quads, cubics) at `tol`, appending
/// segments; closes subpaths explicitly.
pub fn flatten_ts_path(path: &tiny_skia::Path, tol: f64, out: &mut Vec<Seg>) {
    use tiny_skia::PathSegment as S;
    let mut start = V2::default();
    let mut last = V2::default();
    for seg in path.segments() {
        match seg {
            S::MoveTo(p) => {
                start = tp(p);
                last = start;
            }
            S::LineTo(p) => {
                let p = tp(p);
                out.push((last, p));
                last = p;
            }
            S::QuadTo(a, p) => {
                let p = tp(p);
                flatten_bezier(&[last, tp(a), p], tol, out);
                last = p;
            }
            S::CubicTo(a, b, p) => {
                let p = tp(p);
                flatten_bezier(&[last, tp(a), tp(b), p], tol, out);
                last = p;
            }
            S::Close => {
                if last != start {
                    out.push((last, start));
                }
                last = start;
            }
        }
    }
}

/// tiny-skia: stroke `path` at overall tolerance `tol` and flatten.
/// Returns false when tiny-skia produced no outline.
pub fn tiny_skia_lines(
    path: &tiny_skia::Path,
    stroke: &tiny_skia::Stroke,
    tol: f64,
    out: &mut Vec<Seg>,
) -> bool {
    let res_scale = (1.0 / (2.0 * tol)) as f32;
    match path.stroke(stroke, res_scale) {
        Some(outline) => {
            flatten_ts_path(&outline, 0.5 * tol, out);
            true
        }
        None => false,
    }
}

/// kurbo: stroke `path` at overall tolerance `tol` and flatten.
pub fn kurbo_lines(path: &kurbo::BezPath, stroke: &kurbo::Stroke, tol: f64, out: &mut Vec<Seg>) {
    let outline = kurbo::stroke(
        path.iter(),
        stroke,
        &kurbo::StrokeOpts::default(),
        0.5 * tol,
    );
    let kp = |p: kurbo::Point| v2(p.x, p.y);
    let mut start = V2::default();
    let mut last = V2::default();
    kurbo::flatten(&outline, 0.5 * tol, |el| match el {
        kurbo::PathEl::MoveTo(p) => {
            start = kp(p);
            last = start;
        }
        kurbo::PathEl::LineTo(p) => {
            let p = kp(p);
            out.push((last, p));
            last = p;
        }
        kurbo::PathEl::ClosePath => {
            if last != start {
                out.push((last, start));
            }
            last = start;
        }
        // flatten emits only lines; other elements cannot occur.
        _ => {}
    });
}

/// tiny-skia on one cubic. `None` when tiny-skia rejects the input.
pub fn tiny_skia_cubic(c: &Cubic, width: f64, cap: Cap, tol: f64) -> Option<Vec<Seg>> {
    let [p0, p1, p2, p3] = c.p;
    let mut pb = tiny_skia::PathBuilder::new();
    pb.move_to(p0.x as f32, p0.y as f32);
    pb.cubic_to(
        p1.x as f32,
        p1.y as f32,
        p2.x as f32,
        p2.y as f32,
        p3.x as f32,
        p3.y as f32,
    );
    let path = pb.finish()?;
    let stroke = tiny_skia::Stroke {
        width: width as f32,
        line_cap: ts_cap(cap),
        ..Default::default()
    };
    let mut out = Vec::new();
    tiny_skia_lines(&path, &stroke, tol, &mut out).then_some(out)
}

/// kurbo on one cubic.
pub fn kurbo_cubic(c: &Cubic, width: f64, cap: Cap, tol: f64) -> Vec<Seg> {
    let [p0, p1, p2, p3] = c.p;
    let kp = |p: V2| kurbo::Point::new(p.x, p.y);
    let mut path = kurbo::BezPath::new();
    path.move_to(kp(p0));
    path.curve_to(kp(p1), kp(p2), kp(p3));
    let stroke = kurbo::Stroke::new(width).with_caps(kurbo_cap(cap));
    let mut out = Vec::new();
    kurbo_lines(&path, &stroke, tol, &mut out);
    out
}
