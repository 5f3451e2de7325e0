// Geometric Hermite interpolation by an Euler spiral (euler::hermite,
// §7.2).
//
// twin: crates/stroke/src/euler/hermite.rs

#import math

const ANGLE_FIT_MAX: f32 = 1.5;
const K1_COEFFS: array<f32, 10> = array<f32, 10>(5.9999995, -0.10000782, -0.0142814005,
    -0.00070677005, 0.00023156448, -9.468556e-5, -9.486319e-6, 7.101771e-5, 1.879262e-5,
    5.7427343e-7);

fn poly_even(s2: f32, d2: f32) -> f32 {
    let k = K1_COEFFS;
    let deg2 = k[1] * s2 + k[2] * d2;
    let deg4 = s2 * (k[3] * s2 + k[4] * d2) + k[5] * d2 * d2;
    let deg6 = s2 * s2 * (k[6] * s2 + k[7] * d2) + d2 * d2 * (k[8] * s2 + k[9] * d2);
    return k[0] + deg2 + deg4 + deg6;
}

// (k0, k1, c) for chord-relative end angles.
fn hermite_from_angles(th0_in: f32, th1_in: f32) -> vec3<f32> {
    let th0 = clamp(th0_in, -PI, PI);
    let th1 = clamp(th1_in, -PI, PI);
    let k0 = th0 + th1;
    let d = th1 - th0;
    let k1 = d * poly_even(k0 * k0, d * d);
    let c = th1 - 0.5 * k0 - 0.125 * k1;
    return vec3<f32>(k0, k1, c);
}
