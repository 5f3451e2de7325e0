//! Paint records: solid colours and gradients as flat 96-byte records, and
//! the f32 evaluator that `shaders/fine.wgsl` (`paint_at`) repeats line for
//! line.
//!
//! [`crate::gradient::GradientPaint`] holds the gradient math in f64 and
//! decides every degenerate case once, on the host; [`PaintRecord::new`]
//! folds its pixel-to-gradient transform and the gradient's own origin into
//! one f32 affine map per record, so the per-pixel work is the same few f32
//! operations on the CPU and on the GPU:
//!
//! * linear: `t = u.x`, where `u = M p` already includes the projection
//!   `((q − p1) · d) / |d|²` onto the gradient vector;
//! * radial: `u = M p` is the pixel relative to the focal point `F` in
//!   gradient space; then `b = u · (C − F) + fr (r − fr)`,
//!   `c = |u|² − fr²` and the larger admissible root of
//!   `a t² − 2 b t + c = 0` (`crate::gradient` has the derivation); `a` and
//!   the choice of the linear case (`a ≈ 0`) come from the host's f64;
//! * ring: `u` relative to the centre, first stop inside `|u| < r`, last
//!   outside.
//!
//! Stops live in a shared buffer, two `vec4<f32>` per stop: `[offset, 0, 0,
//! 0]`, then the straight (not premultiplied) colour.

use strokex_encode::{ImagePaint, ImagePixels, ImageQuality, Paint, Spread, Stop};

use crate::gradient::{premultiply, solid, spread, GradientPaint, Shape};

/// Record kinds (`PAINT_*` in `fine.wgsl`).
pub const PAINT_NOTHING: u32 = 0;
pub const PAINT_SOLID: u32 = 1;
pub const PAINT_LINEAR: u32 = 2;
pub const PAINT_RADIAL: u32 = 3;
pub const PAINT_RING: u32 = 4;
pub const PAINT_IMAGE: u32 = 5;

/// One paint, 96 bytes; the WGSL struct `Paint` has the same fields:
///
/// ```text
/// struct Paint {
///     head: vec4<u32>,   // kind, spread (0 pad, 1 repeat, 2 reflect), first stop, stop count;
///                        // image: kind, quality | extend << 4, image index, 0
///     color: vec4<f32>,  // solid: premultiplied colour, opacity applied
///     m0: vec4<f32>,     // u = (m0.x x + m0.z y + m1.x, m0.y x + m0.w y + m1.y)
///                        // (image: the point in image pixels)
///     m1: vec4<f32>,     // m1.z: paint opacity; m1.w: 1 when the radial case is linear (a ≈ 0)
///     r0: vec4<f32>,     // radial: fr, r − fr, (C − F).x, (C − F).y
///     r1: vec4<f32>,     // radial: a; ring: r; zw unused
/// }
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Default, bytemuck::Pod, bytemuck::Zeroable)]
#[repr(C)]
pub struct PaintRecord {
    pub head: [u32; 4],
    pub color: [f32; 4],
    pub m0: [f32; 4],
    pub m1: [f32; 4],
    pub r0: [f32; 4],
    pub r1: [f32; 4],
}

fn spread_code(s: Spread) -> u32 {
    match s {
        Spread::Pad => 0,
        Spread::Repeat => 1,
        Spread::Reflect => 2,
    }
}

fn spread_of(code: u32) -> Spread {
    match code {
        1 => Spread::Repeat,
        2 => Spread::Reflect,
        _ => Spread::Pad,
    }
}

impl PaintRecord {
    /// Appends a paint's stops to `stops` (two entries each) and returns its
    /// record.
    pub fn new(p: &Paint, opacity: f32, stops: &mut Vec<[f32; 4]>) -> PaintRecord {
        let mut rec = PaintRecord::default();
        match p {
            Paint::Solid(c) => {
                rec.head[0] = PAINT_SOLID;
                rec.color = solid(*c, opacity);
            }
            Paint::Gradient(g) => {
                let Some(gp) = GradientPaint::new(g, opacity) else {
                    return rec;
                };
                rec.fill_gradient(&gp, stops);
            }
            Paint::Image(ip) => rec.fill_image(ip, opacity),
            Paint::Unsupported(_) => {}
        }
        rec
    }

