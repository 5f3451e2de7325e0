//! Hashes of the line soups of every SVG under `testdata/` and
//! `../shared/corpus/`, on the CPU twin and (with `--gpu`) on the GPU
//! kernels: the before/after check of changes that must not move a single
//! output bit (issue 12: "behaviour does not change").
//!
//! ```text
//! cargo run --release -p strokex-stroke --example soup_hashes -- [--gpu] > after.txt
//! git stash; (same command) > before.txt; git stash pop; diff before.txt after.txt
//! ```
//!
//! One line per file, tolerance and backend: a 64-bit FNV-1a hash of the
//! soup's bytes (path counts, then every line's `path_ix` and coordinate
//! bits), the line count, the file. The GPU writes lines in the order its
//! threads win an atomic; its soup is hashed after sorting the lines of
//! each path by their bits, so equal multisets hash equal. Encoding and
//! expansion errors are printed in place of the hash (they must not change
//! either). Clip encodings are hashed after the main one.

use std::path::{Path, PathBuf};

use strokex_encode::{EncodeOptions, Encoding};
use strokex_stroke::gpu::expand::GpuStroker;
use strokex_stroke::{expand_cpu_serial, ExpandOptions, Line, LineSoup, MAX_LINES};

const TOLS: [f32; 3] = [0.1, 0.25, 1.0];

/// FNV-1a, 64 bits: deterministic and dependency-free.
#[derive(Debug)]
struct Fnv(u64);

impl Fnv {
    fn new() -> Fnv {
        Fnv(0xcbf2_9ce4_8422_2325)
    }
    fn word(&mut self, w: u32) {
        for b in w.to_le_bytes() {
            self.0 ^= u64::from(b);
            self.0 = self.0.wrapping_mul(0x0100_0000_01b3);
        }
    }
}

fn svg_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(rd) = std::fs::read_dir(dir) else {
        return;
    };
    let mut entries: Vec<PathBuf> = rd.filter_map(|e| e.ok().map(|e| e.path())).collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            svg_files(&p, out);
        } else if p.extension().is_some_and(|x| x == "svg") {
            out.push(p);
        }
    }
}

/// The encodings to hash: clip paths travel in the main stream, so that is
/// the one.
fn encodings<'a>(enc: &'a Encoding, out: &mut Vec<&'a Encoding>) {
    out.push(enc);
}

fn hash_soup(h: &mut Fnv, soup: &LineSoup, sort: bool) {
    h.word(soup.path_counts.len() as u32);
    for &c in &soup.path_counts {
        h.word(c);
    }
    for i in 0..soup.path_counts.len() {
        let mut lines: Vec<Line> = soup.path_lines(i).to_vec();
        let key = |l: &Line| {
            [
                l.path_ix,
                l.p0[0].to_bits(),
                l.p0[1].to_bits(),
                l.p1[0].to_bits(),
                l.p1[1].to_bits(),
            ]
        };
        if sort {
            lines.sort_by_key(key);
        }
        for l in &lines {
            for w in key(l) {
                h.word(w);
            }
        }
    }
}

fn main() {
    let gpu = std::env::args().any(|a| a == "--gpu");
    let root = PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."));
    let mut files = Vec::new();
    svg_files(&root.join("testdata"), &mut files);
    let corpus = root.join("../shared/corpus");
    if corpus.is_dir() {
        svg_files(&corpus, &mut files);
    } else {
        eprintln!("no corpus at {}: testdata only", corpus.display());
    }
    let stroker = gpu.then(|| {
        let g = strokex_gpu::Gpu::new(strokex_gpu::Preference::Any)
            .unwrap_or_else(|e| panic!("--gpu: {e}"));
        eprintln!("GPU: {:?}", g.summary());
        GpuStroker::new(g)
    });
    let backend = if gpu { "gpu" } else { "cpu" };
    for f in &files {
        let name = f.strip_prefix(&root).unwrap_or(f).display().to_string();
        let enc = std::fs::read(f)
            .map_err(|e| e.to_string())
            .and_then(|data| {
                usvg::Tree::from_data(&data, &usvg::Options::default()).map_err(|e| e.to_string())
            })
            .and_then(|tree| {
                strokex_encode::encode(&tree, &EncodeOptions::for_tree(&tree))
                    .map_err(|e| e.to_string())
            });
        let enc = match enc {
            Ok(e) => e,
            Err(e) => {
                println!("error({e}) {name}");
                continue;
            }
        };
        let mut all = Vec::new();
        encodings(&enc, &mut all);
        for tol in TOLS {
            let opts = ExpandOptions {
                tol,
                max_lines: MAX_LINES,
            };
            let mut h = Fnv::new();
            let mut n = 0usize;
            let mut err = None;
            for e in &all {
                let soup = match &stroker {
                    Some(s) => s.expand(e, &opts),
                    None => expand_cpu_serial(e, &opts),
                };
                match soup {
                    Ok(s) => {
                        n += s.lines.len();
                        hash_soup(&mut h, &s, gpu);
                    }
                    Err(e) => {
                        err = Some(e.to_string());
                        break;
                    }
                }
            }
            match err {
                Some(e) => println!("error({e}) {name} tol={tol} {backend}"),
                None => println!("{:016x} {n} {name} tol={tol} {backend}", h.0),
            }
        }
    }
}
