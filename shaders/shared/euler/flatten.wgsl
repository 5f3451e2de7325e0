// Flattening an Euler spiral's parallel curve to lines (euler::flatten,
// §2.1, §4): the vertex plans and the OffsetFlattener (`fl_*`), whose
// vertices go to a Chain. See the Rust docs for the chord rules.
//
// twin: crates/stroke/src/euler/flatten.rs

#import math
#import euler/vec2
#import euler/seg
#import euler/density
#import stroke/arc
#import stroke/emit

const SMALL_HK: f32 = 1e-2;
const FLAT_RANGE: f32 = 1e-3;
const CUSP_PIECE_DOT: f32 = 0.9999;
const MAX_LINES_PER_SEG: u32 = 65536u;
const FLATTEN_SAFETY: f32 = 1.2;
const MAX_SPAN: u32 = 4u;
const PORTION_SAMPLES: f32 = 4.0;
const HALF_TURN_MARGIN: f32 = 1e-3;

// Vertex plans (euler::flatten::Plan): kind 0 Uniform { total = a },
// 1 Spiral { g0 = a, g1 = b, ka, k1, factor = e }, 2 Offset { f0 = a,
// f1 = b, ka, k1, h = e }.

// wgsl-only: the Rust Plan is an enum.
const PLAN_UNIFORM: u32 = 0u;
// wgsl-only: the Rust Plan is an enum.
const PLAN_SPIRAL: u32 = 1u;
// wgsl-only: the Rust Plan is an enum.
const PLAN_OFFSET: u32 = 2u;

struct Plan {
    kind: u32,
    a: f32,
    b: f32,
    ka: f32,
    k1: f32,
    e: f32,
}

fn density(k: f32, h: f32) -> f32 {
    return sqrt(abs(k * (1.0 - h * k)));
}

fn g_of(k: f32) -> f32 {
    return abs(k) * sqrt(abs(k)) * signum(k);
}

fn make_plan(k0: f32, k1: f32, h: f32) -> Plan {
    let ka = k0 - 0.5 * k1;
    let kb = k0 + 0.5 * k1;
    let kmax = max(abs(ka), abs(kb));
    let uniform = Plan(PLAN_UNIFORM, max(max(density(ka, h), density(k0, h)), density(kb, h)),
                       0.0, 0.0, 0.0, 0.0);
    if abs(k1) <= FLAT_RANGE * kmax {
        return uniform;
    }
    let hk = abs(h) * kmax;
    if hk < SMALL_HK {
        return Plan(PLAN_SPIRAL, g_of(ka), g_of(kb), ka, k1, sqrt(1.0 + hk));
    }
    let ua = 2.0 * h * ka - 1.0;
    let ub = 2.0 * h * kb - 1.0;
    if abs(ub - ua) <= FLAT_RANGE * max(max(abs(ua), abs(ub)), 1.0) {
        return uniform;
    }
    return Plan(PLAN_OFFSET, espc_int_exact(ua), espc_int_exact(ub), ka, k1, h);
}

fn plan_integral(p: Plan) -> f32 {
    if p.kind == PLAN_SPIRAL {
        return (2.0 / 3.0) * abs((p.b - p.a) / p.k1) * p.e;
    } else if p.kind == PLAN_OFFSET {
        return abs(p.b - p.a) / (4.0 * abs(p.e) * sqrt(abs(p.e)) * abs(p.k1));
    }
    return p.a;
}

fn plan_param(p: Plan, x: f32) -> f32 {
    if p.kind == PLAN_SPIRAL {
        let g = p.a + (p.b - p.a) * x;
        let c = cbrt_f(abs(g));
        let k = copysign(c * c, g);
        return (k - p.ka) / p.k1;
    } else if p.kind == PLAN_OFFSET {
        let u = espc_int_inv(p.a + (p.b - p.a) * x);
        let k = (u + 1.0) / (2.0 * p.e);
        return (k - p.ka) / p.k1;
    }
    return x;
}

// ---------------------------------------------------------------------------
// The offset flattener (euler::flatten::OffsetFlattener, §2.1, §4): see the
// Rust docs for the chord rules. Its output vertices go to a Chain; every
// fl_* function takes the flattener and its chain.

struct Portion {
    es: EulerSeg,
    plan: Plan,
    total: f32,
    x0: f32,
    x1: f32,
    s0: f32,
    s1: f32,
    end: vec2<f32>,
}

