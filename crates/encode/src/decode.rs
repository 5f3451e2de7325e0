//! Reconstructs paths from the streams using only the tag monoid (paper
//! §8.2): each tag is placed by its own exclusive prefix
//! ([`crate::exclusive_scan`] + [`crate::SegmentIndices::resolve`]), never
//! by a cursor carried from tag to tag, which is how the GPU kernels read
//! the streams. Used by tests and as the reference reading of the format.
//!
//! Path `p` collects the tags whose prefix has `path_ix == p`; within it,
//! subpath `k` collects the tags with `subpath_ix == first + k`, where
//! `first` is the `subpath_ix` of the path's first tag (a tag is first when
//! it is tag 0 or follows a path-end tag).

use std::collections::BTreeMap;

use crate::{Encoding, PathTag, SegmentIndices, Style, Transform};

/// A decoded segment with all its points, start point included.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Segment {
    Line([[f32; 2]; 2]),
    Quad([[f32; 2]; 3]),
    Cubic([[f32; 2]; 4]),
}

impl Segment {
    pub fn points(&self) -> &[[f32; 2]] {
        match self {
            Segment::Line(p) => p,
            Segment::Quad(p) => p,
            Segment::Cubic(p) => p,
        }
    }
}

/// The 3 points a stroke cap marker reads.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CapMarker {
    /// The subpath's last point (shared with its last segment).
    pub last: [f32; 2],
    /// The subpath's start point.
    pub start: [f32; 2],
    /// The start tangent vector ([`crate::first_tangent`] of the first
    /// segment).
    pub tangent: [f32; 2],
}

#[derive(Clone, Debug, PartialEq)]
pub struct DecodedSubpath {
    /// Segments as encoded: inserted closing lines included, marker excluded.
    pub segments: Vec<Segment>,
    /// Fills: always true. Strokes: the marker's CLOSED bit.
    pub closed: bool,
    /// Strokes only.
    pub marker: Option<CapMarker>,
}

#[derive(Clone, Debug, PartialEq)]
pub struct DecodedPath {
    /// Index of the path, also of its `Encoding::draws` entry.
    pub path: u32,
    pub transform: Transform,
    pub style: Style,
    pub subpaths: Vec<DecodedSubpath>,
}

/// Why streams could not be decoded.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum DecodeError {
    #[error("tag {tag}: {what}")]
    Malformed { tag: usize, what: &'static str },
}

fn malformed(tag: usize, what: &'static str) -> DecodeError {
    DecodeError::Malformed { tag, what }
}

struct Placed {
    path: u32,
    subpath: u32,
    transform: u32,
    style: u32,
    tag: PathTag,
    point: u32,
}

/// Decodes every path. See the module docs.
pub fn decode(enc: &Encoding) -> Result<Vec<DecodedPath>, DecodeError> {
    let tags = &enc.path_tags;
    let scan = crate::exclusive_scan(tags);
    // Placement of each tag, from its own prefix only.
    let mut placed = Vec::with_capacity(tags.len());
    let mut first_subpath: BTreeMap<u32, u32> = BTreeMap::new();
    for (i, (&tag, &m)) in tags.iter().zip(&scan).enumerate() {
        if !tag.is_f32() {
            return Err(malformed(i, "16-bit coordinates are not supported"));
        }
        if tag.count() == 0 {
            return Err(malformed(i, "coordinate count 0"));
        }
        let ix = SegmentIndices::resolve(tag, m);
        let is_first = i == 0 || tags[i - 1].is_path_end();
        if i == 0 && !(tag.has_transform() && tag.has_style()) {
            return Err(malformed(i, "first tag lacks transform or style bit"));
        }
        if is_first {
            first_subpath.insert(ix.path, m.subpath_ix);
        }
        placed.push(Placed {
            path: ix.path,
            subpath: m.subpath_ix,
            transform: ix.transform,
            style: ix.style,
            tag,
            point: ix.point,
        });
    }
    if let Some(last) = tags.last() {
        if !last.is_path_end() || !last.is_subpath_end() {
            return Err(malformed(tags.len() - 1, "stream does not end a path"));
        }
    }

    let mut paths: BTreeMap<u32, DecodedPath> = BTreeMap::new();
    for (i, pl) in placed.iter().enumerate() {
        let transform = *enc
            .transforms
            .get(pl.transform as usize)
            .ok_or(malformed(i, "transform index out of range"))?;
        let style = enc
            .styles
            .get(pl.style as usize)
            .ok_or(malformed(i, "style index out of range"))?;
        let first = *first_subpath
            .get(&pl.path)
            .ok_or(malformed(i, "path has no first tag"))?;
        let local = pl.subpath.wrapping_sub(first) as usize;
        let count = pl.tag.count() as usize;
        let start = pl.point as usize;
        let pts = enc
            .path_data
            .get(start..start + count + 1)
            .ok_or(malformed(i, "points out of range"))?;

        let path = paths.entry(pl.path).or_insert_with(|| DecodedPath {
            path: pl.path,
            transform,
            style: style.clone(),
            subpaths: Vec::new(),
        });
        if path.transform != transform || &path.style != style {
            return Err(malformed(
                i,
                "tags of one path disagree on transform or style",
            ));
        }
        if local > tags.len() {
            return Err(malformed(i, "subpath index out of range"));
        }
        while path.subpaths.len() <= local {
            path.subpaths.push(DecodedSubpath {
                segments: Vec::new(),
                closed: !style.is_stroke(),
                marker: None,
            });
        }
        let sub = &mut path.subpaths[local];
        if style.is_stroke() && pl.tag.is_subpath_end() {
            if count != 2 {
                return Err(malformed(i, "stroke cap marker must have count 2"));
            }
            sub.closed = pl.tag.is_closed();
            sub.marker = Some(CapMarker {
                last: pts[0],
                start: pts[1],
                tangent: pts[2],
            });
            continue;
        }
        sub.segments.push(match count {
            1 => Segment::Line([pts[0], pts[1]]),
            2 => Segment::Quad([pts[0], pts[1], pts[2]]),
            _ => Segment::Cubic([pts[0], pts[1], pts[2], pts[3]]),
        });
    }
    let out: Vec<DecodedPath> = paths.into_values().collect();
    for (k, p) in out.iter().enumerate() {
        if p.path as usize != k {
            return Err(malformed(0, "path indices are not contiguous"));
        }
    }
    if out.len() != enc.draws.len() {
        return Err(malformed(tags.len(), "path count differs from draw count"));
    }
    Ok(out)
}
