//! What the streams should hold, derived independently of the encoder from
//! the usvg tree: the test walks usvg's path data itself and applies the
//! documented layout rules (crates/encode/src/streams.rs and subpath.rs):
//!
//! * moveto-only subpaths vanish;
//! * fills drop zero-length subpaths, close every subpath, and get a closing
//!   line when the last point differs from the start;
//! * strokes keep zero-length subpaths (`M x y Z` as one zero-length line),
//!   encode a closed zero-length subpath as open, and give a closed subpath
//!   whose last point differs from its start a closing line; a line-like
//!   curve becomes the lines `strokex_encode::line_like::line_like` names
//!   (Skia's convention, unit-tested on its own in the encoder).
//!
//! So a decoded subpath equals usvg's segments plus at most one trailing
//! closing line (or the single zero-length line of `M x y Z`), which is how
//! the roundtrip tests "ignore" inserted lines: they are predicted, not
//! skipped.

use strokex_encode::{Encoding, Segment};

pub type P = [f32; 2];

#[derive(Clone, Debug, PartialEq)]
pub struct Sub {
    pub start: P,
    pub segs: Vec<Segment>,
    pub closed: bool,
}

/// usvg's subpaths of a path, as written in its data (no rules applied).
pub fn source_subpaths(data: &usvg::tiny_skia_path::Path) -> Vec<Sub> {
    use usvg::tiny_skia_path::PathSegment as S;
    let mut out: Vec<Sub> = Vec::new();
    let mut open: Option<Sub> = None;
    let mut cur = [0.0f32; 2];
    let mut start = [0.0f32; 2];
    for s in data.segments() {
        match s {
            S::MoveTo(p) => {
                out.extend(open.take());
                start = [p.x, p.y];
                cur = start;
                open = Some(Sub {
                    start,
                    segs: vec![],
                    closed: false,
                });
                continue;
            }
            S::Close => {
                if let Some(mut o) = open.take() {
                    o.closed = true;
                    out.push(o);
                }
                cur = start;
                continue;
            }
            _ => {}
        }
        let o = open.get_or_insert(Sub {
            start,
            segs: vec![],
            closed: false,
        });
        let seg = match s {
            S::LineTo(p) => Segment::Line([cur, [p.x, p.y]]),
            S::QuadTo(a, p) => Segment::Quad([cur, [a.x, a.y], [p.x, p.y]]),
            S::CubicTo(a, b, p) => Segment::Cubic([cur, [a.x, a.y], [b.x, b.y], [p.x, p.y]]),
            _ => unreachable!(),
        };
        cur = *seg.points().last().unwrap();
        o.segs.push(seg);
    }
    out.extend(open);
    out.retain(|s| !s.segs.is_empty() || s.closed);
    out
}

fn zero_length(s: &Sub) -> bool {
    s.segs
        .iter()
        .all(|g| g.points().iter().all(|&p| p == s.start))
}

fn last_point(s: &Sub) -> P {
    s.segs
        .last()
        .map_or(s.start, |g| *g.points().last().unwrap())
}

/// Expected encoded fill subpaths.
pub fn expected_fill(src: &[Sub]) -> Vec<Sub> {
    src.iter()
        .filter(|s| !zero_length(s))
        .map(|s| {
            let mut s = s.clone();
            let l = last_point(&s);
            if l != s.start {
                s.segs.push(Segment::Line([l, s.start]));
            }
            s.closed = true;
            s
        })
        .collect()
}

/// Expected encoded stroke subpaths.
pub fn expected_stroke(src: &[Sub]) -> Vec<Sub> {
    src.iter()
        .map(|s| {
            let mut e = s.clone();
            e.segs = s
                .segs
                .iter()
                .flat_map(|seg| {
                    let pts: Vec<P> = match *seg {
                        Segment::Line(p) => p.to_vec(),
                        Segment::Quad(p) => p.to_vec(),
                        Segment::Cubic(p) => p.to_vec(),
                    };
                    match strokex_encode::line_like::line_like(&pts) {
                        Some(ends) => {
                            let mut at = pts[0];
                            ends.into_iter()
                                .map(|p| {
                                    let l = Segment::Line([at, p]);
                                    at = p;
                                    l
                                })
                                .collect()
                        }
                        None => vec![*seg],
                    }
                })
                .collect();
            if e.segs.is_empty() {
                e.segs.push(Segment::Line([s.start, s.start]));
            }
            e.closed = s.closed && !zero_length(s);
            let l = last_point(&e);
            if e.closed && l != e.start {
                e.segs.push(Segment::Line([l, e.start]));
            }
            e
        })
        .collect()
}

/// One expected encoded path.
#[derive(Clone, Debug)]
pub struct ExpectedPath {
    pub id: String,
    pub stroke: bool,
    pub transform: usvg::Transform,
    pub subpaths: Vec<Sub>,
}

