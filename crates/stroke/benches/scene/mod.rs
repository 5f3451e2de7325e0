//! Stroked paths of the benchmark corpus, in device pixels, and the same
//! scene prepared for each stroker (built once, outside the timed loops).
//!
//! Every stroked path of a usvg tree is pre-transformed by its absolute
//! transform; the stroke width and dash lengths are scaled by √|det| of that
//! transform (exact for the uniform scales of the Nehab set and the tiger).
//! All three strokers then see identical device-space input.

use std::path::{Path, PathBuf};

use strokex_stroke::builder::{black_draw, EncodingBuilder, Seg, Subpath};

/// The corpus folder, `../shared/corpus` from the workspace root.
pub fn corpus_dir() -> PathBuf {
    PathBuf::from(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../../shared/corpus"
    ))
}

#[derive(Clone, Debug)]
pub struct StrokedPath {
    pub path: tiny_skia::Path,
    pub width: f32,
    pub cap: tiny_skia::LineCap,
    pub join: tiny_skia::LineJoin,
    pub miter_limit: f32,
    /// Empty: solid.
    pub dash: Vec<f32>,
    pub dash_offset: f32,
}

/// Stroked paths of one SVG file.
pub fn load_svg(file: &Path) -> Result<Vec<StrokedPath>, String> {
    let text = std::fs::read_to_string(file).map_err(|e| format!("{}: {e}", file.display()))?;
    let tree = usvg::Tree::from_str(&text, &usvg::Options::default())
        .map_err(|e| format!("{}: {e}", file.display()))?;
    let mut out = Vec::new();
    collect(tree.root(), &mut out);
    Ok(out)
}

fn collect(g: &usvg::Group, out: &mut Vec<StrokedPath>) {
    for node in g.children() {
        match node {
            usvg::Node::Group(g) => collect(g, out),
            usvg::Node::Path(p) => {
                let Some(s) = p.stroke() else { continue };
                if !p.is_visible() {
                    continue;
                }
                let ts = p.abs_transform();
                let scale = (ts.sx * ts.sy - ts.kx * ts.ky).abs().sqrt();
                let Some(path) = p.data().clone().transform(ts) else {
                    continue;
                };
                let join = match s.linejoin() {
                    usvg::LineJoin::Miter => tiny_skia::LineJoin::Miter,
                    usvg::LineJoin::MiterClip => tiny_skia::LineJoin::MiterClip,
                    usvg::LineJoin::Round => tiny_skia::LineJoin::Round,
                    usvg::LineJoin::Bevel => tiny_skia::LineJoin::Bevel,
                };
                let cap = match s.linecap() {
                    usvg::LineCap::Butt => tiny_skia::LineCap::Butt,
                    usvg::LineCap::Round => tiny_skia::LineCap::Round,
                    usvg::LineCap::Square => tiny_skia::LineCap::Square,
                };
                let mut dash: Vec<f32> = s
                    .dasharray()
                    .map(|d| d.iter().map(|v| v * scale).collect())
                    .unwrap_or_default();
                if dash.len() % 2 == 1 {
                    dash.extend(dash.clone());
                }
                // Invalid patterns draw solid (SVG 2 §13.5.2).
                let sum: f32 = dash.iter().sum();
                if dash.iter().any(|d| d.is_nan() || *d < 0.0) || sum.is_nan() || sum <= 0.0 {
                    dash.clear();
                }
                out.push(StrokedPath {
                    path,
                    width: s.width().get() * scale,
                    cap,
                    join,
                    miter_limit: s.miterlimit().get(),
                    dash,
                    dash_offset: s.dashoffset() * scale,
                });
            }
            _ => {}
        }
    }
}

/// The scene as a strokex encoding (identity transforms, strokes only).
pub fn to_strokex(paths: &[StrokedPath]) -> strokex_encode::Encoding {
    let mut b = EncodingBuilder::new(0, 0);
    for sp in paths {
        let style = strokex_encode::Style::Stroke(strokex_encode::Stroke {
            width: sp.width,
            join: match sp.join {
                tiny_skia::LineJoin::Miter => strokex_encode::Join::Miter,
                tiny_skia::LineJoin::MiterClip => strokex_encode::Join::MiterClip,
                tiny_skia::LineJoin::Round => strokex_encode::Join::Round,
                tiny_skia::LineJoin::Bevel => strokex_encode::Join::Bevel,
            },
            start_cap: sx_cap(sp.cap),
            end_cap: sx_cap(sp.cap),
            miter_limit: sp.miter_limit,
            dash_array: sp.dash.clone(),
            dash_offset: sp.dash_offset,
        });
        b.path(
            strokex_encode::Transform::IDENTITY,
            &style,
            black_draw(""),
            &subpaths(&sp.path),
        );
    }
    b.finish()
}

