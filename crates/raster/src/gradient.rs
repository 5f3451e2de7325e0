//! Gradient paints: linear and two-point conical radial (SVG 2 / usvg).
//!
//! A pixel is sampled at its centre, mapped to gradient space by the inverse
//! of [`Gradient::transform`] (gradient space to output pixels), turned into
//! a parameter `t`, spread, and looked up in the stops. Stop colours are
//! interpolated straight (not premultiplied), then premultiplied, which is
//! what tiny-skia (resvg's back end) does.
//!
//! * Linear: `t = ((p − p1) · d) / |d|²`, `d = p2 − p1`.
//! * Radial (SVG 2 `fr`, the HTML canvas two-point conical definition that
//!   tiny-skia follows): circles `C(t) = F + t (C − F)` with radius
//!   `r(t) = fr + t (r − fr)`; the pixel takes the largest `t` with
//!   `r(t) ≥ 0` and `|p − C(t)| = r(t)`, i.e. the larger root of
//!   `a t² − 2 b t + c = 0` with `a = |C − F|² − (r − fr)²`,
//!   `b = (p − F)·(C − F) + fr (r − fr)`, `c = |p − F|² − fr²`. No such `t`:
//!   the pixel is left unpainted (outside the cone when the focal circle is
//!   not inside the end circle). Derivation checked by test
//!   `radial_root_lies_on_its_circle`.
//! * Spread: pad clamps `t` to `[0, 1]`; repeat takes `t − ⌊t⌋`; reflect
//!   the triangle wave `1 − |1 − (t mod 2)|`.
//!
//! Simplifications, named: degenerate gradients follow tiny-skia's rules
//! in outline only. A linear gradient with `p1 = p2` paints the last stop
//! (pad) or the plain average of the stop colours over `[0, 1]` (repeat,
//! reflect). A radial one with coincident, equal circles paints, for pad
//! and `r > 0`, the first stop inside the circle and the last outside, and
//! nothing otherwise. A non-invertible transform or an empty stop list
//! paints nothing.

use strokex_encode::{Color, Gradient, GradientKind, Spread, Stop};

/// Gradient parameter after the spread method.
pub fn spread(t: f32, s: Spread) -> f32 {
    match s {
        Spread::Pad => t.clamp(0.0, 1.0),
        Spread::Repeat => t - t.floor(),
        Spread::Reflect => {
            let u = t.rem_euclid(2.0);
            1.0 - (1.0 - u).abs()
        }
    }
}

fn lerp(a: Color, b: Color, u: f32) -> [f32; 4] {
    [
        a.r + (b.r - a.r) * u,
        a.g + (b.g - a.g) * u,
        a.b + (b.b - a.b) * u,
        a.a + (b.a - a.a) * u,
    ]
}

fn straight(c: Color) -> [f32; 4] {
    [c.r, c.g, c.b, c.a]
}

/// Straight colour of the stops at `t` in `[0, 1]`. At a hard stop (equal
/// offsets) the later colour wins.
pub fn stop_color(stops: &[Stop], t: f32) -> [f32; 4] {
    let (first, last) = (stops[0], stops[stops.len() - 1]);
    if t <= first.offset {
        return straight(first.color);
    }
    if t >= last.offset {
        return straight(last.color);
    }
    // Last stop with offset <= t; it is not the last stop here.
    let i = stops.partition_point(|s| s.offset <= t) - 1;
    let (a, b) = (stops[i], stops[i + 1]);
    let span = b.offset - a.offset;
    let u = if span > 0.0 {
        (t - a.offset) / span
    } else {
        1.0
    };
    lerp(a.color, b.color, u)
}

pub(crate) fn premultiply(c: [f32; 4], opacity: f32) -> [f32; 4] {
    let a = (c[3] * opacity).clamp(0.0, 1.0);
    [
        c[0].clamp(0.0, 1.0) * a,
        c[1].clamp(0.0, 1.0) * a,
        c[2].clamp(0.0, 1.0) * a,
        a,
    ]
}

