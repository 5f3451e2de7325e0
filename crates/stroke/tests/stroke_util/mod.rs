//! Shared helpers of the stroker tests: styles, per-subpath expansion,
//! the watertightness check and f64 reference measurements (signed area,
//! supersampled nonzero coverage).
#![allow(dead_code)]

pub mod degenerate;

use std::collections::HashMap;

use strokex_encode::{Cap, Encoding, FillRule, Join, Stroke, Style, Transform};
use strokex_stroke::builder::{black_draw, EncodingBuilder, Subpath};
use strokex_stroke::cpu::flatten::flatten_segment;
use strokex_stroke::cpu::pathtag_scan::pathtag_scan;
use strokex_stroke::Line;

pub fn stroke(width: f32, join: Join, cap: Cap) -> Style {
    stroke_ml(width, join, cap, 4.0)
}

pub fn stroke_ml(width: f32, join: Join, cap: Cap, miter_limit: f32) -> Style {
    Style::Stroke(Stroke {
        width,
        join,
        start_cap: cap,
        end_cap: cap,
        miter_limit,
        dash_array: Vec::new(),
        dash_offset: 0.0,
    })
}

pub fn dashed(width: f32, join: Join, cap: Cap, dashes: &[f32], offset: f32) -> Style {
    Style::Stroke(Stroke {
        width,
        join,
        start_cap: cap,
        end_cap: cap,
        miter_limit: 4.0,
        dash_array: dashes.to_vec(),
        dash_offset: offset,
    })
}

pub fn fill() -> Style {
    Style::Fill(FillRule::NonZero)
}

pub const JOINS: [Join; 4] = [Join::Bevel, Join::Miter, Join::MiterClip, Join::Round];
pub const CAPS: [Cap; 3] = [Cap::Butt, Cap::Square, Cap::Round];

/// One path encoding.
pub fn one_path(transform: Transform, style: &Style, subpaths: &[Subpath]) -> Encoding {
    let mut b = EncodingBuilder::new(100, 100);
    b.path(transform, style, black_draw("p"), subpaths);
    b.finish()
}

/// Run every flatten thread of `enc` and group the lines by subpath (the
/// monoid's subpath index). Panics on kernel errors (tests feed valid input).
pub fn lines_by_subpath(enc: &Encoding, tol: f32) -> Vec<Vec<Line>> {
    let monoids = pathtag_scan(&enc.path_tags);
    let mut out: Vec<Vec<Line>> = Vec::new();
    for ix in 0..enc.path_tags.len() {
        let sp = monoids[ix].subpath_ix as usize;
        if out.len() <= sp {
            out.resize(sp + 1, Vec::new());
        }
        let v = &mut out[sp];
        flatten_segment(enc, &monoids, ix, tol, &mut |l| v.push(l)).unwrap();
    }
    out
}

fn key(p: [f32; 2]) -> (u32, u32) {
    (p[0].to_bits(), p[1].to_bits())
}

/// The multiset of line starts equals the multiset of line ends, bit for
/// bit. Returns a description of the first mismatch.
pub fn watertight(lines: &[Line]) -> Result<(), String> {
    let mut m: HashMap<(u32, u32), i64> = HashMap::new();
    for l in lines {
        *m.entry(key(l.p0)).or_default() += 1;
        *m.entry(key(l.p1)).or_default() -= 1;
    }
    let bad: Vec<_> = m.iter().filter(|(_, &c)| c != 0).take(4).collect();
    if bad.is_empty() {
        Ok(())
    } else {
        let pts: Vec<String> = bad
            .iter()
            .map(|((x, y), c)| format!("({}, {}) x{c}", f32::from_bits(*x), f32::from_bits(*y)))
            .collect();
        Err(format!(
            "{} lines, unmatched: {}",
            lines.len(),
            pts.join(", ")
        ))
    }
}

pub fn assert_watertight_enc(enc: &Encoding, tol: f32, what: &str) {
    for (i, sp) in lines_by_subpath(enc, tol).iter().enumerate() {
        if let Err(e) = watertight(sp) {
            panic!("{what}: subpath {i} not watertight: {e}");
        }
    }
}

