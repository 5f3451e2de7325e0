//! Blend modes (Compositing and Blending Level 1, §9 and §10), on
//! premultiplied RGBA in f32: the CPU twin of `blend` in
//! `shaders/fine.wgsl`, expression for expression.
//!
//! A layer `S` (premultiplied, its opacity applied) is composited onto the
//! backdrop `D` by the general formula of §9.1 with source-over:
//!
//! `co = cs (1 − αb) + cb (1 − αs) + αs αb B(s, b)`,
//! `αo = αs + αb − αs αb`,
//!
//! where `s = cs / αs` and `b = cb / αb` are the un-premultiplied colours
//! and `B` the blend function of the mode. The term `αs αb B` vanishes when
//! either alpha is 0, so `B` is only evaluated (and the divisions only
//! made) where both are positive. `Normal` is plain source-over
//! (`B(s, b) = s`), `PlusLighter` the clamped sum `min(cs + cb, 1)` of
//! every channel, alpha included.

use strokex_encode::BlendMode;

// The modes as the `END` command carries them (`BLEND_*` in `fine.wgsl`).
pub const BLEND_NORMAL: u32 = BlendMode::Normal as u32;
pub const BLEND_MULTIPLY: u32 = BlendMode::Multiply as u32;
pub const BLEND_SCREEN: u32 = BlendMode::Screen as u32;
pub const BLEND_OVERLAY: u32 = BlendMode::Overlay as u32;
pub const BLEND_DARKEN: u32 = BlendMode::Darken as u32;
pub const BLEND_LIGHTEN: u32 = BlendMode::Lighten as u32;
pub const BLEND_COLOR_DODGE: u32 = BlendMode::ColorDodge as u32;
pub const BLEND_COLOR_BURN: u32 = BlendMode::ColorBurn as u32;
pub const BLEND_HARD_LIGHT: u32 = BlendMode::HardLight as u32;
pub const BLEND_SOFT_LIGHT: u32 = BlendMode::SoftLight as u32;
pub const BLEND_DIFFERENCE: u32 = BlendMode::Difference as u32;
pub const BLEND_EXCLUSION: u32 = BlendMode::Exclusion as u32;
pub const BLEND_HUE: u32 = BlendMode::Hue as u32;
pub const BLEND_SATURATION: u32 = BlendMode::Saturation as u32;
pub const BLEND_COLOR: u32 = BlendMode::Color as u32;
pub const BLEND_LUMINOSITY: u32 = BlendMode::Luminosity as u32;
pub const BLEND_PLUS_LIGHTER: u32 = BlendMode::PlusLighter as u32;

/// The separable blend function `B(s, b)` of one channel (§10.1), for
/// `s`, `b` in `[0, 1]`.
fn separable(mode: u32, s: f32, b: f32) -> f32 {
    match mode {
        BLEND_MULTIPLY => s * b,
        BLEND_SCREEN => s + b - s * b,
        BLEND_OVERLAY => hard_light(b, s),
        BLEND_DARKEN => s.min(b),
        BLEND_LIGHTEN => s.max(b),
        BLEND_COLOR_DODGE => {
            if b <= 0.0 {
                0.0
            } else if s >= 1.0 {
                1.0
            } else {
                (b / (1.0 - s)).min(1.0)
            }
        }
        BLEND_COLOR_BURN => {
            if b >= 1.0 {
                1.0
            } else if s <= 0.0 {
                0.0
            } else {
                1.0 - ((1.0 - b) / s).min(1.0)
            }
        }
        BLEND_HARD_LIGHT => hard_light(s, b),
        BLEND_SOFT_LIGHT => {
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
        }
        BLEND_DIFFERENCE => (s - b).abs(),
        BLEND_EXCLUSION => s + b - 2.0 * s * b,
        _ => s,
    }
}

/// `HardLight(s, b)`: multiply by `2s` below one half, screen above.
fn hard_light(s: f32, b: f32) -> f32 {
    if s <= 0.5 {
        b * (2.0 * s)
    } else {
        let t = 2.0 * s - 1.0;
        b + t - b * t
    }
}

