// The flatten kernel of strokex: one thread per path tag (Levien & Uguray
// 2024, "GPU-friendly Stroke Expansion", §8.1, Algorithm 1), writing device
// space line soup through an atomic bump counter.
//
// This file is the twin of `strokex_stroke::cpu::flatten::flatten_segment`;
// everything it calls is in the shared modules it imports, each the twin of
// the Rust file of the same name (shaders/shared/euler/*.wgsl of
// crates/stroke/src/euler/*.rs, shaders/shared/stroke/*.wgsl of
// crates/stroke/src/cpu/*.rs). Function names follow the Rust ones (`es_*`
// = EulerSeg methods, `fl_*` = OffsetFlattener methods, `chain_*` = Chain).
// The arithmetic is written in the same order as the Rust code, operation
// by operation, so that f32 results match up to the transcendental
// functions (shaders/shared/math.wgsl says how closely). The remaining ulps
// move some vertices by up to a flattening step (vertex placement is
// discontinuous in its inputs: the CPU moves as much when its tolerance
// moves by one ulp), rarely the line count (tests/gpu_flatten.rs).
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
//
// Bindings (group 0); layouts shared with the Rust host
// (`strokex_stroke::gpu::flatten`, `strokex_stroke::gpu::streams`):
//
// | binding | WGSL                                      | content |
// |---------|-------------------------------------------|---------|
// | 0 | var<uniform> config: Config                 | Config { n_tags, line_capacity: u32, tol: f32, first_starts: u32 }, 16 bytes |
// | 1 | var<storage, read> tags: array<u32>         | one tag per u32 (the u8 PathTag zero-extended) |
// | 2 | var<storage, read> monoids: array<TagMonoid>| exclusive prefix (shaders/shared/tag.wgsl), 20 bytes |
// | 3 | var<storage, read> path_data: array<vec2<f32>> | points (local coordinates) |
// | 4 | var<storage, read> transforms: array<f32>   | 6 f32 per transform [a b c d e f] |
// | 5 | var<storage, read> styles: array<Style>     | GpuStyle: { flags: u32, line_width: f32, miter_limit: f32, reserved: u32 }, 16 bytes |
// | 6 | var<storage, read_write> lines: array<Line> | Line (shaders/shared/soup.wgsl), 20 bytes = strokex_stroke::Line |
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
//
// twin: crates/stroke/src/cpu/flatten.rs

#import tag
#import soup
#import math
#import stroke/tangent
#import stroke/emit
#import stroke/curve
#import stroke/join
#import stroke/cap

// rust: crate::gpu::flatten::Config
struct Config {
    n_tags: u32,
    line_capacity: u32,
    tol: f32,
    first_starts: u32,
}

// rust: crate::gpu::streams::GpuStyleWords
struct Style {
    flags: u32,
    line_width: f32,
    miter_limit: f32,
    reserved: u32,
}

// The host reads the count back as one u32.
// rust-size: ::core::mem::size_of::<u32>()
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

// Tags per workgroup.
const WORKGROUP_SIZE: u32 = 256u; // rust: crate::gpu::flatten::WORKGROUP_SIZE

// The style flag of strokes (the join and cap codes are in stroke/join and
// stroke/cap).
const STYLE_STROKE: u32 = 1u; // rust: strokex_encode::GpuStyle::FLAG_STROKE

const MIN_SCALE: f32 = 1e-12;
const REL_PRECISION: f32 = 1e-6;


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
    var rel_mag = h_style;
    for (var i = 0u; i < n; i++) {
        rel_mag = max(max(rel_mag, abs(pts[i].x - pts[0].x)), abs(pts[i].y - pts[0].y));
    }
    // Reserve for the device-space rounding of the output (see the CPU).
    let dev_mag = max(abs(g_xf[4]), abs(g_xf[5])) + sigma * (mag + h_style);
    let tol = max(config.tol - 4.0 * F32_EPSILON * dev_mag, 0.5 * config.tol);
    let tol_local = max(tol / sigma, rel_mag * REL_PRECISION);
    var left: Chain;
    var right: Chain;
    if !is_stroke {
        left = chain_new(pts[0], false);
        right = left;
        let z = vec2<f32>(0.0);
        offset_interior(pts, n, 0.0, tol_local, false, &left, &right, z, z, false, false);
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
    let next = read_tag(ix + 1u);
    if !next.ok {
        return;
    }
    let np = read_points(next);
    if !np.ok {
        return;
    }
    let next_pts = np.p;
    // Whether the pen is round at each end (cpu::flatten).
    var first = config.first_starts != 0u;
    if ix > 0u {
        first = (tags[ix - 1u] & TAG_SUBPATH_END) != 0u;
    }
    var start_round = join == JOIN_ROUND;
    if first {
        start_round = start_cap == CAP_ROUND;
    }
    var end_round = join == JOIN_ROUND;
    if (next.tag & TAG_SUBPATH_END) != 0u && (next.tag & TAG_CLOSED) == 0u {
        end_round = end_cap == CAP_ROUND;
    }
    let t_first = first_tangent(pts, n);
    let t_last = last_tangent(pts, n);
    left = chain_new(offset_point(p0, t_first, h), false);
    right = chain_new(offset_point(p0, t_first, -h), true);
    offset_interior(pts, n, h, tol_local, true, &left, &right, t_first, t_last, start_round,
                    end_round);
    chain_finish(&left, offset_point(p3, t_last, h));
    chain_finish(&right, offset_point(p3, t_last, -h));
    if (next.tag & TAG_SUBPATH_END) == 0u {
        emit_join(p3, t_last, next_pts[0], first_tangent(next_pts, np.n), join,
                  style.miter_limit, h, r_dev, tol);
    } else if (next.tag & TAG_CLOSED) != 0u {
        emit_join(p3, t_last, next_pts[1], next_pts[2], join, style.miter_limit, h, r_dev, tol);
    } else {
        emit_end_cap(p3, t_last, end_cap, h, r_dev, tol);
    }
}

@compute @workgroup_size(WORKGROUP_SIZE)
fn main(
    @builtin(workgroup_id) wid: vec3<u32>,
    @builtin(num_workgroups) nwg: vec3<u32>,
    @builtin(local_invocation_id) lid: vec3<u32>,
) {
    // 2-D dispatch: 65,535 workgroups per dimension never cap the input.
    let ix = (wid.y * nwg.x + wid.x) * WORKGROUP_SIZE + lid.x;
    if ix >= config.n_tags {
        return;
    }
    flatten_tag(ix);
}
