//! Output size and root transform from the SVG size and [`Options`], as
//! resvg's CLI computes them (so strokex and the reference render agree
//! pixel for pixel):
//!
//! * target size, in f32: the SVG size; `--width W`: (W, W h / w);
//!   `--height H`: (H w / h, H); both: the largest size of the SVG's aspect
//!   that fits in W x H; `--zoom Z`: (Z w, Z h);
//! * pixel size: the target size rounded up;
//! * root transform: scale by target / SVG size on each axis (from the
//!   unrounded target, so a 10.5-wide target draws 10.5 pixels of content
//!   into an 11-pixel image).
//!
//! usvg 0.50 already folds the viewBox mapping into the root group's
//! transform (`converter::convert_doc`: `root_ts = svg_ts ∘ view_box
//! .to_transform(tree.size())`), so tree coordinates are in units of
//! `tree.size()`, and the root transform here only scales those to pixels.

use crate::{Error, Options};

fn size_err(msg: String) -> Error {
    Error::Size(msg)
}

/// The largest output dimension accepted, in pixels. Keeps every later
/// buffer (tiles, coverage, the PNG) bounded for any input.
pub const MAX_DIMENSION: u32 = 1 << 16;

/// The pixel size of the output, the scale from the SVG's size to it, and
/// where the SVG's origin lands (in output pixels: 0 for the whole page;
/// negative when the output shows a part of it, see [`crate::Area`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OutputSize {
    pub width: u32,
    pub height: u32,
    pub scale_x: f32,
    pub scale_y: f32,
    pub offset_x: f32,
    pub offset_y: f32,
}

impl OutputSize {
    pub fn encode_options(&self) -> strokex_encode::EncodeOptions {
        strokex_encode::EncodeOptions {
            width: self.width,
            height: self.height,
            root_transform: strokex_encode::Transform([
                self.scale_x,
                0.0,
                0.0,
                self.scale_y,
                self.offset_x,
                self.offset_y,
            ]),
            anti_aliased: strokex_encode::Coverage::Area,
        }
    }
}

/// The size usvg assumes for an SVG with neither width/height nor viewBox,
/// as resvg sets it from the size options.
pub fn default_size(args: &Options) -> (f32, f32) {
    match (args.width, args.height) {
        (Some(w), Some(h)) => (w as f32, h as f32),
        (Some(w), None) => (w as f32, 100.0),
        (None, Some(h)) => (100.0, h as f32),
        (None, None) => (100.0, 100.0),
    }
}

/// Compute the output size for an SVG of size `svg` (usvg guarantees
/// positive finite values; checked again so any input gives an error, never
/// a bad size).
pub fn output_size(svg: (f32, f32), args: &Options) -> Result<OutputSize, Error> {
    sized(svg, args, true)
}

/// [`output_size`] without the raster limits (pixels per side,
/// `max_pixels`): the size of outlines, which are geometry and allocate
/// nothing per pixel. The size must still be finite and fit in `u32`.
pub fn outline_size(svg: (f32, f32), args: &Options) -> Result<OutputSize, Error> {
    sized(svg, args, false)
}

fn sized(svg: (f32, f32), args: &Options, raster: bool) -> Result<OutputSize, Error> {
    let (w, h) = svg;
    if args.zoom.is_some() && (args.width.is_some() || args.height.is_some()) {
        return Err(Error::Options(
            "zoom cannot be combined with a width or height".into(),
        ));
    }
    if let Some(z) = args.zoom {
        if !(z.is_finite() && z > 0.0) {
            return Err(Error::Options(format!(
                "zoom {z} is not a finite number above 0"
            )));
        }
    }
    if args.width == Some(0) || args.height == Some(0) {
        return Err(Error::Options("width and height must be at least 1".into()));
    }
    if !(w.is_finite() && h.is_finite() && w > 0.0 && h > 0.0) {
        return Err(size_err(format!(
            "SVG size {w} x {h} is not a positive finite size"
        )));
    }
    let (tw, th) = match (args.width, args.height, args.zoom) {
        (Some(ow), Some(oh), _) => fit_inside((w, h), (ow as f32, oh as f32)),
        (Some(ow), None, _) => (ow as f32, ow as f32 * h / w),
        (None, Some(oh), _) => (oh as f32 * w / h, oh as f32),
        (None, None, Some(z)) => (w * z, h * z),
        (None, None, None) => (w, h),
    };
    if !(tw.is_finite() && th.is_finite() && tw > 0.0 && th > 0.0) {
        return Err(size_err(format!(
            "output size {tw} x {th} (from SVG size {w} x {h}) is not a positive finite size"
        )));
    }
    let (pw, ph) = (tw.ceil(), th.ceil());
    let (scale_x, scale_y) = (tw / w, th / h);
    if !(scale_x.is_finite() && scale_y.is_finite() && scale_x > 0.0 && scale_y > 0.0) {
        return Err(size_err(format!(
            "scale {scale_x} x {scale_y} from SVG size {w} x {h} is not positive and finite"
        )));
    }
    if raster {
        let max = MAX_DIMENSION as f32;
        if pw > max || ph > max {
            return Err(size_err(format!(
                "output size {pw} x {ph} pixels is larger than the limit of {MAX_DIMENSION} pixels per side \
                 (use --width, --height or --zoom to make it smaller)"
            )));
        }
        let limit = args.max_pixels;
        let pixels = pw as u64 * ph as u64;
        if pixels > limit {
            return Err(size_err(format!(
                "output size {pw} x {ph} = {pixels} pixels is above the limit of {limit} pixels \
                 (raise it with --max-pixels, or use --width, --height or --zoom)"
            )));
        }
    } else if pw > 4_294_967_040.0 || ph > 4_294_967_040.0 {
        // 2^32 - 256 is the largest f32 below 2^32, so the casts are exact.
        return Err(size_err(format!(
            "output size {pw} x {ph} is too large to express in pixels"
        )));
    }
    Ok(OutputSize {
        width: pw as u32,
        height: ph as u32,
        scale_x,
        scale_y,
        offset_x: 0.0,
        offset_y: 0.0,
    })
}