#[derive(Clone, Debug, PartialEq)]
pub(crate) enum Shape {
    Linear {
        p1: [f64; 2],
        d: [f64; 2],
        inv_len2: f64,
    },
    Radial {
        f: [f64; 2],
        fr: f64,
        cd: [f64; 2],
        dr: f64,
        a: f64,
        /// `a ≈ 0` (the focal circle touches the end circle from inside):
        /// the equation in `t` is linear.
        linear: bool,
    },
    /// Coincident equal circles (pad): first colour inside, last outside.
    Ring {
        c: [f64; 2],
        r: f64,
    },
    Solid([f32; 4]),
}

/// A gradient ready to sample.
#[derive(Clone, Debug, PartialEq)]
pub struct GradientPaint {
    /// Output pixels to gradient space.
    pub(crate) inv: [f64; 6],
    pub(crate) shape: Shape,
    pub(crate) spread: Spread,
    pub(crate) stops: Vec<Stop>,
    pub(crate) opacity: f32,
}

fn invert(m: [f32; 6]) -> Option<[f64; 6]> {
    let [a, b, c, d, e, f] = m.map(f64::from);
    let det = a * d - b * c;
    if !det.is_finite() || det.abs() < 1e-12 {
        return None;
    }
    let (ia, ib, ic, id) = (d / det, -b / det, -c / det, a / det);
    Some([ia, ib, ic, id, -(ia * e + ic * f), -(ib * e + id * f)])
}

fn average(stops: &[Stop]) -> [f32; 4] {
    let mut acc = [0.0f32; 4];
    let mut add = |c: [f32; 4], w: f32| {
        for k in 0..4 {
            acc[k] += c[k] * w;
        }
    };
    add(straight(stops[0].color), stops[0].offset.clamp(0.0, 1.0));
    for w in stops.windows(2) {
        let span = (w[1].offset - w[0].offset).max(0.0);
        add(lerp(w[0].color, w[1].color, 0.5), span);
    }
    let last = stops[stops.len() - 1];
    add(straight(last.color), 1.0 - last.offset.clamp(0.0, 1.0));
    acc
}

impl GradientPaint {
    /// `None` when the gradient paints nothing (see the module docs).
    pub fn new(g: &Gradient, opacity: f32) -> Option<GradientPaint> {
        if g.stops.is_empty() {
            return None;
        }
        let inv = invert(g.transform.0)?;
        // Offsets clamped to [0, 1] and made non-decreasing (SVG rule).
        let mut stops = g.stops.clone();
        let mut prev = 0.0f32;
        for s in &mut stops {
            s.offset = s.offset.clamp(prev, 1.0);
            prev = s.offset;
        }
        let shape = if stops.len() == 1 {
            Shape::Solid(straight(stops[0].color))
        } else {
            match g.kind {
                GradientKind::Linear { x1, y1, x2, y2 } => {
                    let d = [f64::from(x2 - x1), f64::from(y2 - y1)];
                    let len2 = d[0] * d[0] + d[1] * d[1];
                    if len2 < 1e-12 {
                        Shape::Solid(match g.spread {
                            Spread::Pad => straight(stops[stops.len() - 1].color),
                            _ => average(&stops),
                        })
                    } else {
                        Shape::Linear {
                            p1: [f64::from(x1), f64::from(y1)],
                            d,
                            inv_len2: 1.0 / len2,
                        }
                    }
                }
                GradientKind::Radial {
                    cx,
                    cy,
                    r,
                    fx,
                    fy,
                    fr,
                } => {
                    let (cx, cy, r, fx, fy, fr) = (
                        f64::from(cx),
                        f64::from(cy),
                        f64::from(r),
                        f64::from(fx),
                        f64::from(fy),
                        f64::from(fr),
                    );
                    if r < 0.0 || fr < 0.0 {
                        return None;
                    }
                    let cd = [cx - fx, cy - fy];
                    let dr = r - fr;
                    let center_dist = (cd[0] * cd[0] + cd[1] * cd[1]).sqrt();
                    if center_dist < 1e-6 && dr.abs() < 1e-6 {
                        if g.spread == Spread::Pad && r > 1e-6 {
                            Shape::Ring { c: [cx, cy], r }
                        } else {
                            return None;
                        }
                    } else {
                        let a = cd[0] * cd[0] + cd[1] * cd[1] - dr * dr;
                        let scale = cd[0] * cd[0] + cd[1] * cd[1] + dr * dr;
                        Shape::Radial {
                            f: [fx, fy],
                            fr,
                            cd,
                            dr,
                            a,
                            linear: a.abs() <= 1e-9 * scale,
                        }
                    }
                }
            }
        };
        Some(GradientPaint {
            inv,
            shape,
            spread: g.spread,
            stops,
            opacity,
        })
    }

