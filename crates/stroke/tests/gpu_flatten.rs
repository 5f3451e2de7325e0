//! The GPU flatten kernel (`shaders/flatten.wgsl`, host
//! `strokex_stroke::gpu::flatten`) against its CPU twin `expand_cpu`.
//!
//! The GPU side runs the same pipeline as `expand_cpu_with`: validation,
//! the CPU dash pass, the CPU tag scan (`cpu::pathtag_scan`, uploaded as the
//! monoid buffer), then the kernel. Checks:
//!
//! 1. builder scenes (fills, strokes with every join and cap, closed
//!    subpaths, transforms, dashes, many paths) and the degenerate table of
//!    `stroke_degenerate.rs` (every case × join × cap × tolerance, batched
//!    as one path each): per path, the GPU line count is within
//!    ⌈1% of the CPU count⌉ (so at most one line apart below 100 lines,
//!    where one chord more or less from an ulp-level difference of a
//!    transcendental is already more than 1%; exactly 0 where the CPU draws
//!    nothing), every coordinate is finite, the count obeys the degenerate
//!    table's `line_bound`, and every path is bit-exactly watertight;
//! 2. the reallocation path: a run started with a one-line buffer gives the
//!    same multiset of lines as a normal run, and a scene beyond
//!    `max_lines` fails with `TooManyLines`;
//! 3. the variant choice: fill-only scenes run without STROKES, lines-only
//!    scenes without CURVES, and each variant still matches the CPU;
//! 4. every scene of at least 3 workgroups also runs on a forced 2-D grid
//!    (`RunOptions::max_workgroups_per_dim`) with the same output.
//!
//! Every test skips (with a message) without a wgpu adapter, and fails
//! instead under STROKEX_REQUIRE_GPU=1. Run with `--nocapture` for the
//! measured CPU/GPU differences.

mod stroke_util;

// The benchmark corpus loader (tiger, Nehab set), when the corpus exists.
#[path = "../benches/scene/mod.rs"]
#[allow(dead_code)]
mod scene;

use std::collections::HashMap;

use stroke_util::degenerate::{line_bound, subpaths, Case, CASES};
use stroke_util::*;
use strokex_encode::{Cap, Encoding, FillRule, Join, Style, Transform};
use strokex_gpu::test_support::gpu_or_skip;
use strokex_gpu::Gpu;
use strokex_stroke::builder::{black_draw, EncodingBuilder, Seg, Subpath};
use strokex_stroke::cpu::dash::dash_encoding;
use strokex_stroke::cpu::flatten::REL_PRECISION;
use strokex_stroke::cpu::pathtag_scan::pathtag_scan;
use strokex_stroke::gpu::flatten::{soup_from_lines, FlattenKernel, RunOptions};
use strokex_stroke::gpu::streams::{upload_monoids, GpuStreams};
use strokex_stroke::validate::validate;
use strokex_stroke::{expand_cpu, Line, LineSoup, StrokeError, MAX_LINES, MIN_TOLERANCE};

const TOLS: [f32; 3] = [0.25, 0.01, 1.0];

/// The GPU twin of `expand_cpu_with` up to the line order: validation and
/// dashing on the CPU, CPU tag scan, the flatten kernel. Returns the lines
/// and the variant that ran.
fn gpu_expand_with(
    gpu: &Gpu,
    kernel: &FlattenKernel,
    enc: &Encoding,
    tol: f32,
    max_lines: usize,
    initial_capacity: Option<usize>,
) -> Result<(Vec<Line>, (bool, bool)), StrokeError> {
    if !(tol.is_finite() && tol > 0.0) {
        return Err(StrokeError::BadTolerance(tol));
    }
    let monoids = pathtag_scan(&enc.path_tags);
    validate(enc, &monoids)?;
    let dashed = dash_encoding(enc, tol.max(MIN_TOLERANCE))?;
    let (enc, monoids) = match &dashed {
        Some(d) => (d, pathtag_scan(&d.path_tags)),
        None => (enc, monoids),
    };
    let t0 = std::time::Instant::now();
    let streams = GpuStreams::new(gpu, enc)?;
    let buf = upload_monoids(gpu, &monoids)?;
    let lines = match initial_capacity {
        Some(c) => kernel.run_with_capacity(gpu, &streams, &buf, tol, max_lines, c)?,
        None => kernel.run(gpu, &streams, &buf, tol, max_lines)?,
    };
    LAST_RUN_SECS.with(|c| c.set(t0.elapsed().as_secs_f64()));
    // The same scene on a forced 2-D grid (two rows of workgroups, the last
    // partly beyond the input) must give the same lines: the shader's
    // thread index covers both dimensions.
    let workgroups = streams.n_tags.div_ceil(256);
    if initial_capacity.is_none() && workgroups >= 3 {
        let opts = RunOptions {
            max_workgroups_per_dim: Some(workgroups.div_ceil(2)),
            ..RunOptions::default()
        };
        let two_d = kernel.run_with(gpu, &streams, &buf, tol, max_lines, &opts)?;
        assert!(
            sorted(&two_d) == sorted(&lines),
            "2-D grid changed the output"
        );
    }
    Ok((lines, FlattenKernel::variant_for(&streams)))
}

