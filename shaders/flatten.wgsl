// The flatten kernel of strokex: one thread per path tag (Levien & Uguray
// 2024, "GPU-friendly Stroke Expansion", §8.1, Algorithm 1), writing device
// space line soup through an atomic bump counter.
//
// This is a line-for-line port of the CPU twin, `strokex_stroke::cpu::flatten::
// flatten_segment` and everything it calls:
//   * crates/stroke/src/euler/      spiral integral (§3), Hermite fit (§7.2),
//                                   cubic -> Euler spirals (§7, §7.1 estimate,
//                                   §7.3 stack, §7.4 cusps), density (§4.2,
//                                   §4.3) and the OffsetFlattener (§2.1, §4);
//   * crates/stroke/src/cpu/        chains and emission, canonical offset
//                                   points and tangents, joins, caps, arcs.
// Function names follow the Rust ones (`es_*` = EulerSeg methods, `fl_*` =
// OffsetFlattener methods, `chain_*` = Chain). The arithmetic is written in
// the same order as the Rust code, operation by operation, so that f32
// results match up to the transcendental functions. Measured on lavapipe
// against Rust (glibc 2.36): +, -, ×, ÷ and sqrt are bit-identical, sin and
// cos within 1 ulp, acosh 3 ulp; the builtin atan2 (300 ulp) and asin
// (3800 ulp) are replaced by software versions (below) within 2 and 1 ulp.
// The remaining ulps move some vertices by up to a flattening step (vertex
// placement is discontinuous in its inputs: the CPU moves as much when its
// tolerance moves by one ulp), rarely the line count (tests/gpu_flatten.rs).
// Dashing (CPU only, `cpu::dash`) happens before this kernel, and the tag
// monoids come in already scanned (`shaders/pathtag_scan.wgsl`).
//
// WGSL has no recursion, closures or f64:
//   * the CPU's callbacks (for_each_euler -> OffsetFlattener::push -> Chain
//     ::push -> Emitter::line) are a loop whose body calls the flattener
//     with explicit pointers to its state and to its output chain;
//   * Option<T> is a flag beside a T; enums are a `kind` word;
//   * every loop has a hard iteration cap, the CPU's own bounds:
//     2^MAX_DEPTH spirals per segment, MAX_LINES_PER_SEG lines per spiral,
//     MAX_ARC_STEPS chords per arc, MAX_PIECES quadrature pieces;
//   * `Transform::max_scale` is computed in f64 on the CPU; here it uses
//     the cancellation-free f32 form (see `max_scale`), within a few ulp.
// Non-finite tests use the bit pattern (exponent all ones), not `x != x`,
// which a compiler may fold away.
//
// Bindings (group 0); layouts shared with the Rust host
// (`strokex_stroke::gpu::flatten`, `strokex_stroke::gpu::streams`):
//
// | binding | WGSL                                      | content |
// |---------|-------------------------------------------|---------|
// | 0 | var<uniform> config: Config                 | Config { n_tags, line_capacity: u32, tol: f32, _pad: u32 }, 16 bytes |
// | 1 | var<storage, read> tags: array<u32>         | one tag per u32 (the u8 PathTag zero-extended) |
// | 2 | var<storage, read> monoids: array<TagMonoid>| exclusive prefix; TagMonoid { trans_ix, pathseg_offset, style_ix, path_ix, subpath_ix: u32 }, 20 bytes |
// | 3 | var<storage, read> path_data: array<vec2<f32>> | points (local coordinates) |
// | 4 | var<storage, read> transforms: array<f32>   | 6 f32 per transform [a b c d e f] |
// | 5 | var<storage, read> styles: array<Style>     | GpuStyle: { flags: u32, line_width: f32, miter_limit: f32, reserved: u32 }, 16 bytes |
// | 6 | var<storage, read_write> lines: array<Line> | Line { path_ix: u32, x0, y0, x1, y1: f32 }, 20 bytes = strokex_stroke::Line |
// | 7 | var<storage, read_write> bump: Bump         | Bump { lines: atomic<u32> }: lines wanted, counted past capacity |
//
// `config.tol` is the device tolerance after the host's MIN_TOLERANCE
// clamp. Style flags: bit 0 stroke; bit 1 even-odd; bits 2-3 join (bevel,
// miter, miter-clip, round); bits 4-5 start cap, 6-7 end cap (butt, square,
// round). Tag bits: see crates/encode/src/tag.rs.
//
// Pipeline-overridable constants (the host picks them from the scene):
// STROKES = false skips all stroke code (offsets, joins, caps); CURVES =
// false (every tag a line) skips the Euler spiral conversion.

struct Config {
    n_tags: u32,
    line_capacity: u32,
    tol: f32,
    _pad: u32,
}

struct TagMonoid {
    trans_ix: u32,
    pathseg_offset: u32,
    style_ix: u32,
    path_ix: u32,
    subpath_ix: u32,
}

