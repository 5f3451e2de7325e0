//! Band-by-band rendering (`strokex_raster::band`, issue 17's bounded
//! memory) gives the bytes of the one-pass render: every SVG of
//! `testdata/` and of the shared corpus, rendered by the CPU twin with the
//! band budget at one piece (every tile row its own band) and at a few
//! thousand pieces (bands of a few rows), against the default budget, under
//! which all of these files are one band.

use std::path::{Path, PathBuf};

use crate::util::{parse_svg, svgs, workspace, TOL};
use strokex_encode::{encode, EncodeOptions};
use strokex_raster::{render_with_budget, Rendered};
use strokex_stroke::expand_cpu;

/// Renders `f` at each budget; `None` when the pipeline rejects the file
/// (the corpus holds such files on purpose).
fn renders(f: &Path, budgets: &[u64]) -> Option<Vec<Rendered>> {
    let tree = parse_svg(f).ok()?;
    let enc = encode(&tree, &EncodeOptions::for_tree(&tree)).ok()?;
    let soup = expand_cpu(&enc, TOL).ok()?;
    budgets
        .iter()
        .map(|&b| render_with_budget(&enc, &soup, Some([255, 255, 255, 255]), b).ok())
        .collect()
}

fn check(files: &[PathBuf]) -> usize {
    let mut done = 0;
    for f in files {
        let Some(r) = renders(f, &[u64::MAX, 1, 3000]) else {
            continue;
        };
        done += 1;
        for (k, other) in r[1..].iter().enumerate() {
            assert!(
                other == &r[0],
                "{}: banded render (budget #{k}) differs from the one-pass render",
                f.display()
            );
        }
    }
    done
}

#[test]
fn banded_render_matches_one_pass_on_testdata() {
    let mut files = Vec::new();
    svgs(&workspace().join("testdata"), &mut files);
    assert!(files.len() > 20, "testdata has {} SVGs", files.len());
    let done = check(&files);
    assert!(done > 20, "only {done} testdata files rendered");
}

#[test]
fn banded_render_matches_one_pass_on_the_shared_corpus() {
    let corpus = workspace().join("../shared/corpus");
    if !corpus.is_dir() {
        eprintln!(
            "SKIPPED: {} is absent; the banded comparison did not run",
            corpus.display()
        );
        return;
    }
    let mut files = Vec::new();
    svgs(&corpus, &mut files);
    let done = check(&files);
    eprintln!("banded render: {done} corpus files compared");
    assert!(done > 100, "only {done} corpus files rendered");
}

/// The GPU rasterizer's bands (`GpuRasterizer::render_with_budget`: the
/// CPU twin's band plan, each band binned within its rows by `bin.wgsl` and
/// drawn by `fine.wgsl` into its rows of the image) give the bytes of its
/// one-band render: every SVG of `testdata/` (with a background, so every
/// pixel is written) at a budget of one piece (each tile row its own band)
/// and of a few thousand, and the tiger at the latter (lavapipe's cost: each
/// band is a pass over all the scene's lines).
#[test]
fn gpu_banded_render_matches_one_band() {
    let Some(gpu) = strokex_gpu::test_support::gpu_or_skip() else {
        return;
    };
    let r = strokex_raster::gpu::GpuRasterizer::new(&gpu).unwrap();
    let mut files = Vec::new();
    svgs(&workspace().join("testdata"), &mut files);
    let mut runs: Vec<(PathBuf, &[u64])> = files.into_iter().map(|f| (f, &[1, 3000][..])).collect();
    let corpus = workspace().join("../shared/corpus");
    for f in ["tiger.svg"] {
        if corpus.join(f).is_file() {
            runs.push((corpus.join(f), &[3000]));
        }
    }
    let (mut done, mut split) = (0, 0);
    for (f, budgets) in &runs {
        let Ok(tree) = parse_svg(f) else { continue };
        let Ok(enc) = encode(&tree, &EncodeOptions::for_tree(&tree)) else {
            continue;
        };
        let Ok(soup) = expand_cpu(&enc, TOL) else {
            continue;
        };
        let bg = Some([255, 255, 255, 255]);
        let Ok((one, s1)) = r.render_with_budget(&gpu, &enc, &soup, bg, u64::MAX) else {
            continue;
        };
        assert_eq!(s1.bands, 1, "{}", f.display());
        done += 1;
        for &budget in *budgets {
            let (b, s) = r.render_with_budget(&gpu, &enc, &soup, bg, budget).unwrap();
            assert!(
                b == one,
                "{}: GPU bands (budget {budget}) differ from one band",
                f.display()
            );
            assert_eq!(
                (s.lines, s.pieces),
                (s1.lines, s1.pieces),
                "{}",
                f.display()
            );
            if s.bands > 1 {
                split += 1;
            }
        }
    }
    assert!(done > 20, "only {done} files rendered");
    assert!(split > 20, "only {split} renders were split into bands");
}