thread_local! {
    /// Seconds of the last `gpu_expand_with` on this thread: upload, kernel
    /// (with reallocation) and readback, without the 2-D grid re-run.
    static LAST_RUN_SECS: std::cell::Cell<f64> = const { std::cell::Cell::new(0.0) };
}

fn last_run_ms() -> f64 {
    1e3 * LAST_RUN_SECS.with(|c| c.get())
}

fn gpu_expand(
    gpu: &Gpu,
    kernel: &FlattenKernel,
    enc: &Encoding,
    tol: f32,
) -> Result<(Vec<Line>, (bool, bool)), StrokeError> {
    gpu_expand_with(gpu, kernel, enc, tol, MAX_LINES, None)
}

fn by_path(lines: &[Line], n_paths: usize) -> Result<Vec<Vec<Line>>, String> {
    let mut out = vec![Vec::new(); n_paths];
    for l in lines {
        match out.get_mut(l.path_ix as usize) {
            Some(v) => v.push(*l),
            None => return Err(format!("line of path {} of {n_paths}", l.path_ix)),
        }
    }
    Ok(out)
}

/// The bits of a line, for sorting and exact comparison.
fn key(l: &Line) -> [u32; 5] {
    [
        l.path_ix,
        l.p0[0].to_bits(),
        l.p0[1].to_bits(),
        l.p1[0].to_bits(),
        l.p1[1].to_bits(),
    ]
}

fn sorted(lines: &[Line]) -> Vec<[u32; 5]> {
    let mut v: Vec<[u32; 5]> = lines.iter().map(key).collect();
    v.sort_unstable();
    v
}

/// Measured CPU/GPU differences over many comparisons.
#[derive(Default, Debug)]
struct Diff {
    paths: usize,
    paths_differing: usize,
    max_abs: u32,
    max_rel: f64,
    cpu_lines: usize,
    gpu_lines: usize,
    /// Lines present bit-identically in both outputs (multiset intersection).
    identical: usize,
    /// Largest distance from a GPU vertex to the nearest CPU vertex of the
    /// same path, over paths with equal counts (device pixels).
    max_vertex_offset: f64,
    /// Largest distance from a GPU vertex to the CPU outline of the same
    /// path, in units of the tolerance, and where.
    max_outline_dist: f64,
    worst_outline: String,
    /// Paths with a GPU vertex farther than 10⁻³ tolerance from the CPU
    /// outline (a decision at a threshold went the other way).
    paths_diverged: usize,
    worst: String,
}

impl Diff {
    fn report(&self, what: &str) {
        println!(
            "{what}: {} paths, {} with a different count, max |gpu - cpu| {} lines, \
             max relative {:.3}%, lines cpu {} gpu {} ({:+.4}%), bit-identical {:.2}%, \
             max vertex offset (equal counts) {:.3e} px, max distance to the CPU outline \
             {:.3} tol ({}), paths beyond 1e-3 tol of it {}{}",
            self.paths,
            self.paths_differing,
            self.max_abs,
            100.0 * self.max_rel,
            self.cpu_lines,
            self.gpu_lines,
            100.0 * (self.gpu_lines as f64 - self.cpu_lines as f64) / self.cpu_lines.max(1) as f64,
            100.0 * self.identical as f64 / self.cpu_lines.max(1) as f64,
            self.max_vertex_offset,
            self.max_outline_dist,
            self.worst_outline,
            self.paths_diverged,
            if self.worst.is_empty() {
                String::new()
            } else {
                format!(", worst: {}", self.worst)
            }
        );
    }
}

