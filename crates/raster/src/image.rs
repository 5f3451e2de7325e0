//! Image paint: sampling premultiplied RGBA8 pixels at a point of image
//! space, the CPU twin of `sample_image` in `shaders/fine.wgsl`.
//!
//! As tiny-skia 0.12 samples a pattern (resvg's images and pattern tiles):
//! a pixel's centre is mapped into image space (`u`, `v`), and
//!
//! * nearest: the texel containing `(u, v)`;
//! * bilinear: the 2 × 2 texels around it, at `u − ½` and `u + ½`, with
//!   weights `1 − f`, `f` where `f = fract(u + ½)` (and the same in `v`);
//! * bicubic: the 4 × 4 texels at `u − 3/2 … u + 3/2`, with the
//!   Mitchell–Netravali weights (B = C = 1/3) `far(1 − f)`, `near(1 − f)`,
//!   `near(f)`, `far(f)`, where `near(t) = ((−21/18 t + 27/18) t + 9/18) t
//!   + 1/18` and `far(t) = t² (7/18 t − 6/18)`; the result is clamped to a
//!   valid premultiplied colour (channels in `[0, α]`, `α` in `[0, 1]`).
//!
//! A texel position is first tiled (repeat: `x − ⌊x / w⌋ w`) or not (pad),
//! then clamped to the image. `tests::bicubic_weights_are_mitchell_netravali`
//! recomputes the weights from the Mitchell–Netravali kernel.

use strokex_encode::ImagePixels;

/// `ImageQuality` codes in a paint record.
pub const QUALITY_NEAREST: u32 = 0;
pub const QUALITY_BILINEAR: u32 = 1;
pub const QUALITY_BICUBIC: u32 = 2;
/// `Extend` codes in a paint record.
pub const EXTEND_PAD: u32 = 0;
pub const EXTEND_REPEAT: u32 = 1;

fn texel(img: &ImagePixels, extend: u32, x: f32, y: f32) -> [f32; 4] {
    let (w, h) = (img.width as f32, img.height as f32);
    let (mut x, mut y) = (x, y);
    if extend == EXTEND_REPEAT {
        x -= (x / w).floor() * w;
        y -= (y / h).floor() * h;
    }
    let ix = x.floor().clamp(0.0, w - 1.0) as usize;
    let iy = y.floor().clamp(0.0, h - 1.0) as usize;
    let i = (iy * img.width as usize + ix) * 4;
    let d = &img.data[i..i + 4];
    [
        f32::from(d[0]) / 255.0,
        f32::from(d[1]) / 255.0,
        f32::from(d[2]) / 255.0,
        f32::from(d[3]) / 255.0,
    ]
}

/// Mitchell–Netravali weight of a tap ½ from the sample's texel boundary.
pub fn bicubic_near(t: f32) -> f32 {
    ((-21.0 / 18.0 * t + 27.0 / 18.0) * t + 9.0 / 18.0) * t + 1.0 / 18.0
}

/// Mitchell–Netravali weight of a tap 3/2 away.
pub fn bicubic_far(t: f32) -> f32 {
    (t * t) * (7.0 / 18.0 * t - 6.0 / 18.0)
}