struct Style {
    flags: u32,
    line_width: f32,
    miter_limit: f32,
    reserved: u32,
}

struct Line {
    path_ix: u32,
    x0: f32,
    y0: f32,
    x1: f32,
    y1: f32,
}

struct Bump {
    lines: atomic<u32>,
}

@group(0) @binding(0) var<uniform> config: Config;
@group(0) @binding(1) var<storage, read> tags: array<u32>;
@group(0) @binding(2) var<storage, read> monoids: array<TagMonoid>;
@group(0) @binding(3) var<storage, read> path_data: array<vec2<f32>>;
@group(0) @binding(4) var<storage, read> transforms: array<f32>;
@group(0) @binding(5) var<storage, read> styles: array<Style>;
@group(0) @binding(6) var<storage, read_write> lines: array<Line>;
@group(0) @binding(7) var<storage, read_write> bump: Bump;

override STROKES: bool = true;
override CURVES: bool = true;

// ---------------------------------------------------------------------------
// Constants (same values as the Rust ones, all typed f32 so that constant
// expressions round like Rust's f32 arithmetic).

const PI: f32 = 3.14159265358979323846;
const FRAC_PI_4: f32 = 0.785398163397448309616;
const F32_EPSILON: f32 = 1.1920929e-7;

// Tag bits (crates/encode/src/tag.rs).
const TAG_COUNT_MASK: u32 = 3u;
const TAG_SUBPATH_END: u32 = 4u;
const TAG_PATH_END: u32 = 16u;
const TAG_TRANSFORM: u32 = 32u;
const TAG_STYLE: u32 = 64u;
const TAG_CLOSED: u32 = 128u;

const STYLE_STROKE: u32 = 1u;
const JOIN_BEVEL: u32 = 0u;
const JOIN_MITER: u32 = 1u;
const JOIN_MITER_CLIP: u32 = 2u;
const JOIN_ROUND: u32 = 3u;
const CAP_BUTT: u32 = 0u;
const CAP_SQUARE: u32 = 1u;
const CAP_ROUND: u32 = 2u;

// cpu::flatten
const MIN_SCALE: f32 = 1e-12;
const REL_PRECISION: f32 = 1e-6;
// cpu::arc
const MAX_ARC_STEPS: u32 = 8192u;
// euler::mod
const ES_TOL_FRACTION: f32 = 0.05;
// euler::seg
const MIN_CHORD_RATIO: f32 = 0.05;
// euler::integral
const MAX_PHASE_PER_PIECE: f32 = 1.0;
const MAX_PIECES: f32 = 16.0;
const GL_X0: f32 = -0.90617985;
const GL_X1: f32 = -0.5384693;
const GL_X3: f32 = 0.5384693;
const GL_X4: f32 = 0.90617985;
const GL_W0: f32 = 0.23692688;
const GL_W1: f32 = 0.47862867;
const GL_W2: f32 = 0.5688889;
// euler::hermite
const ANGLE_FIT_MAX: f32 = 1.5;
const K10: f32 = 5.9999995;
const K11: f32 = -0.10000782;
const K12: f32 = -0.0142814005;
const K13: f32 = -0.00070677005;
const K14: f32 = 0.00023156448;
const K15: f32 = -9.468556e-5;
const K16: f32 = -9.486319e-6;
const K17: f32 = 7.101771e-5;
const K18: f32 = 1.879262e-5;
const K19: f32 = 5.7427343e-7;
// euler::cubic
const MAX_DEPTH: u32 = 16u;
const DERIV_THRESH: f32 = 1e-4;
const DERIV_EPS: f32 = 1e-3;
const MIN_CHORD_FRAC: f32 = 1e-5;
const ESTIMATE_SAFETY: f32 = 1.25;
const CHORD_TO_ARC_MAX: f32 = 1.55;
// Hard cap on the subdivision loop: 2^MAX_DEPTH accepted pieces and one
// fewer subdivisions, so the CPU loop never exceeds 2^17 iterations.
const MAX_EULER_ITERS: u32 = 262144u;
// euler::density
const C1: f32 = 1.0976992;
const C2: f32 = 0.9148118;
const C3: f32 = 0.16145779;
const SQRT83: f32 = 0.94280904;
const X1: f32 = 0.8;
const X2: f32 = 1.25;
const X3: f32 = 2.1;
// euler::flatten
const SMALL_HK: f32 = 1e-2;
const FLAT_RANGE: f32 = 1e-3;
const CUSP_PIECE_DOT: f32 = 0.9999;
const MAX_LINES_PER_SEG: u32 = 65536u;
const FLATTEN_SAFETY: f32 = 1.2;
const MAX_SPAN: u32 = 4u;
const PORTION_SAMPLES: f32 = 4.0;

// The bump counter stops counting here, so that it can never wrap: the host
// reads a count this large as "too many lines".
const BUMP_SATURATE: u32 = 0x80000000u;

// ---------------------------------------------------------------------------
// Scalar helpers: IEEE semantics the CPU code relies on.