/// Expected encoded paths of a tree's main drawing (clips excluded), in draw
/// order, walking groups and flattened text like resvg's renderer does.
pub fn expected_paths(tree: &usvg::Tree) -> Vec<ExpectedPath> {
    let mut out = Vec::new();
    walk(tree.root(), &mut out);
    out
}

fn walk(g: &usvg::Group, out: &mut Vec<ExpectedPath>) {
    for n in g.children() {
        match n {
            usvg::Node::Group(g) => walk(g, out),
            usvg::Node::Text(t) => walk(t.flattened(), out),
            usvg::Node::Image(_) => {}
            usvg::Node::Path(p) => {
                if !p.is_visible() {
                    continue;
                }
                let src = source_subpaths(p.data());
                let mut both = vec![];
                if let Some(_f) = p.fill() {
                    both.push((false, expected_fill(&src)));
                }
                if let Some(_s) = p.stroke() {
                    both.push((true, expected_stroke(&src)));
                }
                if p.paint_order() == usvg::PaintOrder::StrokeAndFill {
                    both.reverse();
                }
                for (stroke, subpaths) in both {
                    if subpaths.is_empty() {
                        continue;
                    }
                    out.push(ExpectedPath {
                        id: p.id().to_string(),
                        stroke,
                        transform: p.abs_transform(),
                        subpaths,
                    });
                }
            }
        }
    }
}

pub fn parse(svg: &str) -> usvg::Tree {
    usvg::Tree::from_str(svg, &usvg::Options::default()).expect("test SVG parses")
}

/// Every visible element's paint, one to one with the tree (no culling):
/// what the model compares against.
pub fn encode_tree(tree: &usvg::Tree) -> Encoding {
    strokex_encode::encode_all(tree, &strokex_encode::EncodeOptions::for_tree(tree))
        .expect("encodes")
}

/// The encoder as the renderer runs it (culling, invisible paint skipped).
pub fn encode_culled(tree: &usvg::Tree) -> Encoding {
    strokex_encode::encode(tree, &strokex_encode::EncodeOptions::for_tree(tree)).expect("encodes")
}

pub fn ts_array(t: usvg::Transform) -> [f32; 6] {
    [t.sx, t.ky, t.kx, t.sy, t.tx, t.ty]
}

/// Compares the decoded encoding (identity root transform) with the model;
/// returns a description of the first difference.
pub fn check_roundtrip(tree: &usvg::Tree, enc: &Encoding) -> Result<(), String> {
    let decoded = strokex_encode::decode(enc).map_err(|e| format!("decode: {e}"))?;
    let expected = expected_paths(tree);
    if decoded.len() != expected.len() {
        return Err(format!(
            "{} paths decoded, {} expected",
            decoded.len(),
            expected.len()
        ));
    }
    for (k, (d, e)) in decoded.iter().zip(&expected).enumerate() {
        let ctx = format!("path {k} (id {:?})", e.id);
        if enc.draws[k].id != e.id {
            return Err(format!("{ctx}: draw id {:?}", enc.draws[k].id));
        }
        if d.style.is_stroke() != e.stroke {
            return Err(format!("{ctx}: stroke flag"));
        }
        if d.transform.0 != ts_array(e.transform) {
            return Err(format!(
                "{ctx}: transform {:?} vs {:?}",
                d.transform, e.transform
            ));
        }
        if d.subpaths.len() != e.subpaths.len() {
            return Err(format!(
                "{ctx}: {} subpaths, {} expected",
                d.subpaths.len(),
                e.subpaths.len()
            ));
        }
        for (j, (ds, es)) in d.subpaths.iter().zip(&e.subpaths).enumerate() {
            if ds.segments != es.segs {
                return Err(format!(
                    "{ctx} subpath {j}: segments\n{:?}\nvs\n{:?}",
                    ds.segments, es.segs
                ));
            }
            if ds.closed != es.closed {
                return Err(format!("{ctx} subpath {j}: closed {}", ds.closed));
            }
            match (&ds.marker, e.stroke) {
                (None, false) => {}
                (Some(m), true) => {
                    let first = ds.segments[0].points();
                    let last = *ds.segments.last().unwrap().points().last().unwrap();
                    let want_tangent = strokex_encode::first_tangent(first);
                    if m.start != es.start || m.last != last || m.tangent != want_tangent {
                        return Err(format!("{ctx} subpath {j}: marker {m:?}"));
                    }
                }
                _ => return Err(format!("{ctx} subpath {j}: marker presence")),
            }
        }
    }
    Ok(())
}

