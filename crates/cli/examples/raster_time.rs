//! The raster stage alone, timed per file, with a hash of its output bytes:
//! for before/after comparisons of a rasterizer change (two builds run in
//! turn) that must keep every byte.
//!
//! `cargo run --release -p strokex --example raster_time -- [--runs N] [--anti-alias resvg] FILE...`
//!
//! Per file: usvg parse → encode → `expand_cpu` at the default tolerance,
//! once; then `strokex_raster::render` `N` times (default 5), printing the
//! best wall time and the best CPU time (all threads, from Linux's
//! `/proc/self/task/*/schedstat`: on a machine shared with other work the
//! CPU time moves far less than the wall time) in ms, and an FNV-1a hash of
//! the RGBA8 image. Run it with `RAYON_NUM_THREADS=1` for one core's time
//! (the rasterizer runs tile rows on rayon).

use std::time::Instant;

use strokex_encode::{encode, EncodeOptions};

fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325u64, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

/// CPU time of every thread of this process so far, in ns (Linux; 0
/// elsewhere).
fn cpu_ns() -> u64 {
    let Ok(tasks) = std::fs::read_dir("/proc/self/task") else {
        return 0;
    };
    tasks
        .flatten()
        .filter_map(|t| std::fs::read_to_string(t.path().join("schedstat")).ok())
        .filter_map(|s| s.split_whitespace().next()?.parse::<u64>().ok())
        .sum()
}

fn main() -> Result<(), String> {
    let mut args: Vec<String> = std::env::args().skip(1).collect();
    let mut runs = 5usize;
    if args.first().map(String::as_str) == Some("--runs") {
        runs = args
            .get(1)
            .and_then(|s| s.parse().ok())
            .ok_or("--runs takes a count")?;
        args.drain(..2);
    }
    // `--anti-alias resvg`: anti-aliased paths by tiny-skia's 4 x 4 samples.
    let mut coverage = strokex_encode::Coverage::Area;
    if args.first().map(String::as_str) == Some("--anti-alias") {
        coverage = match args.get(1).map(String::as_str) {
            Some("exact") => strokex_encode::Coverage::Area,
            Some("resvg") => strokex_encode::Coverage::Sampled,
            _ => return Err("--anti-alias takes exact or resvg".into()),
        };
        args.drain(..2);
    }
    if args.is_empty() {
        return Err("usage: raster_time [--runs N] [--anti-alias exact|resvg] FILE...".into());
    }
    for path in &args {
        let data = std::fs::read(path).map_err(|e| format!("{path}: {e}"))?;
        let tree = usvg::Tree::from_data(&data, &usvg::Options::default())
            .map_err(|e| format!("{path}: {e}"))?;
        let opts = EncodeOptions {
            anti_aliased: coverage,
            ..EncodeOptions::for_tree(&tree)
        };
        let enc = encode(&tree, &opts).map_err(|e| format!("{path}: {e}"))?;
        let soup = strokex_stroke::expand_cpu(&enc, strokex::DEFAULT_TOLERANCE)
            .map_err(|e| format!("{path}: {e}"))?;
        let mut times = Vec::with_capacity(runs);
        let mut cpu = Vec::with_capacity(runs);
        let mut hash = 0;
        for _ in 0..runs.max(1) {
            let (t, c) = (Instant::now(), cpu_ns());
            let out =
                strokex_raster::render(&enc, &soup, None).map_err(|e| format!("{path}: {e}"))?;
            cpu.push((cpu_ns() - c) as f64 * 1e-6);
            times.push(t.elapsed().as_secs_f64() * 1e3);
            hash = fnv1a(&out.image.rgba);
        }
        times.sort_by(f64::total_cmp);
        cpu.sort_by(f64::total_cmp);
        let name = std::path::Path::new(path)
            .file_stem()
            .map_or(path.as_str(), |s| s.to_str().unwrap_or(path));
        println!(
            "{name:<20} wall best {:>9.2} ms  cpu best {:>9.2} ms  hash {hash:016x}",
            times[0], cpu[0]
        );
    }
    Ok(())
}
