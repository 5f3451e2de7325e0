//! Image comparison of the strokex pipeline (usvg → strokex-encode →
//! the library's expansion and rasterizing at `strokex::DEFAULT_TOLERANCE`,
//! the CPU twins unless `*_gpu_*`) against
//! resvg 0.50 / tiny-skia 0.12, both rendering the same usvg tree at the
//! same size:
//!
//! - every SVG in `testdata/` at the SVG's own size, one snapshot per
//!   top-level feature folder (`testdata__stroke`, ...);
//! - every SVG in `../shared/corpus/resvg/` at width 300 (height by aspect
//!   ratio, as resvg's harness and the corpus README do), one snapshot per
//!   folder (`resvg__painting__stroke-linejoin`, ...); skipped, loudly, when
//!   the corpus is absent.
//!
//! Per file, on un-premultiplied RGBA8 with the pixels transparent in both
//! images ignored: pixels whose largest channel difference is above 1 and
//! above 16, the mean absolute channel difference (3 decimals) and the
//! number of compared pixels. The insta snapshots under
//! `snapshots/compare/` hold these figures, so every change shows in review.
//! A failed file (see [`FAIL_SHARE`]) is written as expected | diff | actual
//! to `test-failures/` (gitignored) and its path printed.
//!
//! The GPU backend (the GPU stroker and rasterizer, what `strokex render
//! --backend gpu` runs) is compared the same way by `*_gpu_against_resvg`,
//! with its own snapshots under `snapshots/compare_gpu/` and the same
//! failure rule. They run on any wgpu adapter (lavapipe in CI, which made
//! the snapshots); without one they say they skipped (a failure under
//! `STROKEX_REQUIRE_GPU=1`). Another adapter may move a figure by a pixel
//! where its f32 division or square root rounds differently, which the
//! snapshot then shows.
//!
//! With `RESVG_COMPARE_REF=1` the corpus test also prints, per file, how
//! our resvg render differs from the corpus' reference PNG (`REF file over1
//! over16 compared`): a check of the setup.
//!
//! Text: the usvg font database is left empty, so text converts to nothing
//! in the tree both renderers draw; the figures do not depend on the
//! machine's fonts (text rendering is not compared here).

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::Path;

use crate::util::{
    diff, gpu_or_skip, render_pair_with, side_by_side, svgs, workspace, Backend, Diff, Sizing,
};

/// A file fails when more than this share of its compared pixels differ by
/// more than 16 in some channel *outside the anti-aliasing band*, i.e. at a
/// pixel that is not on an edge of both images (`crate::util::edge_mask`:
/// some 3 x 3 neighbour differs by more than 16). The share is zero: no
/// such pixel is allowed.
///
/// Why not a share of all pixels off by > 16 (e.g. 1 %): on edge pixels two
/// correct renderers legitimately differ by far more than 16. tiny-skia
/// anti-aliases with 4 sub-scanlines (`SUPERSAMPLE_SHIFT = 2` in
/// `scan/path_aa.rs`), so a near-horizontal edge's coverage is quantised in
/// steps of 1/4 (up to ±32/255); strokex flattens within 0.25 px, and a
/// chord of a convex curve lies up to 0.25 px inside it (up to 64/255 of
/// coverage); and the comparison is on un-premultiplied colour, where a
/// small coverage difference between two overlapping edges (a shape over
/// another of a different colour) moves the colour of a low-alpha pixel by
/// a lot. So nearly every edge pixel of a curved shape may be off by > 16,
/// and the share of such pixels is the test's perimeter-to-area ratio (1.5 %
/// for the corpus' plain circle, near 100 % for thin strokes), not a
/// property of the renderer. What a correct renderer must meet is that all
/// these differences stay within the band where both renderers see an edge:
/// both place every edge within 0.25 px + one sub-scanline of the true one,
/// so an edge pixel of one image is within one pixel of an edge of the
/// other. Off the band both images are locally flat (the inside of a fill,
/// stroke or gradient, or the background), where correct renderers agree to
/// within rounding; a wrong join, cap, dash, fill rule, paint or a missing
/// or extra piece of geometry wider than about 2 px shows up there.
const FAIL_SHARE: f64 = 0.0;

