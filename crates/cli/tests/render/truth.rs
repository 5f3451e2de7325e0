//! Helpers for `ground_truth`: a 16×-supersampled resvg render box-filtered
//! down to the output size, and the error of a 1× render against it.
//!
//! Colour space of the comparison: **premultiplied** RGBA on the 0–255
//! scale, as f64.
//!
//! - The truth is the exact mean of the 16 × 16 premultiplied RGBA8 samples
//!   under each output pixel (summed as integers, divided by 256 in f64) and
//!   is *not* rounded: rounding it to 8 bits, or un-premultiplying it, would
//!   put up to ½ level of error into the reference itself, and a renderer
//!   whose rounding happened to match the reference's would be favoured.
//! - A 1× render is taken as it leaves its renderer for a PNG and for
//!   `resvg_compare`: un-premultiplied RGBA8 (strokex: `Image::rgba`;
//!   resvg: `Pixmap::take_demultiplied`), and premultiplied back exactly,
//!   `c · a / 255` in f64. Both renderers go through the same 8-bit
//!   straight-alpha format, so both pay the same quantisation.
//! - Premultiplied rather than straight colour: a box filter, coverage and
//!   source-over compositing are linear in premultiplied colour, so the
//!   error there is the error in "how much paint landed on the pixel". The
//!   straight colour of a pixel of alpha 1/255 can be off by 100 levels
//!   from a coverage error of 1/255 (`resvg_compare`'s docs explain this
//!   for the AA band); on premultiplied colour that pixel is off by ≤ 1.
//!   The straight-colour error is computed too ([`FileError::strokex_straight`]),
//!   with the truth rounded to RGBA8 by strokex's own output rule
//!   (`strokex_raster::to_rgba8`), and only reported.
//!
//! Compared pixels: those not fully transparent in all three images (the
//! truth, the strokex render and the resvg render), the same set for both
//! renderers. A file's error is the mean of |render − truth| over the four
//! channels of those pixels.

use std::path::Path;

use crate::util::Rgba;

/// Supersampling factor per axis.
pub const FACTOR: u32 = 16;

/// Premultiplied RGBA, 0–255 scale, f64, row-major.
#[derive(Clone, Debug)]
pub struct Truth {
    pub width: u32,
    pub height: u32,
    pub data: Vec<[f64; 4]>,
}

/// The output size and scale `crate::util::render_pair` uses for
/// `Sizing::Width(width)` (resvg's harness: `IntSize::scale_to_width`).
fn sizing(tree: &usvg::Tree, width: u32) -> Result<(u32, u32, f32, f32), String> {
    let size = tree.size();
    let s = size.to_int_size();
    let s = s
        .scale_to_width(width)
        .ok_or_else(|| format!("cannot scale {}x{} to width {width}", s.width(), s.height()))?;
    let (w, h) = (s.width(), s.height());
    Ok((w, h, w as f32 / size.width(), h as f32 / size.height()))
}

/// Render `svg` with resvg at [`FACTOR`]× the size `render_pair` uses for
/// `Sizing::Width(width)` (same viewport, the scale transform multiplied by
/// [`FACTOR`]; one pixmap of 256× the pixels, 92 MB at 300 × 300), parsed
/// with the same options (empty font database), and box-filter it back
/// down.
pub fn truth(svg: &Path, width: u32) -> Result<Truth, String> {
    let tree = crate::util::parse_svg(svg)?;
    let (w, h, sx, sy) = sizing(&tree, width)?;
    let f = FACTOR as f32;
    let (big_w, big_h) = (w * FACTOR, h * FACTOR);
    let mut pixmap = tiny_skia::Pixmap::new(big_w, big_h)
        .ok_or_else(|| format!("cannot allocate {big_w}x{big_h} pixmap"))?;
    resvg::render(
        &tree,
        tiny_skia::Transform::from_scale(f * sx, f * sy),
        &mut pixmap.as_mut(),
    );
    let px = pixmap.data();
    let mut out = Truth {
        width: w,
        height: h,
        data: Vec::with_capacity((w as usize) * (h as usize)),
    };
    let n = f64::from(FACTOR * FACTOR);
    let mut acc = vec![0u32; 4 * w as usize];
    for y in 0..h {
        // Sum the block's samples as integers (exact), then divide once.
        acc.fill(0);
        for sub in 0..FACTOR {
            let start = ((y * FACTOR + sub) * big_w * 4) as usize;
            let row = &px[start..start + 4 * big_w as usize];
            for (x, block) in row.chunks_exact(4 * FACTOR as usize).enumerate() {
                let a = &mut acc[4 * x..4 * x + 4];
                for p in block.chunks_exact(4) {
                    for c in 0..4 {
                        a[c] += u32::from(p[c]);
                    }
                }
            }
        }
        out.data.extend(
            acc.chunks_exact(4)
                .map(|a| [a[0], a[1], a[2], a[3]].map(|v| f64::from(v) / n)),
        );
    }
    Ok(out)
}

