//! Renders the resvg regression suite of the external corpus with the CPU
//! pipeline (usvg → strokex-encode → strokex-stroke `expand_cpu` → this
//! crate) and compares against resvg's reference PNGs the way the corpus
//! README describes: width 300, un-premultiplied RGBA8, pixels transparent
//! in both ignored; per file, pixels whose largest channel difference is
//! above 1 and above 16.
//!
//! `cargo run -p strokex-raster --example corpus_diff [filter] [-v]`
//! (`filter`: substring of the path; `-v`: one line per file).

use std::path::{Path, PathBuf};

use strokex_encode::{encode, EncodeOptions, Transform};
use strokex_raster::render;
use strokex_stroke::expand_cpu;

const TOL: f32 = 0.1;

fn svgs(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(rd) = std::fs::read_dir(dir) else {
        return;
    };
    let mut entries: Vec<PathBuf> = rd.filter_map(|e| e.ok().map(|e| e.path())).collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            svgs(&p, out);
        } else if p.extension().is_some_and(|e| e == "svg") {
            out.push(p);
        }
    }
}

struct Diff {
    over1: usize,
    over16: usize,
    compared: usize,
    warnings: Vec<&'static str>,
}

fn run(svg: &Path) -> Result<Diff, String> {
    let png = svg.with_extension("png");
    let reference = image::open(&png)
        .map_err(|e| format!("reference {}: {e}", png.display()))?
        .to_rgba8();
    let data = std::fs::read(svg).map_err(|e| e.to_string())?;
    let opt = usvg::Options {
        resources_dir: svg.parent().map(Path::to_path_buf),
        ..usvg::Options::default()
    };
    let tree = usvg::Tree::from_data(&data, &opt).map_err(|e| format!("usvg: {e}"))?;
    let (w, h) = (reference.width(), reference.height());
    let size = tree.size();
    let opts = EncodeOptions {
        width: w,
        height: h,
        root_transform: Transform([
            w as f32 / size.width(),
            0.0,
            0.0,
            h as f32 / size.height(),
            0.0,
            0.0,
        ]),
    };
    let enc = encode(&tree, &opts).map_err(|e| format!("encode: {e}"))?;
    let soup = expand_cpu(&enc, TOL).map_err(|e| format!("stroke: {e}"))?;
    let r = render(
        &enc,
        &soup,
        |e: &strokex_encode::Encoding| expand_cpu(e, TOL),
        None,
    )
    .map_err(|e| format!("raster: {e}"))?;
    let mut d = Diff {
        over1: 0,
        over16: 0,
        compared: 0,
        warnings: r.warnings,
    };
    for (a, b) in r.image.rgba.chunks(4).zip(reference.as_raw().chunks(4)) {
        if a[3] == 0 && b[3] == 0 {
            continue;
        }
        d.compared += 1;
        let m = a
            .iter()
            .zip(b)
            .map(|(x, y)| x.abs_diff(*y))
            .max()
            .unwrap_or(0);
        if m > 1 {
            d.over1 += 1;
        }
        if m > 16 {
            d.over16 += 1;
        }
    }
    Ok(d)
}

fn main() {
    let root = Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../../shared/corpus/resvg"
    ));
    if !root.is_dir() {
        eprintln!(
            "corpus_diff: {} is absent; nothing to compare",
            root.display()
        );
        return;
    }
    let args: Vec<String> = std::env::args().skip(1).collect();
    let verbose = args.iter().any(|a| a == "-v");
    let filter = args
        .iter()
        .find(|a| *a != "-v")
        .cloned()
        .unwrap_or_default();
    let mut files = Vec::new();
    svgs(root, &mut files);
    let (mut n, mut errors, mut exact, mut clean16, mut warned) = (0, 0, 0, 0, 0);
    let (mut tot1, mut tot16, mut totc) = (0usize, 0usize, 0usize);
    for f in files
        .iter()
        .filter(|f| f.to_string_lossy().contains(&filter))
    {
        let name = f.strip_prefix(root).unwrap_or(f).display().to_string();
        n += 1;
        match run(f) {
            Err(e) => {
                errors += 1;
                println!("{name}: ERROR {e}");
            }
            Ok(d) => {
                if !d.warnings.is_empty() {
                    warned += 1;
                }
                if d.over1 == 0 {
                    exact += 1;
                }
                if d.over16 == 0 {
                    clean16 += 1;
                }
                tot1 += d.over1;
                tot16 += d.over16;
                totc += d.compared;
                if verbose {
                    println!(
                        "{name}: >1 {} >16 {} of {} warnings {:?}",
                        d.over1, d.over16, d.compared, d.warnings
                    );
                }
            }
        }
    }
    println!(
        "files {n}, errors {errors}, with unsupported-feature warnings {warned}; \
         0 px off by >1: {exact}; 0 px off by >16: {clean16}; \
         pixels compared {totc}, off by >1 {tot1}, off by >16 {tot16}"
    );
}
