//! What culling saves where it matters: the generated map of
//! `tests/cli/culling.rs` (10,000 filled blocks and 10,000 stroked roads,
//! every fifth dashed, over 20000 × 20000 user units), rendered 1000 × 1000
//! px zoomed into the corner `[0, 2000]²` (1% of the area), through the
//! library pipeline (encode → `expand_cpu` at 0.25 px → CPU raster).
//!
//! ```sh
//! cargo bench -p strokex --bench culling
//! ```
//!
//! Groups, each with `culled` (`strokex_encode::encode`) and `all`
//! (`encode_all`):
//!
//! * `encode`: the usvg tree to streams alone;
//! * `expand`: stroke expansion of the encoded streams;
//! * `pipeline`: encode + expand + rasterize (what `strokex render` does
//!   after parsing).
//!
//! Before timing, the two renders are compared byte for byte (the test
//! `culling_the_zoomed_map_changes_no_pixel_and_skips_most_paths` asserts
//! the same), and the path and line counts are printed. Parsing is outside
//! the timings: it does not depend on culling.

use std::hint::black_box;
use std::time::Duration;

use criterion::{criterion_group, criterion_main, Criterion};
use strokex_encode::{encode, encode_all, Encoding};
use strokex_stroke::expand_cpu;

#[path = "../tests/cli/culling.rs"]
#[allow(dead_code)]
mod map;

fn pipeline(tree: &usvg::Tree, cull: bool) -> Vec<u8> {
    let opts = map::view_options();
    let enc = if cull {
        encode(tree, &opts)
    } else {
        encode_all(tree, &opts)
    }
    .unwrap();
    map::render_pixels(&enc)
}

fn bench(c: &mut Criterion) {
    let m = map::map(10_000, 10_000);
    let tree = usvg::Tree::from_str(&m.svg, &usvg::Options::default()).unwrap();
    let opts = map::view_options();
    let culled = encode(&tree, &opts).unwrap();
    let all = encode_all(&tree, &opts).unwrap();
    assert!(
        pipeline(&tree, true) == pipeline(&tree, false),
        "culling changed the picture"
    );
    let lines = |e: &Encoding| expand_cpu(e, 0.25).unwrap().lines.len();
    println!(
        "map: {} paths; culled: {} drawn, {} culled, {} lines; all: {} drawn, {} lines",
        m.items.len(),
        culled.draws.len(),
        culled.skipped.culled,
        lines(&culled),
        all.draws.len(),
        lines(&all)
    );

    let mut g = c.benchmark_group("encode");
    g.sample_size(10).measurement_time(Duration::from_secs(5));
    g.bench_function("culled", |b| b.iter(|| encode(black_box(&tree), &opts)));
    g.bench_function("all", |b| b.iter(|| encode_all(black_box(&tree), &opts)));
    g.finish();

    let mut g = c.benchmark_group("expand");
    g.sample_size(10).measurement_time(Duration::from_secs(5));
    g.bench_function("culled", |b| {
        b.iter(|| expand_cpu(black_box(&culled), 0.25))
    });
    g.bench_function("all", |b| b.iter(|| expand_cpu(black_box(&all), 0.25)));
    g.finish();

    let mut g = c.benchmark_group("pipeline");
    g.sample_size(10).measurement_time(Duration::from_secs(10));
    g.bench_function("culled", |b| b.iter(|| pipeline(black_box(&tree), true)));
    g.bench_function("all", |b| b.iter(|| pipeline(black_box(&tree), false)));
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
