//! The degenerate-input table of the stroker (exact and near cusps,
//! coincident control points, collinear back-tracking, loops, 180° turns,
//! zero-length subpaths, tiny and huge curves, extreme widths and
//! coordinates), shared by the CPU test `stroke_degenerate.rs` and the GPU
//! comparison `gpu_flatten.rs`, with the per-case helpers both use.
#![allow(dead_code)]

use strokex_stroke::builder::{Seg, Subpath};
use strokex_stroke::Line;

use super::bbox;

/// One named degenerate input: an open subpath from `start` through `segs`,
/// stroked with `width`.
#[derive(Clone, Copy, Debug)]
pub struct Case {
    pub name: &'static str,
    pub start: [f32; 2],
    pub segs: &'static [Seg],
    pub width: f32,
    /// Half-width beyond the minimum radius of curvature (cusps and corners
    /// count as radius 0): the area comparison runs. Checked against the
    /// geometry by `wide_flags_match_the_geometry`.
    pub wide: bool,
    /// Truly out of range: an `Overflow` / `TooManyLines` error is allowed.
    pub may_err: bool,
}

pub const fn case(
    name: &'static str,
    start: [f32; 2],
    segs: &'static [Seg],
    width: f32,
    wide: bool,
) -> Case {
    Case {
        name,
        start,
        segs,
        width,
        wide,
        may_err: false,
    }
}

use Seg::{Cubic as C, Line as L, Quad as Q};

/// A plain S curve used for the width sweep.
pub const S: &[Seg] = &[C([30.0, -40.0], [70.0, 40.0], [100.0, 0.0])];
pub const CUSP: &[Seg] = &[C([100.0, 100.0], [0.0, 100.0], [100.0, 0.0])];

/// The three examples of issue 16 (each alone in an SVG with round caps,
/// strokex lost up to 40% of their area): shared with `stroke_dash.rs`.
pub const ISSUE16: [Case; 3] = [
    // Collinear control points, p2 = p3: the curve runs out past p0's side
    // and back over itself to end behind its start (a cusp at the turn).
    case(
        "issue 16: collinear back-track, p2 = p3",
        [189.0, 823.0],
        &[C([236.5, 842.0], [171.5, 816.0], [171.5, 816.0])],
        176.0,
        true,
    ),
    // Collinear, running back past both ends (two turning points).
    case(
        "issue 16: collinear back-track past both ends",
        [315.0, 569.0],
        &[C([459.0, 749.0], [-149.0, -11.0], [451.0, 739.0])],
        169.0,
        true,
    ),
    // p1 within 10⁻³ of p0, pointing back: a cusp a hair from the start.
    // (The issue's 174.58106, 958.22192, 994.50897 and 995.42352, written
    // as the f32 values they parse to.)
    case(
        "issue 16: p1 = p0 + 1e-3, cusp at the start",
        [174.581, 958.2229],
        &[C(
            [174.58105, 958.2219],
            [218.76443, 994.509],
            [220.6493, 995.4235],
        )],
        3.96,
        true,
    ),
];