/// Largest distance from a vertex of `b` to the nearest vertex of `a`
/// (f64), through a grid of `a`'s vertices.
fn max_vertex_offset(a: &[Line], b: &[Line]) -> f64 {
    const CELL: f64 = 0.5;
    let verts = |ls: &[Line]| -> Vec<[f64; 2]> {
        ls.iter()
            .flat_map(|l| [l.p0, l.p1])
            .map(|p| [p[0] as f64, p[1] as f64])
            .collect()
    };
    let (va, vb) = (verts(a), verts(b));
    if va.is_empty() || vb.is_empty() {
        return 0.0;
    }
    let cell = |p: [f64; 2]| ((p[0] / CELL).floor() as i64, (p[1] / CELL).floor() as i64);
    let mut grid: HashMap<(i64, i64), Vec<[f64; 2]>> = HashMap::new();
    for &p in &va {
        grid.entry(cell(p)).or_default().push(p);
    }
    let dist = |p: [f64; 2], q: [f64; 2]| (p[0] - q[0]).hypot(p[1] - q[1]);
    let mut worst = 0.0f64;
    for &p in &vb {
        let (cx, cy) = cell(p);
        let mut best = f64::INFINITY;
        for dx in -1..=1 {
            for dy in -1..=1 {
                for &q in grid.get(&(cx + dx, cy + dy)).into_iter().flatten() {
                    best = best.min(dist(p, q));
                }
            }
        }
        if best > CELL {
            // Not within the neighbouring cells: search them all.
            best = va.iter().map(|&q| dist(p, q)).fold(f64::INFINITY, f64::min);
        }
        worst = worst.max(best);
    }
    worst
}

/// Largest distance from a vertex of `b` to the polyline soup `a` (f64,
/// brute force; `None` when that would take too long).
fn max_outline_dist(a: &[Line], b: &[Line]) -> Option<f64> {
    if a.is_empty() || b.is_empty() || a.len() * b.len() > 4_000_000 {
        return None;
    }
    let f = |p: [f32; 2]| [p[0] as f64, p[1] as f64];
    let mut worst = 0.0f64;
    for l in b {
        let p = f(l.p0);
        let d = a
            .iter()
            .map(|m| dist_to_segment(p, f(m.p0), f(m.p1)))
            .fold(f64::INFINITY, f64::min);
        worst = worst.max(d);
    }
    Some(worst)
}

fn multiset_intersection(a: &[Line], b: &[Line]) -> usize {
    let mut m: HashMap<[u32; 5], i64> = HashMap::new();
    for l in a {
        *m.entry(key(l)).or_default() += 1;
    }
    let mut n = 0;
    for l in b {
        if let Some(c) = m.get_mut(&key(l)) {
            if *c > 0 {
                *c -= 1;
                n += 1;
            }
        }
    }
    n
}

/// Compare the GPU lines of `enc` with the CPU soup, path by path; `names`
/// names each path and gives its segment count (for `line_bound`), when
/// known. Failures go to `fails`.
#[allow(clippy::too_many_arguments)]
fn compare(
    what: &str,
    cpu: &LineSoup,
    gpu_lines: &[Line],
    tol: f32,
    names: &[(String, Option<usize>)],
    diff: &mut Diff,
    fails: &mut Vec<String>,
) {
    let n_paths = cpu.path_counts.len();
    let groups = match by_path(gpu_lines, n_paths) {
        Ok(g) => g,
        Err(e) => {
            fails.push(format!("{what}: {e}"));
            return;
        }
    };
    if !all_finite(gpu_lines) {
        fails.push(format!("{what}: non-finite GPU output"));
    }
    for (p, g) in groups.iter().enumerate() {
        let name = names
            .get(p)
            .map_or_else(|| format!("path {p}"), |n| n.0.clone());
        let c = cpu.path_counts[p] as usize;
        let allowed = (0.01 * c as f64).ceil() as usize;
        let d = g.len().abs_diff(c);
        diff.paths += 1;
        diff.cpu_lines += c;
        diff.gpu_lines += g.len();
        diff.identical += multiset_intersection(cpu.path_lines(p), g);
        if let Some(od) = max_outline_dist(cpu.path_lines(p), g) {
            // Relative to the effective tolerance: the stroker never goes
            // below REL_PRECISION of the coordinates.
            let mag = bbox(cpu.path_lines(p))
                .iter()
                .fold(0.0f64, |m, v| m.max(v.abs()));
            let od = od / (tol as f64).max(REL_PRECISION as f64 * mag);
            if od > 1e-3 {
                diff.paths_diverged += 1;
            }
            if od > diff.max_outline_dist {
                diff.max_outline_dist = od;
                diff.worst_outline = format!("{what} / {name}");
            }
        }
        if d == 0 {
            diff.max_vertex_offset = diff
                .max_vertex_offset
                .max(max_vertex_offset(cpu.path_lines(p), g));
        }
        if d > 0 {
            diff.paths_differing += 1;
            let rel = d as f64 / c.max(1) as f64;
            if d as u32 > diff.max_abs || rel > diff.max_rel {
                diff.worst = format!("{what} / {name}: cpu {c} gpu {}", g.len());
            }
            diff.max_abs = diff.max_abs.max(d as u32);
            diff.max_rel = diff.max_rel.max(rel);
        }
        if d > allowed {
            fails.push(format!(
                "{what} / {name}: GPU {} lines vs CPU {c} (allowed ±{allowed})",
                g.len()
            ));
        }
        if let Some(Some(n_segs)) = names.get(p).map(|n| n.1) {
            let bound = line_bound(n_segs, g, tol);
            if g.len() as f64 > bound {
                fails.push(format!(
                    "{what} / {name}: GPU {} lines > bound {bound:.0}",
                    g.len()
                ));
            }
        }
        if let Err(e) = watertight(g) {
            fails.push(format!("{what} / {name}: GPU output not watertight: {e}"));
        }
    }
}

