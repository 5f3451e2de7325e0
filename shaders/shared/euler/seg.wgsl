// Euler spiral segments (euler::seg): `es_*` are the EulerSeg methods.
//
// twin: crates/stroke/src/euler/seg.rs

#import math
#import euler/vec2
#import euler/integral
#import euler/hermite

const MIN_CHORD_RATIO: f32 = 0.05;

struct EulerSeg {
    p0: vec2<f32>,
    p1: vec2<f32>,
    tan0: vec2<f32>,
    tan1: vec2<f32>,
    th0: f32,
    th1: f32,
    k0: f32,
    k1: f32,
    c: f32,
    frame: vec2<f32>,
    t0: f32,
    t1: f32,
}

fn es_straight(p0: vec2<f32>, p1: vec2<f32>, tan0: vec2<f32>, tan1: vec2<f32>, t0: f32,
               t1: f32) -> EulerSeg {
    return EulerSeg(p0, p1, tan0, tan1, 0.0, 0.0, 0.0, 0.0, 0.0, p1 - p0, t0, t1);
}

fn es_line(p0: vec2<f32>, p1: vec2<f32>, t0: f32, t1: f32) -> EulerSeg {
    let chord = p1 - p0;
    let len = length2(chord);
    var tan = vec2<f32>(1.0, 0.0);
    if len > 0.0 {
        tan = chord * (1.0 / len);
    }
    return es_straight(p0, p1, tan, tan, t0, t1);
}

fn es_from_tangents(p0: vec2<f32>, p1: vec2<f32>, tan0: vec2<f32>, tan1: vec2<f32>, t0: f32,
                    t1: f32) -> EulerSeg {
    let chord = p1 - p0;
    let th0 = -atan2_ieee(cross2(chord, tan0), dot2(chord, tan0));
    let th1 = atan2_ieee(cross2(chord, tan1), dot2(chord, tan1));
    if length_sq(chord) == 0.0 || (th0 == 0.0 && th1 == 0.0) {
        var s = es_straight(p0, p1, tan0, tan1, t0, t1);
        s.th0 = th0;
        s.th1 = th1;
        return s;
    }
    let kc = hermite_from_angles(th0, th1);
    let k0 = kc.x;
    let k1 = kc.y;
    let c = kc.z;
    let v = spiral_integral(c, k0, k1, -0.5, 0.5);
    let v2 = length_sq(v);
    if is_nan_f(v2) || v2 < MIN_CHORD_RATIO * MIN_CHORD_RATIO {
        var s = es_straight(p0, p1, tan0, tan1, t0, t1);
        s.th0 = th0;
        s.th1 = th1;
        return s;
    }
    return EulerSeg(p0, p1, tan0, tan1, th0, th1, k0, k1, c, cmul_conj(chord, v) * (1.0 / v2),
                    t0, t1);
}

fn es_is_straight(es: EulerSeg) -> bool {
    return es.k0 == 0.0 && es.k1 == 0.0;
}

fn es_arc_length(es: EulerSeg) -> f32 {
    return length2(es.frame);
}

fn es_curvature(es: EulerSeg, s: f32) -> f32 {
    let len = es_arc_length(es);
    if len > 0.0 {
        return (es.k0 + es.k1 * (s - 0.5)) / len;
    }
    return 0.0;
}

fn es_eval(es: EulerSeg, s: f32) -> vec2<f32> {
    if s <= 0.0 {
        return es.p0;
    }
    if s >= 1.0 {
        return es.p1;
    }
    if es_is_straight(es) {
        // Vec2::lerp
        return es.p0 + (es.p1 - es.p0) * s;
    }
    let i = spiral_integral(es.c, es.k0, es.k1, -0.5, s - 0.5);
    return es.p0 + cmul(es.frame, i);
}

fn es_tangent(es: EulerSeg, s: f32) -> vec2<f32> {
    if s <= 0.0 {
        return es.tan0;
    }
    if s >= 1.0 {
        return es.tan1;
    }
    let len = length2(es.frame);
    if len == 0.0 {
        return es.tan0;
    }
    let th = es.c + (s - 0.5) * (es.k0 + 0.5 * es.k1 * (s - 0.5));
    return cmul(es.frame * (1.0 / len), from_angle(th));
}

fn es_eval_offset(es: EulerSeg, s: f32, h: f32) -> vec2<f32> {
    return es_eval(es, s) + perp(es_tangent(es, s)) * h;
}