fn is_finite_f(x: f32) -> bool {
    return (bitcast<u32>(x) & 0x7f800000u) != 0x7f800000u;
}

fn is_nan_f(x: f32) -> bool {
    let b = bitcast<u32>(x);
    return (b & 0x7f800000u) == 0x7f800000u && (b & 0x007fffffu) != 0u;
}

fn sign_bit(x: f32) -> bool {
    return (bitcast<u32>(x) & 0x80000000u) != 0u;
}

// f32::copysign.
fn copysign(x: f32, s: f32) -> f32 {
    return bitcast<f32>((bitcast<u32>(x) & 0x7fffffffu) | (bitcast<u32>(s) & 0x80000000u));
}

// f32::signum: ±1 by the sign bit (WGSL's sign(0) would be 0).
fn signum(x: f32) -> f32 {
    return select(1.0, -1.0, sign_bit(x));
}

// Inverse trigonometric functions in software. The device's atan2 and
// asin are far less accurate than Rust's libm (lavapipe: up to 300 ulp for
// atan2 and 3800 ulp for asin near 1; Vulkan only requires 4096 ulp), and
// these angles drive the Hermite fit, the §7.1 error estimate and the arc
// step counts, so they are computed from +, -, ×, ÷ and sqrt, which the
// device rounds correctly: ports of musl's atanf / atan2f (within 2 ulp of
// Rust's, which calls glibc) and of glibc's asinf (below).

// musl atanf.
fn atan_f(x_in: f32) -> f32 {
    var x = x_in;
    let bits = bitcast<u32>(x);
    let neg = (bits >> 31u) != 0u;
    let ix = bits & 0x7fffffffu;
    if ix >= 0x4c800000u {
        // |x| >= 2^26 (NaN never reaches here: inputs are finite).
        return select(1.5707963705, -1.5707963705, neg);
    }
    var id = -1;
    if ix < 0x3ee00000u {
        // |x| < 0.4375
        if ix < 0x39800000u {
            return x;
        }
    } else {
        x = abs(x);
        if ix < 0x3f980000u {
            if ix < 0x3f300000u {
                id = 0;
                x = (2.0 * x - 1.0) / (2.0 + x);
            } else {
                id = 1;
                x = (x - 1.0) / (x + 1.0);
            }
        } else {
            if ix < 0x401c0000u {
                id = 2;
                x = (x - 1.5) / (1.0 + 1.5 * x);
            } else {
                id = 3;
                x = -1.0 / x;
            }
        }
    }
    let z = x * x;
    let w = z * z;
    let s1 = z * (3.3333328366e-01 + w * (1.4253635705e-01 + w * 6.1687607318e-02));
    let s2 = w * (-1.9999158382e-01 + w * -1.0648017377e-01);
    if id < 0 {
        return x - x * (s1 + s2);
    }
    var hi: f32;
    var lo: f32;
    switch id {
        case 0: {
            hi = 4.6364760399e-01;
            lo = 5.0121582440e-09;
        }
        case 1: {
            hi = 7.8539812565e-01;
            lo = 3.7748947079e-08;
        }
        case 2: {
            hi = 9.8279368877e-01;
            lo = 3.4473217170e-08;
        }
        default: {
            hi = 1.5707962513e+00;
            lo = 7.5497894159e-08;
        }
    }
    let r = hi - ((x * (s1 + s2) - lo) - x);
    return select(r, -r, neg);
}

// musl atan2f, with IEEE's values at a zero vector (atan2(±0, +0) = ±0,
// atan2(±0, -0) = ±π), which WGSL leaves undefined.
fn atan2_ieee(y: f32, x: f32) -> f32 {
    let pi_lo: f32 = -8.7422776573e-08;
    let bx = bitcast<u32>(x);
    let by = bitcast<u32>(y);
    if bx == 0x3f800000u {
        return atan_f(y);
    }
    let m = ((by >> 31u) & 1u) | ((bx >> 30u) & 2u);
    let ix = bx & 0x7fffffffu;
    let iy = by & 0x7fffffffu;
    if iy == 0u {
        if m < 2u {
            return y;
        } else if m == 2u {
            return PI;
        }
        return -PI;
    }
    if ix == 0u || ix + (26u << 23u) < iy {
        return select(1.5707963705, -1.5707963705, (m & 1u) != 0u);
    }
    var z: f32;
    if (m & 2u) != 0u && iy + (26u << 23u) < ix {
        z = 0.0;
    } else {
        z = atan_f(abs(y / x));
    }
    switch m {
        case 0u: {
            return z;
        }
        case 1u: {
            return -z;
        }
        case 2u: {
            return PI - (z - pi_lo);
        }
        default: {
            return (z - pi_lo) - PI;
        }
    }
}

