//! Path tags (paper Table 1) and the tag monoid (paper §8.2).
//!
//! One `u8` tag per segment. Bit layout, shared with `shaders/pathtag_scan.wgsl`
//! and `shaders/flatten.wgsl`:
//!
//! | bits | meaning |
//! |------|---------|
//! | 0-1  | coordinate count: 1 line, 2 quadratic, 3 cubic (the stroke cap marker is 2) |
//! | 2    | subpath end: last segment of a subpath (for strokes: the cap marker) |
//! | 3    | 32-bit coordinates (always set: strokex writes f32 only; 16-bit is rejected) |
//! | 4    | path end: last tag of a path |
//! | 5    | transform: this tag starts a new entry of the transform stream |
//! | 6    | style: this tag starts a new entry of the style stream |
//! | 7    | closed: on a stroke cap marker, the subpath was closed (`Z`). Table 1 leaves bit 7 free; we use it so that the marker thread knows to draw no start cap and the last segment's thread draws the closing join |
//!
//! The monoid value of a tag is the vector of stream-offset increments it
//! contributes. Its inclusive prefix sum, minus the tag's own increments, gives
//! every segment its offsets (exclusive scan).

/// Bit masks of the 8-bit path tag. See the module docs for the table.
pub mod bits {
    pub const COUNT_MASK: u8 = 0b11;
    pub const LINE: u8 = 1;
    pub const QUAD: u8 = 2;
    pub const CUBIC: u8 = 3;
    pub const SUBPATH_END: u8 = 1 << 2;
    pub const F32: u8 = 1 << 3;
    pub const PATH_END: u8 = 1 << 4;
    pub const TRANSFORM: u8 = 1 << 5;
    pub const STYLE: u8 = 1 << 6;
    pub const CLOSED: u8 = 1 << 7;
}

/// A path tag, one per segment.
#[derive(Clone, Copy, PartialEq, Eq, Hash, Default)]
#[repr(transparent)]
pub struct PathTag(pub u8);

impl std::fmt::Debug for PathTag {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "PathTag(count={}", self.count())?;
        for (bit, name) in [
            (bits::SUBPATH_END, "subpath_end"),
            (bits::PATH_END, "path_end"),
            (bits::TRANSFORM, "transform"),
            (bits::STYLE, "style"),
            (bits::CLOSED, "closed"),
        ] {
            if self.0 & bit != 0 {
                write!(f, " {name}")?;
            }
        }
        write!(f, ")")
    }
}

impl PathTag {
    /// Coordinate count, bits 0-1: the number of points the segment adds.
    pub fn count(self) -> u32 {
        (self.0 & bits::COUNT_MASK) as u32
    }
    pub fn is_subpath_end(self) -> bool {
        self.0 & bits::SUBPATH_END != 0
    }
    pub fn is_path_end(self) -> bool {
        self.0 & bits::PATH_END != 0
    }
    pub fn has_transform(self) -> bool {
        self.0 & bits::TRANSFORM != 0
    }
    pub fn has_style(self) -> bool {
        self.0 & bits::STYLE != 0
    }
    pub fn is_closed(self) -> bool {
        self.0 & bits::CLOSED != 0
    }
    pub fn is_f32(self) -> bool {
        self.0 & bits::F32 != 0
    }
}

/// Offsets into each stream. As a monoid element: the sum of increments over
/// a run of tags. Layout shared with `TagMonoid` in `shaders/pathtag_scan.wgsl`:
/// five `u32`, 20 bytes, no padding.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[repr(C)]
pub struct TagMonoid {
    /// Index into the transform stream, plus one (count of transform bits seen).
    pub trans_ix: u32,
    /// Offset into path data, in points (f32 pairs).
    pub pathseg_offset: u32,
    /// Index into the style stream, plus one (count of style bits seen).
    pub style_ix: u32,
    /// Number of path-end bits seen: the path index of following tags.
    pub path_ix: u32,
    /// Number of subpath-end bits seen.
    pub subpath_ix: u32,
}

impl TagMonoid {
    /// The identity element.
    pub const IDENTITY: TagMonoid = TagMonoid {
        trans_ix: 0,
        pathseg_offset: 0,
        style_ix: 0,
        path_ix: 0,
        subpath_ix: 0,
    };

    /// The monoid value of a single tag: its stream-offset increments.
    ///
    /// The point increment is the coordinate count, plus one at a subpath
    /// end: the next subpath starts with its own first point, which no
    /// segment of the previous subpath owns (paper, Table 1 caption).
    pub fn new(tag: PathTag) -> TagMonoid {
        let end = tag.is_subpath_end() as u32;
        TagMonoid {
            trans_ix: tag.has_transform() as u32,
            pathseg_offset: tag.count() + end,
            style_ix: tag.has_style() as u32,
            path_ix: tag.is_path_end() as u32,
            subpath_ix: end,
        }
    }

    /// The monoid operation: component-wise wrapping sum (associative).
    pub fn combine(self, other: TagMonoid) -> TagMonoid {
        TagMonoid {
            trans_ix: self.trans_ix.wrapping_add(other.trans_ix),
            pathseg_offset: self.pathseg_offset.wrapping_add(other.pathseg_offset),
            style_ix: self.style_ix.wrapping_add(other.style_ix),
            path_ix: self.path_ix.wrapping_add(other.path_ix),
            subpath_ix: self.subpath_ix.wrapping_add(other.subpath_ix),
        }
    }
}

/// Exclusive prefix scan of the tag monoid: element `i` is the combination of
/// the values of tags `0..i`. This is the CPU twin of the GPU scan.
///
/// For segment `i` with monoid `m`: its points are path data points
/// `m.pathseg_offset ..= m.pathseg_offset + count`, its transform is
/// `transforms[m.trans_ix + t - 1]` and its style `styles[m.style_ix + s - 1]`
/// where `t`/`s` are its own transform/style bits (0 or 1), and its path is
/// `m.path_ix`.
pub fn exclusive_scan(tags: &[PathTag]) -> Vec<TagMonoid> {
    let mut out = Vec::with_capacity(tags.len());
    let mut acc = TagMonoid::IDENTITY;
    for &t in tags {
        out.push(acc);
        acc = acc.combine(TagMonoid::new(t));
    }
    out
}

/// Stream indices of one segment, resolved from its exclusive monoid value.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SegmentIndices {
    /// First point of the segment in path data (in points, not floats).
    pub point: u32,
    pub transform: u32,
    pub style: u32,
    pub path: u32,
}

impl SegmentIndices {
    /// Resolve indices from a tag and its exclusive prefix. A tag stream
    /// always starts with the transform and style bits set, so the
    /// subtraction does not underflow for well-formed encodings.
    pub fn resolve(tag: PathTag, prefix: TagMonoid) -> SegmentIndices {
        let inc = prefix.combine(TagMonoid::new(tag));
        SegmentIndices {
            point: prefix.pathseg_offset,
            transform: inc.trans_ix.wrapping_sub(1),
            style: inc.style_ix.wrapping_sub(1),
            path: prefix.path_ix,
        }
    }
}