/// `Lum(C) = 0.3 r + 0.59 g + 0.11 b` (§10.2).
fn lum(c: [f32; 3]) -> f32 {
    0.3 * c[0] + 0.59 * c[1] + 0.11 * c[2]
}

/// `ClipColor(C)` as resvg 0.50 draws it (tiny-skia 0.12's raster pipeline,
/// whose references the suite holds): a colour whose largest channel is
/// above 1 is brought back along the grey axis, as §10.2 says; the other
/// half of the specification's rule (a channel below 0) is not applied, and
/// each channel is clamped at 0 instead. For colours already inside the
/// cube the two agree.
fn clip_color(c: [f32; 3]) -> [f32; 3] {
    let l = lum(c);
    let x = c[0].max(c[1]).max(c[2]);
    let mut out = c;
    if x > 1.0 {
        let k = (1.0 - l) / (x - l);
        out = out.map(|v| l + (v - l) * k);
    }
    out.map(|v| v.max(0.0))
}

/// `SetLum(C, l)`.
fn set_lum(c: [f32; 3], l: f32) -> [f32; 3] {
    let d = l - lum(c);
    clip_color(c.map(|v| v + d))
}

/// `Sat(C) = max − min`.
fn sat(c: [f32; 3]) -> f32 {
    c[0].max(c[1]).max(c[2]) - c[0].min(c[1]).min(c[2])
}

/// `SetSat(C, s)`: the largest channel becomes `s`, the smallest 0, the
/// middle one in proportion (all 0 for a grey `C`).
fn set_sat(c: [f32; 3], s: f32) -> [f32; 3] {
    let x = c[0].max(c[1]).max(c[2]);
    let n = c[0].min(c[1]).min(c[2]);
    let range = x - n;
    if range > 0.0 {
        c.map(|v| (v - n) * s / range)
    } else {
        [0.0; 3]
    }
}

/// The non-separable blend function of `mode` (§10.2) on whole colours.
fn non_separable(mode: u32, s: [f32; 3], b: [f32; 3]) -> [f32; 3] {
    match mode {
        BLEND_HUE => set_lum(set_sat(s, sat(b)), lum(b)),
        BLEND_SATURATION => set_lum(set_sat(b, sat(s)), lum(b)),
        BLEND_COLOR => set_lum(s, lum(b)),
        // Luminosity.
        _ => set_lum(b, lum(s)),
    }
}

