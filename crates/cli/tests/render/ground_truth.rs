//! Which 1× render is closer to the truth: strokex (CPU pipeline, as in
//! `resvg_compare`: the default tolerance, 0.1) or resvg 0.50 / tiny-skia 0.12?
//!
//! Files: every SVG of the corpus' stroke tests (`painting/stroke*/`) and
//! shape tests (`shapes/*/`) in `../shared/corpus/resvg/` (skipped, loudly,
//! when the corpus is absent), at width 300 as in `resvg_compare`.
//!
//! Truth: resvg's render of the same tree at 16× the output size (the same
//! viewport, scale transform × 16), each 16 × 16 block averaged in
//! premultiplied RGBA (`crate::truth::truth`). Error: the mean absolute
//! difference per channel, 0–255, in premultiplied colour, over the pixels
//! not transparent in all three images; `crate::truth`'s docs give the
//! reasons for these choices. The figure of a folder or group is the mean
//! of its files' errors (each test weighs the same); the error pooled over
//! all compared pixels is printed too.
//!
//! Asserted: per group (stroke tests, shape tests), strokex's mean error is
//! at most resvg's. Files that strokex cannot render, or whose scene holds
//! features strokex does not support (it warns), are left out of both
//! renderers' figures and listed in the snapshots.
//!
//! What the truth is and is not: it removes the 1× anti-aliasing and
//! flattening errors (both are 16× smaller in output pixels at 16×; a
//! stroke thinner than 1 px, which tiny-skia draws as a hairline at 1×, is
//! a filled outline at 16×), but it is resvg's own reading of the file:
//! where strokex and resvg disagree on the geometry itself (e.g. the cap
//! direction of a degenerate cubic), the truth sides with resvg.
//!
//! Snapshots under `snapshots/ground_truth/`: one per folder with the
//! per-file figures, one (`groups`) with the per-group figures.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use crate::truth::{errors, truth, FileError};
use crate::util::{render_pair, svgs, workspace, Sizing};
use rayon::prelude::*;

/// Width at which the corpus is rendered (as in `resvg_compare`).
const WIDTH: u32 = 300;

/// The two groups: name and the corpus folders (relative to the suite's
/// root) whose name starts with the prefix.
const GROUPS: &[(&str, &str)] = &[("stroke", "painting/stroke"), ("shapes", "shapes/")];

struct Row {
    group: &'static str,
    folder: String,
    file: String,
    outcome: Result<FileError, String>,
}

fn measure(root: &Path, f: &Path, group: &'static str) -> Row {
    let rel = f.strip_prefix(root).unwrap();
    let folder = rel.parent().unwrap().to_string_lossy().into_owned();
    let file = rel.file_name().unwrap().to_string_lossy().into_owned();
    let outcome = (|| {
        let pair = render_pair(f, Sizing::Width(WIDTH))?;
        if !pair.warnings.is_empty() {
            return Err(format!("unsupported: {}", pair.warnings.join(",")));
        }
        let t = truth(f, WIDTH).map_err(|e| format!("truth: {e}"))?;
        errors(&t, &pair.actual, &pair.expected)
    })();
    Row {
        group,
        folder,
        file,
        outcome,
    }
}

/// Figures of a set of files (the excluded ones left out).
#[derive(Default)]
struct Summary {
    files: usize,
    excluded: usize,
    strokex: f64,
    resvg: f64,
    strokex_pooled: f64,
    resvg_pooled: f64,
    strokex_straight: f64,
    resvg_straight: f64,
    strokex_closer: usize,
}

