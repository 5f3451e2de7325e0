//! Minimal f64 2-D geometry for the oracle.

use std::ops::{Add, Mul, Neg, Sub};

#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct V2 {
    pub x: f64,
    pub y: f64,
}

pub const fn v2(x: f64, y: f64) -> V2 {
    V2 { x, y }
}

impl V2 {
    pub fn dot(self, o: V2) -> f64 {
        self.x * o.x + self.y * o.y
    }
    pub fn cross(self, o: V2) -> f64 {
        self.x * o.y - self.y * o.x
    }
    pub fn len(self) -> f64 {
        self.x.hypot(self.y)
    }
    /// Rotation by +90°: the left normal of a direction (y up).
    pub fn perp(self) -> V2 {
        v2(-self.y, self.x)
    }
    pub fn normalize(self) -> V2 {
        let l = self.len();
        v2(self.x / l, self.y / l)
    }
    pub fn is_finite(self) -> bool {
        self.x.is_finite() && self.y.is_finite()
    }
    pub fn lerp(self, o: V2, t: f64) -> V2 {
        self + (o - self) * t
    }
}

impl Add for V2 {
    type Output = V2;
    fn add(self, o: V2) -> V2 {
        v2(self.x + o.x, self.y + o.y)
    }
}
impl Sub for V2 {
    type Output = V2;
    fn sub(self, o: V2) -> V2 {
        v2(self.x - o.x, self.y - o.y)
    }
}
impl Mul<f64> for V2 {
    type Output = V2;
    fn mul(self, s: f64) -> V2 {
        v2(self.x * s, self.y * s)
    }
}
impl Neg for V2 {
    type Output = V2;
    fn neg(self) -> V2 {
        v2(-self.x, -self.y)
    }
}

/// A line segment of a line soup.
pub type Seg = (V2, V2);

/// Euclidean distance from `p` to the closed segment `s`.
pub fn dist_point_seg(p: V2, s: Seg) -> f64 {
    let d = s.1 - s.0;
    let l2 = d.dot(d);
    let t = if l2 > 0.0 {
        ((p - s.0).dot(d) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (p - s.0.lerp(s.1, t)).len()
}

/// Consecutive pairs of a polyline as segments.
pub fn polyline_segs(pts: &[V2]) -> Vec<Seg> {
    pts.windows(2).map(|w| (w[0], w[1])).collect()
}
