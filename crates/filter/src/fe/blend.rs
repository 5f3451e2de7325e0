//! feBlend (Filter Effects 1, §15.6): `in` is the source, `in2` the
//! backdrop, blended with the mode's function B from Compositing and
//! Blending Level 1 (§5.8–§5.9), premultiplied:
//!
//! `co = cs (1 - ab) + cb (1 - as) + as ab B(Cb, Cs)`,
//! `ao = as + ab - as ab`,
//!
//! where `Cs = cs / as`, `Cb = cb / ab` are the straight colours.
//! `plus-lighter` (usvg's `PlusLighter`) adds and clamps every channel.

use rayon::prelude::*;
use usvg::BlendMode;

use super::util::unit_to_u8;

/// Writes `src` blended onto `backdrop` into `out` (all the same size).
pub fn apply(mode: BlendMode, src: &[u8], backdrop: &[u8], out: &mut [u8]) {
    out.par_chunks_mut(4 * 256)
        .zip(src.par_chunks(4 * 256))
        .zip(backdrop.par_chunks(4 * 256))
        .for_each(|((o, s), b)| {
            for ((o, s), b) in o
                .chunks_exact_mut(4)
                .zip(s.chunks_exact(4))
                .zip(b.chunks_exact(4))
            {
                o.copy_from_slice(&pixel(mode, s, b));
            }
        });
}

fn unit(p: &[u8]) -> [f32; 4] {
    [
        p[0] as f32 / 255.0,
        p[1] as f32 / 255.0,
        p[2] as f32 / 255.0,
        p[3] as f32 / 255.0,
    ]
}

/// One premultiplied pixel `s` blended onto `b`.
pub fn pixel(mode: BlendMode, s: &[u8], b: &[u8]) -> [u8; 4] {
    let s = unit(s);
    let b = unit(b);
    let (sa, ba) = (s[3], b[3]);
    let out = if mode == BlendMode::PlusLighter {
        [
            (s[0] + b[0]).min(1.0),
            (s[1] + b[1]).min(1.0),
            (s[2] + b[2]).min(1.0),
            (sa + ba).min(1.0),
        ]
    } else {
        let ao = sa + ba - sa * ba;
        let straight = |c: &[f32; 4], a: f32| {
            if a > 0.0 {
                [
                    (c[0] / a).min(1.0),
                    (c[1] / a).min(1.0),
                    (c[2] / a).min(1.0),
                ]
            } else {
                [0.0; 3]
            }
        };
        let cs = straight(&s, sa);
        let cb = straight(&b, ba);
        let mixed = mix(mode, cb, cs);
        let mut o = [0.0; 4];
        for i in 0..3 {
            o[i] = s[i] * (1.0 - ba) + b[i] * (1.0 - sa) + sa * ba * mixed[i];
            o[i] = o[i].min(ao);
        }
        o[3] = ao;
        o
    };
    [
        unit_to_u8(out[0]),
        unit_to_u8(out[1]),
        unit_to_u8(out[2]),
        unit_to_u8(out[3]),
    ]
}

/// B(Cb, Cs) for straight colours.
fn mix(mode: BlendMode, cb: [f32; 3], cs: [f32; 3]) -> [f32; 3] {
    let sep = |f: fn(f32, f32) -> f32| [f(cb[0], cs[0]), f(cb[1], cs[1]), f(cb[2], cs[2])];
    match mode {
        BlendMode::Normal | BlendMode::PlusLighter => cs,
        BlendMode::Multiply => sep(|b, s| b * s),
        BlendMode::Screen => sep(screen),
        BlendMode::Overlay => sep(|b, s| hard_light(s, b)),
        BlendMode::Darken => sep(f32::min),
        BlendMode::Lighten => sep(f32::max),
        BlendMode::ColorDodge => sep(|b, s| {
            if b == 0.0 {
                0.0
            } else if s >= 1.0 {
                1.0
            } else {
                (b / (1.0 - s)).min(1.0)
            }
        }),
        BlendMode::ColorBurn => sep(|b, s| {
            if b >= 1.0 {
                1.0
            } else if s == 0.0 {
                0.0
            } else {
                1.0 - ((1.0 - b) / s).min(1.0)
            }
        }),
        BlendMode::HardLight => sep(hard_light),
        BlendMode::SoftLight => sep(|b, s| {
            if s <= 0.5 {
                b - (1.0 - 2.0 * s) * b * (1.0 - b)
            } else {
                let d = if b <= 0.25 {
                    ((16.0 * b - 12.0) * b + 4.0) * b
                } else {
                    b.sqrt()
                };
                b + (2.0 * s - 1.0) * (d - b)
            }
        }),
        BlendMode::Difference => sep(|b, s| (b - s).abs()),
        BlendMode::Exclusion => sep(|b, s| b + s - 2.0 * b * s),
        BlendMode::Hue => set_lum(set_sat(cs, sat(cb)), lum(cb)),
        BlendMode::Saturation => set_lum(set_sat(cb, sat(cs)), lum(cb)),
        BlendMode::Color => set_lum(cs, lum(cb)),
        BlendMode::Luminosity => set_lum(cb, lum(cs)),
    }
}

