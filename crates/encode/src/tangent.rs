//! Start and end tangent vectors of a segment, shared bit for bit by the
//! encoder (the stroke cap marker stores `first_tangent` of a subpath's first
//! segment) and the stroke expander (which calls the same functions for its
//! joins), so the closing join of a closed subpath is watertight.
//!
//! The tangent of a Bézier segment at `t = 0` is along `p1 - p0`; when control
//! points coincide with the endpoint the derivative vanishes and the direction
//! is that of the first distinct control point (the limit of the normalized
//! derivative as `t -> 0`). A segment whose points all coincide has no
//! direction; SVG 2 (painting, "zero length subpaths") orients caps of such
//! subpaths along the positive x axis, so `(1, 0)` is returned.
//!
//! The differences are plain `f32` subtractions of the stored points: no
//! normalization, so the values are exactly reproducible on the GPU.

/// The direction used when every point of a segment coincides.
pub const DEGENERATE_TANGENT: [f32; 2] = [1.0, 0.0];

fn sub(a: [f32; 2], b: [f32; 2]) -> [f32; 2] {
    [a[0] - b[0], a[1] - b[1]]
}

fn is_zero(v: [f32; 2]) -> bool {
    v[0] == 0.0 && v[1] == 0.0
}

/// Start tangent vector of a segment given its points `p0, p1, ..`: the first
/// nonzero of `p1 - p0`, `p2 - p0`, `p3 - p0`; `(1, 0)` when all are zero (or
/// fewer than two points are given).
pub fn first_tangent(p: &[[f32; 2]]) -> [f32; 2] {
    let Some((&p0, rest)) = p.split_first() else {
        return DEGENERATE_TANGENT;
    };
    rest.iter()
        .map(|&q| sub(q, p0))
        .find(|&d| !is_zero(d))
        .unwrap_or(DEGENERATE_TANGENT)
}

/// End tangent vector of a segment given its points `.., pn`: the first
/// nonzero of `pn - p(n-1)`, `pn - p(n-2)`, .., `pn - p0`; `(1, 0)` when all
/// are zero (or fewer than two points are given).
pub fn last_tangent(p: &[[f32; 2]]) -> [f32; 2] {
    let Some((&pn, rest)) = p.split_last() else {
        return DEGENERATE_TANGENT;
    };
    rest.iter()
        .rev()
        .map(|&q| sub(pn, q))
        .find(|&d| !is_zero(d))
        .unwrap_or(DEGENERATE_TANGENT)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn first_tangent_skips_coincident_controls() {
        assert_eq!(first_tangent(&[[1.0, 1.0], [4.0, 5.0]]), [3.0, 4.0]);
        assert_eq!(
            first_tangent(&[[1.0, 1.0], [1.0, 1.0], [1.0, 3.0], [9.0, 9.0]]),
            [0.0, 2.0]
        );
        assert_eq!(
            first_tangent(&[[1.0, 1.0], [1.0, 1.0], [1.0, 1.0], [0.0, 1.0]]),
            [-1.0, 0.0]
        );
        assert_eq!(first_tangent(&[[2.0, 2.0]; 4]), DEGENERATE_TANGENT);
        assert_eq!(first_tangent(&[]), DEGENERATE_TANGENT);
    }

    #[test]
    fn last_tangent_skips_coincident_controls() {
        assert_eq!(last_tangent(&[[1.0, 1.0], [4.0, 5.0]]), [3.0, 4.0]);
        assert_eq!(
            last_tangent(&[[0.0, 0.0], [5.0, 0.0], [2.0, 2.0], [2.0, 2.0]]),
            [-3.0, 2.0]
        );
        assert_eq!(
            last_tangent(&[[0.0, 0.0], [2.0, 2.0], [2.0, 2.0], [2.0, 2.0]]),
            [2.0, 2.0]
        );
        assert_eq!(last_tangent(&[[2.0, 2.0]; 3]), DEGENERATE_TANGENT);
    }

    /// Derivation check: for a cubic with p1 == p0 the derivative
    /// B'(t) = 3(1-t)^2 (p1-p0) + 6(1-t)t (p2-p1) + 3t^2 (p3-p2) is
    /// 6t(p2-p0) + O(t^2), so its direction tends to p2 - p0. Recompute the
    /// derivative numerically at small t and compare directions.
    #[test]
    fn first_tangent_matches_derivative_limit() {
        let p = [[0.0f32, 0.0], [0.0, 0.0], [3.0, 1.0], [5.0, -4.0]];
        let t = 1e-4f64;
        let f = |i: usize, k: usize| f64::from(p[i][k]);
        let d: Vec<f64> = (0..2)
            .map(|k| {
                3.0 * (1.0 - t).powi(2) * (f(1, k) - f(0, k))
                    + 6.0 * (1.0 - t) * t * (f(2, k) - f(1, k))
                    + 3.0 * t * t * (f(3, k) - f(2, k))
            })
            .collect();
        let tan = first_tangent(&p);
        let cross = d[0] * f64::from(tan[1]) - d[1] * f64::from(tan[0]);
        let dot = d[0] * f64::from(tan[0]) + d[1] * f64::from(tan[1]);
        let norm = d[0].hypot(d[1]) * f64::from(tan[0]).hypot(f64::from(tan[1]));
        assert!(dot > 0.0);
        assert!((cross / norm).abs() < 1e-3, "{cross} {norm}");
    }
}