struct Flattener {
    h: f32,
    tol: f32,
    step: f32,
    carry: f32,
    last: vec2<f32>,
    has_prev: bool,
    prev: Portion,
    portions: array<Portion, MAX_SPAN>,
    n_portions: u32,
    open: bool,
    lines: u32,
    round: bool,
}

fn fl_new(h: f32, tol: f32) -> Flattener {
    var f: Flattener;
    f.h = h;
    f.tol = tol;
    f.step = sqrt(8.0 * tol / FLATTEN_SAFETY);
    f.carry = 0.0;
    f.last = vec2<f32>(0.0);
    f.has_prev = false;
    f.n_portions = 0u;
    f.open = false;
    f.lines = 0u;
    f.round = false;
    return f;
}

// The segment's local origin (stroke/curve's offset_interior): vertices are
// computed relative to it and pushed at v + g_origin, as the CPU's closures
// do.
var<private> g_origin: vec2<f32>;

fn fl_vertex(f: ptr<function, Flattener>, ch: ptr<function, Chain>, v: vec2<f32>) {
    chain_push(ch, v + g_origin);
    (*f).last = v;
    (*f).lines += 1u;
}

fn fl_reset(f: ptr<function, Flattener>) {
    (*f).carry = 0.0;
    (*f).n_portions = 0u;
    (*f).open = false;
}

fn fl_split_at_boundaries(f: ptr<function, Flattener>, ch: ptr<function, Chain>) {
    let n = min((*f).n_portions, MAX_SPAN);
    for (var i = 0u; i < n; i++) {
        fl_vertex(f, ch, (*f).portions[i].end);
    }
    fl_reset(f);
}

fn fl_store_prev(f: ptr<function, Flattener>, p: Portion) -> bool {
    if (*f).n_portions >= MAX_SPAN {
        return false;
    }
    (*f).portions[(*f).n_portions] = p;
    (*f).n_portions += 1u;
    return true;
}

// Parallel-curve curvature at s (x) and whether 1 - hκ > 0 there (y > 0).
fn fl_k_h(h: f32, es: EulerSeg, s: f32) -> vec2<f32> {
    if es_is_straight(es) {
        return vec2<f32>(0.0, 1.0);
    }
    let k = es_curvature(es, s);
    let d = 1.0 - h * k;
    return vec2<f32>(k / d, select(0.0, 1.0, d > 0.0));
}

// euler::flatten::range_safety(lo, hi) <= FLATTEN_SAFETY, with the
// infinite cases (a range containing 0, an unbounded ratio) false.
fn range_ok(lo: f32, hi: f32) -> bool {
    var lo_a: f32;
    var hi_a: f32;
    if lo > 0.0 {
        lo_a = lo;
        hi_a = hi;
    } else if hi < 0.0 {
        lo_a = -hi;
        hi_a = -lo;
    } else {
        return false;
    }
    let r = hi_a / lo_a;
    if !is_finite_f(r) {
        return false;
    }
    return 0.5 * (1.0 + sqrt(r)) <= FLATTEN_SAFETY;
}

fn dist_to_segment(p: vec2<f32>, a: vec2<f32>, b: vec2<f32>) -> f32 {
    let ab = b - a;
    let l2 = length_sq(ab);
    var t = 0.0;
    if l2 > 0.0 {
        t = clamp(dot2(p - a, ab) / l2, 0.0, 1.0);
    }
    return length2(p - (a + ab * t));
}

fn fl_portion_at(f: ptr<function, Flattener>, c: Portion, i: u32) -> Portion {
    if i < (*f).n_portions {
        return (*f).portions[i];
    }
    return c;
}

fn fl_chord_ok(f: ptr<function, Flattener>, c: Portion, end: vec2<f32>) -> bool {
    let h = (*f).h;
    let n = min((*f).n_portions, MAX_SPAN) + 1u;
    // By the curvature range (lo/hi start from the first sample instead of
    // ±infinity, which WGSL cannot spell).
    var lo = 0.0;
    var hi = 0.0;
    var first = true;
    var regular = true;
    for (var i = 0u; i < n; i++) {
        let p = fl_portion_at(f, c, i);
        for (var j = 0u; j < 2u; j++) {
            let s = select(p.s1, p.s0, j == 0u);
            let kh = fl_k_h(h, p.es, s);
            if first {
                lo = kh.x;
                hi = kh.x;
                first = false;
            } else {
                lo = min(lo, kh.x);
                hi = max(hi, kh.x);
            }
            regular = regular && kh.y > 0.0;
        }
    }
    if regular && range_ok(lo, hi) {
        return true;
    }
    // Directly.
    var max_gap = 0.0;
    var worst = 0.0;
    let last = (*f).last;
    for (var i = 0u; i < n; i++) {
        let p = fl_portion_at(f, c, i);
        max_gap = max(max_gap, (p.x1 - p.x0) * p.total / PORTION_SAMPLES);
        for (var k = 1u; k < 4u; k++) {
            let x = p.x0 + (p.x1 - p.x0) * (f32(k) / PORTION_SAMPLES);
            let q = es_eval_offset(p.es, plan_param(p.plan, clamp(x, 0.0, 1.0)), h);
            worst = max(worst, dist_to_segment(q, last, end));
        }
        worst = max(worst, dist_to_segment(p.end, last, end));
    }
    let margin = FLATTEN_SAFETY * max_gap * max_gap / 8.0;
    return worst <= (*f).tol - margin;
}

