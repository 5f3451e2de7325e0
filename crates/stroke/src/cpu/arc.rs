//! Circular arcs of round joins and caps, flattened to the device-space
//! tolerance.
//!
//! A chord spanning angle φ on a circle of radius r deviates from the arc by
//! the sagitta r(1 − cos(φ/2)). Requiring sagitta ≤ tol gives the largest
//! step φ = 2·acos(1 − tol/r), so an arc of angle α needs
//! n = ⌈α / (2·acos(1 − tol/r))⌉ chords. The radius is the device-space
//! radius h·σ_max (see [`super::flatten`] for why σ_max bounds the error of
//! the transformed arc). For f32 stability we use the identity
//! 2·acos(1 − x) = 4·asin(√(x/2)), which does not lose x below f32 epsilon
//! next to 1 (test `step_identity_matches_acos_form`).

use super::emit::{Chain, Emitter};
use crate::euler::Vec2;
use crate::soup::Line;

/// Most chords in one arc: bounds the output of a round join or cap when
/// the device radius is astronomically larger than the tolerance (at a
/// 0.25 px tolerance the bound is reached only for radii above ≈ 3·10⁶ px).
pub const MAX_ARC_STEPS: u32 = 8192;

/// Number of chords for an arc of `angle` radians (0..=π), device radius
/// `r`, device tolerance `tol`. At least 1, at most [`MAX_ARC_STEPS`].
pub fn arc_steps(angle: f32, r: f32, tol: f32) -> u32 {
    if !(angle > 0.0) || !(r > 0.0) || !(tol > 0.0) {
        return 1;
    }
    let x = (tol / r).min(2.0);
    let step = 4.0 * (x * 0.5).sqrt().asin();
    let n = (angle / step).ceil();
    if !(n >= 1.0) {
        1
    } else if n >= MAX_ARC_STEPS as f32 {
        MAX_ARC_STEPS
    } else {
        n as u32
    }
}

/// Emit the arc around `center` of local radius `h` from `start` to `end`
/// (both canonical points, computed by the caller with
/// [`super::tangent::offset_point`]), starting in unit direction `u0` and
/// turning by the signed angle `angle` in `n` chords. Interior vertices are
/// `center + h·rot(u0, k·angle/n)`, each evaluated directly (no accumulated
/// rotation error).
#[allow(clippy::too_many_arguments)]
pub fn emit_arc<F: FnMut(Line)>(
    em: &mut Emitter<'_, F>,
    center: Vec2,
    h: f32,
    u0: Vec2,
    angle: f32,
    n: u32,
    start: Vec2,
    end: Vec2,
    reversed: bool,
) {
    let mut chain = Chain::new(start, reversed);
    let d = angle / n as f32;
    for k in 1..n {
        let a = d * k as f32;
        let v = u0.rotate(a.cos(), a.sin());
        chain.push(em, center + v * h);
    }
    // The last pushed vertex is dropped by `finish`, so push a placeholder
    // for the final vertex which `end` replaces.
    chain.push(em, end);
    chain.finish(em, end);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn step_identity_matches_acos_form() {
        // Recompute 2·acos(1 − x) in f64 and compare with the f32 asin form.
        for &x in &[1e-9f32, 1e-6, 1e-3, 0.1, 0.5, 1.0, 1.9, 2.0] {
            let exact = 2.0 * (1.0 - x as f64).acos();
            let ours = 4.0 * ((x * 0.5).sqrt().asin()) as f64;
            assert!(
                (exact - ours).abs() <= 1e-6 * exact.max(1e-3),
                "{x}: {exact} vs {ours}"
            );
        }
    }

    #[test]
    fn arc_steps_meet_the_sagitta_bound() {
        for &(r, tol) in &[(1.0f32, 0.25f32), (10.0, 0.25), (1000.0, 0.1), (5e4, 0.25)] {
            let n = arc_steps(std::f32::consts::PI, r, tol);
            let phi = std::f64::consts::PI / n as f64;
            let sagitta = r as f64 * (1.0 - (phi / 2.0).cos());
            assert!(
                sagitta <= tol as f64 * 1.001,
                "r {r} n {n} sagitta {sagitta}"
            );
            // And not wastefully many: one chord fewer would break the bound.
            if n > 1 {
                let phi = std::f64::consts::PI / (n - 1) as f64;
                assert!(r as f64 * (1.0 - (phi / 2.0).cos()) > tol as f64 * 0.999);
            }
        }
        assert_eq!(arc_steps(3.0, 1e30, 1e-3), MAX_ARC_STEPS);
        assert_eq!(arc_steps(3.0, 0.0, 0.25), 1);
        assert_eq!(arc_steps(f32::NAN, 1.0, 0.25), 1);
    }
}
