//! Run time against error: stroke expansion of the Nehab "timings" set and
//! the tiger (from `../shared/corpus`, skipped loudly when absent) at
//! tolerances 1, 0.25, 0.1, 0.05, 0.01 by strokex (`expand_cpu`), tiny-skia 0.12
//! (stroker + Wang flattening) and kurbo 0.13 (stroke + `kurbo::flatten`),
//! each at the same overall tolerance (budget in `tests/oracle/peers.rs`).
//!
//! Line counts are printed once per set and tolerance (`LINES ...` lines);
//! each stroker's maximum error at a tolerance is measured on random cubics
//! by the oracle tests (`oracle_strokex.rs`, `oracle_peers.rs`).
//!
//! Under `cargo test` criterion runs every benchmark once (test mode).

#[path = "../tests/oracle/mod.rs"]
mod oracle;
mod scene;

use std::hint::black_box;

use criterion::{BenchmarkId, Criterion};
use oracle::geom::Seg;
use oracle::peers::{kurbo_lines, tiny_skia_lines};

const TOLERANCES: [f64; 5] = [1.0, 0.25, 0.1, 0.05, 0.01];
const NEHAB: [&str; 6] = [
    "blender",
    "lorenz",
    "roads",
    "spiral",
    "spirograph",
    "waves",
];

struct Set {
    name: &'static str,
    strokex: Vec<strokex_encode::Encoding>,
    tiny_skia: Vec<Vec<(tiny_skia::Path, tiny_skia::Stroke)>>,
    kurbo: Vec<Vec<(kurbo::BezPath, kurbo::Stroke)>>,
    paths: usize,
}

fn load_set(name: &'static str, files: &[std::path::PathBuf]) -> Result<Set, String> {
    let mut set = Set {
        name,
        strokex: Vec::new(),
        tiny_skia: Vec::new(),
        kurbo: Vec::new(),
        paths: 0,
    };
    for f in files {
        let paths = scene::load_svg(f)?;
        set.paths += paths.len();
        set.strokex.push(scene::to_strokex(&paths));
        set.tiny_skia.push(scene::to_tiny_skia(&paths));
        set.kurbo.push(scene::to_kurbo(&paths));
    }
    Ok(set)
}

fn run_strokex(set: &Set, tol: f64) -> Result<usize, String> {
    let mut n = 0;
    for enc in &set.strokex {
        n += strokex_stroke::expand_cpu(enc, tol as f32)
            .map_err(|e| e.to_string())?
            .lines
            .len();
    }
    Ok(n)
}

fn run_tiny_skia(set: &Set, tol: f64, out: &mut Vec<Seg>) -> usize {
    let mut n = 0;
    for scene in &set.tiny_skia {
        for (path, stroke) in scene {
            out.clear();
            tiny_skia_lines(path, stroke, tol, out);
            n += out.len();
        }
    }
    n
}

fn run_kurbo(set: &Set, tol: f64, out: &mut Vec<Seg>) -> usize {
    let mut n = 0;
    for scene in &set.kurbo {
        for (path, stroke) in scene {
            out.clear();
            kurbo_lines(path, stroke, tol, out);
            n += out.len();
        }
    }
    n
}

fn main() {
    let dir = scene::corpus_dir();
    let nehab: Vec<_> = NEHAB
        .iter()
        .map(|n| dir.join("nehab").join(format!("nehab_{n}.svg")))
        .collect();
    let tiger = vec![dir.join("tiger.svg")];
    if let Some(missing) = nehab.iter().chain(&tiger).find(|p| !p.exists()) {
        eprintln!(
            "SKIPPING expand benchmark: corpus file {} is absent (see /work/shared/corpus/README.md)",
            missing.display()
        );
        return;
    }
    let sets = match (load_set("nehab", &nehab), load_set("tiger", &tiger)) {
        (Ok(a), Ok(b)) => vec![a, b],
        (Err(e), _) | (_, Err(e)) => {
            eprintln!("SKIPPING expand benchmark: cannot load corpus: {e}");
            return;
        }
    };
    let mut out = Vec::new();
    let mut strokex_ok = vec![true; sets.len() * TOLERANCES.len()];
    for (si, set) in sets.iter().enumerate() {
        for (ti, &tol) in TOLERANCES.iter().enumerate() {
            let sx = run_strokex(set, tol);
            if let Err(e) = &sx {
                eprintln!("strokex failed on {} at tol {tol}: {e}", set.name);
                strokex_ok[si * TOLERANCES.len() + ti] = false;
            }
            println!(
                "LINES set={} stroked_paths={} tol={tol} strokex={} tiny-skia={} kurbo={}",
                set.name,
                set.paths,
                sx.map(|n| n.to_string()).unwrap_or_else(|_| "error".into()),
                run_tiny_skia(set, tol, &mut out),
                run_kurbo(set, tol, &mut out)
            );
        }
    }
    let mut c = Criterion::default().sample_size(10).configure_from_args();
    for (si, set) in sets.iter().enumerate() {
        let mut g = c.benchmark_group(format!("expand/{}", set.name));
        for (ti, &tol) in TOLERANCES.iter().enumerate() {
            if strokex_ok[si * TOLERANCES.len() + ti] {
                g.bench_with_input(BenchmarkId::new("strokex", tol), &tol, |b, &tol| {
                    b.iter(|| black_box(run_strokex(set, tol).ok()))
                });
            }
            g.bench_with_input(BenchmarkId::new("tiny-skia", tol), &tol, |b, &tol| {
                b.iter(|| black_box(run_tiny_skia(set, tol, &mut out)))
            });
            g.bench_with_input(BenchmarkId::new("kurbo", tol), &tol, |b, &tol| {
                b.iter(|| black_box(run_kurbo(set, tol, &mut out)))
            });
        }
        g.finish();
    }
    c.final_summary();
}
