//! Encoder throughput on the external corpus (nehab "timings" set and the
//! tiger, ../shared/corpus): usvg parsing is excluded, `encode` and
//! `decode` are timed separately. Skips loudly when the corpus is absent.

use std::path::Path;

use criterion::{criterion_group, criterion_main, Criterion};

fn corpus_files() -> Vec<(String, usvg::Tree)> {
    let root = Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../../shared/corpus"
    ));
    let names = [
        "nehab/nehab_spiral.svg",
        "nehab/nehab_blender.svg",
        "nehab/nehab_spirograph.svg",
        "nehab/nehab_lorenz.svg",
        "nehab/nehab_roads.svg",
        "nehab/nehab_waves.svg",
        "tiger.svg",
    ];
    let mut out = Vec::new();
    for n in names {
        let p = root.join(n);
        let Ok(data) = std::fs::read(&p) else {
            eprintln!("SKIPPED {}: not found", p.display());
            continue;
        };
        match usvg::Tree::from_data(&data, &usvg::Options::default()) {
            Ok(t) => out.push((n.rsplit('/').next().unwrap_or(n).to_string(), t)),
            Err(e) => eprintln!("SKIPPED {}: {e}", p.display()),
        }
    }
    out
}

fn bench(c: &mut Criterion) {
    let files = corpus_files();
    if files.is_empty() {
        eprintln!("SKIPPED encode benchmarks: corpus absent");
        return;
    }
    let mut g = c.benchmark_group("encode");
    for (name, tree) in &files {
        let opts = strokex_encode::EncodeOptions::for_tree(tree);
        let enc = strokex_encode::encode(tree, &opts).expect("corpus encodes");
        eprintln!(
            "{name}: {} paths, {} tags, {} points",
            enc.draws.len(),
            enc.path_tags.len(),
            enc.path_data.len()
        );
        g.bench_function(format!("encode/{name}"), |b| {
            b.iter(|| strokex_encode::encode(tree, &opts).unwrap())
        });
        g.bench_function(format!("decode/{name}"), |b| {
            b.iter(|| strokex_encode::decode(&enc).unwrap())
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