/// An un-premultiplied RGBA8 pixel premultiplied exactly, 0–255 scale.
pub fn premultiply(p: &[u8]) -> [f64; 4] {
    let a = f64::from(p[3]);
    [
        f64::from(p[0]) * a / 255.0,
        f64::from(p[1]) * a / 255.0,
        f64::from(p[2]) * a / 255.0,
        a,
    ]
}

/// strokex's output rule (`strokex_raster::to_rgba8`) on a truth pixel.
pub fn straight8(p: [f64; 4]) -> [u8; 4] {
    let q = |v: f64| (v.clamp(0.0, 1.0) * 255.0 + 0.5).floor() as u8;
    let a = q(p[3] / 255.0);
    if a == 0 {
        return [0; 4];
    }
    let un = |c: f64| q((c / p[3]).min(1.0));
    [un(p[0]), un(p[1]), un(p[2]), a]
}

/// One file's errors against the truth.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FileError {
    /// Pixels compared (not transparent in all three images).
    pub compared: usize,
    /// Sums of |render − truth| over the channels of the compared pixels,
    /// premultiplied.
    pub strokex_sum: f64,
    pub resvg_sum: f64,
    /// The same on straight RGBA8 (informational).
    pub strokex_straight_sum: f64,
    pub resvg_straight_sum: f64,
}

impl FileError {
    fn mean(&self, sum: f64) -> f64 {
        if self.compared == 0 {
            0.0
        } else {
            sum / (4 * self.compared) as f64
        }
    }
    /// Mean absolute error per channel, premultiplied, 0–255.
    pub fn strokex(&self) -> f64 {
        self.mean(self.strokex_sum)
    }
    pub fn resvg(&self) -> f64 {
        self.mean(self.resvg_sum)
    }
    pub fn strokex_straight(&self) -> f64 {
        self.mean(self.strokex_straight_sum)
    }
    pub fn resvg_straight(&self) -> f64 {
        self.mean(self.resvg_straight_sum)
    }
}

/// The errors of the strokex and the resvg 1× renders against `truth`.
pub fn errors(truth: &Truth, strokex: &Rgba, resvg: &Rgba) -> Result<FileError, String> {
    for (name, img) in [("strokex", strokex), ("resvg", resvg)] {
        if (img.width, img.height) != (truth.width, truth.height) {
            return Err(format!(
                "{name} rendered {}x{}, truth is {}x{}",
                img.width, img.height, truth.width, truth.height
            ));
        }
    }
    let mut e = FileError::default();
    for ((t, s), r) in truth
        .data
        .iter()
        .zip(strokex.data.chunks_exact(4))
        .zip(resvg.data.chunks_exact(4))
    {
        if t[3] == 0.0 && s[3] == 0 && r[3] == 0 {
            continue;
        }
        e.compared += 1;
        let (ps, pr) = (premultiply(s), premultiply(r));
        let t8 = straight8(*t);
        for c in 0..4 {
            e.strokex_sum += (ps[c] - t[c]).abs();
            e.resvg_sum += (pr[c] - t[c]).abs();
            e.strokex_straight_sum += f64::from(s[c].abs_diff(t8[c]));
            e.resvg_straight_sum += f64::from(r[c].abs_diff(t8[c]));
        }
    }
    Ok(e)
}
