//! Building [`Encoding`]s by hand, in exactly the stream format of
//! `strokex_encode::streams` (paper §8.2): used by tests, the oracle and the
//! dash pass (which re-encodes dashed paths as open subpaths).
//!
//! Per subpath: its start point, then each segment's points. Fill subpaths
//! are closed with an inserted line when the last point differs from the
//! start; their last segment carries the subpath-end bit. Stroke subpaths get
//! the closing line only when closed, then the stroke cap marker (count 2,
//! subpath end, closed bit when closed) with the start point and the start
//! tangent vector ([`crate::cpu::tangent::first_tangent`] of the first
//! segment). Moveto-only subpaths and paths without segments encode nothing.
//! The first tag of a path carries the transform / style bit when they
//! differ from the previous path's.

use strokex_encode::{bits, Color, Draw, Encoding, Group, Paint, PathTag, Style, Transform};

use crate::cpu::tangent::first_tangent;

/// One segment after the current point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Seg {
    Line([f32; 2]),
    Quad([f32; 2], [f32; 2]),
    Cubic([f32; 2], [f32; 2], [f32; 2]),
}

impl Seg {
    pub fn end(&self) -> [f32; 2] {
        match *self {
            Seg::Line(p) | Seg::Quad(_, p) | Seg::Cubic(_, _, p) => p,
        }
    }

    fn points(&self) -> Vec<[f32; 2]> {
        match *self {
            Seg::Line(p) => vec![p],
            Seg::Quad(a, b) => vec![a, b],
            Seg::Cubic(a, b, c) => vec![a, b, c],
        }
    }
}

/// A subpath: start point, segments, and whether it was closed (`Z`).
#[derive(Clone, Debug, PartialEq)]
pub struct Subpath {
    pub start: [f32; 2],
    pub segs: Vec<Seg>,
    pub closed: bool,
}

impl Subpath {
    /// An open polyline through `pts` (at least one point).
    pub fn polyline(pts: &[[f32; 2]], closed: bool) -> Subpath {
        Subpath {
            start: pts[0],
            segs: pts[1..].iter().map(|&p| Seg::Line(p)).collect(),
            closed,
        }
    }
}

/// Accumulates paths into an [`Encoding`].
#[derive(Debug)]
pub struct EncodingBuilder {
    enc: Encoding,
    last_transform: Option<Transform>,
    last_style: Option<Style>,
}

/// A default draw entry: opaque black, root group.
pub fn black_draw(id: &str) -> Draw {
    Draw {
        paint: Paint::Solid(Color {
            r: 0.0,
            g: 0.0,
            b: 0.0,
            a: 1.0,
        }),
        opacity: 1.0,
        group: 0,
        id: id.to_string(),
    }
}

impl EncodingBuilder {
    pub fn new(width: u32, height: u32) -> EncodingBuilder {
        EncodingBuilder {
            enc: Encoding {
                width,
                height,
                groups: vec![Group {
                    parent: 0,
                    opacity: 1.0,
                    clip: None,
                    unsupported: Vec::new(),
                }],
                ..Encoding::default()
            },
            last_transform: None,
            last_style: None,
        }
    }

    /// Append one path. Returns false when it encoded nothing (no segment).
    pub fn path(
        &mut self,
        transform: Transform,
        style: &Style,
        draw: Draw,
        subpaths: &[Subpath],
    ) -> bool {
        let stroke = style.is_stroke();
        let first_tag = self.enc.path_tags.len();
        for sp in subpaths {
            if sp.segs.is_empty() {
                continue;
            }
            self.enc.path_data.push(sp.start);
            let mut cur = sp.start;
            let mut segs = sp.segs.clone();
            if (sp.closed || !stroke) && segs.last().map(|s| s.end()) != Some(sp.start) {
                segs.push(Seg::Line(sp.start));
            }
            let n = segs.len();
            let mut first_pts = Vec::new();
            for (i, s) in segs.iter().enumerate() {
                let pts = s.points();
                if i == 0 {
                    first_pts.push(cur);
                    first_pts.extend(&pts);
                }
                let mut tag = pts.len() as u8 | bits::F32;
                if !stroke && i + 1 == n {
                    tag |= bits::SUBPATH_END;
                }
                self.enc.path_tags.push(PathTag(tag));
                self.enc.path_data.extend(&pts);
                cur = s.end();
            }
            if stroke {
                let mut tag = bits::QUAD | bits::SUBPATH_END | bits::F32;
                if sp.closed {
                    tag |= bits::CLOSED;
                }
                self.enc.path_tags.push(PathTag(tag));
                self.enc.path_data.push(sp.start);
                self.enc.path_data.push(first_tangent(&first_pts));
            }
        }
        if self.enc.path_tags.len() == first_tag {
            return false;
        }
        if self.last_transform != Some(transform) {
            self.enc.path_tags[first_tag].0 |= bits::TRANSFORM;
            self.enc.transforms.push(transform);
            self.last_transform = Some(transform);
        }
        if self.last_style.as_ref() != Some(style) {
            self.enc.path_tags[first_tag].0 |= bits::STYLE;
            self.enc.styles.push(style.clone());
            self.last_style = Some(style.clone());
        }
        if let Some(t) = self.enc.path_tags.last_mut() {
            t.0 |= bits::PATH_END;
        }
        self.enc.draws.push(draw);
        true
    }

    pub fn finish(self) -> Encoding {
        self.enc
    }
}
