//! The one 2-vector of `f32` of the stroker: the value type of the
//! Euler-spiral core, the joins, caps and arcs. It maps one to one onto WGSL
//! `vec2<f32>` (twin: `shaders/shared/euler/vec2.wgsl`), and every method is
//! written operation by operation as the shader computes it, so the CPU
//! twin and the kernel round alike.
//!
//! `#[repr(C)]` and `Pod`: a slice of the encoding's `[f32; 2]` points is a
//! slice of `Vec2` (`bytemuck::cast_slice`), without a copy.

use core::ops::{Add, Mul, Neg, Sub};

/// [`Vec2::length`] takes the plain square root for squared lengths
/// strictly between these (far from f32's overflow and underflow).
pub const LENGTH_SQ_MAX: f32 = 1e36;
pub const LENGTH_SQ_MIN: f32 = 1e-36;

/// A point or vector in local (path) coordinates.
#[derive(Clone, Copy, Debug, Default, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
#[repr(C)]
pub struct Vec2 {
    pub x: f32,
    pub y: f32,
}

impl Vec2 {
    pub const ZERO: Vec2 = Vec2 { x: 0.0, y: 0.0 };

    pub const fn new(x: f32, y: f32) -> Vec2 {
        Vec2 { x, y }
    }

    pub fn from_array(a: [f32; 2]) -> Vec2 {
        Vec2 { x: a[0], y: a[1] }
    }

    pub fn to_array(self) -> [f32; 2] {
        [self.x, self.y]
    }

    pub fn dot(self, o: Vec2) -> f32 {
        self.x * o.x + self.y * o.y
    }

    /// z component of the 3D cross product: positive when `o` is
    /// counter-clockwise of `self` (y up) .
    pub fn cross(self, o: Vec2) -> f32 {
        self.x * o.y - self.y * o.x
    }

    pub fn length_squared(self) -> f32 {
        self.dot(self)
    }

    /// Euclidean length. `sqrt(x² + y²)` where the square neither
    /// overflows nor underflows (the common case, and much cheaper than
    /// `hypot`, which dominated profiles); `hypot` otherwise.
    pub fn length(self) -> f32 {
        let l2 = self.dot(self);
        if l2 < LENGTH_SQ_MAX && l2 > LENGTH_SQ_MIN {
            l2.sqrt()
        } else {
            self.x.hypot(self.y)
        }
    }

    /// Linear interpolation `self + t (o - self)`.
    pub fn lerp(self, o: Vec2, t: f32) -> Vec2 {
        self + (o - self) * t
    }

    /// The left normal (-y, x): 90 degrees counter-clockwise (y up).
    pub fn perp(self) -> Vec2 {
        Vec2::new(-self.y, self.x)
    }

    /// `self` rotated by the angle whose cosine and sine are `c` and `s`.
    pub fn rotate(self, c: f32, s: f32) -> Vec2 {
        Vec2::new(self.x * c - self.y * s, self.x * s + self.y * c)
    }

    /// Unit vector along `self`, robust against overflow and underflow of
    /// the squared length (the components are first divided by the larger
    /// magnitude). A zero (or non-finite) vector gives +x, the same
    /// fallback as the encoder's tangent rule (SVG 2: a zero-length subpath
    /// is oriented along +x).
    pub fn normalize(self) -> Vec2 {
        let m = self.x.abs().max(self.y.abs());
        if !(m > 0.0) || !m.is_finite() {
            return Vec2::new(1.0, 0.0);
        }
        let b = Vec2::new(self.x / m, self.y / m);
        let len = (b.x * b.x + b.y * b.y).sqrt();
        Vec2::new(b.x / len, b.y / len)
    }

    /// Complex multiplication (rotation and scale when `o` is a rotor).
    pub fn cmul(self, o: Vec2) -> Vec2 {
        Vec2::new(self.x * o.x - self.y * o.y, self.x * o.y + self.y * o.x)
    }

    /// Complex multiplication by the conjugate of `o`.
    pub fn cmul_conj(self, o: Vec2) -> Vec2 {
        Vec2::new(self.x * o.x + self.y * o.y, self.y * o.x - self.x * o.y)
    }

    /// Unit vector at angle `a` (radians).
    pub fn from_angle(a: f32) -> Vec2 {
        let (s, c) = super::trig::sin_cos(a);
        Vec2::new(c, s)
    }

    pub fn atan2(self) -> f32 {
        self.y.atan2(self.x)
    }

    pub fn is_finite(self) -> bool {
        self.x.is_finite() && self.y.is_finite()
    }
}

impl Add for Vec2 {
    type Output = Vec2;
    fn add(self, o: Vec2) -> Vec2 {
        Vec2::new(self.x + o.x, self.y + o.y)
    }
}

impl Sub for Vec2 {
    type Output = Vec2;
    fn sub(self, o: Vec2) -> Vec2 {
        Vec2::new(self.x - o.x, self.y - o.y)
    }
}

impl Mul<f32> for Vec2 {
    type Output = Vec2;
    fn mul(self, s: f32) -> Vec2 {
        Vec2::new(self.x * s, self.y * s)
    }
}

impl Neg for Vec2 {
    type Output = Vec2;
    fn neg(self) -> Vec2 {
        Vec2::new(-self.x, -self.y)
    }
}

impl From<[f32; 2]> for Vec2 {
    fn from(a: [f32; 2]) -> Vec2 {
        Vec2::from_array(a)
    }
}

impl From<Vec2> for [f32; 2] {
    fn from(v: Vec2) -> [f32; 2] {
        v.to_array()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn normalize_survives_extreme_magnitudes() {
        for v in [[3e30f32, 4e30], [3e-40, 4e-40], [0.0, -5.0], [1e-45, 0.0]] {
            let v = Vec2::from(v);
            let u = v.normalize();
            let len = (u.x as f64).hypot(u.y as f64);
            assert!((len - 1.0).abs() < 1e-6, "{v:?} -> {u:?}");
            assert!(u.dot(v) > 0.0);
        }
        assert_eq!(Vec2::ZERO.normalize(), Vec2::new(1.0, 0.0));
    }

    #[test]
    fn perp_is_ccw_and_cross_sign_matches() {
        let a = Vec2::new(1.0, 0.0);
        assert_eq!(a.perp(), Vec2::new(0.0, 1.0));
        assert!(a.cross(a.perp()) > 0.0);
    }

    #[test]
    fn points_cast_to_vectors_in_place() {
        let pts = [[1.0f32, 2.0], [3.0, 4.0]];
        let v: &[Vec2] = bytemuck::cast_slice(&pts);
        assert_eq!(v, &[Vec2::new(1.0, 2.0), Vec2::new(3.0, 4.0)]);
    }
}