    /// An image paint: the inverse of its image-to-pixels transform, in
    /// f64, rounded once; nothing where that transform is singular.
    fn fill_image(&mut self, ip: &ImagePaint, opacity: f32) {
        let [a, b, c, d, e, f] = ip.transform.0.map(f64::from);
        let det = a * d - b * c;
        if !(det.is_finite() && det != 0.0) {
            return;
        }
        let inv = [
            d / det,
            -b / det,
            -c / det,
            a / det,
            (c * f - d * e) / det,
            (b * e - a * f) / det,
        ];
        if inv
            .iter()
            .any(|v| !v.is_finite() || v.abs() > f64::from(f32::MAX))
        {
            return;
        }
        let m0 = [inv[0] as f32, inv[1] as f32, inv[2] as f32, inv[3] as f32];
        // As tiny-skia 0.12 (`Pattern::push_stages`): where the map from
        // pixels to the image is a translation alone, whole or fractional,
        // the image is sampled nearest, whatever the quality asked (so a
        // pattern tile or filter layer drawn at device resolution stays
        // crisp).
        let quality = if m0 == [1.0, 0.0, 0.0, 1.0] {
            ImageQuality::Nearest
        } else {
            ip.quality
        };
        self.head = [
            PAINT_IMAGE,
            quality as u32 | (ip.extend as u32) << 4,
            ip.image,
            0,
        ];
        self.m0 = m0;
        self.m1 = [inv[4] as f32, inv[5] as f32, opacity, 0.0];
    }

    fn fill_gradient(&mut self, gp: &GradientPaint, stops: &mut Vec<[f32; 4]>) {
        let inv = gp.inv;
        // u = A (inv p) + o, composed in f64: A is 2×2 (row-major), o the
        // offset; the record stores the composed map.
        let compose = |a: [f64; 4], o: [f64; 2]| -> [f64; 6] {
            [
                a[0] * inv[0] + a[1] * inv[1],
                a[2] * inv[0] + a[3] * inv[1],
                a[0] * inv[2] + a[1] * inv[3],
                a[2] * inv[2] + a[3] * inv[3],
                a[0] * inv[4] + a[1] * inv[5] + o[0],
                a[2] * inv[4] + a[3] * inv[5] + o[1],
            ]
        };
        let map = match &gp.shape {
            Shape::Solid(c) => {
                self.head[0] = PAINT_SOLID;
                self.color = premultiply(*c, gp.opacity);
                return;
            }
            Shape::Linear { p1, d, inv_len2 } => {
                self.head[0] = PAINT_LINEAR;
                let (kx, ky) = (d[0] * inv_len2, d[1] * inv_len2);
                compose([kx, ky, 0.0, 0.0], [-(p1[0] * kx + p1[1] * ky), 0.0])
            }
            Shape::Radial {
                f,
                fr,
                cd,
                dr,
                a,
                linear,
            } => {
                self.head[0] = PAINT_RADIAL;
                self.r0 = [*fr as f32, *dr as f32, cd[0] as f32, cd[1] as f32];
                self.r1[0] = *a as f32;
                self.m1[3] = if *linear { 1.0 } else { 0.0 };
                compose([1.0, 0.0, 0.0, 1.0], [-f[0], -f[1]])
            }
            Shape::Ring { c, r } => {
                self.head[0] = PAINT_RING;
                self.r1[0] = *r as f32;
                compose([1.0, 0.0, 0.0, 1.0], [-c[0], -c[1]])
            }
        };
        self.m0 = [map[0] as f32, map[1] as f32, map[2] as f32, map[3] as f32];
        self.m1[0] = map[4] as f32;
        self.m1[1] = map[5] as f32;
        self.m1[2] = gp.opacity;
        self.head[1] = spread_code(gp.spread);
        self.head[2] = (stops.len() / 2) as u32;
        self.head[3] = gp.stops.len() as u32;
        for s in &gp.stops {
            stops.push([s.offset, 0.0, 0.0, 0.0]);
            stops.push([s.color.r, s.color.g, s.color.b, s.color.a]);
        }
    }

    pub fn kind(&self) -> u32 {
        self.head[0]
    }

    /// The gradient parameter at pixel position `(x, y)` before the spread,
    /// `None` where the gradient paints nothing (`t_at` in `fine.wgsl`).
    pub fn t_at(&self, x: f32, y: f32) -> Option<f32> {
        let (m0, m1) = (self.m0, self.m1);
        let u = [m0[0] * x + m0[2] * y + m1[0], m0[1] * x + m0[3] * y + m1[1]];
        match self.head[0] {
            PAINT_LINEAR => Some(u[0]),
            PAINT_RING => {
                let d = (u[0] * u[0] + u[1] * u[1]).sqrt();
                Some(if d < self.r1[0] { 0.0 } else { 1.0 })
            }
            PAINT_RADIAL => {
                let [fr, dr, cdx, cdy] = self.r0;
                let a = self.r1[0];
                let b = u[0] * cdx + u[1] * cdy + fr * dr;
                let c = u[0] * u[0] + u[1] * u[1] - fr * fr;
                let ok = |t: f32| fr + t * dr >= 0.0;
                if m1[3] != 0.0 {
                    if b == 0.0 {
                        return None;
                    }
                    let t = c / (2.0 * b);
                    return ok(t).then_some(t);
                }
                let disc = b * b - a * c;
                if disc < 0.0 {
                    return None;
                }
                let sq = disc.sqrt();
                let (t1, t2) = ((b + sq) / a, (b - sq) / a);
                let (hi, lo) = (t1.max(t2), t1.min(t2));
                if ok(hi) {
                    Some(hi)
                } else if ok(lo) {
                    Some(lo)
                } else {
                    None
                }
            }
            _ => Some(0.0),
        }
    }

