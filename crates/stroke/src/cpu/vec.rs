//! Two-component f32 vector helpers on `[f32; 2]`, written as free
//! functions so that `shaders/flatten.wgsl` can follow them with
//! `vec2<f32>` arithmetic operation by operation (same rounding).

pub type V2 = [f32; 2];

#[inline]
pub fn add(a: V2, b: V2) -> V2 {
    [a[0] + b[0], a[1] + b[1]]
}

#[inline]
pub fn sub(a: V2, b: V2) -> V2 {
    [a[0] - b[0], a[1] - b[1]]
}

#[inline]
pub fn scale(a: V2, s: f32) -> V2 {
    [a[0] * s, a[1] * s]
}

#[inline]
pub fn dot(a: V2, b: V2) -> f32 {
    a[0] * b[0] + a[1] * b[1]
}

/// z component of the 3D cross product: positive when `b` is
/// counter-clockwise of `a` in a y-up frame.
#[inline]
pub fn cross(a: V2, b: V2) -> f32 {
    a[0] * b[1] - a[1] * b[0]
}

/// `a` rotated by +90° (counter-clockwise in a y-up frame).
#[inline]
pub fn perp(a: V2) -> V2 {
    [-a[1], a[0]]
}

/// `a` rotated by the angle whose cosine and sine are `c`, `s`.
#[inline]
pub fn rotate(a: V2, c: f32, s: f32) -> V2 {
    [a[0] * c - a[1] * s, a[0] * s + a[1] * c]
}

pub fn is_finite(a: V2) -> bool {
    a[0].is_finite() && a[1].is_finite()
}

/// Unit vector along `a`, robust against overflow and underflow of the
/// squared length (the components are first divided by the larger
/// magnitude). A zero vector gives +x, the same fallback as the encoder's
/// tangent rule (SVG 2: a zero-length subpath is oriented along +x).
pub fn normalize(a: V2) -> V2 {
    let m = a[0].abs().max(a[1].abs());
    if !(m > 0.0) || !m.is_finite() {
        return [1.0, 0.0];
    }
    let b = [a[0] / m, a[1] / m];
    let len = (b[0] * b[0] + b[1] * b[1]).sqrt();
    [b[0] / len, b[1] / len]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn normalize_survives_extreme_magnitudes() {
        for v in [[3e30f32, 4e30], [3e-40, 4e-40], [0.0, -5.0], [1e-45, 0.0]] {
            let u = normalize(v);
            let len = (u[0] as f64).hypot(u[1] as f64);
            assert!((len - 1.0).abs() < 1e-6, "{v:?} -> {u:?}");
            assert!(dot(u, v) > 0.0);
        }
        assert_eq!(normalize([0.0, 0.0]), [1.0, 0.0]);
    }

    #[test]
    fn perp_is_ccw_and_cross_sign_matches() {
        let a = [1.0, 0.0];
        assert_eq!(perp(a), [0.0, 1.0]);
        assert!(cross(a, perp(a)) > 0.0);
    }
}
