//! GPU stroke expansion (`GpuStroker`: tag scan + flatten kernel) against
//! the CPU twin, on the Nehab "timings" set and the tiger (from
//! `../shared/corpus`, skipped loudly when absent) and a synthetic scene of
//! 100,000 stroked cubic segments, at tolerance 0.25.
//!
//! For each input it prints one markdown row: segments, lines, GPU time of
//! the scan and of the flatten passes (timestamp queries, where the adapter
//! has them), host time of the flatten runs (dispatch, wait and read-back of
//! the lines), the whole `expand` wall time (upload, dash pass, kernels,
//! read-back, sort), the CPU twin's wall time, and lines per second of the
//! flatten passes' GPU time. Medians of `RUNS` runs after one warm-up run (the
//! warm-up compiles the pipelines).
//!
//! `cargo bench -p strokex-stroke --bench gpu_expand` (harness = false).
//! Without an adapter it prints why and exits 0.

// The peers' conversions in scene/ serve benches/expand.rs only.
#[allow(dead_code)]
mod scene;

use std::time::Instant;

use strokex_encode::{Cap, Encoding, Join, Stroke, Style, Transform};
use strokex_gpu::{Gpu, Preference};
use strokex_stroke::builder::{black_draw, EncodingBuilder, Seg, Subpath};
use strokex_stroke::gpu::expand::GpuStroker;
use strokex_stroke::{expand_cpu, ExpandOptions, MAX_LINES};

const TOL: f32 = 0.25;
const RUNS: usize = 7;

/// `paths` stroked paths of `segs` random cubics each, in a 2000 × 2000
/// square (deterministic xorshift).
fn synthetic(paths: usize, segs: usize) -> Encoding {
    let mut s = 0x2545_F491_4F6C_DD1Du64;
    let mut r = move || {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        (s >> 40) as f32 / (1u64 << 24) as f32
    };
    let style = Style::Stroke(Stroke {
        width: 3.0,
        join: Join::Round,
        start_cap: Cap::Round,
        end_cap: Cap::Round,
        miter_limit: 4.0,
        dash_array: Vec::new(),
        dash_offset: 0.0,
    });
    let mut b = EncodingBuilder::new(2000, 2000);
    for _ in 0..paths {
        let mut p = [r() * 2000.0, r() * 2000.0];
        let start = p;
        let mut sub = Vec::with_capacity(segs);
        for _ in 0..segs {
            let mut q = || {
                p = [
                    (p[0] + (r() - 0.5) * 60.0).clamp(0.0, 2000.0),
                    (p[1] + (r() - 0.5) * 60.0).clamp(0.0, 2000.0),
                ];
                p
            };
            sub.push(Seg::Cubic(q(), q(), q()));
        }
        b.path(
            Transform::IDENTITY,
            &style,
            black_draw(""),
            &[Subpath {
                start,
                segs: sub,
                closed: false,
            }],
        );
    }
    b.finish()
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() {
    let gpu = match Gpu::new(Preference::Any) {
        Ok(g) => g,
        Err(e) => {
            eprintln!("SKIPPING gpu_expand benchmark: {e}");
            return;
        }
    };
    println!("adapter: {}", gpu.summary());
    println!(
        "timestamps: {}",
        if gpu.has_timestamps() {
            "yes"
        } else {
            "no (host times only)"
        }
    );
    let stroker = GpuStroker::new(gpu);
    let opts = ExpandOptions {
        tol: TOL,
        max_lines: MAX_LINES,
    };

    let mut inputs: Vec<(String, Encoding)> = Vec::new();
    let dir = scene::corpus_dir();
    let mut nehab = Vec::new();
    for n in [
        "blender",
        "lorenz",
        "roads",
        "spiral",
        "spirograph",
        "waves",
    ] {
        let f = dir.join("nehab").join(format!("nehab_{n}.svg"));
        match scene::load_svg(&f) {
            Ok(paths) => nehab.push((format!("nehab_{n}"), scene::to_strokex(&paths))),
            Err(e) => eprintln!("SKIPPING {}: {e}", f.display()),
        }
    }
    inputs.extend(nehab);
    match scene::load_svg(&dir.join("tiger.svg")) {
        Ok(paths) => inputs.push(("tiger".into(), scene::to_strokex(&paths))),
        Err(e) => eprintln!("SKIPPING tiger: {e}"),
    }
    inputs.push(("synthetic 1000 × 100 cubics".into(), synthetic(1000, 100)));

    println!();
    println!("| input | segments | lines | scan GPU ms | flatten GPU ms | flatten host ms | GPU expand ms | CPU expand ms | CPU/GPU wall | flatten lines/s |");
    println!("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|");
    let mut nehab_total = (0.0, 0.0, 0.0);
    for (name, enc) in &inputs {
        let segments = enc
            .path_tags
            .iter()
            .filter(|t| !t.is_subpath_end() || t.count() != 2)
            .count();
        let warm = stroker.expand(enc, &opts).expect("GPU expansion");
        let (mut scan, mut flat, mut fgpu, mut wall, mut cpu) =
            (vec![], vec![], vec![], vec![], vec![]);
        for _ in 0..RUNS {
            let t = Instant::now();
            let (soup, tm) = stroker
                .expand_timed(enc, &opts, true)
                .expect("GPU expansion");
            wall.push(t.elapsed().as_secs_f64());
            assert_eq!(
                soup.lines.len(),
                warm.lines.len(),
                "{name}: line count changed"
            );
            scan.push(tm.scan_s);
            flat.push(tm.flatten_s);
            fgpu.push(tm.flatten_gpu_s);
            let t = Instant::now();
            let c = expand_cpu(enc, TOL).expect("CPU expansion");
            cpu.push(t.elapsed().as_secs_f64());
            std::hint::black_box(c);
        }
        let (scan, flat, fgpu, wall, cpu) = (
            median(scan),
            median(flat),
            median(fgpu),
            median(wall),
            median(cpu),
        );
        if name.starts_with("nehab") {
            nehab_total.0 += wall;
            nehab_total.1 += cpu;
            nehab_total.2 += scan + fgpu;
        }
        println!(
            "| {name} | {segments} | {} | {:.3} | {:.3} | {:.2} | {:.2} | {:.2} | {:.2} | {:.3e} |",
            warm.lines.len(),
            scan * 1e3,
            fgpu * 1e3,
            flat * 1e3,
            wall * 1e3,
            cpu * 1e3,
            cpu / wall,
            warm.lines.len() as f64 / fgpu
        );
    }
    println!(
        "\nnehab set total: GPU passes (scan + flatten) {:.3} ms, GPU expand wall {:.2} ms, CPU expand {:.2} ms",
        nehab_total.2 * 1e3,
        nehab_total.0 * 1e3,
        nehab_total.1 * 1e3
    );
}
