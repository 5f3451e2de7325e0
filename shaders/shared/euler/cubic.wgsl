// Source segments to Euler spirals (euler::cubic, §7): the §7.1 estimate,
// the §7.3 subdivision stack and the §7.4 perturbed derivatives. The CPU's
// `for_each_euler` calls back for each spiral; here `euler_next` hands out
// one spiral per call from the state `EulerIter`, the same loop unrolled at
// its accept points.
//
// twin: crates/stroke/src/euler/cubic.rs

#import math
#import euler/vec2
#import euler/seg
#import euler/hermite

const MAX_DEPTH: u32 = 16u;
const DERIV_THRESH: f32 = 1e-4;
const DERIV_EPS: f32 = 1e-3;
const MIN_CHORD_FRAC: f32 = 1e-5;
const ESTIMATE_SAFETY: f32 = 1.25;
const CHORD_TO_ARC_MAX: f32 = 1.55;
const FIT_SIGMA5: f32 = 4.6255e-6;
const FIT_SIGMA2_DELTA: f32 = 7.5e-3;
const AREA_WEIGHT: f32 = 1.55;
const IMBALANCE_SIGMA: f32 = 0.005;
const IMBALANCE_DELTA: f32 = 0.07;
const FIT_AREA_FACTOR: f32 = 0.15;
// Hard cap on the subdivision loop: 2^MAX_DEPTH accepted pieces and one
// fewer subdivisions, so the CPU loop never exceeds 2^17 iterations.
// wgsl-only: the CPU loop is bounded by its stack arithmetic alone.
const MAX_EULER_ITERS: u32 = 262144u;

struct Cubic {
    c0: vec2<f32>,
    c1: vec2<f32>,
    c2: vec2<f32>,
    c3: vec2<f32>,
}

fn eval_cubic(c: Cubic, t: f32) -> vec2<f32> {
    if t <= 0.0 {
        return c.c0;
    }
    if t >= 1.0 {
        return c.c3;
    }
    let mt = 1.0 - t;
    return c.c0 * (mt * mt * mt) + (c.c1 * (mt * mt * 3.0) + (c.c2 * (mt * 3.0) + c.c3 * t) * t) * t;
}

fn deriv_cubic(c: Cubic, t: f32) -> vec2<f32> {
    let mt = 1.0 - t;
    let d0 = c.c1 - c.c0;
    let d1 = c.c2 - c.c1;
    let d2 = c.c3 - c.c2;
    return (d0 * (mt * mt) + d1 * (2.0 * mt * t) + d2 * (t * t)) * 3.0;
}

struct TanMag {
    tan: vec2<f32>,
    mag: f32,
}

fn tangent_at(c: Cubic, t: f32, dir: f32, thresh: f32) -> TanMag {
    let d = deriv_cubic(c, t);
    let mag = length2(d);
    if mag >= thresh {
        return TanMag(d * (1.0 / mag), mag);
    }
    var tp = t + dir * DERIV_EPS;
    if !(tp >= 0.0 && tp <= 1.0) {
        tp = t - dir * DERIV_EPS;
    }
    let dp = deriv_cubic(c, tp);
    let lp = length2(dp);
    if lp >= thresh {
        return TanMag(dp * (1.0 / lp), mag);
    }
    var cands: array<vec2<f32>, 3>;
    if t < 0.5 {
        cands = array<vec2<f32>, 3>(c.c1 - c.c0, c.c2 - c.c0, c.c3 - c.c0);
    } else {
        cands = array<vec2<f32>, 3>(c.c3 - c.c2, c.c3 - c.c1, c.c3 - c.c0);
    }
    for (var i = 0u; i < 3u; i++) {
        let v = cands[i];
        let l = length2(v);
        if l > 0.0 {
            return TanMag(v * (1.0 / l), mag);
        }
    }
    return TanMag(vec2<f32>(1.0, 0.0), mag);
}

fn fit_area(d0: f32, d1: f32, th0: f32, th1: f32) -> f32 {
    return FIT_AREA_FACTOR * (2.0 * d0 * sin(th0) + 2.0 * d1 * sin(th1) - d0 * d1 * sin(th0 + th1));
}

fn es_fit_error_normalized(th0: f32, th1: f32, d0: f32, d1: f32) -> f32 {
    let s = abs(th0 + th1);
    let dd = abs(th1 - th0);
    // s.powi(5) as Rust lowers it: s · (s²)².
    let s2 = s * s;
    let s5 = s * (s2 * s2);
    let fit = FIT_SIGMA5 * s5 + FIT_SIGMA2_DELTA * s * s * dd;
    let db0 = 2.0 / (3.0 * (1.0 + cos(th0)));
    let db1 = 2.0 / (3.0 * (1.0 + cos(th1)));
    let area = AREA_WEIGHT * abs(fit_area(d0, d1, th0, th1) - fit_area(db0, db1, th0, th1));
    let imb = (IMBALANCE_SIGMA * s + IMBALANCE_DELTA * dd) * hypot_f(db0 - d0, db1 - d1);
    return fit + area + imb;
}

