//! feDiffuseLighting and feSpecularLighting (Filter Effects 1, §15.8,
//! §15.20) with feDistantLight, fePointLight and feSpotLight (§15.9).
//!
//! The input's alpha is a height map Z = surfaceScale · A. The surface
//! normal is N = (-surfaceScale · FACTORx · (Kx ∗ A), -surfaceScale ·
//! FACTORy · (Ky ∗ A), 1), normalised, with the Sobel kernels of the
//! specification. At the image's edges the specification's kernels drop
//! the missing row or column and take a one-sided difference; all nine
//! cases are one rule here: with neighbours clamped to the image,
//! `Kx ∗ A = Σ_rows w(dy) (A(x⁺, y + dy) - A(x⁻, y + dy))` over the rows
//! that exist (weights 1, 2, 1), and `FACTORx = 2 / (Σ w · (x⁺ - x⁻))`,
//! which gives the specification's 1/4, 1/3, 1/2 and 2/3 (and the same
//! with x and y swapped).
//!
//! The unit vector L towards the light: fixed for a distant light
//! (azimuth, elevation); for point and spot lights, from the surface point
//! (x, y, Z) to the light position. A spot light's colour is scaled by
//! `(-L · S)^specularExponent` inside its cone and is black outside
//! (S: unit vector from the light to pointsAt), rounded to whole levels.
//!
//! - diffuse: `kd · (N · L) · colour`, alpha 1;
//! - specular: `ks · (N · H)^specularExponent · colour` with H the unit
//!   half vector L + (0, 0, 1); alpha = max(R, G, B), so the result stays
//!   a valid premultiplied colour.
//!
//! Geometry follows resvg: light positions go through the layer transform
//! (x, y) and z scales by √((sx² + sy²) / 2); the surface is sampled at
//! pixel corners; `kernelUnitLength` is not in usvg's tree (one pixel).
//! The lighting colour is converted to linearRGB when the primitive works
//! there (§17.8 applies `color-interpolation-filters` to `lighting-color`;
//! Chromium does the same, resvg 0.50 uses the sRGB value unconverted; every
//! suite file with a lighting colour works in sRGB, where the two agree).
//! Images smaller than 3 x 3 give a transparent result, as in resvg.

use rayon::prelude::*;
use usvg::filter::{ColorInterpolation, LightSource};
use usvg::Transform;

use super::util::clamp_nan;
use crate::color::channel_to_linear;

/// The light, in layer pixels.
#[derive(Clone, Copy, Debug)]
pub enum Light {
    Distant([f32; 3]),
    Point([f32; 3]),
    Spot {
        pos: [f32; 3],
        /// Unit vector from the light towards pointsAt (or the raw vector
        /// when that has no length).
        dir: [f32; 3],
        exponent: f32,
        cos_cone: Option<f32>,
    },
}

