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

// split_tolerance's share of the Euler spiral fit.
const ES_TOL_FRACTION: f32 = 0.05; // rust: crate::euler::ES_TOL_FRACTION

fn offset_interior(pts: array<vec2<f32>, 4>, n_pts: u32, h: f32, tol_local: f32, both: bool,
                   left: ptr<function, Chain>, right: ptr<function, Chain>) {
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
    var fl = fl_new(h, flat_tol);
    var fr = fl_new(-h, flat_tol);
    var it = euler_begin(pts, n_pts, es_tol);
    while euler_next(&it) {
        fl_push(&fl, left, it.seg);
        if both {
            fl_push(&fr, right, it.seg);
        }
    }
    fl_finish(&fl, left);
    if both {
        fl_finish(&fr, right);
    }
}