// ---------------------------------------------------------------------------
// Scenes.

fn rng(seed: &mut u64) -> f32 {
    *seed ^= *seed << 13;
    *seed ^= *seed >> 7;
    *seed ^= *seed << 17;
    (*seed >> 40) as f32 / (1u64 << 24) as f32
}

fn s_curve() -> Subpath {
    Subpath {
        start: [10.0, 50.0],
        segs: vec![
            Seg::Cubic([30.0, 10.0], [60.0, 90.0], [90.0, 50.0]),
            Seg::Quad([120.0, 20.0], [140.0, 60.0]),
            Seg::Line([150.0, 20.0]),
            Seg::Line([110.0, 30.0]),
        ],
        closed: false,
    }
}

fn closed_curve() -> Subpath {
    Subpath {
        start: [50.0, 10.0],
        segs: vec![
            Seg::Cubic([80.0, 10.0], [90.0, 40.0], [90.0, 50.0]),
            Seg::Cubic([90.0, 80.0], [60.0, 90.0], [50.0, 90.0]),
            Seg::Quad([10.0, 90.0], [10.0, 50.0]),
        ],
        closed: true,
    }
}

fn star() -> Subpath {
    let pts: Vec<[f32; 2]> = (0..5)
        .map(|i| {
            let a = (i * 2 % 5) as f32 * std::f32::consts::TAU / 5.0;
            [50.0 + 40.0 * a.sin(), 50.0 - 40.0 * a.cos()]
        })
        .collect();
    Subpath::polyline(&pts, true)
}

/// Random cubics and quads, `n` subpaths of 3 segments.
fn random_subpaths(seed: u64, n: usize, lines_only: bool) -> Vec<Subpath> {
    let mut s = seed;
    let mut p = || [rng(&mut s) * 400.0, rng(&mut s) * 300.0];
    (0..n)
        .map(|i| Subpath {
            start: p(),
            segs: (0..3)
                .map(|k| match (lines_only, (i + k) % 3) {
                    (true, _) | (false, 0) => Seg::Line(p()),
                    (false, 1) => Seg::Quad(p(), p()),
                    _ => Seg::Cubic(p(), p(), p()),
                })
                .collect(),
            closed: i % 4 == 0,
        })
        .collect()
}

struct Scene {
    name: &'static str,
    enc: Encoding,
    paths: Vec<(String, Option<usize>)>,
}

fn scene(name: &'static str, parts: Vec<(String, Transform, Style, Vec<Subpath>)>) -> Scene {
    let mut b = EncodingBuilder::new(400, 300);
    let mut paths = Vec::new();
    for (n, t, s, sp) in parts {
        if b.path(t, &s, black_draw(&n), &sp) {
            paths.push((n, None));
        }
    }
    Scene {
        name,
        enc: b.finish(),
        paths,
    }
}

fn skew() -> Transform {
    Transform([1.5, 0.3, -0.8, 0.6, 20.0, -5.0])
}