pub const CASES: &[Case] = &[
    ISSUE16[0],
    ISSUE16[1],
    ISSUE16[2],
    // A tiny curve under a wide butt pen (issue 16): the stroke is the fan
    // the normal sweeps.
    case(
        "issue 16: tiny curve 5e-3 px, w40",
        [50.0, 50.0],
        &[C([50.004, 50.001], [50.001, 50.004], [50.005, 50.005])],
        40.0,
        true,
    ),
    // A near-line under a wide pen (issue 16): 0.2 px off its chord.
    case(
        "issue 16: near-line 0.2 px off, w185",
        [0.0, 0.0],
        &[C([30.0, 0.2], [70.0, 0.2], [100.0, 0.0])],
        185.0,
        false,
    ),
    // Cusps.
    case("cusp exact", [0.0, 0.0], CUSP, 10.0, true),
    case("cusp exact w60", [0.0, 0.0], CUSP, 60.0, true),
    case(
        "cusp near +1e-3",
        [0.0, 0.0],
        &[C([100.0, 100.0], [1e-3, 100.0], [100.0, 0.0])],
        10.0,
        true,
    ),
    case(
        "cusp near -1e-3",
        [0.0, 0.0],
        &[C([100.0, 100.0], [-1e-3, 100.0], [100.0, 0.0])],
        10.0,
        true,
    ),
    case(
        "cusp near +1e-6",
        [0.0, 0.0],
        &[C([100.0, 100.0], [1e-6, 100.0], [100.0, 0.0])],
        10.0,
        true,
    ),
    case(
        "cusp near -1e-6",
        [0.0, 0.0],
        &[C([100.0, 100.0], [-1e-6, 100.0], [100.0, 0.0])],
        10.0,
        true,
    ),
    // Loops.
    case(
        "tight loop",
        [0.0, 0.0],
        &[C([150.0, 60.0], [-50.0, 60.0], [100.0, 0.0])],
        20.0,
        true,
    ),
    case(
        "loop closing on itself",
        [0.0, 0.0],
        &[C([100.0, 100.0], [-100.0, 100.0], [0.0, 0.0])],
        50.0,
        true,
    ),
    // Coincident control points.
    case(
        "all four points equal",
        [50.0, 50.0],
        &[C([50.0, 50.0], [50.0, 50.0], [50.0, 50.0])],
        10.0,
        false,
    ),
    case(
        "zero-length line",
        [50.0, 50.0],
        &[L([50.0, 50.0])],
        10.0,
        false,
    ),
    case(
        "cubic p0 = p1",
        [0.0, 0.0],
        &[C([0.0, 0.0], [50.0, 100.0], [100.0, 0.0])],
        10.0,
        true,
    ),
    case(
        "cubic p2 = p3",
        [0.0, 0.0],
        &[C([50.0, 100.0], [100.0, 0.0], [100.0, 0.0])],
        10.0,
        true,
    ),
    case(
        "cubic p0 = p1, p2 = p3",
        [0.0, 0.0],
        &[C([0.0, 0.0], [100.0, 50.0], [100.0, 50.0])],
        10.0,
        false,
    ),
    case(
        "cubic p1 = p2",
        [0.0, 0.0],
        &[C([50.0, 80.0], [50.0, 80.0], [100.0, 0.0])],
        10.0,
        false,
    ),
    case(
        "quad p1 = p0",
        [0.0, 0.0],
        &[Q([0.0, 0.0], [100.0, 50.0])],
        10.0,
        false,
    ),
    case(
        "quad p1 = p2",
        [0.0, 0.0],
        &[Q([100.0, 50.0], [100.0, 50.0])],
        10.0,
        false,
    ),
    // Collinear back-tracking (1D curves with turnaround cusps).
    case(
        "cubic 1D back and forth",
        [0.0, 0.0],
        &[C([100.0, 0.0], [-50.0, 0.0], [50.0, 0.0])],
        10.0,
        true,
    ),
    case(
        "cubic 1D back and forth, diagonal",
        [0.0, 0.0],
        &[C([100.0, 100.0], [-50.0, -50.0], [50.0, 50.0])],
        10.0,
        true,
    ),
    case(
        "quad 1D overshoot",
        [0.0, 0.0],
        &[Q([100.0, 0.0], [50.0, 0.0])],
        10.0,
        true,
    ),
    // 180° turns between line segments, and between curves.
    case(
        "180 turn lines",
        [0.0, 0.0],
        &[L([100.0, 0.0]), L([0.0, 0.0])],
        10.0,
        true,
    ),
    case(
        "180 turn lines wide",
        [0.0, 0.0],
        &[L([100.0, 0.0]), L([0.0, 0.0])],
        300.0,
        true,
    ),
    case(
        "180 turn, shorter return",
        [0.0, 0.0],
        &[L([100.0, 0.0]), L([40.0, 0.0])],
        10.0,
        true,
    ),
    case(
        "180 turn curve to line",
        [0.0, 0.0],
        &[Q([50.0, 40.0], [100.0, 0.0]), L([0.0, 0.0])],
        10.0,
        true,
    ),
    case(
        "zero-length segment between lines",
        [0.0, 0.0],
        &[L([50.0, 0.0]), L([50.0, 0.0]), L([50.0, 50.0])],
        10.0,
        true,
    ),
    // Tiny and huge curves.
    case(
        "tiny 1e-3 w1",
        [10.0, 10.0],
        &[C([10.001, 10.0], [10.001, 10.001], [10.002, 10.001])],
        1.0,
        true,
    ),
    case(
        "tiny 1e-3 w1e-4",
        [10.0, 10.0],
        &[C([10.001, 10.0], [10.001, 10.001], [10.002, 10.001])],
        1e-4,
        false,
    ),
    case(
        "huge 1e6 w1",
        [0.0, 0.0],
        &[C([1e6, 0.0], [1e6, 1e6], [0.0, 1e6])],
        1.0,
        false,
    ),
    case(
        "huge 1e6 w1e5",
        [0.0, 0.0],
        &[C([1e6, 0.0], [1e6, 1e6], [0.0, 1e6])],
        1e5,
        false,
    ),
    case(
        "huge 1e6 cusp w1e3",
        [0.0, 0.0],
        &[C([1e6, 1e6], [0.0, 1e6], [1e6, 0.0])],
        1e3,
        true,
    ),
    // Width sweep on a plain S curve.
    case("S w1e-4", [0.0, 0.0], S, 1e-4, false),
    case("S w1", [0.0, 0.0], S, 1.0, false),
    case("S w1e3", [0.0, 0.0], S, 1e3, true),
    case("S w1e5", [0.0, 0.0], S, 1e5, true),
    // Coordinates where the f32 ulp is 1..2 px.
    case(
        "far 1e7 S",
        [1e7, 1e7],
        &[C(
            [1e7 + 30.0, 1e7 - 40.0],
            [1e7 + 70.0, 1e7 + 40.0],
            [1e7 + 100.0, 1e7],
        )],
        10.0,
        false,
    ),
    case(
        "far 1e7 cusp",
        [1e7, 1e7],
        &[C(
            [1e7 + 100.0, 1e7 + 100.0],
            [1e7, 1e7 + 100.0],
            [1e7 + 100.0, 1e7],
        )],
        10.0,
        true,
    ),
    case(
        "far 3e7 S",
        [3e7, 3e7],
        &[C(
            [3e7 + 30.0, 3e7 - 40.0],
            [3e7 + 70.0, 3e7 + 40.0],
            [3e7 + 100.0, 3e7],
        )],
        10.0,
        false,
    ),
    case(
        "far 3e7 180 turn",
        [3e7, 3e7],
        &[L([3e7 + 100.0, 3e7]), L([3e7, 3e7])],
        10.0,
        true,
    ),
    case(
        "far 3e7 sub-ulp cubic",
        [3e7, 3e7],
        &[C(
            [3e7 + 1.0, 3e7],
            [3e7 + 1.0, 3e7 + 1.0],
            [3e7 + 2.0, 3e7 + 2.0],
        )],
        4.0,
        false,
    ),
    // Coordinates near 1e-30 (far below the tolerance, far above f32 min).
    case(
        "tiny coords 1e-30 w1",
        [1e-30, 1e-30],
        &[C([2e-30, 1e-30], [2e-30, 2e-30], [3e-30, 2e-30])],
        1.0,
        true,
    ),
    case(
        "tiny coords 1e-30 w1e-30",
        [1e-30, 1e-30],
        &[C([2e-30, 1e-30], [2e-30, 2e-30], [3e-30, 2e-30])],
        1e-30,
        false,
    ),
    // Truly out of range: the offset overflows f32.
    Case {
        may_err: true,
        ..case(
            "overflow 3e38",
            [0.0, 0.0],
            &[C([3e38, 0.0], [3e38, 3e38], [0.0, 3e38])],
            3e38,
            true,
        )
    },
];