// asinf as glibc 2.36 computes it (sysdeps/ieee754/flt-32/e_asinf.c:
// fdlibm's structure with Moshier's Cephes polynomial, all in f32), for
// |x| <= 1. Measured against Rust's f32::asin on this machine's glibc:
// bit-identical for |x| <= 0.975, within 1 ulp above.
fn asin_f(x: f32) -> f32 {
    let pio2_hi: f32 = 1.57079637050628662109375;
    let pio2_lo: f32 = -4.37113900018624283e-8;
    let pio4_hi: f32 = 0.785398185253143310546875;
    let p0: f32 = 1.666675248e-1;
    let p1: f32 = 7.495297643e-2;
    let p2: f32 = 4.547037598e-2;
    let p3: f32 = 2.417951451e-2;
    let p4: f32 = 4.216630880e-2;
    let hx = bitcast<u32>(x);
    let ix = hx & 0x7fffffffu;
    if ix >= 0x3f800000u {
        // |x| = 1 (larger values do not occur: the callers clamp).
        return x * pio2_hi + x * pio2_lo;
    }
    if ix < 0x3f000000u {
        // |x| < 0.5
        if ix < 0x32000000u {
            return x;
        }
        let t = x * x;
        let w = t * (p0 + t * (p1 + t * (p2 + t * (p3 + t * p4))));
        return x + x * w;
    }
    let w0 = 1.0 - abs(x);
    let t = w0 * 0.5;
    var p = t * (p0 + t * (p1 + t * (p2 + t * (p3 + t * p4))));
    let s = sqrt(t);
    var r: f32;
    if ix >= 0x3f79999au {
        // |x| > 0.975
        r = pio2_hi - (2.0 * (s + s * p) - pio2_lo);
    } else {
        let w = bitcast<f32>(bitcast<u32>(s) & 0xfffff000u);
        let c = (t - w * w) / (s + w);
        let rr = p;
        p = 2.0 * s * rr - (pio2_lo - 2.0 * c);
        let q = pio4_hi - 2.0 * w;
        r = pio4_hi - (p - q);
    }
    return select(r, -r, (hx >> 31u) != 0u);
}

// f32::cbrt: WGSL has none. exp2(log2(a)/3) as the guess, refined by two
// Newton steps on y³ = a, which brings it within an ulp or so of the
// correctly rounded root.
fn cbrt_f(x: f32) -> f32 {
    let a = abs(x);
    if a == 0.0 || !is_finite_f(a) {
        return x;
    }
    var y = exp2(log2(a) * (1.0 / 3.0));
    for (var i = 0u; i < 2u; i++) {
        y = y - (y * y * y - a) / (3.0 * y * y);
    }
    return copysign(y, x);
}

// f32::hypot, by scaling (the CPU uses libm's; this agrees within an ulp).
fn hypot_f(x: f32, y: f32) -> f32 {
    let ax = abs(x);
    let ay = abs(y);
    let m = max(ax, ay);
    let n = min(ax, ay);
    if m == 0.0 || !is_finite_f(m) {
        return m;
    }
    let r = n / m;
    return m * sqrt(1.0 + r * r);
}