// runs_back: the piece's projection onto its chord turns back somewhere.
fn runs_back(chord: vec2<f32>, e0: vec2<f32>, e1: vec2<f32>, e2: vec2<f32>) -> bool {
    let b = dot2(e1, chord);
    return b < 0.0 && b * b > dot2(e0, chord) * dot2(e2, chord);
}

fn hermite_ok(th0: f32, th1: f32) -> bool {
    return abs(th0) <= ANGLE_FIT_MAX && abs(th1) <= ANGLE_FIT_MAX;
}

// for_each_euler: the state of one segment's conversion. `kind` 0 hands out
// the one straight spiral of a line or of a point-like curve, 1 runs the
// subdivision stack, 2 is done.
struct EulerIter {
    c: Cubic,
    tol: f32,
    thresh: f32,
    depth: u32,
    k: u32,
    iters: u32,
    kind: u32,
    seg: EulerSeg,
}

// The conversion of a segment of n_pts points (line 2, quad 3, cubic 4) at
// tolerance `tol`; the caller has checked the tolerance and the points.
fn euler_begin(pts: array<vec2<f32>, 4>, n_pts: u32, tol: f32) -> EulerIter {
    var it: EulerIter;
    it.tol = tol;
    it.depth = 0u;
    it.k = 0u;
    it.iters = 0u;
    if n_pts == 2u {
        it.c = Cubic(pts[0], pts[0], pts[1], pts[1]);
        it.kind = 0u;
        return it;
    }
    if n_pts == 3u {
        // Degree elevation is exact: the quad is this cubic.
        let p0 = pts[0];
        let p1 = pts[1];
        let p2 = pts[2];
        it.c = Cubic(p0, p0 + (p1 - p0) * (2.0 / 3.0), p2 + (p1 - p2) * (2.0 / 3.0), p2);
    } else {
        it.c = Cubic(pts[0], pts[1], pts[2], pts[3]);
    }
    let c = it.c;
    let poly = length2(c.c1 - c.c0) + length2(c.c2 - c.c1) + length2(c.c3 - c.c2);
    if poly == 0.0 {
        it.kind = 0u;
    } else {
        it.kind = 1u;
        it.thresh = DERIV_THRESH * 3.0 * poly;
    }
    return it;
}

// The next spiral into (*it).seg; false when there is none left.
fn euler_next(it: ptr<function, EulerIter>) -> bool {
    if (*it).kind == 0u {
        (*it).seg = es_line((*it).c.c0, (*it).c.c3, 0.0, 1.0);
        (*it).kind = 2u;
        return true;
    }
    if (*it).kind != 1u {
        return false;
    }
    let c = (*it).c;
    let thresh = (*it).thresh;
    while (*it).iters < MAX_EULER_ITERS {
        (*it).iters += 1u;
        let depth = (*it).depth;
        let k = (*it).k;
        // 2^-depth, exactly.
        let dt = ldexp(1.0, -i32(depth));
        let t0 = f32(k) * dt;
        let t1 = f32(k + 1u) * dt;
        let q0 = eval_cubic(c, t0);
        let q3 = eval_cubic(c, t1);
        let tm0 = tangent_at(c, t0, 1.0, thresh);
        let tm1 = tangent_at(c, t1, -1.0, thresh);
        let tan0 = tm0.tan;
        let tan1 = tm1.tan;
        let arm0 = tm0.mag * dt * (1.0 / 3.0);
        let arm1 = tm1.mag * dt * (1.0 / 3.0);
        let q1 = q0 + tan0 * arm0;
        let q2 = q3 - tan1 * arm1;
        let hull = arm0 + length2(q2 - q1) + arm1;
        let chord = q3 - q0;
        let cl = length2(chord);
        let th0 = -atan2_ieee(cross2(chord, tan0), dot2(chord, tan0));
        let th1 = atan2_ieee(cross2(chord, tan1), dot2(chord, tan1));
        let trusted = cl > MIN_CHORD_FRAC * hull && abs(th0) <= ANGLE_FIT_MAX
            && abs(th1) <= ANGLE_FIT_MAX && !runs_back(chord, q1 - q0, q2 - q1, q3 - q2);
        let bound = hull + cl * CHORD_TO_ARC_MAX;
        var err = hull;
        if trusted {
            err = min(ESTIMATE_SAFETY * es_fit_error_normalized(th0, th1, arm0 / cl, arm1 / cl)
                      * cl, bound);
        }
        if err <= (*it).tol || depth >= MAX_DEPTH {
            if trusted || hermite_ok(th0, th1) {
                (*it).seg = es_from_tangents(q0, q3, tan0, tan1, t0, t1);
            } else {
                (*it).seg = es_line(q0, q3, t0, t1);
                (*it).seg.tan0 = tan0;
                (*it).seg.tan1 = tan1;
            }
            let k1 = k + 1u;
            let tz = min(countTrailingZeros(k1), depth);
            (*it).k = k1 >> tz;
            (*it).depth = depth - tz;
            if (*it).depth == 0u {
                (*it).kind = 2u;
            }
            return true;
        }
        (*it).k = k * 2u;
        (*it).depth = depth + 1u;
    }
    (*it).kind = 2u;
    return false;
}
