//! Work estimates, checked against [`crate::Limits::max_work`] before a
//! primitive runs, so a hostile filter stops before it costs anything.
//!
//! A unit is about one pixel visited once by one simple pass. Every
//! primitive allocates and clips a region-sized image (a few units a
//! pixel); the factors below add what its own algorithm does per pixel.
//! The estimates bound the real cost from above up to a constant factor:
//! blur and morphology are linear in pixels whatever their radius, a
//! convolution costs its kernel's entries a pixel, turbulence its octaves.

use usvg::filter::Kind;

/// Octaves of feTurbulence that can still change an 8-bit result: octave k
/// adds at most 2^-k, and 2^-32 * 255 is far below half a level.
pub const MAX_USEFUL_OCTAVES: u32 = 32;

/// Per-pixel units of `kind`, before multiplying by the region's pixels.
pub fn per_pixel(kind: &Kind) -> u64 {
    const BASE: u64 = 4;
    // Converting one input between colour spaces, or unpremultiplying.
    const CONVERT: u64 = 2;
    BASE + match kind {
        Kind::Blend(_) | Kind::Composite(_) => 2 * CONVERT + 4,
        Kind::Merge(m) => (m.inputs().len() as u64).saturating_mul(CONVERT + 2),
        Kind::ColorMatrix(_) | Kind::ComponentTransfer(_) => CONVERT + 4,
        Kind::ConvolveMatrix(c) => {
            let m = c.matrix();
            CONVERT + (m.columns() as u64).saturating_mul(m.rows() as u64) * 4
        }
        Kind::DiffuseLighting(_) | Kind::SpecularLighting(_) => 24,
        Kind::DisplacementMap(_) => 2 * CONVERT + 4,
        // Blur (two separable passes of three boxes, or a 13-tap kernel),
        // plus the flood and the merge of the shadow.
        Kind::DropShadow(_) => CONVERT + 40 + 8,
        Kind::GaussianBlur(_) => CONVERT + 40,
        Kind::Flood(_) | Kind::Offset(_) | Kind::Tile(_) => 1,
        // The renderer draws the referenced content once.
        Kind::Image(_) => 8,
        // van Herk / Gil-Werman: three comparisons a pixel and axis.
        Kind::Morphology(_) => CONVERT + 12,
        Kind::Turbulence(t) => {
            let octaves = t.num_octaves().min(MAX_USEFUL_OCTAVES) as u64;
            4 * 8 * octaves.max(1)
        }
    }
}

/// A short name of the primitive for messages.
pub fn name(kind: &Kind) -> &'static str {
    match kind {
        Kind::Blend(_) => "feBlend",
        Kind::ColorMatrix(_) => "feColorMatrix",
        Kind::ComponentTransfer(_) => "feComponentTransfer",
        Kind::Composite(_) => "feComposite",
        Kind::ConvolveMatrix(_) => "feConvolveMatrix",
        Kind::DiffuseLighting(_) => "feDiffuseLighting",
        Kind::DisplacementMap(_) => "feDisplacementMap",
        Kind::DropShadow(_) => "feDropShadow",
        Kind::Flood(_) => "feFlood",
        Kind::GaussianBlur(_) => "feGaussianBlur",
        Kind::Image(_) => "feImage",
        Kind::Merge(_) => "feMerge",
        Kind::Morphology(_) => "feMorphology",
        Kind::Offset(_) => "feOffset",
        Kind::SpecularLighting(_) => "feSpecularLighting",
        Kind::Tile(_) => "feTile",
        Kind::Turbulence(_) => "feTurbulence",
    }
}
