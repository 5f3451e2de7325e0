// Caps of open stroked subpaths (cpu::cap).
//
// twin: crates/stroke/src/cpu/cap.rs

#import stroke/arc
#import stroke/tangent

// Cap codes of the style flags (strokex_encode::GpuStyle).
const CAP_BUTT: u32 = 0u; // rust: strokex_encode::Cap::Butt as u32
const CAP_SQUARE: u32 = 1u; // rust: strokex_encode::Cap::Square as u32
const CAP_ROUND: u32 = 2u; // rust: strokex_encode::Cap::Round as u32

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