// ---------------------------------------------------------------------------
// Vectors (cpu::vec and euler::vec2), operation by operation.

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
    if l2 < 1e36 && l2 > 1e-36 {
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

// cpu::vec::normalize: robust against over- and underflow, +x for zero.
fn normalize_robust(a: vec2<f32>) -> vec2<f32> {
    let m = max(abs(a.x), abs(a.y));
    if !(m > 0.0) || !is_finite_f(m) {
        return vec2<f32>(1.0, 0.0);
    }
    let b = vec2<f32>(a.x / m, a.y / m);
    let len = sqrt(b.x * b.x + b.y * b.y);
    return vec2<f32>(b.x / len, b.y / len);
}

// cpu::tangent
fn unit_normal(t: vec2<f32>) -> vec2<f32> {
    return perp(normalize_robust(t));
}

// The canonical offset point p + h·n(t): the one function every thread
// uses for endpoint offsets (bit-exact watertightness).
fn offset_point(p: vec2<f32>, t: vec2<f32>, h: f32) -> vec2<f32> {
    let n = unit_normal(t);
    return vec2<f32>(p.x + n.x * h, p.y + n.y * h);
}

// strokex_encode::first_tangent / last_tangent on n points.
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

// ---------------------------------------------------------------------------
// Emission (cpu::emit): local-space vertices become device-space lines.

var<private> g_xf: array<f32, 6>;
var<private> g_path_ix: u32;

fn apply_transform(p: vec2<f32>) -> vec2<f32> {
    return vec2<f32>(
        g_xf[0] * p.x + g_xf[2] * p.y + g_xf[4],
        g_xf[1] * p.x + g_xf[3] * p.y + g_xf[5],
    );
}

// Emitter::line. Lines that collapse to a point in device space are dropped.
fn emit_line(a: vec2<f32>, b: vec2<f32>) {
    let p0 = apply_transform(a);
    let p1 = apply_transform(b);
    if ne2(p0, p1) {
        // Saturate instead of wrapping (see BUMP_SATURATE).
        if atomicLoad(&bump.lines) >= BUMP_SATURATE {
            return;
        }
        let i = atomicAdd(&bump.lines, 1u);
        if i < config.line_capacity {
            lines[i] = Line(g_path_ix, p0.x, p0.y, p1.x, p1.y);
        }
    }
}

fn emit_line_dir(a: vec2<f32>, b: vec2<f32>, reversed: bool) {
    if reversed {
        emit_line(b, a);
    } else {
        emit_line(a, b);
    }
}

// A polyline streamed vertex by vertex between canonical end points
// (cpu::emit::Chain).
struct Chain {
    prev: vec2<f32>,
    pending: vec2<f32>,
    has_pending: bool,
    reversed: bool,
}

fn chain_new(start: vec2<f32>, reversed: bool) -> Chain {
    return Chain(start, vec2<f32>(0.0), false, reversed);
}

fn chain_emit(c: ptr<function, Chain>, v: vec2<f32>) {
    if (*c).reversed {
        emit_line(v, (*c).prev);
    } else {
        emit_line((*c).prev, v);
    }
    (*c).prev = v;
}

fn chain_push(c: ptr<function, Chain>, v: vec2<f32>) {
    if (*c).has_pending {
        chain_emit(c, (*c).pending);
    }
    (*c).pending = v;
    (*c).has_pending = true;
}

// Close at the canonical end, dropping the last pushed vertex.
fn chain_finish(c: ptr<function, Chain>, end: vec2<f32>) {
    (*c).has_pending = false;
    chain_emit(c, end);
}

// ---------------------------------------------------------------------------
// Arcs (cpu::arc).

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

// ---------------------------------------------------------------------------
// Caps (cpu::cap).

fn cap_shape(cap: u32, h: f32, r_dev: f32, tol_dev: f32, p: vec2<f32>, out_dir: vec2<f32>,
             v: vec2<f32>, p_from: vec2<f32>, p_to: vec2<f32>) {
    if cap == CAP_SQUARE {
        let e = out_dir * h;
        let f1 = p_from + e;
        let t1 = p_to + e;
        emit_line(p_from, f1);
        emit_line(f1, t1);
        emit_line(t1, p_to);
    } else if cap == CAP_ROUND {
        let n = arc_steps(PI, r_dev, tol_dev);
        emit_arc(p, h, v, -PI, n, p_from, p_to, false);
    } else {
        emit_line(p_from, p_to);
    }
}

fn emit_end_cap(p: vec2<f32>, t: vec2<f32>, cap: u32, h: f32, r_dev: f32, tol_dev: f32) {
    let a = offset_point(p, t, h);
    let c = offset_point(p, t, -h);
    cap_shape(cap, h, r_dev, tol_dev, p, normalize_robust(t), unit_normal(t), a, c);
}

fn emit_start_cap(p: vec2<f32>, t: vec2<f32>, cap: u32, h: f32, r_dev: f32, tol_dev: f32) {
    let a = offset_point(p, t, h);
    let c = offset_point(p, t, -h);
    let u = normalize_robust(t);
    let n = unit_normal(t);
    cap_shape(cap, h, r_dev, tol_dev, p, u * -1.0, n * -1.0, c, a);
}

// ---------------------------------------------------------------------------
// Joins (cpu::join).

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

// ---------------------------------------------------------------------------
// The Euler spiral position integral (euler::integral): composite 5-point
// Gauss-Legendre, at most MAX_PIECES pieces.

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
        acc = acc + gl_term(c, k0, k1, mid, hw, GL_X0) * GL_W0;
        acc = acc + gl_term(c, k0, k1, mid, hw, GL_X1) * GL_W1;
        acc = acc + gl_term(c, k0, k1, mid, hw, 0.0) * GL_W2;
        acc = acc + gl_term(c, k0, k1, mid, hw, GL_X3) * GL_W1;
        acc = acc + gl_term(c, k0, k1, mid, hw, GL_X4) * GL_W0;
        sum = sum + acc * (0.5 * hw);
    }
    return sum;
}

// ---------------------------------------------------------------------------
// Geometric Hermite interpolation (euler::hermite, §7.2).

fn poly_even(s2: f32, d2: f32) -> f32 {
    let deg2 = K11 * s2 + K12 * d2;
    let deg4 = s2 * (K13 * s2 + K14 * d2) + K15 * d2 * d2;
    let deg6 = s2 * s2 * (K16 * s2 + K17 * d2) + d2 * d2 * (K18 * s2 + K19 * d2);
    return K10 + deg2 + deg4 + deg6;
}

// (k0, k1, c) for chord-relative end angles.
fn hermite_from_angles(th0_in: f32, th1_in: f32) -> vec3<f32> {
    let th0 = clamp(th0_in, -PI, PI);
    let th1 = clamp(th1_in, -PI, PI);
    let k0 = th0 + th1;
    let d = th1 - th0;
    let k1 = d * poly_even(k0 * k0, d * d);
    let c = th1 - 0.5 * k0 - 0.125 * k1;
    return vec3<f32>(k0, k1, c);
}

