//! SVG filter effects for strokex: applies the filters of a usvg 0.50 group
//! to that group's layer.
//!
//! Specification: W3C Filter Effects Module Level 1
//! (<https://www.w3.org/TR/filter-effects-1/>). Every primitive usvg 0.50
//! exposes ([`usvg::filter::Kind`]) is implemented, one module each under
//! `src/fe/`; the CSS filter functions (`blur()`, `drop-shadow()`,
//! `grayscale()`, ...) arrive already lowered to primitives by usvg, and
//! the inputs usvg does not support (BackgroundImage, FillPaint, ...) as
//! SourceGraphic.
//!
//! Where the specification leaves a choice (pixel rounding of regions,
//! which colour space a result is in, how a fractional offset lands), this
//! crate does what resvg 0.50 does, since resvg's renders are the reference
//! images strokex is measured against; the module docs say where. It
//! departs from resvg 0.50 where resvg departs from the specification and
//! no reference depends on it, or the specification's way is plainly
//! better: feTurbulence fits its stitching tile in user units (resvg mixes
//! layer pixels into it), and `lighting-color` is converted to linearRGB
//! when a lighting primitive works there.
//!
//! Use, from a renderer that meets a group with filters:
//!
//! 1. [`filter_layer`] says where the layer lies and the transform to draw
//!    the group's children into it with;
//! 2. draw the children into a transparent [`Pixmap`] of `rect`'s size;
//! 3. [`apply`] runs the filters over it in place;
//! 4. clip and mask the layer (in layer space, with the layer transform),
//!    then composite it with the group's opacity and blend mode through
//!    [`FilterLayer::layer_to_device`] (resvg fills the layer's rectangle
//!    with the layer as a bilinear pattern, through `rest`).
//!
//! Everything is bounded by [`Limits`]; a filter that would pass them, or
//! that cannot run, leaves the layer transparent and returns a [`Warning`].
//! Results are deterministic: rows and columns run in parallel (rayon), but
//! every output byte depends only on the inputs.

mod color;
mod cost;
mod engine;
mod fe;
mod image;
mod layer;
mod limits;
mod pixmap;
mod rect;

use std::sync::Arc;

pub use layer::{filter_layer, try_filter_layer, FilterLayer};
pub use limits::{Limits, Problem, Warning};
pub use pixmap::Pixmap;
pub use rect::IntRect;

/// The sRGB transfer functions and the 8-bit tables made from them.
pub mod colorspace {
    pub use crate::color::{linear_to_srgb, srgb_to_linear, to_linear_table, to_srgb_table};
}

/// Draws a usvg group's children (source-over) into `target`; `transform`
/// maps the group's user space to target pixels. The renderer provides it:
/// feImage draws its referenced content through it.
pub trait GroupRenderer {
    /// Draws `group`'s children into `target`.
    fn render(&self, group: &usvg::Group, transform: usvg::Transform, target: &mut Pixmap);
}

/// Applies every filter of a group, in order, to `source` (the group's
/// layer, premultiplied RGBA8); `ts` is the layer transform
/// ([`FilterLayer::layer_transform`]). A filter that fails leaves the layer
/// transparent (as resvg does) and adds a [`Warning`]; the filters after
/// it read the transparent layer. Work counts against one [`Limits`]
/// budget for the whole call.
pub fn apply(
    filters: &[Arc<usvg::filter::Filter>],
    ts: usvg::Transform,
    source: &mut Pixmap,
    renderer: &dyn GroupRenderer,
    limits: &Limits,
) -> Vec<Warning> {
    let mut warnings = Vec::new();
    let mut budget = engine::Budget::default();
    for filter in filters {
        if let Err(problem) = engine::run(filter, ts, source, renderer, limits, &mut budget) {
            source.clear();
            warnings.push(Warning {
                filter_id: filter.id().to_string(),
                problem,
            });
        }
    }
    warnings
}