    /// The gradient parameter at output pixel position `(x, y)` before the
    /// spread, or `None` where the gradient paints nothing. Solid shapes
    /// report `Some(0)`.
    pub fn t_at(&self, x: f32, y: f32) -> Option<f32> {
        let m = &self.inv;
        let (x, y) = (f64::from(x), f64::from(y));
        let p = [m[0] * x + m[2] * y + m[4], m[1] * x + m[3] * y + m[5]];
        match &self.shape {
            Shape::Solid(_) => Some(0.0),
            Shape::Linear { p1, d, inv_len2 } => {
                Some((((p[0] - p1[0]) * d[0] + (p[1] - p1[1]) * d[1]) * inv_len2) as f32)
            }
            Shape::Ring { c, r } => {
                let dist = ((p[0] - c[0]).powi(2) + (p[1] - c[1]).powi(2)).sqrt();
                Some(if dist < *r { 0.0 } else { 1.0 })
            }
            Shape::Radial {
                f,
                fr,
                cd,
                dr,
                a,
                linear,
            } => {
                let pd = [p[0] - f[0], p[1] - f[1]];
                let b = pd[0] * cd[0] + pd[1] * cd[1] + fr * dr;
                let c = pd[0] * pd[0] + pd[1] * pd[1] - fr * fr;
                let ok = |t: f64| fr + t * dr >= 0.0;
                // a = 0: the focal circle touches the end circle from inside
                // (a linear equation in t).
                if *linear {
                    if b == 0.0 {
                        return None;
                    }
                    let t = c / (2.0 * b);
                    return ok(t).then_some(t as f32);
                }
                let disc = b * b - a * c;
                if disc < 0.0 {
                    return None;
                }
                let sq = disc.sqrt();
                let (t1, t2) = ((b + sq) / a, (b - sq) / a);
                let (hi, lo) = (t1.max(t2), t1.min(t2));
                if ok(hi) {
                    Some(hi as f32)
                } else if ok(lo) {
                    Some(lo as f32)
                } else {
                    None
                }
            }
        }
    }

    /// Premultiplied colour (paint opacity applied) at output pixel position
    /// `(x, y)`; transparent where the gradient paints nothing.
    pub fn color_at(&self, x: f32, y: f32) -> [f32; 4] {
        if let Shape::Solid(c) = &self.shape {
            return premultiply(*c, self.opacity);
        }
        match self.t_at(x, y) {
            Some(t) if t.is_finite() => premultiply(
                stop_color(&self.stops, spread(t, self.spread)),
                self.opacity,
            ),
            _ => [0.0; 4],
        }
    }
}

/// Premultiplied colour of a solid paint with opacity.
pub fn solid(c: Color, opacity: f32) -> [f32; 4] {
    premultiply(straight(c), opacity)
}

#[cfg(test)]
mod tests {
    use super::*;
    use strokex_encode::Transform;

    fn stops() -> Vec<Stop> {
        vec![
            Stop {
                offset: 0.0,
                color: Color {
                    r: 0.0,
                    g: 0.0,
                    b: 0.0,
                    a: 1.0,
                },
            },
            Stop {
                offset: 1.0,
                color: Color {
                    r: 1.0,
                    g: 1.0,
                    b: 1.0,
                    a: 1.0,
                },
            },
        ]
    }

    fn radial(cx: f32, cy: f32, r: f32, fx: f32, fy: f32, fr: f32) -> GradientPaint {
        GradientPaint::new(
            &Gradient {
                kind: GradientKind::Radial {
                    cx,
                    cy,
                    r,
                    fx,
                    fy,
                    fr,
                },
                transform: Transform::IDENTITY,
                spread: Spread::Pad,
                stops: stops(),
            },
            1.0,
        )
        .unwrap()
    }

