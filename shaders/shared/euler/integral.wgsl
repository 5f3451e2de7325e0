// The Euler spiral position integral (euler::integral): composite 5-point
// Gauss-Legendre, at most MAX_PIECES pieces.
//
// twin: crates/stroke/src/euler/integral.rs

#import euler/vec2

const MAX_PHASE_PER_PIECE: f32 = 1.0;
const MAX_PIECES: f32 = 16.0;
// 5-point Gauss-Legendre nodes and weights on [-1, 1].
const GL_X: array<f32, 5> = array<f32, 5>(-0.90617985, -0.5384693, 0.0, 0.5384693, 0.90617985);
const GL_W: array<f32, 5> = array<f32, 5>(0.23692688, 0.47862867, 0.5688889, 0.47862867,
                                          0.23692688);

fn gl_term(c: f32, k0: f32, k1: f32, mid: f32, hw: f32, x: f32) -> vec2<f32> {
    let u = mid + 0.5 * hw * x;
    let th = c + u * (k0 + 0.5 * k1 * u);
    return from_angle(th);
}

fn spiral_integral(c: f32, k0: f32, k1: f32, a: f32, b: f32) -> vec2<f32> {
    let w = b - a;
    let slope = max(abs(k0 + k1 * a), abs(k0 + k1 * b));
    let spread = slope * abs(w);
    // (ceil as u32).clamp(1, MAX_PIECES), NaN giving 1 like Rust's cast.
    var pf = ceil(spread / MAX_PHASE_PER_PIECE);
    if !(pf >= 1.0) {
        pf = 1.0;
    }
    if pf > MAX_PIECES {
        pf = MAX_PIECES;
    }
    let pieces = u32(pf);
    let hw = w / f32(pieces);
    var sum = vec2<f32>(0.0);
    for (var p = 0u; p < pieces; p++) {
        let mid = a + hw * (f32(p) + 0.5);
        var acc = vec2<f32>(0.0);
        for (var i = 0u; i < 5u; i++) {
            acc = acc + gl_term(c, k0, k1, mid, hw, GL_X[i]) * GL_W[i];
        }
        sum = sum + acc * (0.5 * hw);
    }
    return sum;
}
