//! The GPU stroke kernels against their CPU twin, on every SVG in
//! `testdata/` and in the shared corpus (`../shared/corpus`: resvg's suite,
//! the nehab timings files, the tiger), clip paths included (they are paths
//! of the one encoding):
//!
//! * every path has the same number of lines within 1 %;
//! * both soups rasterize (this crate's coverage, the path's own fill rule,
//!   without the overlap fix, whose switching on a piece count is not
//!   continuous in the geometry: `coverage_accumulated`) to the same
//!   coverage within 1/255 per pixel.
//!
//! Those two hold for every path of `testdata/` and are asserted there. On
//! the corpus they fail for a handful of paths (4 of 2,560 at the default
//! tolerance, on lavapipe), and cannot be made to hold in general: where a
//! vertex goes is a discrete decision (a subdivision count, whether a chord
//! may cross a spiral boundary) on an f32 value, and a last-bit difference
//! between the GPU's and the CPU's sin, cos or sqrt can flip it, moving the
//! vertices of that stretch by up to a step. The CPU twin does the same to
//! itself when its tolerance moves by one ulp (measured in
//! `crates/stroke/tests/gpu_flatten.rs`). So on the corpus a path that
//! misses either figure must instead show that both soups are valid
//! approximations of one outline: every vertex of each within 2 × tol of
//! the other's lines (each is within tol of the exact outline), a line
//! count within one line or 1 %; and such paths must stay below 0.5 % of
//! all paths. The test prints how many there were.
//!
//! Runs on lavapipe in CI; without any wgpu adapter it says it skipped
//! (a failure under `STROKEX_REQUIRE_GPU=1`). Without the corpus, the
//! corpus test says so and checks testdata only.

use std::path::{Path, PathBuf};

use crate::util::{svgs, TOL};
use strokex_encode::{encode, EncodeOptions, Encoding};
use strokex_gpu::test_support::gpu_or_skip;
use strokex_raster::{coverage_accumulated, path_rules};
use strokex_stroke::gpu::expand::GpuStroker;
use strokex_stroke::{expand_cpu, ExpandOptions, Line, LineSoup, MAX_LINES};

