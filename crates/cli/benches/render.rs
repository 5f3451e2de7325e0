//! Whole-file rendering: the strokex CPU pipeline against resvg 0.50 /
//! tiny-skia 0.12, on the six Nehab "timings" files and the tiger (from
//! `../shared/corpus`, skipped loudly when absent), each at its own size
//! (`EncodeOptions::for_tree`; resvg draws into a pixmap of that size with
//! the identity transform).
//!
//! Per file, in one criterion group `render/<file>` of one run:
//!
//! - `strokex`: `strokex::render_svg` on the CPU twins at the default
//!   tolerance (usvg parse → encode → expand → raster, un-premultiplied
//!   RGBA8 out), what a library user calls. Raster runs tile rows in
//!   parallel and expansion flattens large scenes in parallel (rayon, all
//!   cores); parse and encode are sequential.
//! - `resvg`: usvg parse → `Pixmap::new` → `resvg::render` (premultiplied
//!   pixmap out, one thread).
//! - the strokex stages alone: `parse`, `encode` (from the parsed tree),
//!   `expand` (from the encoding), `raster` (from the encoding and soup);
//!   and `resvg-render` (from the parsed tree).
//!
//! Both parse with the default `usvg::Options` (empty font database; these
//! files hold no text). Under `cargo test` criterion runs every benchmark
//! once (test mode).

use std::hint::black_box;
use std::path::{Path, PathBuf};
use std::time::Duration;

use criterion::Criterion;
use strokex_encode::{encode, EncodeOptions, Encoding};
use strokex_raster::render;
use strokex_stroke::expand_cpu;

/// Flattening tolerance in output pixels (as the CLI's default and
/// `resvg_compare`).
const TOL: f32 = strokex::DEFAULT_TOLERANCE;

mod corpus_files;
use corpus_files::FILES;

fn corpus_dir() -> PathBuf {
    PathBuf::from(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../../shared/corpus"
    ))
}

fn parse(data: &[u8]) -> Result<usvg::Tree, String> {
    usvg::Tree::from_data(data, &usvg::Options::default()).map_err(|e| e.to_string())
}

fn strokex_stages(tree: &usvg::Tree) -> Result<(Encoding, strokex_stroke::LineSoup), String> {
    let enc = encode(tree, &EncodeOptions::for_tree(tree)).map_err(|e| e.to_string())?;
    let soup = expand_cpu(&enc, TOL).map_err(|e| e.to_string())?;
    Ok((enc, soup))
}

fn raster(enc: &Encoding, soup: &strokex_stroke::LineSoup) -> Result<Vec<u8>, String> {
    render(enc, soup, None)
        .map(|r| r.image.rgba)
        .map_err(|e| e.to_string())
}

fn strokex_total(data: &[u8]) -> Result<strokex::Image, strokex::Error> {
    let options = strokex::Options {
        backend: strokex::Backend::Cpu,
        tolerance: TOL,
        ..strokex::Options::default()
    };
    strokex::render_svg(data, &options)
}

fn resvg_render(tree: &usvg::Tree) -> Option<tiny_skia::Pixmap> {
    let o = EncodeOptions::for_tree(tree);
    let mut pixmap = tiny_skia::Pixmap::new(o.width, o.height)?;
    resvg::render(tree, tiny_skia::Transform::identity(), &mut pixmap.as_mut());
    Some(pixmap)
}

fn resvg_total(data: &[u8]) -> Option<tiny_skia::Pixmap> {
    resvg_render(&parse(data).ok()?)
}

/// Everything a file's benchmarks need, checked once before timing.
struct Loaded {
    name: String,
    data: Vec<u8>,
    tree: usvg::Tree,
    enc: Encoding,
    soup: strokex_stroke::LineSoup,
}

fn load(path: &Path) -> Result<Loaded, String> {
    let data = std::fs::read(path).map_err(|e| e.to_string())?;
    let tree = parse(&data)?;
    let (enc, soup) = strokex_stages(&tree)?;
    raster(&enc, &soup)?;
    resvg_render(&tree).ok_or("resvg: cannot allocate the pixmap")?;
    let name = path.file_stem().unwrap().to_string_lossy().into_owned();
    println!(
        "FILE {name} size={}x{} paths={} lines={} unsupported={:?}",
        enc.width,
        enc.height,
        enc.n_paths(),
        soup.lines.len(),
        enc.unsupported
    );
    Ok(Loaded {
        name,
        data,
        tree,
        enc,
        soup,
    })
}

fn main() {
    let dir = corpus_dir();
    let paths: Vec<PathBuf> = FILES.iter().map(|f| dir.join(f)).collect();
    if let Some(missing) = paths.iter().find(|p| !p.exists()) {
        eprintln!(
            "SKIPPING render benchmark: corpus file {} is absent (see ../shared/corpus/README.md)",
            missing.display()
        );
        return;
    }
    let mut loaded = Vec::new();
    for p in &paths {
        match load(p) {
            Ok(l) => loaded.push(l),
            Err(e) => eprintln!("SKIPPING {} in the render benchmark: {e}", p.display()),
        }
    }
    println!("THREADS rayon={}", rayon::current_num_threads());
    let mut c = Criterion::default()
        .sample_size(10)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2))
        .configure_from_args();
    for l in &loaded {
        let mut g = c.benchmark_group(format!("render/{}", l.name));
        g.bench_function("strokex", |b| {
            b.iter(|| black_box(strokex_total(black_box(&l.data))))
        });
        g.bench_function("resvg", |b| {
            b.iter(|| black_box(resvg_total(black_box(&l.data))))
        });
        g.bench_function("parse", |b| b.iter(|| black_box(parse(black_box(&l.data)))));
        g.bench_function("encode", |b| {
            b.iter(|| black_box(encode(&l.tree, &EncodeOptions::for_tree(&l.tree))))
        });
        g.bench_function("expand", |b| b.iter(|| black_box(expand_cpu(&l.enc, TOL))));
        g.bench_function("raster", |b| b.iter(|| black_box(raster(&l.enc, &l.soup))));
        g.bench_function("resvg-render", |b| {
            b.iter(|| black_box(resvg_render(&l.tree)))
        });
        g.finish();
    }
    c.final_summary();
}
