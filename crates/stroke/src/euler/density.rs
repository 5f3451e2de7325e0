//! The subdivision-density integral of an Euler spiral's parallel curve
//! (paper §4.2) and its piecewise invertible approximation (§4.3).
//!
//! F(x) = ∫_0^x √|1 - u²| du, odd. Closed form:
//! * |x| ≤ 1: (x √(1 - x²) + asin x) / 2
//! * x ≥ 1:   (x √(x² - 1) - acosh x) / 2 + π/4
//!
//! (The paper prints the second case as ½(x√|x²-1| - acosh x + π/4), which
//! is discontinuous at 1; the π/4 = F(1) belongs outside the half, as the
//! §4.3 approximation, which is π/4 at x = 1, confirms.)
//!
//! Approximation for x ≥ 0 (odd extension):
//! * x < 0.8:         sin(c1 x) / c1
//! * 0.8 ≤ x < 1.25:  (√8/3) sgn(x-1)|x-1|^1.5 + π/4
//! * 1.25 ≤ x < 2.1:  0.6406 x² - 0.81 x + c2
//! * x ≥ 2.1:         0.5 x² - 0.156 x + c3
//!
//! The extracted paper text shows the second piece's factor as "∛x/3"-like
//! (`\sqrt[8]{x}/3`); that is a transcription artefact of √8/3 = 2√2/3: it
//! is the leading term of F near 1 (F(1 ± ε) ≈ π/4 ± (2√2/3) ε^1.5), and
//! only with it are the pieces continuous at 0.8 and 1.25 (the given c1, c2,
//! c3 make them continuous; `tests/euler_density.rs` checks continuity, the
//! worst relative error against the closed form, and the inverse).
//!
//! How F is used (the derivation the paper leaves out; `flatten.rs`): for the
//! spiral κ(s) and offset h along the left normal, the parallel curve has
//! ds_h = (1 - hκ) ds and κ_h = κ / (1 - hκ), so its density is
//! √|κ_h| |ds_h| = √|κ (1 - hκ)| ds. With u = 2hκ - 1 (inflection κ = 0 at
//! u = -1, the parallel curve's cusp hκ = 1 at u = +1), κ(1 - hκ) =
//! (1 - u²)/(4h), and for κ' = k1 constant, ds = du / (2 h k1):
//! ∫ √|κ_h| ds_h = (F(u1) - F(u0)) / (4 |h|^1.5 |k1|) in absolute value.

use core::f32::consts::FRAC_PI_4;

pub const C1: f32 = 1.097_699_2;
pub const C2: f32 = 0.914_811_8;
pub const C3: f32 = 0.161_457_79;
/// 2√2/3.
pub const SQRT8_3: f32 = 0.942_809_04;
/// The quadratic pieces of the §4.3 approximation: Q2_A x² − Q2_B x + C2
/// on [X2, X3) and Q3_A x² − Q3_B x + C3 beyond (the inverse of the last
/// uses Q3_A = 1/2).
pub const Q2_A: f32 = 0.6406;
pub const Q2_B: f32 = 0.81;
pub const Q3_A: f32 = 0.5;
pub const Q3_B: f32 = 0.156;
/// [`espc_int_inv`] stops refining where F' = √|1 − x²| is below this.
pub const NEWTON_MIN_SLOPE: f32 = 1e-2;
/// Piece boundaries in x and the approximation's values there.
pub const X1: f32 = 0.8;
pub const X2: f32 = 1.25;
pub const X3: f32 = 2.1;

/// Exact F(x) (closed form).
pub fn espc_int_exact(x: f32) -> f32 {
    let a = x.abs();
    let y = if a <= 1.0 {
        0.5 * (a * (1.0 - a * a).sqrt() + a.asin())
    } else {
        0.5 * (a * (a * a - 1.0).sqrt() - a.acosh()) + FRAC_PI_4
    };
    y.copysign(x)
}

/// The §4.3 approximation of F.
pub fn espc_int_approx(x: f32) -> f32 {
    let a = x.abs();
    let y = if a < X1 {
        (C1 * a).sin() * (1.0 / C1)
    } else if a < X2 {
        let t = a - 1.0;
        SQRT8_3 * t * t.abs().sqrt() + FRAC_PI_4
    } else if a < X3 {
        (Q2_A * a - Q2_B) * a + C2
    } else {
        (Q3_A * a - Q3_B) * a + C3
    };
    y.copysign(x)
}

/// Inverse of [`espc_int_approx`] (exact up to rounding; each piece is
/// inverted in closed form).
pub fn espc_int_inv_approx(y: f32) -> f32 {
    let a = y.abs();
    let y1 = espc_int_approx(X1);
    let y2 = espc_int_approx(X2);
    let y3 = espc_int_approx(X3);
    let x = if a < y1 {
        (C1 * a).min(1.0).asin() * (1.0 / C1)
    } else if a < y2 {
        let t = (a - FRAC_PI_4) * (1.0 / SQRT8_3);
        // |t|^(2/3) as cbrt² (cheaper than powf).
        let c = t.abs().cbrt();
        1.0 + (c * c).copysign(t)
    } else if a < y3 {
        let disc = (Q2_B * Q2_B - 4.0 * Q2_A * (C2 - a)).max(0.0);
        (Q2_B + disc.sqrt()) * (1.0 / (2.0 * Q2_A))
    } else {
        let disc = (Q3_B * Q3_B - 2.0 * (C3 - a)).max(0.0);
        Q3_B + disc.sqrt()
    };
    x.copysign(y)
}

/// Inverse of the closed form [`espc_int_exact`]: the §4.3 inverse as the
/// first guess, then two Newton steps on the closed form (F' = √|1 - x²|).
///
/// The approximation alone is within 1.2% of F, but its *differences* over
/// short ranges are off by up to 5.5% (near x = 1.2), and the flattener
/// spaces vertices by differences: a chord could then cover 5.5% more
/// integral than planned and miss the tolerance by 11%.
/// `tests/euler_density.rs` measures both.
pub fn espc_int_inv(y: f32) -> f32 {
    let mut x = espc_int_inv_approx(y);
    for _ in 0..2 {
        let d = (1.0 - x * x).abs().sqrt();
        // Near |x| = 1 the derivative vanishes; the approximation's piece
        // there is F's own leading term, so the guess is kept.
        if !(d > NEWTON_MIN_SLOPE) {
            break;
        }
        x -= (espc_int_exact(x) - y) / d;
    }
    x
}