fn screen(b: f32, s: f32) -> f32 {
    b + s - b * s
}

/// HardLight(Cb, Cs): multiply or screen by the source.
fn hard_light(b: f32, s: f32) -> f32 {
    if s <= 0.5 {
        b * 2.0 * s
    } else {
        screen(b, 2.0 * s - 1.0)
    }
}

fn lum(c: [f32; 3]) -> f32 {
    0.3 * c[0] + 0.59 * c[1] + 0.11 * c[2]
}

fn clip_color(c: [f32; 3]) -> [f32; 3] {
    let l = lum(c);
    let n = c[0].min(c[1]).min(c[2]);
    let x = c[0].max(c[1]).max(c[2]);
    let mut c = c;
    if n < 0.0 && l - n > 0.0 {
        for v in &mut c {
            *v = l + (*v - l) * l / (l - n);
        }
    }
    if x > 1.0 && x - l > 0.0 {
        for v in &mut c {
            *v = l + (*v - l) * (1.0 - l) / (x - l);
        }
    }
    c
}

fn set_lum(c: [f32; 3], l: f32) -> [f32; 3] {
    let d = l - lum(c);
    clip_color([c[0] + d, c[1] + d, c[2] + d])
}

fn sat(c: [f32; 3]) -> f32 {
    c[0].max(c[1]).max(c[2]) - c[0].min(c[1]).min(c[2])
}

/// SetSat: the largest channel becomes `s`, the smallest 0, the middle
/// one scaled in proportion.
fn set_sat(c: [f32; 3], s: f32) -> [f32; 3] {
    let max = c[0].max(c[1]).max(c[2]);
    let min = c[0].min(c[1]).min(c[2]);
    if max <= min {
        return [0.0; 3];
    }
    c.map(|v| (v - min) * s / (max - min))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn normal_is_source_over() {
        // 50 % red over opaque blue: (0.5, 0, 0.5, 1) -> 128, 0, 128.
        let p = pixel(BlendMode::Normal, &[128, 0, 0, 128], &[0, 0, 255, 255]);
        assert_eq!(p, [128, 0, 127, 255]);
    }

    #[test]
    fn multiply_and_screen_by_hand() {
        // Opaque 0.4 grey (102) and 0.50196 grey (128).
        let m = pixel(
            BlendMode::Multiply,
            &[102, 102, 102, 255],
            &[128, 128, 128, 255],
        );
        // 0.4 * 0.50196 = 0.20078 -> 51.2 -> 51.
        assert_eq!(m, [51, 51, 51, 255]);
        let s = pixel(
            BlendMode::Screen,
            &[102, 102, 102, 255],
            &[128, 128, 128, 255],
        );
        // 0.4 + 0.50196 - 0.20078 = 0.70118 -> 178.8 -> 179.
        assert_eq!(s, [179, 179, 179, 255]);
    }

    #[test]
    fn darken_lighten_difference() {
        let s = [200, 10, 100, 255];
        let b = [50, 60, 100, 255];
        assert_eq!(pixel(BlendMode::Darken, &s, &b), [50, 10, 100, 255]);
        assert_eq!(pixel(BlendMode::Lighten, &s, &b), [200, 60, 100, 255]);
        assert_eq!(pixel(BlendMode::Difference, &s, &b), [150, 50, 0, 255]);
    }

    #[test]
    fn transparent_backdrop_keeps_source() {
        for mode in [
            BlendMode::Multiply,
            BlendMode::ColorBurn,
            BlendMode::Hue,
            BlendMode::SoftLight,
        ] {
            assert_eq!(
                pixel(mode, &[40, 80, 120, 200], &[0; 4]),
                [40, 80, 120, 200]
            );
            assert_eq!(
                pixel(mode, &[0; 4], &[40, 80, 120, 200]),
                [40, 80, 120, 200]
            );
        }
    }

    #[test]
    fn luminosity_keeps_backdrop_hue() {
        // Luminosity of a white source onto opaque red: SetLum(red, 1)
        // = red + 0.7 -> (1.7, 0.7, 0.7), clipped towards lum 1 -> white.
        let p = pixel(
            BlendMode::Luminosity,
            &[255, 255, 255, 255],
            &[255, 0, 0, 255],
        );
        assert_eq!(p, [255, 255, 255, 255]);
        // Colour of pure green onto mid grey: SetLum(green, 0.50196):
        // d = 0.50196 - 0.59 = -0.088 -> (-0.088, 0.912, -0.088), then
        // clipped: l = 0.50196, n = -0.088: (v - l) * l / (l - n) + l.
        let p = pixel(BlendMode::Color, &[0, 255, 0, 255], &[128, 128, 128, 255]);
        let l = 128.0 / 255.0;
        let n = l - 0.59;
        let g = l + (1.0 + l - 0.59 - l) * l / (l - n);
        assert_eq!(p, [0, (g * 255.0f32 + 0.5) as u8, 0, 255]);
    }

    #[test]
    fn plus_lighter_clamps() {
        let p = pixel(
            BlendMode::PlusLighter,
            &[200, 10, 0, 200],
            &[100, 10, 0, 100],
        );
        assert_eq!(p, [255, 20, 0, 255]);
    }
}