fn sub(a: [f32; 3], b: [f32; 3]) -> [f32; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn dot(a: [f32; 3], b: [f32; 3]) -> f32 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn normalized(v: [f32; 3]) -> [f32; 3] {
    let l = dot(v, v).sqrt();
    if l > 0.0 && l.is_finite() {
        [v[0] / l, v[1] / l, v[2] / l]
    } else {
        v
    }
}

impl Light {
    /// `source` with its positions mapped by `ts` (user space to region
    /// pixels).
    pub fn new(source: LightSource, ts: Transform) -> Light {
        let z_scale = ((ts.sx * ts.sx + ts.sy * ts.sy) / 2.0).sqrt();
        let map = |x: f32, y: f32, z: f32| {
            [
                ts.sx * x + ts.kx * y + ts.tx,
                ts.ky * x + ts.sy * y + ts.ty,
                z * z_scale,
            ]
        };
        match source {
            LightSource::DistantLight(d) => {
                let (az, el) = (d.azimuth.to_radians(), d.elevation.to_radians());
                Light::Distant([az.cos() * el.cos(), az.sin() * el.cos(), el.sin()])
            }
            LightSource::PointLight(p) => Light::Point(map(p.x, p.y, p.z)),
            LightSource::SpotLight(s) => {
                let pos = map(s.x, s.y, s.z);
                let at = map(s.points_at_x, s.points_at_y, s.points_at_z);
                Light::Spot {
                    pos,
                    dir: normalized(sub(at, pos)),
                    exponent: s.specular_exponent.get(),
                    cos_cone: s.limiting_cone_angle.map(|a| a.to_radians().cos()),
                }
            }
        }
    }

    /// Unit vector from surface point `p` towards the light.
    fn towards(&self, p: [f32; 3]) -> [f32; 3] {
        match *self {
            Light::Distant(l) => l,
            Light::Point(pos) | Light::Spot { pos, .. } => normalized(sub(pos, p)),
        }
    }

    /// The light's colour (0..255 floats) reaching a point along `l`.
    fn color(&self, base: [f32; 3], l: [f32; 3]) -> [f32; 3] {
        match *self {
            Light::Distant(_) | Light::Point(_) => base,
            Light::Spot {
                dir,
                exponent,
                cos_cone,
                ..
            } => {
                let minus_l_dot_s = -dot(l, dir);
                if !(minus_l_dot_s > 0.0) {
                    return [0.0; 3];
                }
                if let Some(c) = cos_cone {
                    if minus_l_dot_s < c {
                        return [0.0; 3];
                    }
                }
                let f = if exponent == 1.0 {
                    minus_l_dot_s
                } else {
                    minus_l_dot_s.powf(exponent)
                };
                // Rounded to whole levels before the surface term, as resvg
                // does (specular highlights are low-alpha, where a level
                // shows after un-premultiplying).
                base.map(|c| ((clamp_nan(c * f, 0.0, 255.0) + 0.5) as u8) as f32)
            }
        }
    }
}

/// The lighting model.
#[derive(Clone, Copy, Debug)]
pub enum Model {
    Diffuse { kd: f32 },
    Specular { ks: f32, exponent: f32 },
}

/// The surface and its light colour.
#[derive(Clone, Copy, Debug)]
pub struct Surface {
    pub scale: f32,
    pub color: usvg::Color,
    pub space: ColorInterpolation,
}

/// The surface normal's (x, y) at pixel (x, y) before the surface scale:
/// `-FACTOR · (K ∗ A)` with A in [0, 1], edge kernels included.
pub fn normal_xy(alpha: &[u8], w: usize, h: usize, x: usize, y: usize) -> [f32; 2] {
    let a = |xx: usize, yy: usize| alpha[yy * w + xx] as f32 / 255.0;
    if x > 0 && y > 0 && x + 1 < w && y + 1 < h {
        // Interior: the full Sobel kernels, FACTOR 1/4.
        let (tl, t, tr) = (a(x - 1, y - 1), a(x, y - 1), a(x + 1, y - 1));
        let (l, r) = (a(x - 1, y), a(x + 1, y));
        let (bl, b, br) = (a(x - 1, y + 1), a(x, y + 1), a(x + 1, y + 1));
        let kx = (tr - tl) + 2.0 * (r - l) + (br - bl);
        let ky = (bl - tl) + 2.0 * (b - t) + (br - tr);
        return [-0.25 * kx, -0.25 * ky];
    }
    let (xl, xr) = (x.saturating_sub(1), (x + 1).min(w - 1));
    let (yt, yb) = (y.saturating_sub(1), (y + 1).min(h - 1));
    // Kx: rows y-1, y, y+1 (those that exist) weighted 1, 2, 1.
    let mut kx = 0.0;
    let mut wx = 0.0;
    for (yy, wgt) in [(y.wrapping_sub(1), 1.0), (y, 2.0), (y + 1, 1.0)] {
        if yy < h {
            kx += wgt * (a(xr, yy) - a(xl, yy));
            wx += wgt;
        }
    }
    let mut ky = 0.0;
    let mut wy = 0.0;
    for (xx, wgt) in [(x.wrapping_sub(1), 1.0), (x, 2.0), (x + 1, 1.0)] {
        if xx < w {
            ky += wgt * (a(xx, yb) - a(xx, yt));
            wy += wgt;
        }
    }
    let fx = 2.0 / (wx * (xr - xl) as f32);
    let fy = 2.0 / (wy * (yb - yt) as f32);
    [-fx * kx, -fy * ky]
}

/// Lights the alpha of `src` (`w` x `h`) into `out`.
pub fn apply(s: &Surface, model: Model, light: &Light, w: u32, h: u32, src: &[u8], out: &mut [u8]) {
    let (w, h) = (w as usize, h as usize);
    if w < 3 || h < 3 {
        out.fill(0);
        return;
    }
    let alpha: Vec<u8> = src.chunks_exact(4).map(|p| p[3]).collect();
    let mut base = [s.color.red, s.color.green, s.color.blue];
    if s.space == ColorInterpolation::LinearRGB {
        base = base.map(channel_to_linear);
    }
    let base = base.map(|c| c as f32);
    out.par_chunks_exact_mut(w * 4)
        .enumerate()
        .for_each(|(y, row)| {
            for x in 0..w {
                let n = normal_xy(&alpha, w, h, x, y);
                let n = normalized([n[0] * s.scale, n[1] * s.scale, 1.0]);
                let z = s.scale * alpha[y * w + x] as f32 / 255.0;
                let l = light.towards([x as f32, y as f32, z]);
                let c = light.color(base, l);
                let factor = match model {
                    Model::Diffuse { kd } => kd * dot(n, l),
                    Model::Specular { ks, exponent } => {
                        let hv = [l[0], l[1], l[2] + 1.0];
                        let len = dot(hv, hv).sqrt();
                        if len > 0.0 {
                            let nh = dot(n, hv) / len;
                            ks * if exponent == 1.0 {
                                nh
                            } else {
                                nh.powf(exponent)
                            }
                        } else {
                            0.0
                        }
                    }
                };
                let v = c.map(|c| (clamp_nan(c * factor, 0.0, 255.0) + 0.5) as u8);
                let a = match model {
                    Model::Diffuse { .. } => 255,
                    Model::Specular { .. } => v[0].max(v[1]).max(v[2]),
                };
                row[x * 4..x * 4 + 4].copy_from_slice(&[v[0], v[1], v[2], a]);
            }
        });
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The specification's kernels, written out, for comparison with the
    /// single rule of `normal_xy`. Each is (FACTOR, 3 x 3 kernel over
    /// offsets -1..=1), indexed [row][col].
    fn spec_kx(left: bool, right: bool, top: bool, bottom: bool) -> (f32, [[f32; 3]; 3]) {
        match (left, right, top, bottom) {
            (true, _, true, _) => (2.0 / 3.0, [[0., 0., 0.], [0., -2., 2.], [0., -1., 1.]]),
            (_, true, true, _) => (2.0 / 3.0, [[0., 0., 0.], [-2., 2., 0.], [-1., 1., 0.]]),
            (_, _, true, _) => (1.0 / 3.0, [[0., 0., 0.], [-2., 0., 2.], [-1., 0., 1.]]),
            (true, _, _, true) => (2.0 / 3.0, [[0., -1., 1.], [0., -2., 2.], [0., 0., 0.]]),
            (_, true, _, true) => (2.0 / 3.0, [[-1., 1., 0.], [-2., 2., 0.], [0., 0., 0.]]),
            (_, _, _, true) => (1.0 / 3.0, [[-1., 0., 1.], [-2., 0., 2.], [0., 0., 0.]]),
            (true, _, _, _) => (1.0 / 2.0, [[0., -1., 1.], [0., -2., 2.], [0., -1., 1.]]),
            (_, true, _, _) => (1.0 / 2.0, [[-1., 1., 0.], [-2., 2., 0.], [-1., 1., 0.]]),
            _ => (1.0 / 4.0, [[-1., 0., 1.], [-2., 0., 2.], [-1., 0., 1.]]),
        }
    }

    fn spec_ky(left: bool, right: bool, top: bool, bottom: bool) -> (f32, [[f32; 3]; 3]) {
        match (left, right, top, bottom) {
            (true, _, true, _) => (2.0 / 3.0, [[0., 0., 0.], [0., -2., -1.], [0., 2., 1.]]),
            (_, true, true, _) => (2.0 / 3.0, [[0., 0., 0.], [-1., -2., 0.], [1., 2., 0.]]),
            (_, _, true, _) => (1.0 / 2.0, [[0., 0., 0.], [-1., -2., -1.], [1., 2., 1.]]),
            (true, _, _, true) => (2.0 / 3.0, [[0., -2., -1.], [0., 2., 1.], [0., 0., 0.]]),
            (_, true, _, true) => (2.0 / 3.0, [[-1., -2., 0.], [1., 2., 0.], [0., 0., 0.]]),
            (_, _, _, true) => (1.0 / 2.0, [[-1., -2., -1.], [1., 2., 1.], [0., 0., 0.]]),
            (true, _, _, _) => (1.0 / 3.0, [[0., -2., -1.], [0., 0., 0.], [0., 2., 1.]]),
            (_, true, _, _) => (1.0 / 3.0, [[-1., -2., 0.], [0., 0., 0.], [1., 2., 0.]]),
            _ => (1.0 / 4.0, [[-1., -2., -1.], [0., 0., 0.], [1., 2., 1.]]),
        }
    }

    #[test]
    fn one_rule_gives_the_specification_kernels() {
        let (w, h) = (5usize, 4usize);
        let mut x = 99u32;
        let alpha: Vec<u8> = (0..w * h)
            .map(|_| {
                x = x.wrapping_mul(1664525).wrapping_add(1013904223);
                (x >> 24) as u8
            })
            .collect();
        let a = |xx: i64, yy: i64| {
            if xx < 0 || yy < 0 || xx >= w as i64 || yy >= h as i64 {
                0.0
            } else {
                alpha[yy as usize * w + xx as usize] as f32 / 255.0
            }
        };
        for y in 0..h {
            for x in 0..w {
                let e = (x == 0, x == w - 1, y == 0, y == h - 1);
                let conv = |(f, k): (f32, [[f32; 3]; 3])| {
                    let mut s = 0.0;
                    for (r, row) in k.iter().enumerate() {
                        for (c, v) in row.iter().enumerate() {
                            s += v * a(x as i64 + c as i64 - 1, y as i64 + r as i64 - 1);
                        }
                    }
                    -f * s
                };
                let want = [
                    conv(spec_kx(e.0, e.1, e.2, e.3)),
                    conv(spec_ky(e.0, e.1, e.2, e.3)),
                ];
                let got = normal_xy(&alpha, w, h, x, y);
                assert!(
                    (got[0] - want[0]).abs() < 1e-6,
                    "{x},{y} x: {got:?} {want:?}"
                );
                assert!(
                    (got[1] - want[1]).abs() < 1e-6,
                    "{x},{y} y: {got:?} {want:?}"
                );
            }
        }
    }

    fn surface(color: usvg::Color) -> Surface {
        Surface {
            scale: 1.0,
            color,
            space: ColorInterpolation::SRGB,
        }
    }

    #[test]
    fn flat_surface_diffuse_is_kd_sin_elevation() {
        // A flat opaque surface: N = (0, 0, 1); a distant light at 30°
        // elevation: N · L = sin 30° = 0.5; kd = 1: 255 * 0.5 -> 128.
        let src = vec![255u8; 4 * 4 * 4];
        let mut out = vec![0u8; src.len()];
        let light = Light::Distant([
            30f32.to_radians().cos() * 0.0f32.to_radians().cos(),
            0.0,
            30f32.to_radians().sin(),
        ]);
        let s = surface(usvg::Color::new_rgb(255, 255, 255));
        apply(&s, Model::Diffuse { kd: 1.0 }, &light, 4, 4, &src, &mut out);
        for p in out.chunks(4) {
            assert_eq!(p, [128, 128, 128, 255]);
        }
    }

    #[test]
    fn flat_surface_specular_by_hand() {
        // Light straight above (elevation 90°): L = (0, 0, 1), H = L, N · H
        // = 1: ks * 1 * colour; exponent irrelevant. Red light, ks 0.5.
        let src = vec![0u8; 3 * 3 * 4];
        let mut out = vec![0u8; src.len()];
        let light = Light::Distant([0.0, 0.0, 1.0]);
        let s = surface(usvg::Color::new_rgb(255, 0, 0));
        let m = Model::Specular {
            ks: 0.5,
            exponent: 10.0,
        };
        apply(&s, m, &light, 3, 3, &src, &mut out);
        for p in out.chunks(4) {
            assert_eq!(p, [128, 0, 0, 128]);
        }
    }

    #[test]
    fn point_light_falls_off_with_angle() {
        // Flat surface at z = 0 (transparent input), light at (1, 1, 1):
        // at pixel (1, 1) L = (0, 0, 1): full; at (2, 1) L = (-1, 0, 1)/√2.
        let src = vec![0u8; 4 * 3 * 4];
        let mut out = vec![0u8; src.len()];
        let light = Light::Point([1.0, 1.0, 1.0]);
        let s = surface(usvg::Color::new_rgb(200, 200, 200));
        apply(&s, Model::Diffuse { kd: 1.0 }, &light, 4, 3, &src, &mut out);
        let px = |x: usize, y: usize| out[(y * 4 + x) * 4];
        assert_eq!(px(1, 1), 200);
        assert_eq!(px(2, 1), (200.0 / 2f32.sqrt() + 0.5) as u8);
    }

    #[test]
    fn spot_light_cone_cuts_off() {
        // Spot at (0, 0, 10) pointing straight down, cone 10°: the pixel
        // under it is lit, one 5 px away (27° off axis) is black.
        let pos = [0.0, 0.0, 10.0];
        let light = Light::Spot {
            pos,
            dir: [0.0, 0.0, -1.0],
            exponent: 1.0,
            cos_cone: Some(10f32.to_radians().cos()),
        };
        let base = [255.0, 255.0, 255.0];
        let under = light.color(base, light.towards([0.0, 0.0, 0.0]));
        assert_eq!(under, base);
        let off = light.color(base, light.towards([5.0, 0.0, 0.0]));
        assert_eq!(off, [0.0; 3]);
        // Inside the cone: colour scaled by cos(angle)^exponent.
        let wide = Light::Spot {
            pos,
            dir: [0.0, 0.0, -1.0],
            exponent: 2.0,
            cos_cone: None,
        };
        let c = wide.color(base, wide.towards([5.0, 0.0, 0.0]));
        // cos² = 100 / 125 = 0.8: 204 exactly.
        assert_eq!(c, [204.0; 3]);
    }
}