fn builder_scenes() -> Vec<Scene> {
    let id = Transform::IDENTITY;
    let mut out = Vec::new();
    let even_odd = Style::Fill(FillRule::EvenOdd);
    out.push(scene(
        "fills",
        vec![
            ("s curve".into(), id, fill(), vec![s_curve()]),
            (
                "closed curve x2".into(),
                Transform([2.0, 0.0, 0.0, 2.0, 5.0, 7.0]),
                fill(),
                vec![closed_curve()],
            ),
            ("star even-odd".into(), id, even_odd, vec![star()]),
            (
                "two subpaths skewed".into(),
                skew(),
                fill(),
                vec![closed_curve(), star()],
            ),
            ("random".into(), id, fill(), random_subpaths(7, 20, false)),
        ],
    ));
    let mut parts = Vec::new();
    for join in JOINS {
        for cap in CAPS {
            parts.push((
                format!("open {join:?} {cap:?}"),
                id,
                stroke(6.0, join, cap),
                vec![s_curve()],
            ));
            parts.push((
                format!("closed {join:?} {cap:?}"),
                id,
                stroke(4.0, join, cap),
                vec![closed_curve(), star()],
            ));
            parts.push((
                format!("skewed {join:?} {cap:?}"),
                skew(),
                stroke(3.0, join, cap),
                vec![s_curve(), star()],
            ));
        }
        parts.push((
            format!("miter limit 1.2 {join:?}"),
            id,
            stroke_ml(5.0, join, Cap::Butt, 1.2),
            vec![star()],
        ));
    }
    out.push(scene("strokes", parts));
    out.push(scene(
        "transformed strokes",
        vec![
            (
                "scale 10".into(),
                Transform([10.0, 0.0, 0.0, 10.0, 0.0, 0.0]),
                stroke(0.5, Join::Round, Cap::Round),
                vec![s_curve()],
            ),
            (
                "non-uniform".into(),
                Transform([3.0, 0.0, 0.0, 0.25, 0.0, 0.0]),
                stroke(4.0, Join::Round, Cap::Round),
                vec![closed_curve()],
            ),
            (
                "rotation".into(),
                Transform([0.6, 0.8, -0.8, 0.6, 100.0, 0.0]),
                stroke(5.0, Join::Miter, Cap::Square),
                vec![s_curve(), closed_curve()],
            ),
            (
                "hairline".into(),
                id,
                stroke(0.1, Join::Bevel, Cap::Butt),
                vec![s_curve()],
            ),
            (
                "wide".into(),
                id,
                stroke(80.0, Join::Round, Cap::Round),
                vec![s_curve()],
            ),
            (
                "zero width".into(),
                id,
                stroke(0.0, Join::Round, Cap::Round),
                vec![s_curve()],
            ),
        ],
    ));
    out.push(scene(
        "dashed",
        vec![
            (
                "dashed curve".into(),
                id,
                dashed(3.0, Join::Round, Cap::Round, &[8.0, 4.0], 2.0),
                vec![s_curve()],
            ),
            (
                "dashed closed".into(),
                skew(),
                dashed(2.0, Join::Miter, Cap::Square, &[5.0, 3.0, 1.0, 3.0], 0.0),
                vec![closed_curve(), star()],
            ),
        ],
    ));
    out.push(scene(
        "many paths",
        (0..120)
            .map(|i| {
                let style = match i % 3 {
                    0 => fill(),
                    1 => stroke(1.0 + (i % 7) as f32, JOINS[i % 4], CAPS[i % 3]),
                    _ => stroke(2.0, Join::Round, Cap::Round),
                };
                (
                    format!("random {i}"),
                    id,
                    style,
                    random_subpaths(100 + i as u64, 3, false),
                )
            })
            .collect(),
    ));
    out
}

/// The degenerate table, one path per case × join × cap (`may_err` cases
/// left out: they fail the whole scene by design).
fn degenerate_scene() -> Scene {
    let mut b = EncodingBuilder::new(100, 100);
    let mut paths = Vec::new();
    for c in CASES.iter().filter(|c| !c.may_err) {
        for join in JOINS {
            for cap in CAPS {
                let name = format!("{} (w {}) {join:?} {cap:?}", c.name, c.width);
                if b.path(
                    Transform::IDENTITY,
                    &stroke(c.width, join, cap),
                    black_draw(&name),
                    &subpaths(c),
                ) {
                    paths.push((name, Some(c.segs.len())));
                }
            }
        }
    }
    Scene {
        name: "degenerate table",
        enc: b.finish(),
        paths,
    }
}

