//! Pass counts on resvg's regression suite (`../shared/resvg-suite`), per
//! folder, for strokex on the CPU twins and on the GPU and for resvg 0.50,
//! by the suite README's rule (see `tests/render/suite.rs`):
//!
//! ```sh
//! cargo run --release -p strokex --example suite -- [--gpu] [--resvg] [--anti-alias exact|resvg|both] [--depth N] [--fails] [FILTER...]
//! ```
//!
//! `--gpu` adds the GPU backend's column (any wgpu adapter, lavapipe
//! included), `--resvg` resvg's; `--anti-alias` picks strokex's
//! anti-aliasing (`both`: a column for each); `--depth N` groups by the first N folder
//! levels (default 2: `masking/mask`); `--fails` lists each failing file
//! with its figures; FILTER arguments keep the files whose path contains
//! one of them. Prints a markdown table.

#[path = "../tests/render/suite.rs"]
mod suite;

use std::collections::BTreeMap;

use rayon::prelude::*;
use suite::{evaluate, svgs, tally, Outcome, Renderer};

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let Some(root) = suite::suite_root() else {
        eprintln!("suite: ../shared/resvg-suite not found");
        std::process::exit(1);
    };
    let depth: usize = args
        .iter()
        .position(|a| a == "--depth")
        .and_then(|i| args.get(i + 1))
        .and_then(|d| d.parse().ok())
        .unwrap_or(2);
    let filters: Vec<&String> = args
        .iter()
        .enumerate()
        .filter(|(i, a)| {
            !a.starts_with("--")
                && (*i == 0 || (args[i - 1] != "--depth" && args[i - 1] != "--anti-alias"))
        })
        .map(|(_, a)| a)
        .collect();
    let files: Vec<_> = svgs(&root.join("tests"))
        .into_iter()
        .filter(|f| {
            filters.is_empty()
                || filters
                    .iter()
                    .any(|s| f.to_string_lossy().contains(s.as_str()))
        })
        .collect();
    use strokex::{AntiAlias, Backend};
    let aa_modes: &[(AntiAlias, &str)] = match args.iter().position(|a| a == "--anti-alias") {
        None => &[(AntiAlias::Exact, "")],
        Some(i) => match args.get(i + 1).map(String::as_str) {
            Some("exact") => &[(AntiAlias::Exact, "")],
            Some("resvg") => &[(AntiAlias::Resvg, ", resvg AA")],
            Some("both") => &[(AntiAlias::Exact, ""), (AntiAlias::Resvg, ", resvg AA")],
            other => {
                eprintln!("suite: --anti-alias takes exact, resvg or both, got {other:?}");
                std::process::exit(2);
            }
        },
    };
    let gpu = args.iter().any(|a| a == "--gpu");
    let mut who: Vec<(String, Renderer)> = Vec::new();
    for &(aa, tag) in aa_modes {
        who.push((
            format!("strokex CPU{tag}"),
            Renderer::Strokex(Backend::Cpu, aa),
        ));
        if gpu {
            who.push((
                format!("strokex GPU{tag}"),
                Renderer::Strokex(Backend::Gpu, aa),
            ));
        }
    }
    if args.iter().any(|a| a == "--resvg") {
        who.push(("resvg 0.50".into(), Renderer::Resvg));
    }
    let group = |folder: &str| -> String {
        folder
            .split('/')
            .take(depth.max(1))
            .collect::<Vec<_>>()
            .join("/")
    };
    let mut columns: Vec<BTreeMap<String, (usize, usize)>> = Vec::new();
    for (name, r) in &who {
        let t = std::time::Instant::now();
        let run = |f: &std::path::PathBuf| evaluate(&root, f, *r, false);
        let outcomes: Vec<Outcome> = if matches!(r, Renderer::Strokex(Backend::Gpu, _)) {
            files.iter().map(run).collect()
        } else {
            files.par_iter().map(run).collect()
        };
        eprintln!(
            "suite: {name}: {} files in {:.1?}",
            files.len(),
            t.elapsed()
        );
        if args.iter().any(|a| a == "--fails") {
            for o in outcomes.iter().filter(|o| !o.passed) {
                println!("FAIL {name}: {}/{}: {}", o.folder, o.file, o.note);
            }
        }
        let mut grouped: BTreeMap<String, (usize, usize)> = BTreeMap::new();
        for (folder, (n, p)) in tally(&outcomes) {
            let e = grouped.entry(group(&folder)).or_default();
            e.0 += n;
            e.1 += p;
        }
        columns.push(grouped);
    }
    let header: Vec<&str> = who.iter().map(|(n, _)| n.as_str()).collect();
    println!("| folder | files | {} |", header.join(" | "));
    println!("| --- | ---: |{}", " ---: |".repeat(who.len()));
    let mut totals = vec![0usize; who.len()];
    let mut total_files = 0;
    for (folder, (n, _)) in &columns[0] {
        total_files += n;
        let cells: Vec<String> = columns
            .iter()
            .zip(totals.iter_mut())
            .map(|(c, t)| {
                let p = c.get(folder).map_or(0, |v| v.1);
                *t += p;
                p.to_string()
            })
            .collect();
        println!("| {folder} | {n} | {} |", cells.join(" | "));
    }
    let cells: Vec<String> = totals
        .iter()
        .map(|t| {
            format!(
                "{t} ({:.1} %)",
                100.0 * *t as f64 / total_files.max(1) as f64
            )
        })
        .collect();
    println!("| **all** | {total_files} | {} |", cells.join(" | "));
}
