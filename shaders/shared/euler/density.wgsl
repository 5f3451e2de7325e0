// Subdivision density of an Euler spiral's parallel curve (euler::density,
// §4.2, §4.3): the closed form F, its approximation and their inverses.
//
// twin: crates/stroke/src/euler/density.rs

#import math

const C1: f32 = 1.0976992;
const C2: f32 = 0.9148118;
const C3: f32 = 0.16145779;
const SQRT8_3: f32 = 0.94280904;
const Q2_A: f32 = 0.6406;
const Q2_B: f32 = 0.81;
const Q3_A: f32 = 0.5;
const Q3_B: f32 = 0.156;
const NEWTON_MIN_SLOPE: f32 = 1e-2;
const X1: f32 = 0.8;
const X2: f32 = 1.25;
const X3: f32 = 2.1;

fn espc_int_exact(x: f32) -> f32 {
    let a = abs(x);
    var y: f32;
    if a <= 1.0 {
        y = 0.5 * (a * sqrt(1.0 - a * a) + asin_f(a));
    } else {
        y = 0.5 * (a * sqrt(a * a - 1.0) - acosh(a)) + FRAC_PI_4;
    }
    return copysign(y, x);
}

fn espc_int_approx(x: f32) -> f32 {
    let a = abs(x);
    var y: f32;
    if a < X1 {
        y = sin(C1 * a) * (1.0 / C1);
    } else if a < X2 {
        let t = a - 1.0;
        y = SQRT8_3 * t * sqrt(abs(t)) + FRAC_PI_4;
    } else if a < X3 {
        y = (Q2_A * a - Q2_B) * a + C2;
    } else {
        y = (Q3_A * a - Q3_B) * a + C3;
    }
    return copysign(y, x);
}

fn espc_int_inv_approx(y: f32) -> f32 {
    let a = abs(y);
    let y1 = espc_int_approx(X1);
    let y2 = espc_int_approx(X2);
    let y3 = espc_int_approx(X3);
    var x: f32;
    if a < y1 {
        x = asin_f(min(C1 * a, 1.0)) * (1.0 / C1);
    } else if a < y2 {
        let t = (a - FRAC_PI_4) * (1.0 / SQRT8_3);
        let c = cbrt_f(abs(t));
        x = 1.0 + copysign(c * c, t);
    } else if a < y3 {
        // Typed constants, so Q2_B², 4·Q2_A and 2·Q2_A round as in f32.
        let disc = max(Q2_B * Q2_B - 4.0 * Q2_A * (C2 - a), 0.0);
        x = (Q2_B + sqrt(disc)) * (1.0 / (2.0 * Q2_A));
    } else {
        let disc = max(Q3_B * Q3_B - 2.0 * (C3 - a), 0.0);
        x = Q3_B + sqrt(disc);
    }
    return copysign(x, y);
}

fn espc_int_inv(y: f32) -> f32 {
    var x = espc_int_inv_approx(y);
    for (var i = 0u; i < 2u; i++) {
        let d = sqrt(abs(1.0 - x * x));
        if !(d > NEWTON_MIN_SLOPE) {
            break;
        }
        x -= (espc_int_exact(x) - y) / d;
    }
    return x;
}