// Round the corner at c from a (emitted) to b (emitted last).
// OffsetFlattener::turn: round the corner at c from a (emitted) to b
// (emitted last); `inner_arc`: the inner side goes round too; `disc`: the
// outer side adds a whole turn. Near a half turn both sides go round the
// front and the left side (h > 0) adds a whole turn.
fn fl_turn(f: ptr<function, Flattener>, ch: ptr<function, Chain>, c: vec2<f32>, a: vec2<f32>,
           b: vec2<f32>, t_in: vec2<f32>, inner_arc: bool, disc: bool) {
    let va = a - c;
    let vb = b - c;
    var angle = atan2_ieee(cross2(va, vb), dot2(va, vb));
    let r = abs((*f).h);
    var looped = false;
    let near_half_turn = abs(angle) > PI - HALF_TURN_MARGIN;
    if near_half_turn {
        let toward_front = dot2(perp(va), t_in) >= 0.0;
        var turn = abs(angle);
        if (*f).h > 0.0 {
            turn = abs(angle) + TAU;
        }
        if toward_front {
            angle = turn;
        } else {
            angle = -turn;
        }
    } else {
        let mid = cmul(va, from_angle(0.5 * angle));
        if dot2(mid, t_in) < 0.0 {
            if !inner_arc {
                fl_vertex(f, ch, b);
                return;
            }
        } else if disc {
            looped = true;
            angle += select(-TAU, TAU, angle >= 0.0);
        }
    }
    let n = arc_steps(abs(angle), r, (*f).tol);
    // With the disc: the circumscribed polygon (see the CPU).
    var grow = 1.0;
    if looped {
        grow = 1.0 / from_angle(0.5 * angle / f32(n)).x;
    }
    for (var i = 1u; i < n; i++) {
        let v = c + cmul(va, from_angle(angle * (f32(i) / f32(n)))) * grow;
        fl_vertex(f, ch, v);
    }
    fl_vertex(f, ch, b);
}

// OffsetFlattener::corner: both sides round, the disc under a round pen.
fn fl_corner(f: ptr<function, Flattener>, ch: ptr<function, Chain>, c: vec2<f32>, a: vec2<f32>,
             b: vec2<f32>, t_in: vec2<f32>) {
    fl_turn(f, ch, c, a, b, t_in, true, (*f).round);
}

// OffsetFlattener::end_fan: the fan at a source segment's end.
fn fl_end_fan(f: ptr<function, Flattener>, ch: ptr<function, Chain>, c: vec2<f32>, a: vec2<f32>,
              b: vec2<f32>, t_in: vec2<f32>, round: bool) {
    (*f).last = a;
    fl_turn(f, ch, c, a, b, t_in, true, round);
}

fn fl_cusp_piece(f: ptr<function, Flattener>, ch: ptr<function, Chain>, es: EulerSeg,
                 start: vec2<f32>) {
    let h = (*f).h;
    if !(*f).has_prev {
        (*f).last = start;
    } else {
        var p = (*f).prev;
        let prev_end = es_eval_offset(p.es, 1.0, h);
        if ne2(start, prev_end) {
            fl_split_at_boundaries(f, ch);
            fl_vertex(f, ch, prev_end);
            fl_corner(f, ch, es.p0, prev_end, start, p.es.tan1);
        } else if (*f).open {
            p.end = prev_end;
            _ = fl_store_prev(f, p);
            fl_split_at_boundaries(f, ch);
            if ne2((*f).last, start) {
                fl_vertex(f, ch, start);
            }
        }
    }
    let turned = es.p0 + perp(es.tan1) * h;
    fl_corner(f, ch, es.p0, start, turned, es.tan0);
    let end = es_eval_offset(es, 1.0, h);
    fl_vertex(f, ch, end);
    fl_reset(f);
    (*f).has_prev = true;
    (*f).prev = Portion(es, Plan(PLAN_UNIFORM, 0.0, 0.0, 0.0, 0.0, 0.0), 0.0, 1.0, 1.0, 1.0, 1.0,
                        end);
}

