// Joins between consecutive segments of a stroked subpath (cpu::join).
//
// twin: crates/stroke/src/cpu/join.rs

#import stroke/arc
#import stroke/tangent

// Join codes of the style flags (strokex_encode::GpuStyle).
const JOIN_BEVEL: u32 = 0u; // rust: strokex_encode::Join::Bevel as u32
const JOIN_MITER: u32 = 1u; // rust: strokex_encode::Join::Miter as u32
const JOIN_MITER_CLIP: u32 = 2u; // rust: strokex_encode::Join::MiterClip as u32
const JOIN_ROUND: u32 = 3u; // rust: strokex_encode::Join::Round as u32

fn miter_within_limit(cos_theta: f32, limit: f32) -> bool {
    let one_plus = 1.0 + cos_theta;
    return one_plus > 0.0 && limit * limit * one_plus >= 2.0;
}

fn emit_join(p0: vec2<f32>, t0: vec2<f32>, p1: vec2<f32>, t1: vec2<f32>, join: u32,
             miter_limit: f32, h: f32, r_dev: f32, tol_dev: f32) {
    let a = offset_point(p0, t0, h);
    let b = offset_point(p1, t1, h);
    let c = offset_point(p0, t0, -h);
    let d = offset_point(p1, t1, -h);
    let u0 = normalize_robust(t0);
    let u1 = normalize_robust(t1);
    let cr = cross2(u0, u1);
    let cos_theta = dot2(u0, u1);
    if cr == 0.0 && cos_theta > 0.0 {
        emit_line(a, b);
        emit_line(d, c);
        return;
    }
    let left_outer = cr <= 0.0;
    var o0 = c;
    var o1 = d;
    var sgn = -1.0;
    if left_outer {
        o0 = a;
        o1 = b;
        sgn = 1.0;
    }
    let v0 = unit_normal(t0) * sgn;
    let v1 = unit_normal(t1) * sgn;
    if left_outer {
        emit_line(d, c);
    } else {
        emit_line(a, b);
    }
    let rev = !left_outer;
    if join == JOIN_MITER || join == JOIN_MITER_CLIP {
        if miter_within_limit(cos_theta, miter_limit) {
            let tip = p0 + (v0 + v1) * (h / (1.0 + cos_theta));
            emit_line_dir(o0, tip, rev);
            emit_line_dir(tip, o1, rev);
        } else if join == JOIN_MITER_CLIP {
            let cos_half = sqrt(max((1.0 + cos_theta) * 0.5, 0.0));
            let sin_half = sqrt(max((1.0 - cos_theta) * 0.5, 0.0));
            if sin_half > 0.0 {
                let len = (miter_limit * h - h * cos_half) / sin_half;
                let q0 = o0 + u0 * len;
                let q1 = o1 + u1 * -len;
                emit_line_dir(o0, q0, rev);
                emit_line_dir(q0, q1, rev);
                emit_line_dir(q1, o1, rev);
            } else {
                emit_line_dir(o0, o1, rev);
            }
        } else {
            emit_line_dir(o0, o1, rev);
        }
    } else if join == JOIN_ROUND {
        let theta = atan2_ieee(abs(cr), cos_theta);
        let n = arc_steps(theta, r_dev, tol_dev);
        let angle = -sgn * theta;
        emit_arc(p0, h, v0, angle, n, o0, o1, rev);
    } else {
        emit_line_dir(o0, o1, rev);
    }
}