    /// Premultiplied colour at pixel position `(x, y)` (`paint_at` in
    /// `fine.wgsl`); transparent where the paint paints nothing. `images`
    /// are the scene's images, for image paints.
    pub fn color_at(&self, stops: &[[f32; 4]], images: &[ImagePixels], x: f32, y: f32) -> [f32; 4] {
        match self.head[0] {
            PAINT_SOLID => self.color,
            PAINT_NOTHING => [0.0; 4],
            PAINT_IMAGE => {
                let Some(img) = images.get(self.head[2] as usize) else {
                    return [0.0; 4];
                };
                let (m0, m1) = (self.m0, self.m1);
                let u = m0[0] * x + m0[2] * y + m1[0];
                let v = m0[1] * x + m0[3] * y + m1[1];
                let flags = self.head[1];
                let c = crate::image::sample_image(img, flags & 0xf, flags >> 4, u, v);
                c.map(|ch| ch * m1[2])
            }
            _ => match self.t_at(x, y) {
                Some(t) if t.is_finite() => {
                    let t = spread(t, spread_of(self.head[1]));
                    premultiply(stop_color(stops, self.head[2], self.head[3], t), self.m1[2])
                }
                _ => [0.0; 4],
            },
        }
    }
}

/// Straight colour of `count` stops starting at stop `first` of `stops`
/// (two entries per stop) at `t` in `[0, 1]`: the stop search and
/// interpolation of [`crate::gradient::stop_color`], over the flat buffer.
pub fn stop_color(stops: &[[f32; 4]], first: u32, count: u32, t: f32) -> [f32; 4] {
    let off = |i: u32| stops[2 * (first + i) as usize][0];
    let col = |i: u32| stops[2 * (first + i) as usize + 1];
    if t <= off(0) {
        return col(0);
    }
    if t >= off(count - 1) {
        return col(count - 1);
    }
    // Last stop with offset <= t (not the last stop here): a linear scan,
    // as the shader does.
    let mut i = 0;
    while i + 1 < count && off(i + 1) <= t {
        i += 1;
    }
    let (a, b) = (col(i), col(i + 1));
    let span = off(i + 1) - off(i);
    let u = if span > 0.0 { (t - off(i)) / span } else { 1.0 };
    [
        a[0] + (b[0] - a[0]) * u,
        a[1] + (b[1] - a[1]) * u,
        a[2] + (b[2] - a[2]) * u,
        a[3] + (b[3] - a[3]) * u,
    ]
}

