//! The GPU rasterizer (`GpuRasterizer`: bin.wgsl + fine.wgsl) against its
//! CPU twin (`render`), from the same line soup, on the Nehab "timings"
//! files and the tiger (from `../shared/corpus`, skipped loudly when
//! absent), each at its own size.
//!
//! For each file it prints one markdown row: size, paths, soup lines,
//! tiles and pieces the GPU binned, the GPU rasterizer's wall time (upload,
//! both binning submits and the box read-back, fine, image read-back) and
//! the CPU twin's wall time (all cores), and whether the two images agree
//! within 1 per channel. Medians of `RUNS` runs after one warm-up run (the
//! warm-up compiles the pipelines).
//!
//! `cargo bench -p strokex --bench gpu_render` (harness = false).
//! Arguments that do not start with `-` pick files by substring
//! (`... --bench gpu_render -- tiger`). Without an adapter it prints why and
//! exits 0.

use std::path::PathBuf;
use std::time::Instant;

use strokex_encode::{encode, EncodeOptions};
use strokex_gpu::{Gpu, Preference};
use strokex_raster::gpu::GpuRasterizer;
use strokex_raster::render;
use strokex_stroke::expand_cpu;

const TOL: f32 = strokex::DEFAULT_TOLERANCE;
const RUNS: usize = 5;

mod corpus_files;
use corpus_files::FILES;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() {
    let corpus = PathBuf::from(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../../shared/corpus"
    ));
    if !corpus.is_dir() {
        println!("SKIPPED: {} is absent", corpus.display());
        return;
    }
    let gpu = match Gpu::new(Preference::Any) {
        Ok(g) => g,
        Err(e) => {
            println!("SKIPPED: no wgpu adapter: {e}");
            return;
        }
    };
    println!("adapter: {}", gpu.summary());
    let t = Instant::now();
    let r = GpuRasterizer::new(&gpu).expect("GPU rasterizer pipelines");
    println!("pipelines created in {:.2} s", t.elapsed().as_secs_f64());
    println!();
    println!("| file | size | paths | lines | tiles | pieces | GPU raster ms | CPU raster ms | CPU / GPU | images within 1 |");
    println!("| --- | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | --- |");
    let picks: Vec<String> = std::env::args()
        .skip(1)
        .filter(|a| !a.starts_with('-'))
        .collect();
    for f in FILES {
        if !picks.is_empty() && !picks.iter().any(|p| f.contains(p.as_str())) {
            continue;
        }
        let path = corpus.join(f);
        let data = std::fs::read(&path).expect("corpus file");
        let tree = usvg::Tree::from_data(&data, &usvg::Options::default()).expect("parse");
        let enc = encode(&tree, &EncodeOptions::for_tree(&tree)).expect("encode");
        let soup = expand_cpu(&enc, TOL).expect("expand");
        let (warm, stats) = r.render(&gpu, &enc, &soup, None).expect("GPU render");
        let cpu_img = render(&enc, &soup, None).expect("CPU render");
        let within = warm
            .image
            .rgba
            .iter()
            .zip(&cpu_img.image.rgba)
            .all(|(a, b)| a.abs_diff(*b) <= 1);
        let mut g = Vec::new();
        let mut c = Vec::new();
        for _ in 0..RUNS {
            let t = Instant::now();
            std::hint::black_box(r.render(&gpu, &enc, &soup, None).expect("GPU render"));
            g.push(t.elapsed().as_secs_f64() * 1e3);
            let t = Instant::now();
            std::hint::black_box(render(&enc, &soup, None).expect("CPU render"));
            c.push(t.elapsed().as_secs_f64() * 1e3);
        }
        let (g, c) = (median(g), median(c));
        let name = path.file_stem().unwrap().to_string_lossy();
        println!(
            "| {name} | {}x{} | {} | {} | {} | {} | {g:.1} | {c:.1} | {:.2} | {} |",
            enc.width,
            enc.height,
            enc.n_paths(),
            soup.lines.len(),
            stats.tiles,
            stats.pieces,
            c / g,
            if within { "yes" } else { "NO" }
        );
    }
}