fn kernel(gpu: &Gpu) -> FlattenKernel {
    FlattenKernel::new(gpu).unwrap_or_else(|e| panic!("flatten kernel on {}: {e}", gpu.summary()))
}

// ---------------------------------------------------------------------------
// 1. GPU vs CPU.

#[test]
fn builder_scenes_match_the_cpu() {
    let Some(gpu) = gpu_or_skip() else { return };
    let k = kernel(&gpu);
    let mut fails = Vec::new();
    let mut diff = Diff::default();
    for sc in builder_scenes() {
        for tol in TOLS {
            let what = format!("{} tol {tol}", sc.name);
            let cpu = expand_cpu(&sc.enc, tol).unwrap();
            let (lines, _) = gpu_expand(&gpu, &k, &sc.enc, tol)
                .unwrap_or_else(|e| panic!("{what}: GPU failed: {e}"));
            println!(
                "{what}: {} tags, {} lines, GPU {:.1} ms",
                sc.enc.path_tags.len(),
                lines.len(),
                last_run_ms()
            );
            // Grouped by path, the soup is the same whatever the thread
            // order, and its path table agrees with the per-path counts.
            let soup = soup_from_lines(lines.clone(), cpu.path_counts.len());
            assert_eq!(soup.lines.len(), lines.len(), "{what}");
            compare(
                &what,
                &cpu,
                &soup.lines,
                tol,
                &sc.paths,
                &mut diff,
                &mut fails,
            );
        }
    }
    diff.report("builder scenes");
    assert!(diff.paths > 100, "too few paths compared: {}", diff.paths);
    assert!(
        fails.is_empty(),
        "{} failures:\n{}",
        fails.len(),
        fails.join("\n")
    );
}

/// Not a GPU test: how far the CPU's own output moves when the tolerance
/// moves by one ulp, with the same measures as the GPU comparison, as the
/// reference for the GPU/CPU differences (printed with --nocapture).
/// Vertex placement is discontinuous in its inputs (floor of the spacing
/// integral, the §7.1 acceptance test, the chord checks), so an ulp moves
/// some vertices by up to a step: the GPU's few-ulp differences in sin,
/// cos, atan2 and acosh do the same. The CPU must itself pass the count
/// criterion the GPU is held to.
#[test]
fn cpu_sensitivity_to_one_ulp_of_tolerance() {
    let mut diff = Diff::default();
    let mut fails = Vec::new();
    for sc in builder_scenes() {
        for tol in TOLS {
            let a = expand_cpu(&sc.enc, tol).unwrap();
            let tol2 = f32::from_bits(tol.to_bits() + 1);
            let b = expand_cpu(&sc.enc, tol2).unwrap();
            compare(sc.name, &a, &b.lines, tol, &sc.paths, &mut diff, &mut fails);
        }
    }
    diff.report("CPU vs CPU at tol + 1 ulp, builder scenes");
    assert!(fails.is_empty(), "{}", fails.join("\n"));
}

#[test]
fn degenerate_table_matches_the_cpu() {
    let Some(gpu) = gpu_or_skip() else { return };
    let k = kernel(&gpu);
    let sc = degenerate_scene();
    let mut fails = Vec::new();
    let mut diff = Diff::default();
    for tol in TOLS {
        let what = format!("degenerate tol {tol}");
        let cpu = expand_cpu(&sc.enc, tol).unwrap();
        let (lines, variant) = gpu_expand(&gpu, &k, &sc.enc, tol)
            .unwrap_or_else(|e| panic!("{what}: GPU failed: {e}"));
        println!(
            "{what}: {} paths, {} lines, GPU {:.1} ms",
            sc.paths.len(),
            lines.len(),
            last_run_ms()
        );
        assert_eq!(variant, (true, true));
        compare(&what, &cpu, &lines, tol, &sc.paths, &mut diff, &mut fails);
    }
    diff.report("degenerate table");
    assert!(
        diff.paths >= 3 * 12 * (CASES.len() - 1),
        "{} paths",
        diff.paths
    );
    assert!(
        fails.is_empty(),
        "{} failures:\n{}",
        fails.len(),
        fails.join("\n")
    );
}