/// The stops of a record, for tests.
pub fn record_stops(rec: &PaintRecord, stops: &[[f32; 4]]) -> Vec<Stop> {
    (0..rec.head[3])
        .map(|i| {
            let o = stops[2 * (rec.head[2] + i) as usize][0];
            let c = stops[2 * (rec.head[2] + i) as usize + 1];
            Stop {
                offset: o,
                color: strokex_encode::Color {
                    r: c[0],
                    g: c[1],
                    b: c[2],
                    a: c[3],
                },
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use strokex_encode::{Color, Gradient, GradientKind, Transform};

    fn stops() -> Vec<Stop> {
        let c = |r, g, b, a| Color { r, g, b, a };
        vec![
            Stop {
                offset: 0.0,
                color: c(1.0, 0.0, 0.0, 1.0),
            },
            Stop {
                offset: 0.4,
                color: c(0.0, 1.0, 0.0, 0.5),
            },
            Stop {
                offset: 1.0,
                color: c(0.0, 0.0, 1.0, 1.0),
            },
        ]
    }

    /// The f32 record agrees with the f64 `GradientPaint` it was made from,
    /// for linear, radial (cone, focal inside, focal on the circle) and
    /// ring gradients under a rotated, scaled transform, in every spread.
    #[test]
    fn record_matches_the_f64_gradient() {
        let kinds = [
            GradientKind::Linear {
                x1: 10.0,
                y1: 20.0,
                x2: 80.0,
                y2: 60.0,
            },
            GradientKind::Radial {
                cx: 50.0,
                cy: 50.0,
                r: 30.0,
                fx: 40.0,
                fy: 45.0,
                fr: 5.0,
            },
            GradientKind::Radial {
                cx: 50.0,
                cy: 50.0,
                r: 10.0,
                fx: 80.0,
                fy: 50.0,
                fr: 4.0,
            },
            GradientKind::Radial {
                cx: 50.0,
                cy: 50.0,
                r: 20.0,
                fx: 70.0,
                fy: 50.0,
                fr: 0.0,
            },
            GradientKind::Radial {
                cx: 50.0,
                cy: 50.0,
                r: 20.0,
                fx: 50.0,
                fy: 50.0,
                fr: 20.0,
            },
        ];
        let transform = Transform([0.8, 0.3, -0.25, 1.1, 12.0, -7.0]);
        for kind in kinds {
            let kind = &kind;
            for spread in [Spread::Pad, Spread::Repeat, Spread::Reflect] {
                let g = Gradient {
                    kind: kind.clone(),
                    transform,
                    spread,
                    stops: stops(),
                };
                let paint = Paint::Gradient(g.clone());
                let mut buf = Vec::new();
                let rec = PaintRecord::new(&paint, 0.75, &mut buf);
                let Some(want) = GradientPaint::new(&g, 0.75) else {
                    assert_eq!(rec.kind(), PAINT_NOTHING);
                    continue;
                };
                assert_ne!(rec.kind(), PAINT_NOTHING);
                assert_eq!(record_stops(&rec, &buf).len(), want.stops.len());
                let mut worst = 0.0f32;
                for y in (0..120).step_by(3) {
                    for x in (0..120).step_by(3) {
                        let (px, py) = (x as f32 + 0.5, y as f32 + 0.5);
                        let a = rec.color_at(&buf, &[], px, py);
                        let b = want.color_at(px, py);
                        for k in 0..4 {
                            worst = worst.max((a[k] - b[k]).abs());
                        }
                    }
                }
                // Hard edges (cone boundary, ring, repeat seams) may move by
                // a rounding step; everywhere else the two agree closely.
                assert!(worst < 1.0, "{kind:?} {spread:?}: {worst}");
                // The parameter agrees (relative to its size) nearly
                // everywhere; the colour wherever the spread has no seam.
                let mut close = 0;
                let mut n = 0;
                for y in 0..120 {
                    for x in 0..120 {
                        let (px, py) = (x as f32 + 0.5, y as f32 + 0.5);
                        n += 1;
                        let ok = match (rec.t_at(px, py), want.t_at(px, py)) {
                            (None, None) => true,
                            (Some(a), Some(b)) => {
                                let t_ok = (a - b).abs() <= 1e-4 * (1.0 + b.abs());
                                let ca = rec.color_at(&buf, &[], px, py);
                                let cb = want.color_at(px, py);
                                let c_ok = (0..4).all(|k| (ca[k] - cb[k]).abs() < 1e-4);
                                t_ok && (c_ok || spread != Spread::Pad)
                            }
                            _ => false,
                        };
                        close += usize::from(ok);
                    }
                }
                assert!(
                    close * 1000 >= n * 998,
                    "{kind:?} {spread:?}: {close} of {n} pixels agree"
                );
            }
        }
    }

    #[test]
    fn solid_and_unsupported() {
        let mut buf = Vec::new();
        let red = Paint::Solid(Color {
            r: 1.0,
            g: 0.0,
            b: 0.0,
            a: 0.5,
        });
        let rec = PaintRecord::new(&red, 0.5, &mut buf);
        assert_eq!(rec.kind(), PAINT_SOLID);
        assert_eq!(rec.color_at(&buf, &[], 3.0, 4.0), [0.25, 0.0, 0.0, 0.25]);
        let none = PaintRecord::new(&Paint::Unsupported("pattern"), 1.0, &mut buf);
        assert_eq!(none.kind(), PAINT_NOTHING);
        assert_eq!(none.color_at(&buf, &[], 3.0, 4.0), [0.0; 4]);
        assert!(buf.is_empty());
    }

    #[test]
    fn translated_images_sample_nearest_as_tiny_skia() {
        let paint = |transform: Transform| {
            let ip = ImagePaint {
                image: 0,
                transform,
                quality: ImageQuality::Bicubic,
                extend: strokex_encode::Extend::Repeat,
            };
            let mut buf = Vec::new();
            PaintRecord::new(&Paint::Image(ip), 1.0, &mut buf).head[1] & 0xf
        };
        let q = |v: ImageQuality| v as u32;
        assert_eq!(
            paint(Transform([1.0, 0.0, 0.0, 1.0, 3.25, -7.5])),
            q(ImageQuality::Nearest)
        );
        assert_eq!(paint(Transform::IDENTITY), q(ImageQuality::Nearest));
        assert_eq!(
            paint(Transform([1.5, 0.0, 0.0, 1.5, 0.0, 0.0])),
            q(ImageQuality::Bicubic)
        );
        assert_eq!(
            paint(Transform([0.0, 1.0, -1.0, 0.0, 0.0, 0.0])),
            q(ImageQuality::Bicubic)
        );
    }
}