// ---------------------------------------------------------------------------
// Euler spiral segments (euler::seg).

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

// ---------------------------------------------------------------------------
// Cubic to Euler spirals (euler::cubic, §7).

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
    return 0.15 * (2.0 * d0 * sin(th0) + 2.0 * d1 * sin(th1) - d0 * d1 * sin(th0 + th1));
}

fn es_fit_error_normalized(th0: f32, th1: f32, d0: f32, d1: f32) -> f32 {
    let s = abs(th0 + th1);
    let dd = abs(th1 - th0);
    // s.powi(5) as Rust lowers it: s · (s²)².
    let s2 = s * s;
    let s5 = s * (s2 * s2);
    let fit = 4.6255e-6 * s5 + 7.5e-3 * s * s * dd;
    let db0 = 2.0 / (3.0 * (1.0 + cos(th0)));
    let db1 = 2.0 / (3.0 * (1.0 + cos(th1)));
    let area = 1.55 * abs(fit_area(d0, d1, th0, th1) - fit_area(db0, db1, th0, th1));
    let imb = (0.005 * s + 0.07 * dd) * hypot_f(db0 - d0, db1 - d1);
    return fit + area + imb;
}

fn hermite_ok(th0: f32, th1: f32) -> bool {
    return abs(th0) <= ANGLE_FIT_MAX && abs(th1) <= ANGLE_FIT_MAX;
}

// ---------------------------------------------------------------------------
// Subdivision density (euler::density, §4.2, §4.3).

fn espc_int_exact(x: f32) -> f32 {
    let a = abs(x);
    var y: f32;
    if a <= 1.0 {
        y = 0.5 * (a * sqrt(1.0 - a * a) + asin_f(a));
    } else {
        y = 0.5 * (a * sqrt(a * a - 1.0) - acosh(a)) + FRAC_PI_4;
    }
    return copysign(y, x);
}

fn espc_int_approx(x: f32) -> f32 {
    let a = abs(x);
    var y: f32;
    if a < X1 {
        y = sin(C1 * a) * (1.0 / C1);
    } else if a < X2 {
        let t = a - 1.0;
        y = SQRT83 * t * sqrt(abs(t)) + FRAC_PI_4;
    } else if a < X3 {
        y = (0.6406 * a - 0.81) * a + C2;
    } else {
        y = (0.5 * a - 0.156) * a + C3;
    }
    return copysign(y, x);
}

fn espc_int_inv_approx(y: f32) -> f32 {
    let a = abs(y);
    let y1 = espc_int_approx(X1);
    let y2 = espc_int_approx(X2);
    let y3 = espc_int_approx(X3);
    var x: f32;
    if a < y1 {
        x = asin_f(min(C1 * a, 1.0)) * (1.0 / C1);
    } else if a < y2 {
        let t = (a - FRAC_PI_4) * (1.0 / SQRT83);
        let c = cbrt_f(abs(t));
        x = 1.0 + copysign(c * c, t);
    } else if a < y3 {
        // Typed so that 0.81², 4·0.6406 and 2·0.6406 round as in f32.
        let q: f32 = 0.81;
        let r: f32 = 0.6406;
        let disc = max(q * q - 4.0 * r * (C2 - a), 0.0);
        x = (q + sqrt(disc)) * (1.0 / (2.0 * r));
    } else {
        let q: f32 = 0.156;
        let disc = max(q * q - 2.0 * (C3 - a), 0.0);
        x = q + sqrt(disc);
    }
    return copysign(x, y);
}

fn espc_int_inv(y: f32) -> f32 {
    var x = espc_int_inv_approx(y);
    for (var i = 0u; i < 2u; i++) {
        let d = sqrt(abs(1.0 - x * x));
        if !(d > 1e-2) {
            break;
        }
        x -= (espc_int_exact(x) - y) / d;
    }
    return x;
}

// ---------------------------------------------------------------------------
// Vertex plans (euler::flatten::Plan): kind 0 Uniform { total = a },
// 1 Spiral { g0 = a, g1 = b, ka, k1, factor = e }, 2 Offset { f0 = a,
// f1 = b, ka, k1, h = e }.

const PLAN_UNIFORM: u32 = 0u;
const PLAN_SPIRAL: u32 = 1u;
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
    return f;
}

