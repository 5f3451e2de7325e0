// End tangents and the canonical offset points of a segment: the one
// function every thread uses for endpoint offsets (bit-exact
// watertightness; see crates/stroke/src/cpu/tangent.rs).
//
// twin: crates/stroke/src/cpu/tangent.rs

#import euler/vec2

fn unit_normal(t: vec2<f32>) -> vec2<f32> {
    return perp(normalize_robust(t));
}

// The canonical offset point p + h·n(t): the one function every thread
// uses for endpoint offsets (bit-exact watertightness).
fn offset_point(p: vec2<f32>, t: vec2<f32>, h: f32) -> vec2<f32> {
    let n = unit_normal(t);
    return vec2<f32>(p.x + n.x * h, p.y + n.y * h);
}

// strokex_encode::first_tangent / last_tangent (cpu::tangent's
// start_tangent / end_tangent) on n points.
fn first_tangent(pts: array<vec2<f32>, 4>, n: u32) -> vec2<f32> {
    var p = pts;
    for (var i = 1u; i < n; i++) {
        let d = p[i] - p[0];
        if !is_zero2(d) {
            return d;
        }
    }
    return vec2<f32>(1.0, 0.0);
}

fn last_tangent(pts: array<vec2<f32>, 4>, n: u32) -> vec2<f32> {
    var p = pts;
    if n < 2u {
        return vec2<f32>(1.0, 0.0);
    }
    for (var j = 1u; j < n; j++) {
        let d = p[n - 1u] - p[n - 1u - j];
        if !is_zero2(d) {
            return d;
        }
    }
    return vec2<f32>(1.0, 0.0);
}