/// Distance from `p` to the segment `a`–`b`, in f64.
fn dist_to_segment(p: [f32; 2], a: [f32; 2], b: [f32; 2]) -> f64 {
    let (px, py) = (f64::from(p[0]), f64::from(p[1]));
    let (ax, ay) = (f64::from(a[0]), f64::from(a[1]));
    let (dx, dy) = (f64::from(b[0]) - ax, f64::from(b[1]) - ay);
    let len2 = dx * dx + dy * dy;
    let t = if len2 > 0.0 {
        (((px - ax) * dx + (py - ay) * dy) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (px - ax - t * dx).hypot(py - ay - t * dy)
}

/// Largest distance from a vertex of `from` to the nearest line of `to`.
fn one_sided_distance(from: &[Line], to: &[Line]) -> f64 {
    from.iter()
        .flat_map(|l| [l.p0, l.p1])
        .map(|p| {
            to.iter()
                .map(|m| dist_to_segment(p, m.p0, m.p1))
                .fold(f64::INFINITY, f64::min)
        })
        .fold(0.0, f64::max)
}

/// How two soups of one encoding compare.
#[derive(Debug, Default)]
struct Agreement {
    paths: usize,
    lines_cpu: usize,
    lines_gpu: usize,
    /// Largest |gpu − cpu| / cpu line count over the paths.
    worst_count_ratio: f64,
    /// Largest per-pixel coverage difference.
    worst_coverage: f32,
    /// Paths that missed the count or coverage figure but passed the
    /// outline-distance check (corpus only; see the module docs).
    flipped: Vec<String>,
    failures: Vec<String>,
}

fn compare_encoding(
    what: &str,
    enc: &Encoding,
    cpu: &LineSoup,
    gpu: &LineSoup,
    allow_flips: bool,
    a: &mut Agreement,
) {
    let rules = path_rules(enc).unwrap();
    for (p, rule) in rules.iter().enumerate() {
        let (c, g) = (cpu.path_lines(p), gpu.path_lines(p));
        a.paths += 1;
        a.lines_cpu += c.len();
        a.lines_gpu += g.len();
        let diff = c.len().abs_diff(g.len()) as f64;
        if !c.is_empty() {
            a.worst_count_ratio = a.worst_count_ratio.max(diff / c.len() as f64);
        }
        let mut missed = Vec::new();
        if diff > 0.01 * c.len() as f64 {
            missed.push(format!("{} CPU lines, {} GPU lines", c.len(), g.len()));
        }
        let cc = coverage_accumulated(c, *rule, enc.width, enc.height).unwrap();
        let gc = coverage_accumulated(g, *rule, enc.width, enc.height).unwrap();
        let x0 = cc.x0.min(gc.x0);
        let y0 = cc.y0.min(gc.y0);
        let x1 = (cc.x0 + cc.width).max(gc.x0 + gc.width);
        let y1 = (cc.y0 + cc.height).max(gc.y0 + gc.height);
        let mut worst = (0.0f32, 0, 0);
        for y in y0..y1 {
            for x in x0..x1 {
                let d = (cc.get(x, y) - gc.get(x, y)).abs();
                if d > worst.0 {
                    worst = (d, x, y);
                }
            }
        }
        a.worst_coverage = a.worst_coverage.max(worst.0);
        if worst.0 > 1.0 / 255.0 {
            missed.push(format!(
                "coverage differs by {:.4} at ({}, {})",
                worst.0, worst.1, worst.2
            ));
        }
        if missed.is_empty() {
            continue;
        }
        let missed = format!("{what} path {p}: {}", missed.join("; "));
        if !allow_flips {
            a.failures.push(missed);
            continue;
        }
        // Both valid approximations of one outline (module docs).
        let dist = one_sided_distance(c, g).max(one_sided_distance(g, c));
        let count_ok = diff <= 1.0 || diff <= 0.01 * c.len() as f64;
        let bound = 2.0 * f64::from(TOL) * 1.001;
        if count_ok && dist <= bound {
            a.flipped
                .push(format!("{missed}; outlines {dist:.4} px apart"));
        } else {
            a.failures.push(format!(
                "{missed}; outlines {dist:.4} px apart (bound {bound:.4})"
            ));
        }
    }
}

fn check_files(files: &[PathBuf], allow_flips: bool) -> Option<Agreement> {
    let gpu = gpu_or_skip()?;
    let stroker = GpuStroker::new(gpu);
    let opts = ExpandOptions {
        tol: TOL,
        max_lines: MAX_LINES,
    };
    let mut a = Agreement::default();
    for f in files {
        let data = std::fs::read(f).unwrap();
        let Ok(tree) = usvg::Tree::from_data(&data, &usvg::Options::default()) else {
            continue; // the corpus holds files usvg rejects on purpose
        };
        let Ok(enc) = encode(&tree, &EncodeOptions::for_tree(&tree)) else {
            continue;
        };
        let what = f.display().to_string();
        let cpu = expand_cpu(&enc, TOL);
        let gpu = stroker.expand(&enc, &opts);
        match (cpu, gpu) {
            (Ok(c), Ok(g)) => compare_encoding(&what, &enc, &c, &g, allow_flips, &mut a),
            (Err(c), Err(g)) if c == g => {}
            (c, g) => a.failures.push(format!(
                "{what}: CPU {:?} but GPU {:?}",
                c.map(|s| s.lines.len()),
                g.map(|s| s.lines.len())
            )),
        }
    }
    Some(a)
}

fn report(name: &str, files: usize, a: &Agreement) {
    eprintln!(
        "{name}: {files} files, {} paths, {} CPU / {} GPU lines, worst count ratio {:.4}, \
         worst coverage difference {:.5}",
        a.paths, a.lines_cpu, a.lines_gpu, a.worst_count_ratio, a.worst_coverage
    );
    eprintln!(
        "{name}: {} paths missed a figure by a flipped decision (outlines within 2 × tol):",
        a.flipped.len()
    );
    for f in &a.flipped {
        eprintln!("  {f}");
    }
    assert!(
        a.failures.is_empty(),
        "{name}: {} disagreements:\n{}",
        a.failures.len(),
        a.failures.join("\n")
    );
    assert!(
        a.flipped.len() as f64 <= 0.005 * a.paths as f64,
        "{name}: {} of {} paths needed the outline-distance check",
        a.flipped.len(),
        a.paths
    );
}

#[test]
fn gpu_soup_matches_cpu_on_testdata() {
    let mut files = Vec::new();
    svgs(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("../../testdata"),
        &mut files,
    );
    assert!(files.len() >= 20, "testdata has {} SVGs", files.len());
    if let Some(a) = check_files(&files, false) {
        assert!(a.paths > 50, "only {} paths compared", a.paths);
        report("testdata", files.len(), &a);
    }
}

#[test]
fn gpu_soup_matches_cpu_on_the_shared_corpus() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/corpus");
    if !dir.is_dir() {
        eprintln!("SKIPPED: no shared corpus at {} (CI has it)", dir.display());
        return;
    }
    let mut files = Vec::new();
    svgs(&dir, &mut files);
    assert!(files.len() > 400, "corpus has {} SVGs", files.len());
    if let Some(a) = check_files(&files, true) {
        report("corpus", files.len(), &a);
    }
}
