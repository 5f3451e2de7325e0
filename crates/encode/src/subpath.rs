//! Splitting usvg path data into subpaths, and the per-subpath rules of the
//! stream layout (see [`crate::streams`]).
//!
//! * A subpath is a moveto followed by segments, optionally ended by `Z`.
//!   tiny-skia path data always starts a subpath with a moveto (its builder
//!   injects one after `Z`), but segments without a moveto are accepted too:
//!   they start at the previous subpath's start point, as SVG says.
//! * Moveto-only subpaths (no segments, no `Z`) encode nothing.
//! * A *zero-length* subpath is one whose every point equals its start point.
//!   Fills drop it (it covers no area). Strokes keep it, because round and
//!   square caps draw a dot or a square there (SVG 2 painting, "zero length
//!   subpaths"). `M x y Z` gets a zero-length line so the cap marker has a
//!   segment to follow, and a closed zero-length subpath is encoded *open*:
//!   SVG 2 draws its caps, and tiny-skia's stroker (the reference renderer's)
//!   likewise treats "moveto, zero-length segments, close" as a zero-length
//!   line with caps. So the CLOSED bit never marks a zero-length subpath.
//! * A closed subpath (every fill subpath, and a stroke subpath with `Z`)
//!   whose last point differs from its start gets an inserted closing line.

use crate::builder::{Seg, Subpath};

/// A subpath as found in the source data.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct SourceSubpath {
    pub start: [f32; 2],
    pub segs: Vec<Seg>,
    pub closed: bool,
}

fn pt(p: usvg::tiny_skia_path::Point) -> [f32; 2] {
    [p.x, p.y]
}

/// Splits path data into subpaths, dropping moveto-only ones.
pub(crate) fn split(path: &usvg::tiny_skia_path::Path) -> Vec<SourceSubpath> {
    use usvg::tiny_skia_path::PathSegment as S;
    let mut out = Vec::new();
    let mut cur: Option<SourceSubpath> = None;
    // Where a segment without a preceding moveto starts.
    let mut last_start = [0.0f32; 2];
    let finish = |cur: &mut Option<SourceSubpath>, out: &mut Vec<SourceSubpath>| {
        if let Some(s) = cur.take() {
            if !s.segs.is_empty() || s.closed {
                out.push(s);
            }
        }
    };
    for seg in path.segments() {
        let s = match seg {
            S::MoveTo(p) => {
                finish(&mut cur, &mut out);
                last_start = pt(p);
                cur = Some(SourceSubpath {
                    start: pt(p),
                    segs: Vec::new(),
                    closed: false,
                });
                continue;
            }
            S::Close => {
                if let Some(c) = cur.as_mut() {
                    c.closed = true;
                }
                finish(&mut cur, &mut out);
                continue;
            }
            S::LineTo(p) => Seg::Line(pt(p)),
            S::QuadTo(p1, p2) => Seg::Quad(pt(p1), pt(p2)),
            S::CubicTo(p1, p2, p3) => Seg::Cubic(pt(p1), pt(p2), pt(p3)),
        };
        cur.get_or_insert_with(|| SourceSubpath {
            start: last_start,
            segs: Vec::new(),
            closed: false,
        })
        .segs
        .push(s);
    }
    finish(&mut cur, &mut out);
    out
}

impl SourceSubpath {
    pub fn is_zero_length(&self) -> bool {
        self.segs.iter().all(|s| {
            let (pts, n) = s.points();
            pts[..n].iter().all(|&p| p == self.start)
        })
    }

    fn last_point(&self) -> [f32; 2] {
        self.segs.last().map_or(self.start, Seg::end)
    }
}

/// Applies the fill rules of the module docs; `None` when nothing is drawn.
/// The result is ready to be written: segments including any inserted
/// closing line.
pub(crate) fn prepare_fill(s: &SourceSubpath) -> Option<Subpath> {
    if s.is_zero_length() {
        return None;
    }
    let mut segs = s.segs.clone();
    if s.last_point() != s.start {
        segs.push(Seg::Line(s.start));
    }
    Some(Subpath {
        start: s.start,
        segs,
        closed: true,
    })
}

/// Applies the stroke rules of the module docs. Line-like curves become
/// lines first ([`crate::line_like`], Skia's convention, where the pen of
/// half-width `h` drawn at `scale` device pixels per unit keeps the outline
/// within its tolerance).
pub(crate) fn prepare_stroke(s: &SourceSubpath, h: f32, scale: f32) -> Subpath {
    let mut segs = Vec::with_capacity(s.segs.len());
    let mut at = s.start;
    for seg in &s.segs {
        let (p, n) = seg.points();
        let mut pts = [at; 4];
        pts[1..=n].copy_from_slice(&p[..n]);
        match crate::line_like::line_like(&pts[..=n], h, scale) {
            Some(ends) => segs.extend(ends.into_iter().map(Seg::Line)),
            None => segs.push(*seg),
        }
        at = seg.end();
    }
    if segs.is_empty() {
        segs.push(Seg::Line(s.start));
    }
    let closed = s.closed && !s.is_zero_length();
    if closed && s.last_point() != s.start {
        segs.push(Seg::Line(s.start));
    }
    Subpath {
        start: s.start,
        segs,
        closed,
    }
}