fn summary<'a>(rows: impl IntoIterator<Item = &'a Row>) -> Summary {
    let mut s = Summary::default();
    let (mut sum_s, mut sum_r, mut n) = (0.0, 0.0, 0usize);
    for r in rows {
        match &r.outcome {
            Err(_) => s.excluded += 1,
            Ok(e) => {
                s.files += 1;
                s.strokex += e.strokex();
                s.resvg += e.resvg();
                s.strokex_straight += e.strokex_straight();
                s.resvg_straight += e.resvg_straight();
                sum_s += e.strokex_sum;
                sum_r += e.resvg_sum;
                n += 4 * e.compared;
                if e.strokex() <= e.resvg() {
                    s.strokex_closer += 1;
                }
            }
        }
    }
    if s.files > 0 {
        let k = s.files as f64;
        s.strokex /= k;
        s.resvg /= k;
        s.strokex_straight /= k;
        s.resvg_straight /= k;
    }
    if n > 0 {
        s.strokex_pooled = sum_s / n as f64;
        s.resvg_pooled = sum_r / n as f64;
    }
    s
}

fn folder_table(rows: &[&Row]) -> String {
    let m = summary(rows.iter().copied());
    let label = format!("(mean of {} files)", m.files);
    let fw = rows
        .iter()
        .map(|r| r.file.len())
        .chain(["file".len(), label.len()])
        .max()
        .unwrap();
    let mut s = format!(
        "{:<fw$}  {:>8}  {:>8}  {:>8}  {:>9}  {:>9}\n",
        "file", "compared", "strokex", "resvg", "strokex8", "resvg8"
    );
    for r in rows {
        match &r.outcome {
            Ok(e) => writeln!(
                s,
                "{:<fw$}  {:>8}  {:>8.3}  {:>8.3}  {:>9.3}  {:>9.3}",
                r.file,
                e.compared,
                e.strokex(),
                e.resvg(),
                e.strokex_straight(),
                e.resvg_straight()
            )
            .unwrap(),
            Err(e) => writeln!(s, "{:<fw$}  EXCLUDED {e}", r.file).unwrap(),
        }
    }
    writeln!(
        s,
        "{:<fw$}  {:>8}  {:>8.3}  {:>8.3}  {:>9.3}  {:>9.3}",
        label, "", m.strokex, m.resvg, m.strokex_straight, m.resvg_straight
    )
    .unwrap();
    s
}

