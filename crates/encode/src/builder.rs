//! Writing paths into the streams, in exactly the format of
//! [`crate::streams`] (paper §8.2). The one place that builds encodings:
//! the usvg walk ([`crate::encode`]) writes through it, and so do the dash
//! pass (which re-encodes dashed paths as open subpaths), hand-built test
//! scenes and the oracle.
//!
//! Per subpath: its start point, then each segment's points. Fill subpaths
//! are closed with an inserted line when the last point differs from the
//! start; their last segment carries the subpath-end bit. Stroke subpaths get
//! the closing line only when closed, then the stroke cap marker (count 2,
//! subpath end, closed bit when closed) with the start point and the start
//! tangent vector ([`crate::first_tangent`] of the first segment).
//! Moveto-only subpaths and paths without segments encode nothing. The first
//! tag of a path carries the transform / style bit when they differ from the
//! previous path's.
//!
//! [`EncodingBuilder::new`] makes a flat scene: every path is drawn in the
//! root group (the scene stream is `Begin(0) Draw(0) Draw(1) … End`).
//! Groups and clips are written with [`EncodingBuilder::begin_group`] and
//! friends, in the order the scene stream lists them.

use crate::tag::{bits, PathTag};
use crate::{Color, Draw, Encoding, Group, Paint, SceneItem, Style, Transform};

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

    /// Number of points after the start point: 1, 2 or 3 (the tag's count).
    pub fn count(&self) -> u8 {
        match self {
            Seg::Line(_) => 1,
            Seg::Quad(..) => 2,
            Seg::Cubic(..) => 3,
        }
    }

    /// The points after the start point, in stream order.
    pub fn points(&self) -> ([[f32; 2]; 3], usize) {
        match *self {
            Seg::Line(p) => ([p, [0.0; 2], [0.0; 2]], 1),
            Seg::Quad(a, p) => ([a, p, [0.0; 2]], 2),
            Seg::Cubic(a, b, p) => ([a, b, p], 3),
        }
    }

    fn push_points(&self, out: &mut Vec<[f32; 2]>) {
        let (pts, n) = self.points();
        out.extend_from_slice(&pts[..n]);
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

/// A default draw entry: opaque black.
pub fn black_draw(id: &str) -> Draw {
    Draw {
        paint: Paint::Solid(Color {
            r: 0.0,
            g: 0.0,
            b: 0.0,
            a: 1.0,
        }),
        opacity: 1.0,
        id: id.to_string(),
        coverage: crate::Coverage::Area,
    }
}

/// Accumulates paths, groups and clips into an [`Encoding`].
#[derive(Debug)]
pub struct EncodingBuilder {
    pub(crate) enc: Encoding,
    last_transform: Option<Transform>,
    last_style: Option<Style>,
    /// Whether `finish` closes the root group opened by `new`.
    flat_root: bool,
}

impl EncodingBuilder {
    /// A flat scene: the root group (opacity 1, no clip) is open, and every
    /// path is drawn in it unless groups are opened.
    pub fn new(width: u32, height: u32) -> EncodingBuilder {
        let mut b = EncodingBuilder::bare(width, height);
        b.begin_group(Group::plain());
        b.flat_root = true;
        b
    }

    /// No group open: the caller writes the whole scene stream.
    pub(crate) fn bare(width: u32, height: u32) -> EncodingBuilder {
        EncodingBuilder {
            enc: Encoding {
                width,
                height,
                ..Encoding::default()
            },
            last_transform: None,
            last_style: None,
            flat_root: false,
        }
    }

    /// Opens a group; returns its index.
    pub fn begin_group(&mut self, group: Group) -> u32 {
        let g = self.enc.groups.len() as u32;
        self.enc.groups.push(group);
        self.enc.scene.push(SceneItem::Begin(g));
        g
    }

    /// Closes the innermost group.
    pub fn end_group(&mut self) {
        self.enc.scene.push(SceneItem::End);
    }

    /// Opens the clip of the group being closed (or of the clip being
    /// written); mark that group `clipped`.
    pub fn begin_clip(&mut self) {
        self.enc.scene.push(SceneItem::BeginClip);
    }

    pub fn end_clip(&mut self) {
        self.enc.scene.push(SceneItem::EndClip);
    }

    /// Opens a mask of the group being closed; mark that group `masked`.
    pub fn begin_mask(&mut self, kind: crate::MaskKind) {
        self.enc.scene.push(SceneItem::BeginMask(kind));
    }

    pub fn end_mask(&mut self) {
        self.enc.scene.push(SceneItem::EndMask);
    }

    /// Append one path and its `Draw` item. Returns false when it encoded
    /// nothing (no segment). A path whose start tangent overflows f32 is
    /// written anyway; [`EncodingBuilder::try_path`] refuses it.
    pub fn path(
        &mut self,
        transform: Transform,
        style: &Style,
        draw: Draw,
        subpaths: &[Subpath],
    ) -> bool {
        self.write(transform, style, draw, subpaths, false)
            .unwrap_or(false)
    }

    /// [`EncodingBuilder::path`], failing (before writing anything) with
    /// `"start tangent"` when a stroke's start tangent is not finite.
    pub fn try_path(
        &mut self,
        transform: Transform,
        style: &Style,
        draw: Draw,
        subpaths: &[Subpath],
    ) -> Result<bool, &'static str> {
        self.write(transform, style, draw, subpaths, true)
    }

    fn write(
        &mut self,
        transform: Transform,
        style: &Style,
        draw: Draw,
        subpaths: &[Subpath],
        check: bool,
    ) -> Result<bool, &'static str> {
        let stroke = style.is_stroke();
        let tangent = |sp: &Subpath| {
            let mut first = vec![sp.start];
            if let Some(s0) = sp.segs.first() {
                s0.push_points(&mut first);
            }
            crate::first_tangent(&first)
        };
        if check && stroke {
            // Checked first, so that an error leaves the streams as they were.
            for sp in subpaths.iter().filter(|sp| !sp.segs.is_empty()) {
                let t = tangent(sp);
                if !(t[0].is_finite() && t[1].is_finite()) {
                    return Err("start tangent");
                }
            }
        }
        let enc = &mut self.enc;
        let first_tag = enc.path_tags.len();
        for sp in subpaths {
            if sp.segs.is_empty() {
                continue;
            }
            enc.path_data.push(sp.start);
            let closing = (sp.closed || !stroke) && sp.segs.last().map(Seg::end) != Some(sp.start);
            let n = sp.segs.len() + usize::from(closing);
            let segs = sp
                .segs
                .iter()
                .copied()
                .chain(closing.then_some(Seg::Line(sp.start)));
            for (i, s) in segs.enumerate() {
                let mut tag = s.count() | bits::F32;
                if !stroke && i + 1 == n {
                    tag |= bits::SUBPATH_END;
                }
                enc.path_tags.push(PathTag(tag));
                s.push_points(&mut enc.path_data);
            }
            if stroke {
                let mut tag = bits::QUAD | bits::SUBPATH_END | bits::F32;
                if sp.closed {
                    tag |= bits::CLOSED;
                }
                enc.path_tags.push(PathTag(tag));
                enc.path_data.push(sp.start);
                enc.path_data.push(tangent(sp));
            }
        }
        if enc.path_tags.len() == first_tag {
            return Ok(false);
        }
        if self.last_transform != Some(transform) {
            enc.path_tags[first_tag].0 |= bits::TRANSFORM;
            enc.transforms.push(transform);
            self.last_transform = Some(transform);
        }
        if self.last_style.as_ref() != Some(style) {
            enc.path_tags[first_tag].0 |= bits::STYLE;
            enc.styles.push(style.clone());
            self.last_style = Some(style.clone());
        }
        if let Some(t) = enc.path_tags.last_mut() {
            t.0 |= bits::PATH_END;
        }
        enc.scene.push(SceneItem::Draw(enc.draws.len() as u32));
        enc.draws.push(draw);
        Ok(true)
    }

    /// Appends a whole encoding written by another builder after what this
    /// one holds: its paths, draws and groups are renumbered after this
    /// one's, and its scene stream follows this one's. Its first path
    /// carries the transform and style bits (a builder's first path always
    /// does), so its transform and style entries stay its own, except that
    /// a first entry equal to the one in effect here is shared instead of
    /// repeated.
    pub(crate) fn append(&mut self, other: Encoding) {
        let (d0, g0) = (self.enc.draws.len() as u32, self.enc.groups.len() as u32);
        let Encoding {
            mut path_tags,
            path_data,
            mut transforms,
            mut styles,
            draws,
            groups,
            scene,
            images,
            skipped,
            ..
        } = other;
        if let Some(first) = path_tags.first_mut() {
            if first.0 & bits::TRANSFORM != 0 && transforms.first() == self.last_transform.as_ref()
            {
                first.0 &= !bits::TRANSFORM;
                transforms.remove(0);
            }
            if first.0 & bits::STYLE != 0 && styles.first() == self.last_style.as_ref() {
                first.0 &= !bits::STYLE;
                styles.remove(0);
            }
        }
        if let Some(t) = transforms.last() {
            self.last_transform = Some(*t);
        }
        if let Some(s) = styles.last() {
            self.last_style = Some(s.clone());
        }
        let enc = &mut self.enc;
        enc.path_tags.extend_from_slice(&path_tags);
        enc.path_data.extend_from_slice(&path_data);
        enc.transforms.extend_from_slice(&transforms);
        enc.styles.extend(styles);
        // Image paints name images by index: renumber them after this
        // encoding's.
        let i0 = enc.images.len() as u32;
        enc.images.extend(images);
        enc.draws.extend(draws.into_iter().map(|mut d| {
            if let crate::Paint::Image(p) = &mut d.paint {
                p.image += i0;
            }
            d
        }));
        enc.groups.extend(groups);
        enc.scene.extend(scene.iter().map(|item| match *item {
            SceneItem::Draw(i) => SceneItem::Draw(i + d0),
            SceneItem::Begin(g) => SceneItem::Begin(g + g0),
            other => other,
        }));
        enc.skipped.culled += skipped.culled;
        enc.skipped.invisible += skipped.invisible;
    }

    pub fn finish(mut self) -> Encoding {
        if self.flat_root {
            if self.enc.draws.is_empty() {
                // An empty scene draws nothing: no root group either.
                self.enc.scene.clear();
                self.enc.groups.clear();
            } else {
                self.end_group();
            }
        }
        self.enc
    }
}
