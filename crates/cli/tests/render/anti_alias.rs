//! `AntiAlias::Resvg` (`--anti-alias resvg`, `strokex_raster::sampled`):
//! tiny-skia's 4 x 4 samples, so that edges falling on its sample centres
//! come out as resvg draws them, on both backends with the same bytes.

use std::path::PathBuf;

use rayon::prelude::*;
use strokex::AntiAlias;

use crate::suite::{evaluate, suite_root, svgs as suite_svgs, tally, Outcome, Renderer};
use crate::truth::{errors, truth};
use crate::util::{
    diff, gpu_or_skip, render_pair_aa, side_by_side, svgs, workspace, Backend, Sizing,
};

fn files() -> Vec<PathBuf> {
    let mut files = Vec::new();
    svgs(&workspace().join("testdata/anti-alias"), &mut files);
    assert!(!files.is_empty(), "testdata/anti-alias is empty");
    files
}

/// On `testdata/anti-alias` (resvg's suite frame at scale 3.75, rectangles
/// and a triangle with edges on sample centres, a hairline), the resvg mode
/// matches resvg's alpha within 1 and no pixel is off by more than 16,
/// while exact area is off by more than 16 on a thousand pixels or more
/// (so the files do test the rule). On a failure, expected | diff | actual
/// goes to `test-failures/`.
#[test]
fn resvg_anti_aliasing_matches_resvg_at_sample_centres() {
    for backend in [Backend::Cpu, Backend::Gpu] {
        if backend == Backend::Gpu && !gpu_or_skip() {
            continue;
        }
        for f in files() {
            let name = f.file_stem().unwrap().to_string_lossy().into_owned();
            let exact = render_pair_aa(&f, Sizing::Own, backend, AntiAlias::Exact).unwrap();
            let sampled = render_pair_aa(&f, Sizing::Own, backend, AntiAlias::Resvg).unwrap();
            let (de, ds) = (
                diff(&exact.expected, &exact.actual),
                diff(&sampled.expected, &sampled.actual),
            );
            let alpha_off = sampled
                .expected
                .data
                .chunks(4)
                .zip(sampled.actual.data.chunks(4))
                .map(|(a, b)| a[3].abs_diff(b[3]))
                .max()
                .unwrap_or(0);
            println!(
                "{backend:?} {name}: exact {} px off by > 16, resvg AA {} (alpha within {alpha_off})",
                de.over16, ds.over16
            );
            if ds.over16 > 0 || alpha_off > 1 {
                let dir = workspace().join("test-failures");
                std::fs::create_dir_all(&dir).unwrap();
                let png = dir.join(format!("anti-alias__{backend:?}__{name}.png"));
                side_by_side(&sampled.expected, &sampled.actual)
                    .save(&png)
                    .unwrap();
                panic!(
                    "{backend:?} {name}: resvg AA off resvg ({} px by > 16, alpha by {alpha_off}); \
                     expected | diff | actual written to {}",
                    ds.over16,
                    png.display()
                );
            }
            assert!(
                de.over16 >= 1000,
                "{backend:?} {name}: exact area is off resvg by > 16 on only {} px: \
                 the file no longer tests the sample rule",
                de.over16
            );
        }
    }
}

/// The folders of resvg's suite whose frame edges fall on sample centres,
/// CPU, resvg AA: at least what resvg 0.50 passes minus one (53 of 55 and
/// 4 of 4 when measured); by exact area they pass 18 and 1.
#[test]
fn resvg_anti_aliasing_passes_the_image_folders() {
    let Some(root) = suite_root() else {
        println!("SKIPPED: ../shared/resvg-suite not found (image folders, resvg AA)");
        eprintln!("SKIPPED: ../shared/resvg-suite not found (image folders, resvg AA)");
        return;
    };
    let tests = root.join("tests");
    let mut files = suite_svgs(&tests.join("structure/image"));
    files.extend(suite_svgs(&tests.join("painting/image-rendering")));
    let outcomes: Vec<Outcome> = files
        .par_iter()
        .map(|f| {
            evaluate(
                &root,
                f,
                Renderer::Strokex(strokex::Backend::Cpu, AntiAlias::Resvg),
                false,
            )
        })
        .collect();
    let got = tally(&outcomes);
    for o in outcomes.iter().filter(|o| !o.passed) {
        println!("  fails: {}/{}: {}", o.folder, o.file, o.note);
    }
    for (folder, n, floor) in [
        ("structure/image", 55, 53),
        ("painting/image-rendering", 4, 3),
    ] {
        let (files, passed) = got.get(folder).copied().unwrap_or_default();
        println!("{folder}: {passed} of {files} (floor {floor})");
        assert_eq!(files, n, "{folder}: the suite changed");
        assert!(passed >= floor, "{folder}: {passed} < {floor}");
    }
}

/// Why exact area stays the default: on a sample of the corpus' stroke
/// tests (every third file of `painting/stroke*`, at width 300), strokex's
/// exact area is nearer the 16x ground truth (`crate::truth`) than its own
/// resvg mode, file by file on average; resvg's figure is printed beside.
#[test]
fn exact_area_is_nearer_the_truth_than_resvg_anti_aliasing() {
    let root = workspace().join("../shared/corpus/resvg");
    if !root.is_dir() {
        println!("SKIPPED: ../shared/corpus/resvg not found (anti-aliasing against the truth)");
        eprintln!("SKIPPED: ../shared/corpus/resvg not found (anti-aliasing against the truth)");
        return;
    }
    let mut all = Vec::new();
    svgs(&root.join("painting"), &mut all);
    let files: Vec<PathBuf> = all
        .into_iter()
        .filter(|f| {
            f.parent()
                .and_then(|d| d.file_name())
                .is_some_and(|d| d.to_string_lossy().starts_with("stroke"))
        })
        .step_by(3)
        .collect();
    assert!(files.len() >= 20, "{} stroke files", files.len());
    let rows: Vec<Option<(f64, f64, f64)>> = files
        .par_iter()
        .map(|f| {
            let exact =
                render_pair_aa(f, Sizing::Width(300), Backend::Cpu, AntiAlias::Exact).ok()?;
            if !exact.warnings.is_empty() {
                return None;
            }
            let sampled =
                render_pair_aa(f, Sizing::Width(300), Backend::Cpu, AntiAlias::Resvg).ok()?;
            let t = truth(f, 300).ok()?;
            let e = errors(&t, &exact.actual, &exact.expected).ok()?;
            let s = errors(&t, &sampled.actual, &sampled.expected).ok()?;
            Some((e.strokex(), s.strokex(), e.resvg()))
        })
        .collect();
    let measured: Vec<(f64, f64, f64)> = rows.into_iter().flatten().collect();
    assert!(
        measured.len() >= 20,
        "only {} files measured",
        measured.len()
    );
    let n = measured.len() as f64;
    let mean = |k: fn(&(f64, f64, f64)) -> f64| measured.iter().map(k).sum::<f64>() / n;
    let (exact, sampled, resvg) = (mean(|r| r.0), mean(|r| r.1), mean(|r| r.2));
    println!(
        "{} stroke files, mean error against the 16x truth (0-255, premultiplied): \
         exact {exact:.3}, resvg AA {sampled:.3}, resvg 0.50 {resvg:.3}",
        measured.len()
    );
    assert!(
        exact < sampled,
        "exact area {exact:.3} is not nearer the truth than resvg AA {sampled:.3}"
    );
}