#[test]
fn stroke_and_shape_tests_against_16x_truth() {
    let root = workspace().join("../shared/corpus/resvg");
    if !root.is_dir() {
        eprintln!("SKIPPED ground_truth: ../shared/corpus/resvg not found");
        return;
    }
    let root = root.canonicalize().unwrap();
    let mut all = Vec::new();
    svgs(&root, &mut all);
    let files: Vec<(PathBuf, &'static str)> = all
        .into_iter()
        .filter_map(|f| {
            let rel = f
                .strip_prefix(&root)
                .unwrap()
                .to_string_lossy()
                .into_owned();
            GROUPS
                .iter()
                .find(|(_, prefix)| rel.starts_with(prefix))
                .map(|(g, _)| (f, *g))
        })
        .collect();
    let rows: Vec<Row> = files
        .par_iter()
        .map(|(f, g)| measure(&root, f, g))
        .collect();

    let mut folders: BTreeMap<&str, Vec<&Row>> = BTreeMap::new();
    for r in &rows {
        folders.entry(&r.folder).or_default().push(r);
    }
    let mut settings = insta::Settings::clone_current();
    settings.set_snapshot_path(workspace().join("snapshots/ground_truth"));
    settings.set_prepend_module_to_snapshot(false);

    let mut groups = format!(
        "{:<7}  {:>5}  {:>8}  {:>7}  {:>7}  {:>14}  {:>12}  {:>13}  {:>11}  {:>8}  {:>6}\n",
        "group",
        "files",
        "excluded",
        "strokex",
        "resvg",
        "strokex-pooled",
        "resvg-pooled",
        "strokex8",
        "resvg8",
        "closer",
        "ratio"
    );
    let mut failures = Vec::new();
    for (g, _) in GROUPS {
        let grows: Vec<&Row> = rows.iter().filter(|r| r.group == *g).collect();
        let s = summary(grows.iter().copied());
        writeln!(
            groups,
            "{g:<7}  {:>5}  {:>8}  {:>7.3}  {:>7.3}  {:>14.3}  {:>12.3}  {:>13.3}  {:>11.3}  {:>8}  {:>6.3}",
            s.files,
            s.excluded,
            s.strokex,
            s.resvg,
            s.strokex_pooled,
            s.resvg_pooled,
            s.strokex_straight,
            s.resvg_straight,
            s.strokex_closer,
            s.strokex / s.resvg,
        )
        .unwrap();
        for r in &grows {
            if let Err(e) = &r.outcome {
                println!("EXCLUDED {}/{}: {e}", r.folder, r.file);
            }
        }
        assert!(s.files > 0, "group {g}: no files measured");
        if !(s.strokex <= s.resvg) {
            let mut worst: Vec<(&Row, f64)> = grows
                .iter()
                .filter_map(|r| {
                    r.outcome
                        .as_ref()
                        .ok()
                        .map(|e| (*r, e.strokex() - e.resvg()))
                })
                .collect();
            worst.sort_by(|a, b| b.1.total_cmp(&a.1));
            let worst: Vec<String> = worst
                .iter()
                .take(5)
                .map(|(r, d)| format!("{}/{} (+{d:.3})", r.folder, r.file))
                .collect();
            failures.push(format!(
                "group {g}: strokex's mean error {:.3} > resvg's {:.3}; worst files: {worst:?}",
                s.strokex, s.resvg
            ));
        }
    }
    println!("{groups}");
    settings.bind(|| {
        for (folder, rows) in &folders {
            let name = format!("resvg__{}", folder.replace('/', "__"));
            insta::assert_snapshot!(name, folder_table(rows));
        }
        insta::assert_snapshot!("groups", groups);
    });
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// The worst channel of any pixel of `img` against `truth`, premultiplied,
/// 0–255, and where.
fn worst_pixel(truth: &crate::truth::Truth, img: &crate::util::Rgba) -> (f64, u32, u32) {
    let mut worst = (0.0, 0, 0);
    for y in 0..truth.height {
        for x in 0..truth.width {
            let i = (y * truth.width + x) as usize;
            let got = crate::truth::premultiply(&img.data[i * 4..i * 4 + 4]);
            for (g, t) in got.iter().zip(&truth.data[i]) {
                let e = (g - t).abs();
                if e > worst.0 {
                    worst = (e, x, y);
                }
            }
        }
    }
    worst
}

/// Edges that overlap inside a pixel (`testdata/overlap/`: the zig-zag
/// stroke whose segment outlines overlap, thin self-crossing star strokes,
/// self-crossing fills under both rules, cross-hatching): no channel of
/// any pixel of strokex's render more than 24/255 from the 16× truth, on
/// the CPU and (where an adapter exists) the GPU rasterizer. resvg's worst
/// pixel is printed beside it.
#[test]
fn overlapping_edges_stay_near_the_truth() {
    let mut files = Vec::new();
    svgs(&workspace().join("testdata/overlap"), &mut files);
    assert!(
        files.len() >= 4,
        "testdata/overlap has {} SVGs",
        files.len()
    );
    let mut failures = Vec::new();
    for f in &files {
        let name = f.file_name().unwrap().to_string_lossy().into_owned();
        let cpu = render_pair(f, Sizing::Own).unwrap();
        let t = truth(f, cpu.actual.width).unwrap();
        let mut renders = vec![("cpu", cpu.actual.clone())];
        if crate::util::gpu_or_skip() {
            let gpu =
                crate::util::render_pair_with(f, Sizing::Own, crate::util::Backend::Gpu).unwrap();
            renders.push(("gpu", gpu.actual));
        }
        let (re, rx, ry) = worst_pixel(&t, &cpu.expected);
        for (backend, img) in &renders {
            let (e, x, y) = worst_pixel(&t, img);
            println!(
                "{name} ({backend}): worst pixel {e:.1}/255 at ({x}, {y}); resvg {re:.1}/255 at ({rx}, {ry})"
            );
            if e > 24.0 {
                failures.push(format!(
                    "{name} ({backend}): pixel ({x}, {y}) off by {e:.1}/255"
                ));
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