fn fl_vertex(f: ptr<function, Flattener>, ch: ptr<function, Chain>, v: vec2<f32>) {
    chain_push(ch, v);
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
fn fl_corner(f: ptr<function, Flattener>, ch: ptr<function, Chain>, c: vec2<f32>, a: vec2<f32>,
             b: vec2<f32>, t_in: vec2<f32>) {
    let va = a - c;
    let vb = b - c;
    var angle = atan2_ieee(cross2(va, vb), dot2(va, vb));
    let r = abs((*f).h);
    let near_half_turn = abs(angle) > PI - 1e-3;
    if near_half_turn {
        let toward_front = dot2(perp(va), t_in) >= 0.0;
        if toward_front {
            angle = abs(angle);
        } else {
            angle = -abs(angle);
        }
    } else {
        let mid = cmul(va, from_angle(0.5 * angle));
        if dot2(mid, t_in) < 0.0 {
            fl_vertex(f, ch, b);
            return;
        }
    }
    let n = arc_steps(abs(angle), r, (*f).tol);
    for (var i = 1u; i < n; i++) {
        let v = c + cmul(va, from_angle(angle * (f32(i) / f32(n))));
        fl_vertex(f, ch, v);
    }
    fl_vertex(f, ch, b);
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

// ---------------------------------------------------------------------------
// The offset curves of one segment (cpu::curve): the segment becomes Euler
// spirals (for_each_euler / cubic_to_euler, the §7.3 stack loop) and each
// spiral goes straight into the flattener of each side, instead of through
// the CPU's callback. `both`: offsets h into `left` and -h into `right`
// (strokes); otherwise offset h into `left` only (fills, h = 0).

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
    var c: Cubic;
    if n_pts == 3u {
        // Degree elevation is exact: the quad is this cubic.
        let p0 = pts[0];
        let p1 = pts[1];
        let p2 = pts[2];
        c = Cubic(p0, p0 + (p1 - p0) * (2.0 / 3.0), p2 + (p1 - p2) * (2.0 / 3.0), p2);
    } else {
        c = Cubic(pts[0], pts[1], pts[2], pts[3]);
    }
    let poly = length2(c.c1 - c.c0) + length2(c.c2 - c.c1) + length2(c.c3 - c.c2);
    if poly == 0.0 {
        let es = es_line(c.c0, c.c3, 0.0, 1.0);
        fl_push(&fl, left, es);
        if both {
            fl_push(&fr, right, es);
        }
    } else {
        let thresh = DERIV_THRESH * 3.0 * poly;
        var depth = 0u;
        var k = 0u;
        for (var iter = 0u; iter < MAX_EULER_ITERS; iter++) {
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
                && abs(th1) <= ANGLE_FIT_MAX;
            let bound = hull + cl * CHORD_TO_ARC_MAX;
            var err = hull;
            if trusted {
                err = min(ESTIMATE_SAFETY * es_fit_error_normalized(th0, th1, arm0 / cl, arm1 / cl)
                          * cl, bound);
            }
            if err <= es_tol || depth >= MAX_DEPTH {
                var es: EulerSeg;
                if trusted || hermite_ok(th0, th1) {
                    es = es_from_tangents(q0, q3, tan0, tan1, t0, t1);
                } else {
                    es = es_line(q0, q3, t0, t1);
                    es.tan0 = tan0;
                    es.tan1 = tan1;
                }
                fl_push(&fl, left, es);
                if both {
                    fl_push(&fr, right, es);
                }
                k += 1u;
                let tz = min(countTrailingZeros(k), depth);
                k >>= tz;
                depth -= tz;
                if depth == 0u {
                    break;
                }
            } else {
                k *= 2u;
                depth += 1u;
            }
        }
    }
    fl_finish(&fl, left);
    if both {
        fl_finish(&fr, right);
    }
}

// ---------------------------------------------------------------------------
// One thread: one path tag (cpu::flatten::flatten_segment).

struct TagInfo {
    ok: bool,
    tag: u32,
    point: u32,
    transform: u32,
    style: u32,
    path: u32,
}

// read_tag + SegmentIndices::resolve; ok = false where the CPU reports a
// malformed stream.
//
// Only the buffers bound it, not config.n_tags: a chunk of the tag stream
// (crates/stroke/src/gpu/expand.rs) carries one tag of lookahead past its
// n_tags, the next segment whose start the chunk's last join needs.
fn read_tag(ix: u32) -> TagInfo {
    var r: TagInfo;
    r.ok = false;
    if ix >= arrayLength(&tags) || ix >= arrayLength(&monoids) {
        return r;
    }
    let tag = tags[ix];
    let m = monoids[ix];
    r.tag = tag;
    r.point = m.pathseg_offset;
    r.transform = m.trans_ix + select(0u, 1u, (tag & TAG_TRANSFORM) != 0u) - 1u;
    r.style = m.style_ix + select(0u, 1u, (tag & TAG_STYLE) != 0u) - 1u;
    r.path = m.path_ix;
    r.ok = (tag & TAG_COUNT_MASK) != 0u;
    return r;
}

struct Points {
    ok: bool,
    n: u32,
    p: array<vec2<f32>, 4>,
}

// read_points: count + 1 points from `point`.
fn read_points(info: TagInfo) -> Points {
    var r: Points;
    r.n = (info.tag & TAG_COUNT_MASK) + 1u;
    let s = info.point;
    let len = arrayLength(&path_data);
    r.ok = s < len && r.n <= len - s;
    if r.ok {
        for (var i = 0u; i < r.n; i++) {
            r.p[i] = path_data[s + i];
        }
    }
    return r;
}

// Transform::max_scale, the largest singular value of [[a c] [b d]]:
// (√((a+d)² + (b-c)²) + √((a-d)² + (b+c)²)) / 2, which has no cancellation
// (the CPU's f64 eigenvalue form would lose half its digits in f32).
fn max_scale() -> f32 {
    let a = g_xf[0];
    let b = g_xf[1];
    let c = g_xf[2];
    let d = g_xf[3];
    let s = length2(vec2<f32>(a + d, b - c));
    let t = length2(vec2<f32>(a - d, b + c));
    return 0.5 * (s + t);
}

fn flatten_tag(ix: u32) {
    let info = read_tag(ix);
    if !info.ok {
        return;
    }
    if info.style >= arrayLength(&styles) {
        return;
    }
    let style = styles[info.style];
    let n_xf = arrayLength(&transforms) / 6u;
    if info.transform >= n_xf {
        return;
    }
    for (var i = 0u; i < 6u; i++) {
        g_xf[i] = transforms[info.transform * 6u + i];
    }
    g_path_ix = info.path;
    let sigma = max_scale();
    if !(sigma > MIN_SCALE) || !is_finite_f(sigma) {
        return;
    }
    let rp = read_points(info);
    if !rp.ok {
        return;
    }
    let pts = rp.p;
    let n = rp.n;
    let is_stroke = (style.flags & STYLE_STROKE) != 0u;
    var h_style = 0.0;
    if is_stroke {
        h_style = 0.5 * abs(style.line_width);
    }
    var mag = h_style;
    for (var i = 0u; i < n; i++) {
        mag = max(max(mag, abs(pts[i].x)), abs(pts[i].y));
    }
    // Reserve for the device-space rounding of the output (see the CPU).
    let dev_mag = max(abs(g_xf[4]), abs(g_xf[5])) + sigma * (mag + h_style);
    let tol = max(config.tol - 4.0 * F32_EPSILON * dev_mag, 0.5 * config.tol);
    let tol_local = max(tol / sigma, mag * REL_PRECISION);
    var left: Chain;
    var right: Chain;
    if !is_stroke {
        left = chain_new(pts[0], false);
        right = left;
        offset_interior(pts, n, 0.0, tol_local, false, &left, &right);
        chain_finish(&left, pts[n - 1u]);
        return;
    }
    if !STROKES {
        // The host only picks this variant for scenes without strokes.
        return;
    }
    let h = 0.5 * style.line_width;
    if !(h > 0.0) {
        return;
    }
    let r_dev = h * sigma;
    let join = (style.flags >> 2u) & 3u;
    let start_cap = (style.flags >> 4u) & 3u;
    let end_cap = (style.flags >> 6u) & 3u;
    let tag = info.tag;
    if (tag & TAG_SUBPATH_END) != 0u {
        // Stroke cap marker: [last point, start point, start tangent].
        if (tag & TAG_CLOSED) == 0u {
            emit_start_cap(pts[1], pts[2], start_cap, h, r_dev, tol);
        }
        return;
    }
    let p0 = pts[0];
    let p3 = pts[n - 1u];
    let t_first = first_tangent(pts, n);
    let t_last = last_tangent(pts, n);
    left = chain_new(offset_point(p0, t_first, h), false);
    right = chain_new(offset_point(p0, t_first, -h), true);
    offset_interior(pts, n, h, tol_local, true, &left, &right);
    chain_finish(&left, offset_point(p3, t_last, h));
    chain_finish(&right, offset_point(p3, t_last, -h));
    let next = read_tag(ix + 1u);
    if !next.ok {
        return;
    }
    let np = read_points(next);
    if !np.ok {
        return;
    }
    let next_pts = np.p;
    if (next.tag & TAG_SUBPATH_END) == 0u {
        emit_join(p3, t_last, next_pts[0], first_tangent(next_pts, np.n), join,
                  style.miter_limit, h, r_dev, tol);
    } else if (next.tag & TAG_CLOSED) != 0u {
        emit_join(p3, t_last, next_pts[1], next_pts[2], join, style.miter_limit, h, r_dev, tol);
    } else {
        emit_end_cap(p3, t_last, end_cap, h, r_dev, tol);
    }
}

@compute @workgroup_size(256)
fn main(
    @builtin(workgroup_id) wid: vec3<u32>,
    @builtin(num_workgroups) nwg: vec3<u32>,
    @builtin(local_invocation_id) lid: vec3<u32>,
) {
    // 2-D dispatch: 65,535 workgroups per dimension never cap the input.
    let ix = (wid.y * nwg.x + wid.x) * 256u + lid.x;
    if ix >= config.n_tags {
        return;
    }
    flatten_tag(ix);
}