fn head_portion(es: EulerSeg, plan: Plan, total: f32, x1: f32, s1: f32, end: vec2<f32>) -> Portion {
    return Portion(es, plan, total, 0.0, x1, 0.0, s1, end);
}

// OffsetFlattener::push: add the next spiral of the chain.
fn fl_push(f: ptr<function, Flattener>, ch: ptr<function, Chain>, es: EulerSeg) {
    let h = (*f).h;
    let len = es_arc_length(es);
    let curved = !es_is_straight(es) && len > 0.0;
    let plan = make_plan(es.k0, es.k1, select(0.0, h / len, curved));
    var total = 0.0;
    if curved {
        total = plan_integral(plan) * sqrt(len);
    }
    if !(total > 0.0 && is_finite_f(total)) {
        total = 0.0;
    }
    let start = es_eval_offset(es, 0.0, h);
    let step = (*f).step;
    if !curved && dot2(es.tan0, es.tan1) < CUSP_PIECE_DOT {
        fl_cusp_piece(f, ch, es, start);
        return;
    }
    var first = step;
    if (*f).has_prev {
        let p = (*f).prev;
        let prev_end = es_eval_offset(p.es, 1.0, h);
        if ne2(start, prev_end) {
            fl_split_at_boundaries(f, ch);
            fl_vertex(f, ch, prev_end);
            fl_corner(f, ch, es.p0, prev_end, start, p.es.tan1);
            fl_reset(f);
        } else if (*f).open {
            var whole_prev = p;
            whole_prev.x1 = 1.0;
            whole_prev.s1 = 1.0;
            whole_prev.end = prev_end;
            if !fl_store_prev(f, whole_prev) {
                fl_split_at_boundaries(f, ch);
                fl_vertex(f, ch, prev_end);
                fl_reset(f);
            } else if (*f).carry + total < step {
                (*f).carry += total;
                (*f).prev = head_portion(es, plan, total, 0.0, 0.0, start);
                return;
            } else {
                let into = step - (*f).carry;
                let x1 = into / total;
                let s1 = plan_param(plan, x1);
                let end = es_eval_offset(es, s1, h);
                if fl_chord_ok(f, head_portion(es, plan, total, x1, s1, end), end) {
                    first = into;
                } else {
                    fl_split_at_boundaries(f, ch);
                }
            }
        }
    } else {
        (*f).last = start;
    }
    if first >= total {
        (*f).carry += total;
        (*f).open = true;
        (*f).has_prev = true;
        (*f).prev = head_portion(es, plan, total, 0.0, 0.0, start);
        return;
    }
    let n_f = floor((total - first) / step) + 1.0;
    var n = MAX_LINES_PER_SEG;
    if n_f < f32(MAX_LINES_PER_SEG) {
        n = u32(n_f);
    }
    var last_s = 0.0;
    var at = first;
    for (var j = 0u; j < n; j++) {
        let x = (first + f32(j) * step) / total;
        if !(x < 1.0) {
            break;
        }
        at = first + f32(j) * step;
        let s = clamp(plan_param(plan, x), last_s, 1.0);
        last_s = s;
        fl_vertex(f, ch, es_eval_offset(es, s, h));
    }
    fl_reset(f);
    (*f).carry = clamp(total - at, 0.0, step);
    (*f).open = true;
    (*f).has_prev = true;
    var p = head_portion(es, plan, total, 1.0, 1.0, start);
    p.x0 = min(at / total, 1.0);
    p.s0 = last_s;
    (*f).prev = p;
}

// OffsetFlattener::finish: the end vertex of the last spiral.
fn fl_finish(f: ptr<function, Flattener>, ch: ptr<function, Chain>) {
    if (*f).has_prev {
        let p = (*f).prev;
        (*f).has_prev = false;
        let end = es_eval_offset(p.es, 1.0, (*f).h);
        if (*f).open && (*f).n_portions > 0u {
            var tail = p;
            tail.x1 = 1.0;
            tail.s1 = 1.0;
            tail.end = end;
            if !fl_chord_ok(f, tail, end) {
                fl_split_at_boundaries(f, ch);
            }
        }
        fl_vertex(f, ch, end);
    }
}