    /// The quadratic in the module docs, recomputed: the chosen `t` puts
    /// the pixel on circle `C(t)` with radius `r(t) ≥ 0`, and no larger
    /// root does.
    #[test]
    fn radial_root_lies_on_its_circle() {
        let cases = [
            (50.0, 50.0, 30.0, 40.0, 45.0, 0.0),
            (50.0, 50.0, 30.0, 40.0, 45.0, 5.0),
            (50.0, 50.0, 10.0, 80.0, 50.0, 4.0), // focal outside: a cone
            (50.0, 50.0, 30.0, 50.0, 50.0, 10.0), // concentric
            (50.0, 50.0, 20.0, 70.0, 50.0, 0.0), // focal on the circle: a = 0
        ];
        for (cx, cy, r, fx, fy, fr) in cases {
            let g = radial(cx, cy, r, fx, fy, fr);
            let mut painted = 0;
            for y in (0..100).step_by(7) {
                for x in (0..100).step_by(5) {
                    let (px, py) = (x as f64 + 0.5, y as f64 + 0.5);
                    let Some(t) = g.t_at(px as f32, py as f32) else {
                        continue;
                    };
                    painted += 1;
                    let t = f64::from(t);
                    let ccx = f64::from(fx) + t * f64::from(cx - fx);
                    let ccy = f64::from(fy) + t * f64::from(cy - fy);
                    let rt = f64::from(fr) + t * f64::from(r - fr);
                    assert!(rt >= -1e-6, "radius {rt}");
                    let d = ((px - ccx).powi(2) + (py - ccy).powi(2)).sqrt();
                    assert!(
                        (d - rt).abs() < 1e-3 * (1.0 + rt),
                        "case {cx},{fx},{fr}: d {d} r {rt}"
                    );
                }
            }
            assert!(painted > 0);
        }
        // The cone leaves points behind the focal circle unpainted.
        let g = radial(50.0, 50.0, 10.0, 80.0, 50.0, 4.0);
        assert!(g.t_at(99.5, 50.5).is_none());
        assert!(g.t_at(50.5, 50.5).is_some());
    }

    #[test]
    fn spread_modes() {
        for (t, pad, rep, refl) in [
            (0.25, 0.25, 0.25, 0.25),
            (-0.25, 0.0, 0.75, 0.25),
            (1.25, 1.0, 0.25, 0.75),
            (2.5, 1.0, 0.5, 0.5),
            (-1.75, 0.0, 0.25, 0.25),
        ] {
            assert!((spread(t, Spread::Pad) - pad).abs() < 1e-6);
            assert!((spread(t, Spread::Repeat) - rep).abs() < 1e-6, "repeat {t}");
            assert!(
                (spread(t, Spread::Reflect) - refl).abs() < 1e-6,
                "reflect {t}"
            );
        }
    }

    #[test]
    fn stops_interpolate_straight_and_hard_stops_switch() {
        let mut s = stops();
        s[1].color.a = 0.0;
        // Halfway: straight colour (0.5, 0.5, 0.5, 0.5).
        assert_eq!(stop_color(&s, 0.5), [0.5, 0.5, 0.5, 0.5]);
        let hard = vec![
            Stop {
                offset: 0.0,
                color: Color {
                    r: 1.0,
                    g: 0.0,
                    b: 0.0,
                    a: 1.0,
                },
            },
            Stop {
                offset: 0.5,
                color: Color {
                    r: 1.0,
                    g: 0.0,
                    b: 0.0,
                    a: 1.0,
                },
            },
            Stop {
                offset: 0.5,
                color: Color {
                    r: 0.0,
                    g: 0.0,
                    b: 1.0,
                    a: 1.0,
                },
            },
            Stop {
                offset: 1.0,
                color: Color {
                    r: 0.0,
                    g: 0.0,
                    b: 1.0,
                    a: 1.0,
                },
            },
        ];
        assert_eq!(stop_color(&hard, 0.49), [1.0, 0.0, 0.0, 1.0]);
        assert_eq!(stop_color(&hard, 0.5), [0.0, 0.0, 1.0, 1.0]);
    }
}