/// The largest size of aspect `s` that fits in `b` (tiny-skia's
/// `Size::scale_to`, the same comparisons so results match resvg).
fn fit_inside(s: (f32, f32), b: (f32, f32)) -> (f32, f32) {
    let width_at_box_height = b.1 * s.0 / s.1;
    if width_at_box_height < b.0 {
        (width_at_box_height, b.1)
    } else {
        (b.0, b.0 * s.1 / s.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn args(width: Option<u32>, height: Option<u32>, zoom: Option<f32>) -> Options {
        Options {
            width,
            height,
            zoom,
            ..Options::default()
        }
    }

    #[test]
    fn default_is_svg_size_rounded_up() {
        let s = output_size((100.0, 80.5), &Options::default()).unwrap();
        assert_eq!((s.width, s.height), (100, 81));
        assert_eq!((s.scale_x, s.scale_y), (1.0, 1.0));
    }

    #[test]
    fn width_keeps_aspect() {
        let s = output_size((100.0, 80.0), &args(Some(50), None, None)).unwrap();
        assert_eq!((s.width, s.height), (50, 40));
        assert_eq!((s.scale_x, s.scale_y), (0.5, 0.5));
    }

    #[test]
    fn height_keeps_aspect() {
        let s = output_size((100.0, 80.0), &args(None, Some(160), None)).unwrap();
        assert_eq!((s.width, s.height), (200, 160));
        assert_eq!((s.scale_x, s.scale_y), (2.0, 2.0));
    }

    #[test]
    fn both_fit_inside_the_box() {
        // Box wider than the aspect: height limits.
        let s = output_size((100.0, 80.0), &args(Some(500), Some(40), None)).unwrap();
        assert_eq!((s.width, s.height), (50, 40));
        // Box taller than the aspect: width limits.
        let s = output_size((100.0, 80.0), &args(Some(50), Some(500), None)).unwrap();
        assert_eq!((s.width, s.height), (50, 40));
        assert_eq!(s.scale_x, s.scale_y);
    }

    #[test]
    fn zoom_scales_and_rounds_up() {
        let s = output_size((10.0, 7.0), &args(None, None, Some(1.5))).unwrap();
        assert_eq!((s.width, s.height), (15, 11));
        assert_eq!((s.scale_x, s.scale_y), (1.5, 1.5));
    }

    #[test]
    fn tiny_target_is_one_pixel() {
        let s = output_size((1.0, 1.0), &args(None, None, Some(0.001))).unwrap();
        assert_eq!((s.width, s.height), (1, 1));
    }

    #[test]
    fn oversized_and_bad_sizes_are_errors() {
        assert!(output_size((100.0, 100.0), &args(None, None, Some(1e6))).is_err());
        assert!(output_size((100.0, 100.0), &args(None, None, Some(1e38))).is_err());
        assert!(output_size((f32::NAN, 1.0), &Options::default()).is_err());
        assert!(output_size((0.0, 1.0), &Options::default()).is_err());
        // An extreme aspect ratio overflows the other side.
        assert!(output_size((1.0, 1e6), &args(Some(100), None, None)).is_err());
        // Zoom overflowing f32 to infinity.
        assert!(output_size((3e38, 1.0), &args(None, None, Some(10.0))).is_err());
        // Options the CLI's parser refuses are refused here too.
        assert!(output_size((10.0, 10.0), &args(Some(5), None, Some(2.0))).is_err());
        assert!(output_size((10.0, 10.0), &args(None, None, Some(f32::NAN))).is_err());
        assert!(output_size((10.0, 10.0), &args(None, None, Some(-1.0))).is_err());
        assert!(output_size((10.0, 10.0), &args(Some(0), None, None)).is_err());
    }

    #[test]
    fn encode_options_carry_the_scale() {
        let s = output_size((100.0, 80.0), &args(None, None, Some(2.0))).unwrap();
        let o = s.encode_options();
        assert_eq!((o.width, o.height), (200, 160));
        assert_eq!(o.root_transform.0, [2.0, 0.0, 0.0, 2.0, 0.0, 0.0]);
    }

    #[test]
    fn outline_size_has_no_raster_limit() {
        let big = (100_000.0, 80_000.0);
        assert!(output_size(big, &Options::default()).is_err());
        let s = outline_size(big, &Options::default()).unwrap();
        assert_eq!((s.width, s.height), (100_000, 80_000));
        assert!(outline_size((3e38, 1.0), &Options::default()).is_err());
        assert!(outline_size((f32::NAN, 1.0), &Options::default()).is_err());
    }

    #[test]
    fn default_size_follows_resvg() {
        assert_eq!(default_size(&Options::default()), (100.0, 100.0));
        assert_eq!(default_size(&args(Some(30), None, None)), (30.0, 100.0));
        assert_eq!(default_size(&args(Some(30), Some(40), None)), (30.0, 40.0));
    }
}
