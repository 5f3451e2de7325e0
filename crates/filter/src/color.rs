//! Colour-space conversion of premultiplied RGBA8 images, and the
//! premultiply/unpremultiply steps the primitives that work on straight
//! colour need.
//!
//! `color-interpolation-filters` (Filter Effects 1, §17.8): primitives
//! compute in linearRGB unless told sRGB. The transfer functions are the
//! sRGB ones of IEC 61966-2-1:
//!
//! - to linear: `c <= 0.04045 ? c / 12.92 : ((c + 0.055) / 1.055)^2.4`
//! - to sRGB: `c <= 0.0031308 ? c * 12.92 : 1.055 * c^(1/2.4) - 0.055`
//!
//! Images stay 8-bit between primitives, as in resvg: a conversion
//! unpremultiplies, maps each colour channel through a 256-entry table
//! computed from the formulas above (rounded to nearest), and
//! premultiplies again. The tables are computed at first use, never typed in.

use std::sync::OnceLock;

use rayon::prelude::*;

/// sRGB transfer function, decode direction, on [0, 1].
pub fn srgb_to_linear(c: f64) -> f64 {
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

/// sRGB transfer function, encode direction, on [0, 1].
pub fn linear_to_srgb(c: f64) -> f64 {
    if c <= 0.0031308 {
        c * 12.92
    } else {
        1.055 * c.powf(1.0 / 2.4) - 0.055
    }
}

fn table(f: fn(f64) -> f64) -> [u8; 256] {
    let mut t = [0u8; 256];
    for (i, v) in t.iter_mut().enumerate() {
        *v = (f(i as f64 / 255.0) * 255.0).round().clamp(0.0, 255.0) as u8;
    }
    t
}

/// 8-bit sRGB value to 8-bit linear value.
pub fn to_linear_table() -> &'static [u8; 256] {
    static T: OnceLock<[u8; 256]> = OnceLock::new();
    T.get_or_init(|| table(srgb_to_linear))
}

/// 8-bit linear value to 8-bit sRGB value.
pub fn to_srgb_table() -> &'static [u8; 256] {
    static T: OnceLock<[u8; 256]> = OnceLock::new();
    T.get_or_init(|| table(linear_to_srgb))
}

/// `round(c * 255 / a)` clamped to 255: a premultiplied channel made straight.
#[inline]
pub fn unpremul(c: u8, a: u8) -> u8 {
    if a == 0 {
        0
    } else {
        ((c as u32 * 255 + a as u32 / 2) / a as u32).min(255) as u8
    }
}

/// `round(c * a / 255)`: a straight channel premultiplied.
#[inline]
pub fn premul(c: u8, a: u8) -> u8 {
    div255(c as u32 * a as u32)
}

/// `round(v / 255)` for `v <= 255 * 255`, exact.
#[inline]
pub fn div255(v: u32) -> u8 {
    ((v + 127) / 255) as u8
}

/// `unpremul(c, a)` for every (a, c), indexed `[a][c]`: a division saved
/// per channel in the conversions.
pub fn unpremul_table() -> &'static [[u8; 256]; 256] {
    static T: OnceLock<Box<[[u8; 256]; 256]>> = OnceLock::new();
    T.get_or_init(|| {
        let mut t = Box::new([[0u8; 256]; 256]);
        for (a, row) in t.iter_mut().enumerate() {
            for (c, v) in row.iter_mut().enumerate() {
                *v = unpremul(c as u8, a as u8);
            }
        }
        t
    })
}

/// Maps every premultiplied pixel's colour through `t` (straight values).
fn convert(data: &mut [u8], t: &[u8; 256]) {
    let un = unpremul_table();
    data.par_chunks_mut(4 * 1024).for_each(|chunk| {
        for p in chunk.chunks_exact_mut(4) {
            let a = p[3];
            match a {
                0 => p[..3].fill(0),
                255 => {
                    for c in &mut p[..3] {
                        *c = t[*c as usize];
                    }
                }
                _ => {
                    let row = &un[a as usize];
                    for c in &mut p[..3] {
                        *c = premul(t[row[*c as usize] as usize], a);
                    }
                }
            }
        }
    });
}

