//! Work estimates, checked against [`crate::Limits::max_work`] before a
//! primitive runs, so a hostile filter stops before it costs anything.
//!
//! A unit is about a nanosecond of one core: each factor below is the
//! per-pixel time of the primitive over a 1000 x 1000 layer, measured with
//! `cargo run --release -p strokex-filter --example time_primitive` under
//! `RAYON_NUM_THREADS=1` (minimum of 15 runs, on the 2-core development
//! machine while shared), rounded up. Blur and morphology are linear in
//! pixels whatever their radius; a convolution costs its kernel's entries
//! a pixel, turbulence its octaves.

use usvg::filter::Kind;

use crate::fe::blur;

/// Octaves of feTurbulence that can still change an 8-bit result: octave k
/// adds at most 2^-k, and 2^-32 * 255 is far below half a level.
pub const MAX_USEFUL_OCTAVES: u32 = 32;

/// Per-pixel units of `kind` under a layer scale of (sx, sy), before
/// multiplying by the region's pixels.
pub fn per_pixel(kind: &Kind, sx: f32, sy: f32) -> u64 {
    // Allocating, clearing and clipping a region-sized image (measured:
    // feOffset, 6.7 ns a pixel).
    const BASE: u64 = 6;
    let blur = |dx: f32, dy: f32| match blur::Deviation::resolve(dx, dy, sx, sy) {
        None => 0,
        // Measured: 80 ns (deviation 12, boxes), 198 ns (1.5, recursive).
        Some(d) if d.x >= blur::BOX_FROM || d.y >= blur::BOX_FROM => 90,
        Some(_) => 200,
    };
    BASE + match kind {
        // Hue (non-separable) measured 51 ns.
        Kind::Blend(_) => 48,
        // Arithmetic measured 23 ns.
        Kind::Composite(_) => 20,
        Kind::Merge(m) => (m.inputs().len() as u64).saturating_mul(12),
        // Gamma transfer measured 12 ns, a saturate matrix 26.
        Kind::ColorMatrix(_) | Kind::ComponentTransfer(_) => 24,
        Kind::ConvolveMatrix(c) => {
            // 5 x 5 measured 90 ns.
            let m = c.matrix();
            8 + (m.columns() as u64).saturating_mul(m.rows() as u64) * 4
        }
        // Spot-lit diffuse measured 108 ns, specular 103.
        Kind::DiffuseLighting(_) | Kind::SpecularLighting(_) => 110,
        // Measured 30 ns.
        Kind::DisplacementMap(_) => 30,
        Kind::DropShadow(d) => blur(d.std_dev_x().get(), d.std_dev_y().get()) + 24,
        Kind::GaussianBlur(g) => blur(g.std_dev_x().get(), g.std_dev_y().get()),
        Kind::Flood(_) | Kind::Offset(_) | Kind::Tile(_) => 4,
        // The renderer draws the referenced content once.
        Kind::Image(_) => 16,
        // Radius 10 measured 51 ns (and any radius costs the same).
        Kind::Morphology(_) => 52,
        Kind::Turbulence(t) => {
            // Four octaves measured 382 ns.
            let octaves = t.num_octaves().min(MAX_USEFUL_OCTAVES) as u64;
            96 * octaves.max(1)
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
