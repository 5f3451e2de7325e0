//! strokex-encode: a `usvg` tree becomes the parallel streams of
//! "GPU-friendly Stroke Expansion" (Levien & Uguray 2024, §8.2): 8-bit path
//! tags (Table 1, see [`tag`]), path data, transforms, styles, and a draw
//! list with paints (see [`streams`]).
//!
//! * [`encode`] (module `walk`) writes the streams through [`builder`], the
//!   one place that writes them (hand-built scenes and the dash pass use it
//!   too); [`decode`] reads them
//!   back through the tag monoid only, as the GPU does.
//! * [`first_tangent`] / [`last_tangent`] are the tangent rules the encoder
//!   and the stroke expander share bit for bit.
//! * [`SceneStats`] counts what a scene holds.
//! * [`soup`]: the line soup, the stroker's output and the rasterizer's
//!   input ([`Line`], [`LineSoup`]).

mod affine;
pub mod builder;
pub mod decode;
pub mod line_like;
pub mod offscreen;
mod paint;
pub mod soup;
pub mod stats;
pub mod streams;
mod style;
mod subpath;
pub mod tag;
pub mod tangent;
mod walk;

pub use builder::{black_draw, EncodingBuilder};
pub use decode::{decode, CapMarker, DecodeError, DecodedPath, DecodedSubpath, Segment};
pub use soup::{Line, LineSoup};
pub use stats::{SceneStats, Stages};
pub use streams::*;
pub use style::normalize_dashes;
pub use tag::{bits, exclusive_scan, PathTag, SegmentIndices, TagMonoid};
pub use tangent::{first_tangent, last_tangent, DEGENERATE_TANGENT};
pub use walk::{encode, encode_all, encode_group};

/// Why a scene could not be encoded. Messages name the SVG element.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum EncodeError {
    /// A coordinate, transform, gradient or stroke parameter is infinite or
    /// NaN, in the source or after composing transforms into output pixels.
    #[error("element {element}: non-finite {what}")]
    NonFinite { element: String, what: &'static str },
}

/// Where and how large the scene is drawn.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EncodeOptions {
    /// Output size in pixels.
    pub width: u32,
    pub height: u32,
    /// Maps usvg's user space (after its own view box handling) to output
    /// pixels, e.g. a scale for `--zoom` / `--width`.
    pub root_transform: Transform,
    /// The coverage of every path drawn with anti-aliasing (those whose
    /// `shape-rendering` turns it off are [`Coverage::Aliased`] whatever
    /// this says): [`Coverage::Area`] (the default) or resvg's
    /// [`Coverage::Sampled`].
    pub anti_aliased: Coverage,
}

impl EncodeOptions {
    /// The tree's own size (rounded up to whole pixels, at least 1), identity
    /// root transform.
    pub fn for_tree(tree: &usvg::Tree) -> EncodeOptions {
        let size = tree.size();
        let px = |v: f32| (v.ceil() as u32).max(1);
        EncodeOptions {
            width: px(size.width()),
            height: px(size.height()),
            root_transform: Transform::IDENTITY,
            anti_aliased: Coverage::Area,
        }
    }
}