/// The stroked paths of the benchmark corpus (tiger and the Nehab set, as
/// `benches/expand.rs` loads them), when `/work/shared/corpus` exists.
#[test]
fn corpus_matches_the_cpu() {
    let dir = scene::corpus_dir();
    let mut files = vec![dir.join("tiger.svg")];
    for n in [
        "blender",
        "lorenz",
        "roads",
        "spiral",
        "spirograph",
        "waves",
    ] {
        files.push(dir.join("nehab").join(format!("nehab_{n}.svg")));
    }
    files.retain(|f| f.exists());
    if files.is_empty() {
        println!("skipped: no corpus at {}", dir.display());
        return;
    }
    let Some(gpu) = gpu_or_skip() else { return };
    let k = kernel(&gpu);
    let mut fails = Vec::new();
    let mut diff = Diff::default();
    // Warm-up, so that the timings below exclude pipeline creation.
    let warm = scene::to_strokex(&scene::load_svg(&files[0]).unwrap());
    gpu_expand(&gpu, &k, &warm, 1.0).unwrap();
    for f in &files {
        let paths = scene::load_svg(f).unwrap();
        let enc = scene::to_strokex(&paths);
        let names: Vec<(String, Option<usize>)> = (0..enc.draws.len())
            .map(|i| (format!("path {i}"), None))
            .collect();
        let name = f.file_name().unwrap().to_string_lossy().into_owned();
        for tol in [0.25, 1.0] {
            let t0 = std::time::Instant::now();
            let cpu = expand_cpu(&enc, tol).unwrap();
            let t_cpu = t0.elapsed().as_secs_f64();
            let (lines, _) = gpu_expand(&gpu, &k, &enc, tol)
                .unwrap_or_else(|e| panic!("{name}: GPU failed: {e}"));
            println!(
                "{name} tol {tol}: {} tags, {} lines; CPU {:.1} ms, GPU (lavapipe, with upload \
                 and readback) {:.1} ms",
                enc.path_tags.len(),
                lines.len(),
                1e3 * t_cpu,
                last_run_ms()
            );
            let what = format!("{name} tol {tol}");
            compare(&what, &cpu, &lines, tol, &names, &mut diff, &mut fails);
        }
    }
    diff.report("corpus");
    assert!(
        fails.is_empty(),
        "{} failures:\n{}",
        fails.len(),
        fails.join("\n")
    );
}

/// The truly out-of-range cases: where the CPU fails with a clear error the
/// GPU must too (overflow or too many lines), and where it succeeds, match.
#[test]
fn out_of_range_cases_fail_like_the_cpu() {
    let Some(gpu) = gpu_or_skip() else { return };
    let k = kernel(&gpu);
    let cases: Vec<&Case> = CASES.iter().filter(|c| c.may_err).collect();
    assert!(!cases.is_empty());
    let mut fails = Vec::new();
    let mut diff = Diff::default();
    for c in cases {
        for join in JOINS {
            for cap in CAPS {
                let what = format!("{} {join:?} {cap:?}", c.name);
                let enc = one_path(
                    Transform::IDENTITY,
                    &stroke(c.width, join, cap),
                    &subpaths(c),
                );
                let cpu = expand_cpu(&enc, 0.25);
                let gpu_r = gpu_expand(&gpu, &k, &enc, 0.25);
                match (cpu, gpu_r) {
                    (Ok(cpu), Ok((lines, _))) => {
                        let names = [(what.clone(), Some(c.segs.len()))];
                        compare(&what, &cpu, &lines, 0.25, &names, &mut diff, &mut fails);
                    }
                    (
                        Err(_),
                        Err(StrokeError::Overflow { .. } | StrokeError::TooManyLines { .. }),
                    ) => {}
                    (cpu, gpu_r) => fails.push(format!(
                        "{what}: CPU {:?} vs GPU {:?}",
                        cpu.map(|s| s.lines.len()),
                        gpu_r.map(|r| r.0.len())
                    )),
                }
            }
        }
    }
    assert!(fails.is_empty(), "{}", fails.join("\n"));
}