/// ∮ x dy over the directed lines: the winding-number-weighted area.
pub fn signed_area(lines: &[Line]) -> f64 {
    lines
        .iter()
        .map(|l| {
            let (x0, y0, x1, y1) = (
                l.p0[0] as f64,
                l.p0[1] as f64,
                l.p1[0] as f64,
                l.p1[1] as f64,
            );
            0.5 * (x0 * y1 - x1 * y0)
        })
        .sum()
}

pub fn all_finite(lines: &[Line]) -> bool {
    lines
        .iter()
        .all(|l| l.p0.iter().chain(&l.p1).all(|v| v.is_finite()))
}

pub fn bbox(lines: &[Line]) -> [f64; 4] {
    let mut b = [f64::MAX, f64::MAX, f64::MIN, f64::MIN];
    for l in lines {
        for p in [l.p0, l.p1] {
            b[0] = b[0].min(p[0] as f64);
            b[1] = b[1].min(p[1] as f64);
            b[2] = b[2].max(p[0] as f64);
            b[3] = b[3].max(p[1] as f64);
        }
    }
    b
}

/// Area where the nonzero winding number of `lines` is non-zero, by
/// scanlines: for each of `rows` sample rows over the bounding box, the
/// exact crossings are sorted and the covered x-intervals summed (f64).
pub fn nonzero_area(lines: &[Line], rows: usize) -> f64 {
    if lines.is_empty() {
        return 0.0;
    }
    let b = bbox(lines);
    let dy = (b[3] - b[1]) / rows as f64;
    if !(dy > 0.0) {
        return 0.0;
    }
    let mut area = 0.0;
    for r in 0..rows {
        let y = b[1] + (r as f64 + 0.5) * dy;
        for (x0, x1) in nonzero_row(lines, y) {
            area += (x1 - x0) * dy;
        }
    }
    area
}

/// The x-intervals, in order and not merged, where the nonzero winding
/// number of `lines` is non-zero along the row y.
pub fn nonzero_row(lines: &[Line], y: f64) -> Vec<(f64, f64)> {
    let mut xs: Vec<(f64, i32)> = Vec::new();
    for l in lines {
        let (x0, y0, x1, y1) = (
            l.p0[0] as f64,
            l.p0[1] as f64,
            l.p1[0] as f64,
            l.p1[1] as f64,
        );
        if (y0 <= y) != (y1 <= y) {
            let t = (y - y0) / (y1 - y0);
            xs.push((x0 + t * (x1 - x0), if y1 > y0 { 1 } else { -1 }));
        }
    }
    xs.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut out = Vec::new();
    let mut w = 0;
    for i in 0..xs.len() {
        w += xs[i].1;
        if w != 0 && i + 1 < xs.len() {
            out.push((xs[i].0, xs[i + 1].0));
        }
    }
    out
}

/// Winding number of `lines` at `p`.
pub fn winding(lines: &[Line], p: [f64; 2]) -> i32 {
    let mut w = 0;
    for l in lines {
        let (x0, y0, x1, y1) = (
            l.p0[0] as f64,
            l.p0[1] as f64,
            l.p1[0] as f64,
            l.p1[1] as f64,
        );
        if (y0 <= p[1]) != (y1 <= p[1]) {
            let t = (p[1] - y0) / (y1 - y0);
            if x0 + t * (x1 - x0) > p[0] {
                w += if y1 > y0 { 1 } else { -1 };
            }
        }
    }
    w
}

/// Distance from `p` to the segment a-b (f64).
pub fn dist_to_segment(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    let d = [b[0] - a[0], b[1] - a[1]];
    let l2 = d[0] * d[0] + d[1] * d[1];
    let t = if l2 > 0.0 {
        (((p[0] - a[0]) * d[0] + (p[1] - a[1]) * d[1]) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let q = [a[0] + t * d[0], a[1] + t * d[1]];
    ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2)).sqrt()
}

pub fn vertices(lines: &[Line]) -> Vec<[f64; 2]> {
    lines
        .iter()
        .flat_map(|l| [l.p0, l.p1])
        .map(|p| [p[0] as f64, p[1] as f64])
        .collect()
}
