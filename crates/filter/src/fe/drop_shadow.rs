//! feDropShadow (Filter Effects 1, §15.7): the input's alpha, blurred by
//! `stdDeviation`, filled with `flood-color` at `flood-opacity`, moved by
//! (dx, dy), with the input drawn over it. The equivalent chain is
//! feGaussianBlur (on the input) → feFlood + feComposite in → feOffset →
//! feMerge (shadow, input), which is how this is computed, in the
//! primitive's colour space; the offset truncates to whole pixels as
//! feOffset does.

use usvg::filter::{ColorInterpolation, DropShadow};

use super::{blur, composite, flood, offset};
use crate::color;
use crate::limits::Problem;

/// The drop shadow of `input` (`w` x `h`, premultiplied, already in `cs`).
/// `sx`, `sy` scale user units to layer pixels.
#[allow(clippy::too_many_arguments)]
pub fn apply(
    fe: &DropShadow,
    cs: ColorInterpolation,
    sx: f32,
    sy: f32,
    w: u32,
    h: u32,
    input: &[u8],
) -> Result<Vec<u8>, Problem> {
    let mut shadow = input.to_vec();
    if let Some(dev) = blur::Deviation::resolve(fe.std_dev_x().get(), fe.std_dev_y().get(), sx, sy)
    {
        blur::apply(dev, w, h, &mut shadow)?;
    }
    // The flood colour at its opacity times the blurred alpha, premultiplied
    // in sRGB, then taken to the primitive's space (the order resvg uses;
    // at low alpha the 8-bit rounding of the two orders differs visibly).
    let c = fe.color();
    let opacity = flood::pixel(c, fe.opacity().get())[3] as f32 / 255.0;
    for p in shadow.chunks_exact_mut(4) {
        let a = opacity * (p[3] as f32 / 255.0);
        p[0] = (c.red as f32 * a + 0.5) as u8;
        p[1] = (c.green as f32 * a + 0.5) as u8;
        p[2] = (c.blue as f32 * a + 0.5) as u8;
        p[3] = (a * 255.0 + 0.5) as u8;
    }
    if cs == ColorInterpolation::LinearRGB {
        color::into_linear(&mut shadow);
    }
    let mut out = vec![0u8; input.len()];
    match offset::whole_pixels(fe.dx() * sx, fe.dy() * sy) {
        None => out.copy_from_slice(&shadow),
        Some((dx, dy)) => offset::shift(&shadow, w, h, dx, dy, &mut out),
    }
    composite::source_over_in_place(input, &mut out);
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(snippet: &str) -> DropShadow {
        match crate::fe::test_util::primitive(snippet) {
            usvg::filter::Kind::DropShadow(d) => d,
            k => panic!("not a drop shadow: {k:?}"),
        }
    }

    #[test]
    fn unblurred_shadow_is_offset_flood_under_input() {
        let fe = parse(
            r#"<feDropShadow dx="1" dy="0" stdDeviation="0" flood-color="red" flood-opacity="0.5"/>"#,
        );
        // 3 x 1: an opaque white pixel at x = 0.
        let mut input = vec![0u8; 12];
        input[..4].copy_from_slice(&[255; 4]);
        let out = apply(&fe, ColorInterpolation::SRGB, 1.0, 1.0, 3, 1, &input).unwrap();
        // x = 0: white over nothing; x = 1: red at alpha 128 (premultiplied).
        assert_eq!(&out[..4], &[255; 4]);
        assert_eq!(&out[4..8], &[128, 0, 0, 128]);
        assert_eq!(&out[8..], &[0; 4]);
    }
}