pub fn subpaths(c: &Case) -> Vec<Subpath> {
    vec![Subpath {
        start: c.start,
        segs: c.segs.to_vec(),
        closed: false,
    }]
}

/// Control points of each segment (including its start point), f64.
pub fn segment_points(c: &Case) -> Vec<Vec<[f64; 2]>> {
    let mut cur = c.start;
    let mut out = Vec::new();
    for s in c.segs {
        let mut pts = vec![cur];
        match *s {
            Seg::Line(p) => pts.push(p),
            Seg::Quad(a, p) => pts.extend([a, p]),
            Seg::Cubic(a, b, p) => pts.extend([a, b, p]),
        }
        cur = s.end();
        out.push(pts.iter().map(|p| [p[0] as f64, p[1] as f64]).collect());
    }
    out
}

/// Upper bound on the number of output lines. The outline is made of
/// flattened offset curves, joins and caps. A round arc of radius r and
/// angle θ flattened at tolerance tol has ⌈θ / (2·acos(1 − tol/r))⌉ ≤
/// 1 + θ·√(r / 2tol) ≤ 1 + θ + θ·r/tol chords (√x ≤ 1 + x), i.e. at most
/// one per piece, one per radian of turning and one per tol of length; the
/// Euler-spiral flattener obeys the same kind of bound for offset curves.
/// Every offset curve, join and cap of our inputs stays inside the output
/// bounding box and consists of a few monotone pieces, each no longer than
/// half its perimeter P, so the length is ≤ ~4·P (8·P for safety), the
/// turning ≤ a few π per piece and the pieces ≤ 8 per segment (64 per
/// segment leaves ample room). `tol` is the requested tolerance: the
/// stroker's effective one is never finer.
pub fn line_bound(n_segs: usize, lines: &[Line], tol: f32) -> f64 {
    let b = bbox(lines);
    let perimeter = if lines.is_empty() {
        0.0
    } else {
        2.0 * ((b[2] - b[0]) + (b[3] - b[1]))
    };
    64.0 * (n_segs as f64 + 1.0) + 8.0 * perimeter / tol as f64
}

pub fn is_zero_length(c: &Case) -> bool {
    segment_points(c)
        .iter()
        .flatten()
        .all(|p| p == &[c.start[0] as f64, c.start[1] as f64])
}
