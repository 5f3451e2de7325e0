//! feFlood (Filter Effects 1, §15.14): the region filled with
//! `flood-color` at `flood-opacity`, an sRGB colour (the engine tags the
//! result sRGB and converts it where a primitive needs linearRGB).

use rayon::prelude::*;

use crate::color::premul;

/// The premultiplied pixel of `color` at `opacity` (in [0, 1]).
pub fn pixel(color: usvg::Color, opacity: f32) -> [u8; 4] {
    let a = (opacity.clamp(0.0, 1.0) * 255.0 + 0.5) as u8;
    [
        premul(color.red, a),
        premul(color.green, a),
        premul(color.blue, a),
        a,
    ]
}

/// Fills `out` with the flood colour.
pub fn fill(color: usvg::Color, opacity: f32, out: &mut [u8]) {
    let p = pixel(color, opacity);
    out.par_chunks_mut(4 * 1024).for_each(|c| {
        for q in c.chunks_exact_mut(4) {
            q.copy_from_slice(&p);
        }
    });
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn premultiplied_flood() {
        let c = usvg::Color::new_rgb(255, 128, 0);
        // opacity 0.5 -> alpha 128 (127.5 rounds up); 128 * 128 / 255 = 64.25.
        assert_eq!(pixel(c, 0.5), [128, 64, 0, 128]);
        let mut out = vec![0; 12];
        fill(c, 1.0, &mut out);
        assert_eq!(out, [255, 128, 0, 255].repeat(3));
    }
}
