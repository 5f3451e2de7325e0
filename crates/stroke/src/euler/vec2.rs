//! A plain 2-vector of `f32`, the value type of the Euler-spiral core and the
//! stroker. It maps one to one onto WGSL `vec2<f32>`, so the CPU twin and the
//! shader do the same arithmetic in the same order.

use core::ops::{Add, Mul, Neg, Sub};

/// A point or vector in local (path) coordinates.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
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
        if l2 < 1e36 && l2 > 1e-36 {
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
        let (s, c) = a.sin_cos();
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
