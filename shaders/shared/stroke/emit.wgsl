// Emission (cpu::emit): local-space vertices become device-space lines
// through the path's transform, appended to the soup through the bump
// counter. Uses the kernel's bindings `config`, `lines` and `bump`
// (shaders/flatten.wgsl).
//
// twin: crates/stroke/src/cpu/emit.rs

#import euler/vec2
#import soup

// The bump counter stops counting here, so that it can never wrap: the host
// reads a count this large as "too many lines".
// rust: crate::gpu::flatten::BUMP_SATURATE
const BUMP_SATURATE: u32 = 0x80000000u;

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
            lines[i] = Line(g_path_ix, array<f32, 2>(p0.x, p0.y), array<f32, 2>(p1.x, p1.y));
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