/// Pre-order list of the usvg groups the encoder turns into group entries
/// (root first, flattened text groups included).
pub fn groups_preorder(root: &usvg::Group) -> Vec<&usvg::Group> {
    fn go<'a>(g: &'a usvg::Group, out: &mut Vec<&'a usvg::Group>) {
        out.push(g);
        for n in g.children() {
            match n {
                usvg::Node::Group(c) => go(c, out),
                usvg::Node::Text(t) if !t.flattened().children().is_empty() => {
                    go(t.flattened(), out)
                }
                _ => {}
            }
        }
    }
    let mut out = Vec::new();
    go(root, &mut out);
    out
}

fn mul(a: usvg::Transform, b: usvg::Transform) -> [f64; 6] {
    let [a0, a1, a2, a3, a4, a5] = ts_array(a).map(f64::from);
    let [b0, b1, b2, b3, b4, b5] = ts_array(b).map(f64::from);
    [
        a0 * b0 + a2 * b1,
        a1 * b0 + a3 * b1,
        a0 * b2 + a2 * b3,
        a1 * b2 + a3 * b3,
        a0 * b4 + a2 * b5 + a4,
        a1 * b4 + a3 * b5 + a5,
    ]
}

fn to_ts(m: [f64; 6]) -> usvg::Transform {
    let m = m.map(|v| v as f32);
    usvg::Transform::from_row(m[0], m[1], m[2], m[3], m[4], m[5])
}

/// Clip encodings against usvg's clip paths: for each group with a clip,
/// the clip's fill paths (visible, with a fill) decode to their segments
/// with the expected fill rules, in pixels `group.abs * clip.transform *
/// path.abs`; a clip-path on the clipPath links to a clip encoded with
/// `group.abs * inner.transform`. Recurses into groups inside clips.
pub fn check_clips(
    root: &usvg::Group,
    enc: &Encoding,
    base: usvg::Transform,
) -> Result<(), String> {
    let groups = groups_preorder(root);
    if groups.len() != enc.groups.len() {
        return Err(format!(
            "{} groups, {} expected",
            enc.groups.len(),
            groups.len()
        ));
    }
    for (k, (g, eg)) in groups.iter().zip(&enc.groups).enumerate() {
        let mut clip = g.clip_path();
        let mut idx = eg.clip;
        let group_base = to_ts(mul(base, g.abs_transform()));
        while let Some(c) = clip {
            let i = idx.ok_or(format!("group {k}: clip missing"))? as usize;
            let ce = enc
                .clips
                .get(i)
                .ok_or(format!("group {k}: clip {i} out of range"))?;
            let cbase = to_ts(mul(group_base, c.transform()));
            check_clip_paths(c.root(), &ce.encoding, cbase)
                .map_err(|e| format!("group {k} clip {:?}: {e}", c.id()))?;
            check_clips(c.root(), &ce.encoding, cbase)?;
            clip = c.clip_path();
            idx = ce.clip;
        }
        if idx.is_some() {
            return Err(format!("group {k}: unexpected clip"));
        }
    }
    Ok(())
}

fn check_clip_paths(
    root: &usvg::Group,
    enc: &Encoding,
    base: usvg::Transform,
) -> Result<(), String> {
    fn collect(g: &usvg::Group, base: usvg::Transform, out: &mut Vec<(usvg::Transform, Vec<Sub>)>) {
        for n in g.children() {
            match n {
                usvg::Node::Group(c) => collect(c, base, out),
                usvg::Node::Text(t) => collect(t.flattened(), base, out),
                usvg::Node::Path(p) if p.is_visible() && p.fill().is_some() => {
                    let subs = expected_fill(&source_subpaths(p.data()));
                    if !subs.is_empty() {
                        out.push((to_ts(mul(base, p.abs_transform())), subs));
                    }
                }
                _ => {}
            }
        }
    }
    let mut want = Vec::new();
    collect(root, base, &mut want);
    let got = strokex_encode::decode(enc).map_err(|e| e.to_string())?;
    if got.len() != want.len() {
        return Err(format!("{} clip paths, {} expected", got.len(), want.len()));
    }
    for (j, (d, (t, subs))) in got.iter().zip(&want).enumerate() {
        let close = d
            .transform
            .0
            .iter()
            .zip(ts_array(*t))
            .all(|(a, b)| (a - b).abs() <= 1e-5 * (1.0 + b.abs()));
        if !close {
            return Err(format!(
                "clip path {j}: transform {:?} vs {t:?}",
                d.transform
            ));
        }
        if d.style.is_stroke() {
            return Err(format!("clip path {j}: stroke"));
        }
        let segs: Vec<_> = d.subpaths.iter().map(|s| s.segments.clone()).collect();
        let want_segs: Vec<_> = subs.iter().map(|s| s.segs.clone()).collect();
        if segs != want_segs {
            return Err(format!("clip path {j}: segments differ"));
        }
    }
    Ok(())
}
