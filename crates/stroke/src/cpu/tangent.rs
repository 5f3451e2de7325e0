//! End tangents and the canonical offset points of a segment.
//!
//! Bit-exact watertightness (every outline vertex shared by two threads is
//! computed identically by both) rests on two rules:
//!
//! 1. The end tangents of a segment are exact f32 differences of its encoded
//!    points ([`first_tangent`], [`last_tangent`]); the stroke cap marker
//!    carries the first segment's [`first_tangent`] verbatim, so the marker
//!    thread and the first segment's thread see the same bits.
//! 2. Every point at distance ±h from an endpoint is produced by the single
//!    function [`offset_point`] from (point, tangent, signed h). Segment
//!    threads, join code and cap code all call it, and the other side is
//!    obtained by negating `h`, which is exact in IEEE arithmetic.
//!
//! Tangent rule (owned by `strokex_encode::tangent`) for a cubic `p0..p3`,
//! the derivative direction at t = 0: `p1 - p0`, or if that is zero
//! `p2 - p0` (B'(0) = 0 and B''(0) ∝ p2 - p0), or `p3 - p0`, or +x when all
//! points coincide (SVG 2 orients a zero-length subpath along +x).
//! Quadratics and lines follow the same rule with their own points; the last
//! tangent is the mirror image.

use crate::euler::Vec2;

/// The encoder's tangent rules, used verbatim: the cap marker's tangent is
/// `strokex_encode::first_tangent` of the first segment, so the stroker must
/// compute the same bits.
pub use strokex_encode::{first_tangent, last_tangent};

/// [`first_tangent`] of a segment's points as the stroker holds them.
pub fn start_tangent(pts: &[Vec2]) -> Vec2 {
    Vec2::from(first_tangent(bytemuck::cast_slice(pts)))
}

/// [`last_tangent`] of a segment's points as the stroker holds them.
pub fn end_tangent(pts: &[Vec2]) -> Vec2 {
    Vec2::from(last_tangent(bytemuck::cast_slice(pts)))
}

/// Unit left normal of a tangent: `normalize(t).perp()`.
pub fn unit_normal(t: Vec2) -> Vec2 {
    t.normalize().perp()
}

/// The canonical offset point `p + h · n(t)`. Negative `h` gives the right
/// side. The one function every thread uses for endpoint offsets.
pub fn offset_point(p: Vec2, t: Vec2, h: f32) -> Vec2 {
    p + unit_normal(t) * h
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tangent_fallbacks_follow_the_derivative() {
        let c = [[0.0, 0.0], [0.0, 0.0], [2.0, 1.0], [3.0, 0.0]];
        assert_eq!(first_tangent(&c), [2.0, 1.0]);
        assert_eq!(last_tangent(&c), [1.0, -1.0]);
        let d = [[1.0, 1.0], [1.0, 1.0], [1.0, 1.0], [1.0, 1.0]];
        assert_eq!(first_tangent(&d), [1.0, 0.0]);
        assert_eq!(last_tangent(&d), [1.0, 0.0]);
        let e = [[0.0, 0.0], [5.0, 0.0], [5.0, 0.0]];
        assert_eq!(last_tangent(&e), [5.0, 0.0]);
    }

    #[test]
    fn negated_offset_is_the_mirror_point_bit_for_bit() {
        let p = Vec2::new(10.3, -7.1);
        let t = Vec2::new(0.3, 0.9);
        let n = unit_normal(t);
        let h = 2.7f32;
        let l = offset_point(p, t, h);
        let r = offset_point(p, t, -h);
        assert_eq!(l, Vec2::new(p.x + n.x * h, p.y + n.y * h));
        assert_eq!(r, Vec2::new(p.x - n.x * h, p.y - n.y * h));
    }
}