#[test]
fn empty_encoding_and_bad_tolerance() {
    let Some(gpu) = gpu_or_skip() else { return };
    let k = kernel(&gpu);
    let empty = EncodingBuilder::new(10, 10).finish();
    assert_eq!(gpu_expand(&gpu, &k, &empty, 0.25).unwrap().0, Vec::new());
    let enc = one_path(Transform::IDENTITY, &fill(), &[star()]);
    let streams = GpuStreams::new(&gpu, &enc).unwrap();
    let buf = upload_monoids(&gpu, &pathtag_scan(&enc.path_tags)).unwrap();
    for bad in [0.0, -1.0, f32::NAN, f32::INFINITY] {
        assert!(matches!(
            k.run(&gpu, &streams, &buf, bad, MAX_LINES),
            Err(StrokeError::BadTolerance(_))
        ));
    }
    // Below MIN_TOLERANCE: clamped as on the CPU.
    let cpu = expand_cpu(&enc, 1e-9).unwrap();
    let got = k.run(&gpu, &streams, &buf, 1e-9, MAX_LINES).unwrap();
    assert_eq!(got.len(), cpu.lines.len());
}

// ---------------------------------------------------------------------------
// 2. Reallocation.

#[test]
fn realloc_from_a_tiny_buffer_loses_nothing() {
    let Some(gpu) = gpu_or_skip() else { return };
    let k = kernel(&gpu);
    let sc = builder_scenes()
        .into_iter()
        .find(|s| s.name == "many paths")
        .unwrap();
    let tol = 0.25;
    let (normal, _) = gpu_expand(&gpu, &k, &sc.enc, tol).unwrap();
    assert!(
        normal.len() > 1024,
        "{} lines: too few to need a realloc",
        normal.len()
    );
    for cap in [1, 7, normal.len() - 1, normal.len()] {
        let (grown, _) = gpu_expand_with(&gpu, &k, &sc.enc, tol, MAX_LINES, Some(cap)).unwrap();
        assert_eq!(grown.len(), normal.len(), "initial capacity {cap}");
        assert!(
            sorted(&grown) == sorted(&normal),
            "initial capacity {cap}: lines differ"
        );
    }
    // The CPU count, for scale (the counts match per path, test 1).
    let cpu = expand_cpu(&sc.enc, tol).unwrap();
    println!(
        "realloc scene: GPU {} lines, CPU {}",
        normal.len(),
        cpu.lines.len()
    );
    // Exactly at the limit is fine; one below is a clear error, from either
    // starting capacity.
    let n = normal.len();
    assert_eq!(
        gpu_expand_with(&gpu, &k, &sc.enc, tol, n, Some(1))
            .unwrap()
            .0
            .len(),
        n
    );
    for start in [None, Some(1)] {
        match gpu_expand_with(&gpu, &k, &sc.enc, tol, n - 1, start) {
            Err(StrokeError::TooManyLines { limit }) => assert_eq!(limit, n - 1),
            other => panic!("max_lines {}: {:?}", n - 1, other.map(|r| r.0.len())),
        }
    }
}

// ---------------------------------------------------------------------------
// 3. Variants.

#[test]
fn variants_follow_the_scene() {
    let Some(gpu) = gpu_or_skip() else { return };
    let k = kernel(&gpu);
    let id = Transform::IDENTITY;
    let poly = random_subpaths(3, 30, true);
    let curves = random_subpaths(4, 30, false);
    let cases: Vec<(&str, Scene, (bool, bool))> = vec![
        (
            "fill, lines only",
            scene("a", vec![("p".into(), id, fill(), poly.clone())]),
            (false, false),
        ),
        (
            "fill, curves",
            scene("b", vec![("p".into(), id, fill(), curves.clone())]),
            (false, true),
        ),
        (
            "stroke, lines only",
            scene(
                "c",
                vec![(
                    "p".into(),
                    skew(),
                    stroke(3.0, Join::Round, Cap::Round),
                    poly.clone(),
                )],
            ),
            (true, false),
        ),
        (
            "stroke and fill, curves",
            scene(
                "d",
                vec![
                    ("s".into(), id, stroke(3.0, Join::Miter, Cap::Square), poly),
                    ("f".into(), id, fill(), curves),
                ],
            ),
            (true, true),
        ),
    ];
    let mut fails = Vec::new();
    let mut diff = Diff::default();
    for (what, sc, want) in &cases {
        let (lines, variant) = gpu_expand(&gpu, &k, &sc.enc, 0.25).unwrap();
        assert_eq!(variant, *want, "{what}");
        let cpu = expand_cpu(&sc.enc, 0.25).unwrap();
        compare(what, &cpu, &lines, 0.25, &sc.paths, &mut diff, &mut fails);
    }
    diff.report("variants");
    assert_eq!(
        k.compiled_variants(),
        vec![(false, false), (false, true), (true, false), (true, true)]
    );
    assert!(fails.is_empty(), "{}", fails.join("\n"));
}