/// The premultiplied colour of `img` at image-space point `(u, v)`.
pub fn sample_image(img: &ImagePixels, quality: u32, extend: u32, u: f32, v: f32) -> [f32; 4] {
    if img.width == 0 || img.height == 0 || !(u.is_finite() && v.is_finite()) {
        return [0.0; 4];
    }
    if quality == QUALITY_NEAREST {
        return texel(img, extend, u, v);
    }
    let fx = (u + 0.5) - (u + 0.5).floor();
    let fy = (v + 0.5) - (v + 0.5).floor();
    let mut out = [0.0f32; 4];
    if quality == QUALITY_BILINEAR {
        let wx = [1.0 - fx, fx];
        let wy = [1.0 - fy, fy];
        for (j, wyj) in wy.iter().enumerate() {
            for (i, wxi) in wx.iter().enumerate() {
                let t = texel(img, extend, u - 0.5 + i as f32, v - 0.5 + j as f32);
                let w = wxi * wyj;
                for c in 0..4 {
                    out[c] += w * t[c];
                }
            }
        }
        return out;
    }
    let wx = [
        bicubic_far(1.0 - fx),
        bicubic_near(1.0 - fx),
        bicubic_near(fx),
        bicubic_far(fx),
    ];
    let wy = [
        bicubic_far(1.0 - fy),
        bicubic_near(1.0 - fy),
        bicubic_near(fy),
        bicubic_far(fy),
    ];
    for (j, wyj) in wy.iter().enumerate() {
        for (i, wxi) in wx.iter().enumerate() {
            let t = texel(img, extend, u - 1.5 + i as f32, v - 1.5 + j as f32);
            let w = wxi * wyj;
            for c in 0..4 {
                out[c] += w * t[c];
            }
        }
    }
    let a = out[3].clamp(0.0, 1.0);
    [
        out[0].clamp(0.0, a),
        out[1].clamp(0.0, a),
        out[2].clamp(0.0, a),
        a,
    ]
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::Arc;

    /// The Mitchell–Netravali cubic with B = C = 1/3, from its definition.
    fn mitchell(x: f64) -> f64 {
        let (b, c) = (1.0 / 3.0, 1.0 / 3.0);
        let x = x.abs();
        if x < 1.0 {
            ((12.0 - 9.0 * b - 6.0 * c) * x.powi(3)
                + (-18.0 + 12.0 * b + 6.0 * c) * x * x
                + (6.0 - 2.0 * b))
                / 6.0
        } else if x < 2.0 {
            ((-b - 6.0 * c) * x.powi(3)
                + (6.0 * b + 30.0 * c) * x * x
                + (-12.0 * b - 48.0 * c) * x
                + (8.0 * b + 24.0 * c))
                / 6.0
        } else {
            0.0
        }
    }

    #[test]
    fn bicubic_weights_are_mitchell_netravali() {
        // A sample a fraction f past a texel centre has its four taps at
        // distances 1 + f, f, 1 − f and 2 − f: with the kernel k,
        // near(t) = k(1 − t) and far(t) = k(2 − t).
        for k in 0..=20 {
            let f = k as f64 / 20.0;
            let want = [
                mitchell(1.0 + f),
                mitchell(f),
                mitchell(1.0 - f),
                mitchell(2.0 - f),
            ];
            let f32f = f as f32;
            let got = [
                bicubic_far(1.0 - f32f),
                bicubic_near(1.0 - f32f),
                bicubic_near(f32f),
                bicubic_far(f32f),
            ];
            for (g, w) in got.iter().zip(want) {
                assert!(
                    (f64::from(*g) - w).abs() < 1e-6,
                    "f = {f}: {got:?} vs {want:?}"
                );
            }
            let sum: f32 = got.iter().sum();
            assert!((sum - 1.0).abs() < 1e-6, "weights sum to 1");
        }
    }

    fn checker() -> ImagePixels {
        // 2 × 2: red, green / blue, transparent.
        ImagePixels {
            width: 2,
            height: 2,
            data: Arc::new(vec![
                255, 0, 0, 255, 0, 255, 0, 255, 0, 0, 255, 255, 0, 0, 0, 0,
            ]),
        }
    }

    #[test]
    fn nearest_pads_and_repeats() {
        let img = checker();
        assert_eq!(
            sample_image(&img, QUALITY_NEAREST, EXTEND_PAD, 0.5, 0.5),
            [1.0, 0.0, 0.0, 1.0]
        );
        assert_eq!(
            sample_image(&img, QUALITY_NEAREST, EXTEND_PAD, 1.5, 0.5),
            [0.0, 1.0, 0.0, 1.0]
        );
        // Beyond the edge: the edge pixel (pad), the wrapped pixel (repeat).
        assert_eq!(
            sample_image(&img, QUALITY_NEAREST, EXTEND_PAD, 7.5, 0.5),
            [0.0, 1.0, 0.0, 1.0]
        );
        assert_eq!(
            sample_image(&img, QUALITY_NEAREST, EXTEND_REPEAT, 2.5, 1.5),
            [0.0, 0.0, 1.0, 1.0]
        );
        assert_eq!(
            sample_image(&img, QUALITY_NEAREST, EXTEND_REPEAT, -0.5, -0.5),
            [0.0; 4]
        );
    }

    #[test]
    fn bilinear_is_exact_at_centres_and_averages_between() {
        let img = checker();
        for (u, v) in [(0.5, 0.5), (1.5, 0.5), (0.5, 1.5)] {
            assert_eq!(
                sample_image(&img, QUALITY_BILINEAR, EXTEND_PAD, u, v),
                sample_image(&img, QUALITY_NEAREST, EXTEND_PAD, u, v)
            );
        }
        let mid = sample_image(&img, QUALITY_BILINEAR, EXTEND_PAD, 1.0, 1.0);
        let want = [0.25, 0.25, 0.25, 0.75];
        assert!(
            mid.iter().zip(want).all(|(a, b)| (a - b).abs() < 1e-6),
            "{mid:?}"
        );
    }

    #[test]
    fn bicubic_stays_a_valid_premultiplied_colour() {
        let img = checker();
        for i in 0..40 {
            for j in 0..40 {
                let (u, v) = (i as f32 * 0.07 - 0.4, j as f32 * 0.07 - 0.4);
                for extend in [EXTEND_PAD, EXTEND_REPEAT] {
                    let c = sample_image(&img, QUALITY_BICUBIC, extend, u, v);
                    assert!((0.0..=1.0).contains(&c[3]), "{c:?}");
                    assert!(c[..3].iter().all(|&x| (0.0..=c[3]).contains(&x)), "{c:?}");
                }
            }
        }
        // A uniform image stays uniform.
        let flat = ImagePixels {
            width: 3,
            height: 3,
            data: Arc::new([51u8, 102, 153, 204].repeat(9)),
        };
        let c = sample_image(&flat, QUALITY_BICUBIC, EXTEND_PAD, 1.3, 1.7);
        let want = [0.2, 0.4, 0.6, 0.8];
        assert!(
            c.iter().zip(want).all(|(a, b)| (a - b).abs() < 1e-5),
            "{c:?}"
        );
    }
}
