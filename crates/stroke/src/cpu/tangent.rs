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

use super::vec::{add, normalize, perp, scale, V2};

/// The encoder's tangent rules, used verbatim: the cap marker's tangent is
/// `strokex_encode::first_tangent` of the first segment, so the stroker must
/// compute the same bits.
pub use strokex_encode::{first_tangent, last_tangent};

/// Unit left normal of a tangent: `perp(normalize(t))`.
pub fn unit_normal(t: V2) -> V2 {
    perp(normalize(t))
}

/// The canonical offset point `p + h · n(t)`. Negative `h` gives the right
/// side. The one function every thread uses for endpoint offsets.
pub fn offset_point(p: V2, t: V2, h: f32) -> V2 {
    add(p, scale(unit_normal(t), h))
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
        let p = [10.3f32, -7.1];
        let t = [0.3f32, 0.9];
        let n = unit_normal(t);
        let h = 2.7f32;
        let l = offset_point(p, t, h);
        let r = offset_point(p, t, -h);
        assert_eq!(l, [p[0] + n[0] * h, p[1] + n[1] * h]);
        assert_eq!(r, [p[0] - n[0] * h, p[1] - n[1] * h]);
    }
}
