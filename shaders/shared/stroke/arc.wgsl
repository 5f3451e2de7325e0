// Circular arcs of round joins and caps, flattened to the device tolerance
// (cpu::arc).
//
// twin: crates/stroke/src/cpu/arc.rs

#import math
#import stroke/emit

const MAX_ARC_STEPS: u32 = 8192u;

fn arc_steps(angle: f32, r: f32, tol: f32) -> u32 {
    if !(angle > 0.0) || !(r > 0.0) || !(tol > 0.0) {
        return 1u;
    }
    let x = min(tol / r, 2.0);
    let step = 4.0 * asin_f(sqrt(x * 0.5));
    let n = ceil(angle / step);
    if !(n >= 1.0) {
        return 1u;
    } else if n >= f32(MAX_ARC_STEPS) {
        return MAX_ARC_STEPS;
    }
    return u32(n);
}

fn emit_arc(center: vec2<f32>, h: f32, u0: vec2<f32>, angle: f32, n: u32,
            start: vec2<f32>, end: vec2<f32>, reversed: bool) {
    var chain = chain_new(start, reversed);
    let d = angle / f32(n);
    for (var k = 1u; k < min(n, MAX_ARC_STEPS); k++) {
        let a = d * f32(k);
        let v = rotate(u0, cos(a), sin(a));
        chain_push(&chain, center + v * h);
    }
    chain_push(&chain, end);
    chain_finish(&chain, end);
}
