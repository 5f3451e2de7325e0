// The offset curves of one segment (cpu::curve): the segment becomes Euler
// spirals (euler/cubic's iterator, the CPU's for_each_euler) and each
// spiral goes into the flattener of each side. `both`: offsets h into
// `left` and -h into `right` (strokes); otherwise offset h into `left` only
// (fills, h = 0). `CURVES` is the kernel's pipeline-overridable constant.
//
// twin: crates/stroke/src/cpu/curve.rs

#import math
#import euler/cubic
#import euler/flatten
#import stroke/emit
#import stroke/tangent

// split_tolerance's share of the Euler spiral fit.
const ES_TOL_FRACTION: f32 = 0.05; // rust: crate::euler::ES_TOL_FRACTION

// FAN_GAP of cpu::curve: an end fan where the offsets are further apart.
const FAN_GAP: f32 = 0.05; // rust: crate::cpu::curve::FAN_GAP

// cpu::curve::fan_needed.
fn fan_needed(t: vec2<f32>, u: vec2<f32>, h: f32, gap: f32) -> bool {
    let c = cross2(t, u);
    return !(dot2(t, u) > 0.0) || h * h * (c * c) > 0.5 * (gap * gap) * dot2(t, t);
}

// The segment is converted relative to its first point (cpu::curve,
// "Local origin"); `ends` are the canonical end tangents (strokes), `round`
// whether the pen is round at each end.
fn offset_interior(pts: array<vec2<f32>, 4>, n_pts: u32, h: f32, tol_local: f32, both: bool,
                   left: ptr<function, Chain>, right: ptr<function, Chain>,
                   t_first: vec2<f32>, t_last: vec2<f32>, round0: bool, round1: bool) {
    if n_pts == 2u || !CURVES {
        return;
    }
    let es_tol = tol_local * ES_TOL_FRACTION;
    let flat_tol = tol_local * (1.0 - ES_TOL_FRACTION);
    // check_tol: the CPU fails the scene on a non-positive tolerance; the
    // thread draws no interior vertices instead.
    if !(es_tol > 0.0 && flat_tol > 0.0) || !is_finite_f(tol_local) {
        return;
    }
    let o = pts[0];
    var q: array<vec2<f32>, 4>;
    for (var i = 0u; i < n_pts; i++) {
        q[i] = pts[i] - o;
    }
    g_origin = o;
    var fl = fl_new(h, flat_tol);
    var fr = fl_new(-h, flat_tol);
    fl.round = round0 || round1;
    fr.round = round0 || round1;
    let gap = FAN_GAP * flat_tol;
    var first = true;
    var tan_end = vec2<f32>(0.0);
    var it = euler_begin(q, n_pts, es_tol);
    while euler_next(&it) {
        if both && first {
            first = false;
            if fan_needed(t_first, it.seg.tan0, h, gap) {
                let z = vec2<f32>(0.0);
                fl_end_fan(&fl, left, z, offset_point(z, t_first, h),
                           es_eval_offset(it.seg, 0.0, h), t_first, round0);
                fl_end_fan(&fr, right, z, offset_point(z, t_first, -h),
                           es_eval_offset(it.seg, 0.0, -h), t_first, round0);
            }
        }
        fl_push(&fl, left, it.seg);
        if both {
            fl_push(&fr, right, it.seg);
        }
        tan_end = it.seg.tan1;
    }
    fl_finish(&fl, left);
    if both {
        fl_finish(&fr, right);
        if fan_needed(t_last, tan_end, h, gap) {
            let p3 = q[n_pts - 1u];
            let nrm = unit_normal(tan_end);
            fl_end_fan(&fl, left, p3, p3 + nrm * h, offset_point(p3, t_last, h), tan_end, round1);
            fl_end_fan(&fr, right, p3, p3 + nrm * (-h), offset_point(p3, t_last, -h), tan_end,
                       round1);
        }
    }
    g_origin = vec2<f32>(0.0);
}
