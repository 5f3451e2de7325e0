//! feDisplacementMap (Filter Effects 1, §15.15):
//!
//! `P'(x, y) = P(x + scale (XC(x, y) - 0.5), y + scale (YC(x, y) - 0.5))`
//!
//! where XC, YC are the selected channels of the map (`in2`), straight
//! colour in [0, 1], and P is `in`. The scale is in layer pixels per axis
//! (the engine scales it). As in resvg, the sample position is rounded to
//! the nearest pixel and a position outside the image reads transparent.

use rayon::prelude::*;
use usvg::filter::{ColorChannel, DisplacementMap};

use crate::color::unpremul;

fn channel(c: ColorChannel) -> usize {
    match c {
        ColorChannel::R => 0,
        ColorChannel::G => 1,
        ColorChannel::B => 2,
        ColorChannel::A => 3,
    }
}

/// Displaces `src` by `map` into `out` (all `w` x `h`, premultiplied).
pub fn apply(
    fe: &DisplacementMap,
    scale: (f32, f32),
    w: u32,
    h: u32,
    src: &[u8],
    map: &[u8],
    out: &mut [u8],
) {
    let (cx, cy) = (
        channel(fe.x_channel_selector()),
        channel(fe.y_channel_selector()),
    );
    let row_len = w as usize * 4;
    out.par_chunks_exact_mut(row_len)
        .enumerate()
        .for_each(|(y, row)| {
            for x in 0..w as usize {
                let m = &map[y * row_len + x * 4..y * row_len + x * 4 + 4];
                let straight = |c: usize| {
                    if c == 3 {
                        m[3]
                    } else {
                        unpremul(m[c], m[3])
                    }
                };
                let dx = straight(cx) as f32 / 255.0 - 0.5;
                let dy = straight(cy) as f32 / 255.0 - 0.5;
                // `as` saturates and maps NaN to 0.
                let sx = (x as f32 + dx * scale.0).round() as i64;
                let sy = (y as f32 + dy * scale.1).round() as i64;
                let o = &mut row[x * 4..x * 4 + 4];
                if sx >= 0 && sy >= 0 && sx < w as i64 && sy < h as i64 {
                    let i = sy as usize * row_len + sx as usize * 4;
                    o.copy_from_slice(&src[i..i + 4]);
                } else {
                    o.fill(0);
                }
            }
        });
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(snippet: &str) -> DisplacementMap {
        match crate::fe::test_util::primitive(snippet) {
            usvg::filter::Kind::DisplacementMap(d) => d,
            k => panic!("not a displacement map: {k:?}"),
        }
    }

    #[test]
    fn displaces_by_the_selected_channel() {
        let fe =
            parse(r#"<feDisplacementMap scale="4" xChannelSelector="R" yChannelSelector="A"/>"#);
        // 4 x 1 source: values 10, 20, 30, 40 in red, opaque.
        let src: Vec<u8> = [10, 20, 30, 40]
            .iter()
            .flat_map(|&v| [v, 0, 0, 255])
            .collect();
        // Map: red straight 1.0 at x = 0 -> dx = 4 * 0.5 = 2 -> reads x = 2;
        // red 0.5 (128) at x = 1 -> dx = 4 * 0.00196 -> 1; red 0 at x = 2 ->
        // -2 -> x = 0; red 1.0 at x = 3 -> x = 5: outside, transparent.
        // Alpha 255 everywhere: dy = 4 * 0.5 = 2 -> y = 2, outside a 1-row
        // image, so use scale on y = 0 by making alpha 128 (dy ~ 0).
        let map: Vec<u8> = [255u8, 128, 0, 255]
            .iter()
            .flat_map(|&r| [crate::color::premul(r, 128), 0, 0, 128])
            .collect();
        let mut out = vec![0; 16];
        apply(&fe, (4.0, 4.0), 4, 1, &src, &map, &mut out);
        let px: Vec<u8> = out.chunks(4).map(|p| p[0]).collect();
        assert_eq!(px, [30, 20, 10, 0]);
    }
}
