//! `AntiAlias::Resvg` (`--anti-alias resvg`, `strokex_raster::sampled`):
//! tiny-skia's 4 x 4 samples, so that edges falling on its sample centres
//! come out as resvg draws them, on both backends with the same bytes.

use std::path::PathBuf;

use rayon::prelude::*;
use strokex::AntiAlias;

use crate::suite::{evaluate, suite_root, svgs as suite_svgs, tally, Outcome, Renderer};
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