/// Width at which the corpus is rendered (its reference PNGs' width).
const CORPUS_WIDTH: u32 = 300;

/// Folders of the corpus in which no file may fail: the stroke geometry
/// this project is about (caps, joins) and plain shapes.
const CORPUS_STRICT: &[&str] = &[
    "painting/stroke-linecap",
    "painting/stroke-linejoin",
    "shapes/",
];

/// One file's result.
struct Row {
    /// Name inside its folder.
    file: String,
    /// Path relative to the root of its suite, for messages.
    rel: String,
    outcome: Result<(Diff, Vec<&'static str>), String>,
}

impl Row {
    fn warned(&self) -> bool {
        matches!(&self.outcome, Ok((_, w)) if !w.is_empty())
    }

    /// Whether the file fails: an error, or too many pixels off by > 16 in
    /// a file without unsupported features.
    fn failed(&self) -> bool {
        match &self.outcome {
            Err(_) => true,
            Ok((d, w)) => w.is_empty() && interior16_share(d) > FAIL_SHARE,
        }
    }

    /// Over the threshold but excused by unsupported features.
    fn excused(&self) -> bool {
        match &self.outcome {
            Err(_) => false,
            Ok((d, w)) => !w.is_empty() && interior16_share(d) > FAIL_SHARE,
        }
    }
}

fn interior16_share(d: &Diff) -> f64 {
    if d.compared == 0 {
        0.0
    } else {
        d.interior16 as f64 / d.compared as f64
    }
}

fn table(rows: &[Row]) -> String {
    let fw = rows
        .iter()
        .map(|r| r.file.len())
        .chain(["file".len()])
        .max()
        .unwrap();
    let mut s = format!(
        "{:<fw$}  {:>6}  {:>6}  {:>7}  {:>8}  warnings\n",
        "file", "over1", "over16", "mean", "compared"
    );
    for r in rows {
        match &r.outcome {
            Ok((d, w)) => {
                let w = if w.is_empty() {
                    "-".to_string()
                } else {
                    w.join(",")
                };
                writeln!(
                    s,
                    "{:<fw$}  {:>6}  {:>6}  {:>7.3}  {:>8}  {w}",
                    r.file, d.over1, d.over16, d.mean, d.compared
                )
                .unwrap();
            }
            Err(e) => writeln!(s, "{:<fw$}  ERROR {e}", r.file).unwrap(),
        }
    }
    s
}

/// Render and compare every file; `group` maps a path relative to `root`
/// to (folder, file name inside it). Failed files are written to
/// `test-failures/<prefix>__<folder>__<file>.png`.
fn compare_all(
    root: &Path,
    prefix: &str,
    sizing: Sizing,
    backend: Backend,
    group: impl Fn(&Path) -> (String, String),
) -> BTreeMap<String, Vec<Row>> {
    let mut files = Vec::new();
    svgs(root, &mut files);
    assert!(!files.is_empty(), "no SVGs under {}", root.display());
    let out_dir = workspace().join("test-failures");
    let mut folders: BTreeMap<String, Vec<Row>> = BTreeMap::new();
    let mut size_mismatch = Vec::new();
    for f in &files {
        let rel_path = f.strip_prefix(root).unwrap();
        let (folder, file) = group(rel_path);
        let rel = rel_path.to_string_lossy().into_owned();
        let row = match render_pair_with(f, sizing, backend) {
            Err(e) => Row {
                file,
                rel,
                outcome: Err(e),
            },
            Ok(pair) => {
                // The corpus' reference PNGs are resvg's renders at the size
                // resvg's harness uses: ours must have that size (a check of
                // the sizing, not of the pixels: the PNGs come from another
                // resvg commit).
                let png = f.with_extension("png");
                if matches!(sizing, Sizing::Width(_)) && png.is_file() {
                    let dims = image::image_dimensions(&png).unwrap();
                    if dims != (pair.expected.width, pair.expected.height) {
                        size_mismatch.push(format!("{rel}: {dims:?}"));
                    }
                    if std::env::var_os("RESVG_COMPARE_REF").is_some() {
                        let r = image::open(&png).unwrap().to_rgba8();
                        let r = crate::util::Rgba {
                            width: r.width(),
                            height: r.height(),
                            data: r.into_raw(),
                        };
                        let d = diff(&r, &pair.expected);
                        println!("REF {rel} {} {} {}", d.over1, d.over16, d.compared);
                    }
                }
                let d = diff(&pair.expected, &pair.actual);
                let row = Row {
                    file,
                    rel,
                    outcome: Ok((d, pair.warnings.clone())),
                };
                if row.failed() {
                    std::fs::create_dir_all(&out_dir).unwrap();
                    let name = format!(
                        "{prefix}__{}.png",
                        row.rel.trim_end_matches(".svg").replace('/', "__")
                    );
                    let png = out_dir.join(name);
                    side_by_side(&pair.expected, &pair.actual)
                        .save(&png)
                        .unwrap();
                    println!(
                        "FAILED {prefix}/{}: {} of {} px off by >16 ({:.2} %), {} outside the AA band; \
                         expected | diff | actual written to {}",
                        row.rel,
                        d.over16,
                        d.compared,
                        100.0 * d.over16 as f64 / d.compared.max(1) as f64,
                        d.interior16,
                        png.display()
                    );
                }
                row
            }
        };
        if let Err(e) = &row.outcome {
            println!("FAILED {prefix}/{}: {e}", row.rel);
        }
        folders.entry(folder).or_default().push(row);
    }
    assert!(
        size_mismatch.is_empty(),
        "rendered at another size than the reference PNG: {size_mismatch:?}"
    );
    for rows in folders.values_mut() {
        rows.sort_by(|a, b| a.file.cmp(&b.file));
    }
    folders
}

/// Print the per-folder summary and check the snapshots. Returns the
/// failed files per folder.
fn report(
    prefix: &str,
    snapshots: &str,
    folders: &BTreeMap<String, Vec<Row>>,
) -> BTreeMap<String, Vec<String>> {
    println!(
        "{prefix}: folder  files  failures  excused(unsupported)  warned  \
         over16>1%(not a failure criterion)  mean-of-means"
    );
    let mut failed = BTreeMap::new();
    for (folder, rows) in folders {
        let means: Vec<f64> = rows
            .iter()
            .filter_map(|r| r.outcome.as_ref().ok().map(|(d, _)| d.mean))
            .collect();
        let mom = if means.is_empty() {
            0.0
        } else {
            means.iter().sum::<f64>() / means.len() as f64
        };
        let f: Vec<String> = rows
            .iter()
            .filter(|r| r.failed())
            .map(|r| r.rel.clone())
            .collect();
        let over1pc = rows
            .iter()
            .filter(
                |r| matches!(&r.outcome, Ok((d, _)) if d.over16 as f64 > 0.01 * d.compared as f64),
            )
            .count();
        println!(
            "{prefix}: {folder}  {}  {}  {}  {}  {over1pc}  {mom:.3}",
            rows.len(),
            f.len(),
            rows.iter().filter(|r| r.excused()).count(),
            rows.iter().filter(|r| r.warned()).count(),
        );
        failed.insert(folder.clone(), f);
    }
    let mut settings = insta::Settings::clone_current();
    settings.set_snapshot_path(workspace().join(snapshots));
    settings.set_prepend_module_to_snapshot(false);
    settings.bind(|| {
        for (folder, rows) in folders {
            let name = format!("{prefix}__{}", folder.replace('/', "__"));
            insta::assert_snapshot!(name, table(rows));
        }
    });
    failed
}

/// testdata folders whose reference is not resvg: `overlap` (edges that
/// overlap inside a pixel) is measured against a 16x supersampled truth in
/// `ground_truth.rs`, where resvg's own renders are off by up to 142/255;
/// it stays in the snapshots, but its difference from resvg is no failure.
const TESTDATA_NOT_RESVG: &[&str] = &["overlap"];

/// testdata files that differ from resvg for a known, open reason (named
/// in the issue notes), listed in the snapshots but not failed on:
/// `mask/luminance.svg`, the low-alpha colour of a gradient under a
/// luminance mask (resvg keeps every layer as premultiplied RGBA8, so at
/// low alpha the un-premultiplied colour it shows is coarse; strokex keeps
/// f32 layers and rounds only the mask).
const TESTDATA_KNOWN: &[&str] = &["mask/luminance.svg"];

fn testdata_on(backend: Backend, prefix: &str, snapshots: &str) {
    let root = workspace().join("testdata");
    let folders = compare_all(&root, prefix, Sizing::Own, backend, |rel| {
        let mut c = rel.components();
        let folder = c.next().unwrap().as_os_str().to_string_lossy().into_owned();
        let rest = c.as_path().to_string_lossy().into_owned();
        (folder, rest)
    });
    let n: usize = folders.values().map(Vec::len).sum();
    assert!(n >= 40, "testdata/ has only {n} SVGs");
    let failed: Vec<String> = report(prefix, snapshots, &folders)
        .into_iter()
        .filter(|(folder, _)| !TESTDATA_NOT_RESVG.contains(&folder.as_str()))
        .flat_map(|(_, files)| files)
        .filter(|f| !TESTDATA_KNOWN.iter().any(|k| f.ends_with(k)))
        .collect();
    assert!(
        failed.is_empty(),
        "{} testdata file(s) differ from resvg beyond the threshold: {failed:?}",
        failed.len()
    );
}

fn corpus_on(backend: Backend, prefix: &str, snapshots: &str) {
    let root = workspace().join("../shared/corpus/resvg");
    if !root.is_dir() {
        println!("SKIPPED: ../shared/corpus/resvg not found");
        return;
    }
    let root = root.canonicalize().unwrap();
    let folders = compare_all(&root, prefix, Sizing::Width(CORPUS_WIDTH), backend, |rel| {
        let folder = rel
            .parent()
            .map(|p| p.to_string_lossy().into_owned())
            .unwrap_or_default();
        let file = rel.file_name().unwrap().to_string_lossy().into_owned();
        (folder, file)
    });
    let n: usize = folders.values().map(Vec::len).sum();
    assert!(n >= 400, "the corpus has only {n} SVGs");
    let failed = report(prefix, snapshots, &folders);
    let all: Vec<&String> = failed.values().flatten().collect();
    println!("{prefix}: {} failing file(s) of {n}: {all:?}", all.len());
    let strict: Vec<&String> = failed
        .iter()
        .filter(|(folder, _)| {
            CORPUS_STRICT
                .iter()
                .any(|s| folder.as_str() == *s || folder.starts_with(s))
        })
        .flat_map(|(_, f)| f)
        .collect();
    assert!(
        strict.is_empty(),
        "{} file(s) of {CORPUS_STRICT:?} differ from resvg beyond the threshold: {strict:?}",
        strict.len()
    );
}

#[test]
fn testdata_against_resvg() {
    testdata_on(Backend::Cpu, "testdata", "snapshots/compare");
}

#[test]
fn corpus_against_resvg() {
    corpus_on(Backend::Cpu, "resvg", "snapshots/compare");
}

#[test]
fn testdata_gpu_against_resvg() {
    if gpu_or_skip() {
        testdata_on(Backend::Gpu, "gpu__testdata", "snapshots/compare_gpu");
    }
}

#[test]
fn corpus_gpu_against_resvg() {
    if gpu_or_skip() {
        corpus_on(Backend::Gpu, "gpu__resvg", "snapshots/compare_gpu");
    }
}