/// Premultiplied sRGB to premultiplied linearRGB, in place.
pub fn into_linear(data: &mut [u8]) {
    convert(data, to_linear_table());
}

/// Premultiplied linearRGB to premultiplied sRGB, in place.
pub fn into_srgb(data: &mut [u8]) {
    convert(data, to_srgb_table());
}

/// A straight sRGB colour channel in linearRGB, 8-bit.
pub fn channel_to_linear(c: u8) -> u8 {
    to_linear_table()[c as usize]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn transfer_functions_are_inverse_and_continuous() {
        for i in 0..=1000 {
            let c = i as f64 / 1000.0;
            assert!((linear_to_srgb(srgb_to_linear(c)) - c).abs() < 1e-9);
        }
        // The two branches meet at the breakpoints (within the formula's
        // published rounding of 0.04045 / 0.0031308).
        assert!((0.04045 / 12.92 - ((0.04045f64 + 0.055) / 1.055).powf(2.4)).abs() < 1e-7);
        assert!((0.0031308 * 12.92 - (1.055 * 0.0031308f64.powf(1.0 / 2.4) - 0.055)).abs() < 1e-7);
    }

    #[test]
    fn tables_match_formula_at_known_points() {
        let l = to_linear_table();
        let s = to_srgb_table();
        assert_eq!((l[0], l[255], s[0], s[255]), (0, 255, 0, 255));
        // sRGB 128/255 = 0.50196 -> linear 0.21586 -> 55.04 -> 55.
        assert_eq!(l[128], 55);
        // linear 1/255 = 0.0039216 -> sRGB 0.0497 -> 12.7 -> 13.
        assert_eq!(s[1], 13);
        // Both tables are monotone.
        assert!(l.windows(2).all(|w| w[0] <= w[1]));
        assert!(s.windows(2).all(|w| w[0] <= w[1]));
    }

    #[test]
    fn premultiply_rounds_to_nearest() {
        assert_eq!(premul(255, 128), 128);
        assert_eq!(premul(100, 51), 20); // 100 * 51 / 255 = 20.0
        assert_eq!(premul(1, 128), 1); // 0.502 -> 1
        assert_eq!(unpremul(64, 128), 128); // 64 * 255 / 128 = 127.5 -> 128
        assert_eq!(unpremul(200, 100), 255); // clamped
        assert_eq!(unpremul(7, 0), 0);
        for v in 0..=255 * 255 {
            assert_eq!(div255(v) as u32, (v as f64 / 255.0).round() as u32, "{v}");
        }
    }

    #[test]
    fn conversion_keeps_alpha_and_round_trips_opaque_grey() {
        let mut px = vec![188, 188, 188, 255, 0, 0, 0, 0];
        into_linear(&mut px);
        // 188/255 = 0.737 -> 0.503 -> 128.3 -> 128.
        assert_eq!(&px, &[128, 128, 128, 255, 0, 0, 0, 0]);
        into_srgb(&mut px);
        assert_eq!(&px, &[188, 188, 188, 255, 0, 0, 0, 0]);
        // Half-transparent: unpremultiply (64 -> 128), map (128 -> 55),
        // premultiply (55 * 128 / 255 = 27.6 -> 28).
        let mut px = vec![64, 64, 64, 128];
        into_linear(&mut px);
        assert_eq!(&px, &[28, 28, 28, 128]);
    }

    #[test]
    fn unpremultiply_table_matches_the_division() {
        let t = unpremul_table();
        for a in 0..=255u8 {
            for c in 0..=255u8 {
                assert_eq!(t[a as usize][c as usize], unpremul(c, a));
            }
        }
    }
}
