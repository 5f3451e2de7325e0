//! Affine transform composition for the encoder.
//!
//! Transforms compose in `f64` (the product of two `f32` matrices is exact
//! in `f64` up to one rounding per sum) and are rounded to `f32` once, when
//! an entry of the transform stream is written. Matrix order is SVG's
//! `[a b c d e f]`: x' = a x + c y + e, y' = b x + d y + f.

use crate::Transform;

/// An affine transform in `f64`, same layout as [`Transform`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Affine(pub [f64; 6]);

impl Affine {
    pub fn from_usvg(t: usvg::Transform) -> Affine {
        Affine([t.sx, t.ky, t.kx, t.sy, t.tx, t.ty].map(f64::from))
    }

    pub fn from_transform(t: Transform) -> Affine {
        Affine(t.0.map(f64::from))
    }

    /// `self * other`: apply `other` first, then `self`.
    pub fn then_apply(self, other: Affine) -> Affine {
        let [a, b, c, d, e, f] = self.0;
        let [a2, b2, c2, d2, e2, f2] = other.0;
        Affine([
            a * a2 + c * b2,
            b * a2 + d * b2,
            a * c2 + c * d2,
            b * c2 + d * d2,
            a * e2 + c * f2 + e,
            b * e2 + d * f2 + f,
        ])
    }

    /// The `f32` stream entry, or `None` when any coefficient is not finite
    /// in `f32` (overflow included).
    pub fn to_f32(self) -> Option<Transform> {
        let t = self.0.map(|v| v as f32);
        t.iter().all(|v| v.is_finite()).then_some(Transform(t))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn composition_order_matches_point_application() {
        // translate(10, 0) after scale(2): (1, 1) -> (2, 2) -> (12, 2).
        let s = Affine([2.0, 0.0, 0.0, 2.0, 0.0, 0.0]);
        let t = Affine([1.0, 0.0, 0.0, 1.0, 10.0, 0.0]);
        let m = t.then_apply(s).to_f32().unwrap();
        assert_eq!(m.apply([1.0, 1.0]), [12.0, 2.0]);
        let m2 = s.then_apply(t).to_f32().unwrap();
        assert_eq!(m2.apply([1.0, 1.0]), [22.0, 2.0]);
    }

    #[test]
    fn overflow_is_rejected() {
        let big = Affine([1e30, 0.0, 0.0, 1e30, 0.0, 0.0]);
        assert!(big.to_f32().is_some());
        assert!(big.then_apply(big).to_f32().is_none());
    }
}