/// Composites premultiplied `s` onto premultiplied `d` with blend mode
/// `mode` (a [`BlendMode`] as `u32`; see the module docs).
pub fn blend(mode: u32, s: [f32; 4], d: [f32; 4]) -> [f32; 4] {
    let (sa, da) = (s[3], d[3]);
    if mode == BLEND_NORMAL {
        let inv = 1.0 - sa;
        return [
            s[0] + d[0] * inv,
            s[1] + d[1] * inv,
            s[2] + d[2] * inv,
            sa + da * inv,
        ];
    }
    if mode == BLEND_PLUS_LIGHTER {
        return [
            (s[0] + d[0]).min(1.0),
            (s[1] + d[1]).min(1.0),
            (s[2] + d[2]).min(1.0),
            (sa + da).min(1.0),
        ];
    }
    let mut out = [
        s[0] * (1.0 - da) + d[0] * (1.0 - sa),
        s[1] * (1.0 - da) + d[1] * (1.0 - sa),
        s[2] * (1.0 - da) + d[2] * (1.0 - sa),
        sa + da - sa * da,
    ];
    if sa > 0.0 && da > 0.0 {
        let (isa, ida) = (1.0 / sa, 1.0 / da);
        let su = [s[0] * isa, s[1] * isa, s[2] * isa].map(|v| v.clamp(0.0, 1.0));
        let bu = [d[0] * ida, d[1] * ida, d[2] * ida].map(|v| v.clamp(0.0, 1.0));
        let f = if mode >= BLEND_HUE {
            non_separable(mode, su, bu)
        } else {
            [
                separable(mode, su[0], bu[0]),
                separable(mode, su[1], bu[1]),
                separable(mode, su[2], bu[2]),
            ]
        };
        let k = sa * da;
        for c in 0..3 {
            out[c] += k * f[c];
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn premul(c: [f32; 3], a: f32) -> [f32; 4] {
        [c[0] * a, c[1] * a, c[2] * a, a]
    }

    fn close(a: [f32; 4], b: [f32; 4]) -> bool {
        a.iter().zip(&b).all(|(x, y)| (x - y).abs() < 1e-5)
    }

    #[test]
    fn opaque_layers_blend_by_the_mode_functions() {
        // Opaque over opaque: the result is B(s, b) itself.
        let s = [0.8, 0.25, 0.5];
        let b = [0.4, 0.6, 0.5];
        let cases: [(BlendMode, [f32; 3]); 6] = [
            (BlendMode::Multiply, [0.32, 0.15, 0.25]),
            (BlendMode::Screen, [0.88, 0.7, 0.75]),
            (BlendMode::Darken, [0.4, 0.25, 0.5]),
            (BlendMode::Lighten, [0.8, 0.6, 0.5]),
            (BlendMode::Difference, [0.4, 0.35, 0.0]),
            (BlendMode::Exclusion, [0.56, 0.55, 0.5]),
        ];
        for (mode, want) in cases {
            let got = blend(mode as u32, premul(s, 1.0), premul(b, 1.0));
            assert!(close(got, premul(want, 1.0)), "{mode:?}: {got:?}");
        }
        // Overlay is hard light with the arguments swapped.
        let o = blend(BlendMode::Overlay as u32, premul(s, 1.0), premul(b, 1.0));
        let h = blend(BlendMode::HardLight as u32, premul(b, 1.0), premul(s, 1.0));
        assert!(close(o, h));
    }

    #[test]
    fn transparent_backdrop_or_source_is_source_over() {
        let s = premul([0.2, 0.9, 0.4], 0.6);
        for mode in 0..=BlendMode::Luminosity as u32 {
            assert!(close(blend(mode, s, [0.0; 4]), s), "mode {mode}");
            let d = premul([0.7, 0.1, 0.3], 0.5);
            assert!(close(blend(mode, [0.0; 4], d), d), "mode {mode}");
        }
    }

    #[test]
    fn non_separable_modes_keep_luminosity_as_the_spec_says() {
        let s = [0.9, 0.2, 0.1];
        let b = [0.2, 0.4, 0.8];
        let r = |m: BlendMode| {
            let o = blend(m as u32, premul(s, 1.0), premul(b, 1.0));
            [o[0], o[1], o[2]]
        };
        // Color and hue keep the backdrop's luminosity, luminosity the
        // source's; saturation keeps the backdrop's luminosity.
        for m in [BlendMode::Color, BlendMode::Hue, BlendMode::Saturation] {
            assert!((lum(r(m)) - lum(b)).abs() < 1e-5, "{m:?}");
        }
        assert!((lum(r(BlendMode::Luminosity)) - lum(s)).abs() < 1e-5);
        // Saturation takes the source's saturation.
        assert!((sat(r(BlendMode::Saturation)) - sat(s)).abs() < 1e-5);
        // Every result is a colour.
        for m in [
            BlendMode::Hue,
            BlendMode::Saturation,
            BlendMode::Color,
            BlendMode::Luminosity,
        ] {
            assert!(r(m).iter().all(|v| (0.0..=1.0).contains(v)), "{m:?}");
        }
    }

    #[test]
    fn plus_lighter_clamps_the_sum() {
        let o = blend(
            BlendMode::PlusLighter as u32,
            [0.5, 0.2, 0.9, 0.9],
            [0.6, 0.1, 0.3, 0.5],
        );
        assert!(close(o, [1.0, 0.3, 1.0, 1.0]));
    }

    #[test]
    fn half_transparent_layers_follow_the_general_formula() {
        // Multiply, s = (1, 0, 0) at 0.5 over b = (0, 0, 1) at 0.5:
        // co = cs (1 − αb) + cb (1 − αs) + αs αb s b.
        let o = blend(
            BlendMode::Multiply as u32,
            premul([1.0, 0.0, 0.0], 0.5),
            premul([0.0, 0.0, 1.0], 0.5),
        );
        assert!(close(o, [0.25, 0.0, 0.25, 0.75]), "{o:?}");
    }
}