fn sx_cap(c: tiny_skia::LineCap) -> strokex_encode::Cap {
    match c {
        tiny_skia::LineCap::Butt => strokex_encode::Cap::Butt,
        tiny_skia::LineCap::Round => strokex_encode::Cap::Round,
        tiny_skia::LineCap::Square => strokex_encode::Cap::Square,
    }
}

fn subpaths(path: &tiny_skia::Path) -> Vec<Subpath> {
    use tiny_skia::PathSegment as S;
    let pt = |p: tiny_skia::Point| [p.x, p.y];
    let mut out: Vec<Subpath> = Vec::new();
    for seg in path.segments() {
        match seg {
            S::MoveTo(p) => out.push(Subpath {
                start: pt(p),
                segs: Vec::new(),
                closed: false,
            }),
            S::LineTo(p) => push(&mut out, Seg::Line(pt(p))),
            S::QuadTo(a, p) => push(&mut out, Seg::Quad(pt(a), pt(p))),
            S::CubicTo(a, b, p) => push(&mut out, Seg::Cubic(pt(a), pt(b), pt(p))),
            S::Close => {
                if let Some(last) = out.last_mut() {
                    last.closed = true;
                }
            }
        }
    }
    out
}

fn push(out: &mut [Subpath], s: Seg) {
    if let Some(last) = out.last_mut() {
        last.segs.push(s);
    }
}

/// The scene for tiny-skia: paths and their `Stroke`s.
pub fn to_tiny_skia(paths: &[StrokedPath]) -> Vec<(tiny_skia::Path, tiny_skia::Stroke)> {
    paths
        .iter()
        .map(|sp| {
            let dash = if sp.dash.is_empty() {
                None
            } else {
                tiny_skia::StrokeDash::new(sp.dash.clone(), sp.dash_offset)
            };
            (
                sp.path.clone(),
                tiny_skia::Stroke {
                    width: sp.width,
                    miter_limit: sp.miter_limit,
                    line_cap: sp.cap,
                    line_join: sp.join,
                    dash,
                },
            )
        })
        .collect()
}

/// The scene for kurbo: paths and their `Stroke`s.
pub fn to_kurbo(paths: &[StrokedPath]) -> Vec<(kurbo::BezPath, kurbo::Stroke)> {
    use tiny_skia::PathSegment as S;
    paths
        .iter()
        .map(|sp| {
            let kp = |p: tiny_skia::Point| kurbo::Point::new(p.x as f64, p.y as f64);
            let mut bp = kurbo::BezPath::new();
            for seg in sp.path.segments() {
                match seg {
                    S::MoveTo(p) => bp.move_to(kp(p)),
                    S::LineTo(p) => bp.line_to(kp(p)),
                    S::QuadTo(a, p) => bp.quad_to(kp(a), kp(p)),
                    S::CubicTo(a, b, p) => bp.curve_to(kp(a), kp(b), kp(p)),
                    S::Close => bp.close_path(),
                }
            }
            let cap = match sp.cap {
                tiny_skia::LineCap::Butt => kurbo::Cap::Butt,
                tiny_skia::LineCap::Round => kurbo::Cap::Round,
                tiny_skia::LineCap::Square => kurbo::Cap::Square,
            };
            let join = match sp.join {
                tiny_skia::LineJoin::Miter | tiny_skia::LineJoin::MiterClip => kurbo::Join::Miter,
                tiny_skia::LineJoin::Round => kurbo::Join::Round,
                tiny_skia::LineJoin::Bevel => kurbo::Join::Bevel,
            };
            let mut st = kurbo::Stroke::new(sp.width as f64)
                .with_caps(cap)
                .with_join(join)
                .with_miter_limit(sp.miter_limit as f64);
            if !sp.dash.is_empty() {
                st = st.with_dashes(
                    sp.dash_offset as f64,
                    sp.dash.iter().map(|&d| d as f64).collect::<Vec<_>>(),
                );
            }
            (bp, st)
        })
        .collect()
}
