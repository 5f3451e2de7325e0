// The stroker's 2-vector (crates/stroke/src/euler/vec2.rs, `Vec2`) as
// WGSL `vec2<f32>` helpers, operation by operation as the Rust methods.
//
// twin: crates/stroke/src/euler/vec2.rs

#import math

const LENGTH_SQ_MAX: f32 = 1e36;
const LENGTH_SQ_MIN: f32 = 1e-36;

fn dot2(a: vec2<f32>, b: vec2<f32>) -> f32 {
    return a.x * b.x + a.y * b.y;
}

fn cross2(a: vec2<f32>, b: vec2<f32>) -> f32 {
    return a.x * b.y - a.y * b.x;
}

fn perp(a: vec2<f32>) -> vec2<f32> {
    return vec2<f32>(-a.y, a.x);
}

fn rotate(a: vec2<f32>, c: f32, s: f32) -> vec2<f32> {
    return vec2<f32>(a.x * c - a.y * s, a.x * s + a.y * c);
}

fn cmul(a: vec2<f32>, o: vec2<f32>) -> vec2<f32> {
    return vec2<f32>(a.x * o.x - a.y * o.y, a.x * o.y + a.y * o.x);
}

fn cmul_conj(a: vec2<f32>, o: vec2<f32>) -> vec2<f32> {
    return vec2<f32>(a.x * o.x + a.y * o.y, a.y * o.x - a.x * o.y);
}

fn from_angle(a: f32) -> vec2<f32> {
    return vec2<f32>(cos(a), sin(a));
}

fn length_sq(a: vec2<f32>) -> f32 {
    return dot2(a, a);
}

// Vec2::length.
fn length2(a: vec2<f32>) -> f32 {
    let l2 = dot2(a, a);
    if l2 < LENGTH_SQ_MAX && l2 > LENGTH_SQ_MIN {
        return sqrt(l2);
    }
    return hypot_f(a.x, a.y);
}

fn is_zero2(v: vec2<f32>) -> bool {
    return v.x == 0.0 && v.y == 0.0;
}

fn ne2(a: vec2<f32>, b: vec2<f32>) -> bool {
    return a.x != b.x || a.y != b.y;
}

// Vec2::normalize: robust against over- and underflow, +x for zero.
fn normalize_robust(a: vec2<f32>) -> vec2<f32> {
    let m = max(abs(a.x), abs(a.y));
    if !(m > 0.0) || !is_finite_f(m) {
        return vec2<f32>(1.0, 0.0);
    }
    let b = vec2<f32>(a.x / m, a.y / m);
    let len = sqrt(b.x * b.x + b.y * b.y);
    return vec2<f32>(b.x / len, b.y / len);
}
