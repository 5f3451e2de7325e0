//! Filters and patterns, the offscreen content (`ImageSource::Scene`),
//! against resvg's suite (`../shared/resvg-suite/tests/filters/*` and
//! `tests/paint-servers/pattern`), by the suite README's rule
//! ([`crate::suite`]):
//!
//! * every file on the CPU twins, with a floor per folder ([`FLOORS`]:
//!   the pass counts measured when the floors were set, 2026-12, with
//!   `cargo run --release -p strokex --example suite -- --resvg filters
//!   paint-servers/pattern`; resvg 0.50's own counts beside them);
//! * on the GPU backend, every filters file and a sample of the pattern
//!   files ([`GPU_SAMPLE`]: every n-th, lavapipe is slow), which must give
//!   the very bytes of the CPU twins: a scene that paints offscreen
//!   content (filter layers, pattern tiles) is drawn on the CPU twins
//!   whatever the backend (the renderer's rule, `-v` says so), so such a
//!   file is the same bytes everywhere.
//!
//! Skipped, loudly, when `../shared/resvg-suite` is absent.

use std::collections::BTreeMap;

use rayon::prelude::*;

use crate::suite::{evaluate, suite_root, svgs, tally, Outcome, Renderer};

/// (folder, files, strokex CPU floor, resvg 0.50's count on the same
/// references). Where strokex is below resvg: `feTurbulence/
/// stitchTiles=stitch` (strokex-filter fits the stitch tile in user units,
/// as the specification says, resvg in layer pixels) and
/// `pattern/tiny-pattern-upscaled` (anti-aliasing of the tile's circles:
/// faint edge pixels, repeated 64 times, pass 1 % of the image).
const FLOORS: &[(&str, usize, usize, usize)] = &[
    ("filters/enable-background", 21, 21, 21),
    ("filters/feBlend", 10, 10, 10),
    ("filters/feColorMatrix", 16, 16, 16),
    ("filters/feComponentTransfer", 22, 22, 22),
    ("filters/feComposite", 19, 19, 19),
    ("filters/feConvolveMatrix", 25, 25, 25),
    ("filters/feDiffuseLighting", 22, 21, 21),
    ("filters/feDisplacementMap", 1, 1, 1),
    ("filters/feDistantLight", 4, 4, 4),
    ("filters/feDropShadow", 8, 8, 8),
    ("filters/feFlood", 8, 7, 7),
    ("filters/feGaussianBlur", 13, 12, 12),
    ("filters/feImage", 27, 25, 25),
    ("filters/feMerge", 3, 2, 2),
    ("filters/feMorphology", 14, 13, 13),
    ("filters/feOffset", 9, 8, 8),
    ("filters/fePointLight", 4, 3, 3),
    ("filters/feSpecularLighting", 8, 8, 8),
    ("filters/feSpotLight", 12, 11, 11),
    ("filters/feTile", 7, 6, 6),
    ("filters/feTurbulence", 19, 17, 18),
    ("filters/filter", 74, 69, 69),
    ("filters/flood-color", 7, 7, 7),
    ("filters/flood-opacity", 2, 2, 2),
    ("paint-servers/pattern", 31, 23, 24),
];

/// The GPU run takes every this-many-th file of the folders above.
const GPU_SAMPLE: usize = 12;

fn files() -> Option<(std::path::PathBuf, Vec<std::path::PathBuf>)> {
    let Some(root) = suite_root() else {
        println!("SKIPPED: ../shared/resvg-suite not found (filter and pattern floors)");
        eprintln!("SKIPPED: ../shared/resvg-suite not found (filter and pattern floors)");
        return None;
    };
    let tests = root.join("tests");
    let mut files = svgs(&tests.join("filters"));
    files.extend(svgs(&tests.join("paint-servers/pattern")));
    Some((root, files))
}

#[test]
fn filters_and_patterns_keep_their_floors_on_the_cpu() {
    let Some((root, files)) = files() else {
        return;
    };
    let outcomes: Vec<Outcome> = files
        .par_iter()
        .map(|f| {
            evaluate(
                &root,
                f,
                Renderer::Strokex(strokex::Backend::Cpu, strokex::AntiAlias::Exact),
                false,
            )
        })
        .collect();
    let got: BTreeMap<String, (usize, usize)> = tally(&outcomes);
    let mut low = Vec::new();
    for &(folder, n, floor, resvg) in FLOORS {
        let (files, passed) = got.get(folder).copied().unwrap_or_default();
        println!("{folder}: {passed} of {files} (floor {floor}, resvg 0.50 {resvg})");
        assert_eq!(
            files, n,
            "{folder}: the suite changed ({files} files, {n} expected)"
        );
        if passed < floor {
            low.push(format!("{folder}: {passed} < {floor}"));
        }
    }
    assert_eq!(
        got.len(),
        FLOORS.len(),
        "folders without a floor: {:?}",
        got.keys()
            .filter(|k| !FLOORS.iter().any(|f| f.0 == k.as_str()))
            .collect::<Vec<_>>()
    );
    for o in outcomes.iter().filter(|o| !o.passed) {
        println!("  fails: {}/{}: {}", o.folder, o.file, o.note);
    }
    assert!(low.is_empty(), "below the floor: {low:?}");
    let filters: usize = FLOORS
        .iter()
        .filter(|f| f.0.starts_with("filters/"))
        .map(|f| got[f.0].1)
        .sum();
    // Issue 14's bar: 93 % of the filters folder.
    assert!(filters * 100 >= 93 * 355, "filters: {filters} of 355");
}

#[test]
fn gpu_gives_the_cpu_bytes_on_filters_and_patterns() {
    let Some((root, files)) = files() else {
        return;
    };
    if !crate::util::gpu_or_skip() {
        return;
    }
    let in_filters = |f: &std::path::Path| f.strip_prefix(root.join("tests/filters")).is_ok();
    let sample: Vec<_> = files
        .iter()
        .filter(|f| in_filters(f))
        .chain(files.iter().filter(|f| !in_filters(f)).step_by(GPU_SAMPLE))
        .collect();
    assert!(sample.len() >= 355, "only {} files sampled", sample.len());
    let mut differ = Vec::new();
    let mut offscreen = 0;
    let mut identical = 0;
    for f in &sample {
        let rel = f
            .strip_prefix(root.join("tests"))
            .unwrap()
            .to_string_lossy()
            .into_owned();
        let cpu = evaluate(
            &root,
            f,
            Renderer::Strokex(strokex::Backend::Cpu, strokex::AntiAlias::Exact),
            true,
        );
        let gpu = evaluate(
            &root,
            f,
            Renderer::Strokex(strokex::Backend::Gpu, strokex::AntiAlias::Exact),
            true,
        );
        let (Some(a), Some(b)) = (&cpu.image, &gpu.image) else {
            assert_eq!(cpu.image.is_none(), gpu.image.is_none(), "{rel}");
            continue;
        };
        if std::fs::read_to_string(f).is_ok_and(|s| s.contains("<filter") || s.contains("<pattern"))
        {
            offscreen += 1;
        }
        let off: Vec<u8> = a
            .data
            .iter()
            .zip(&b.data)
            .map(|(x, y)| x.abs_diff(*y))
            .filter(|d| *d > 0)
            .collect();
        if off.is_empty() {
            identical += 1;
            continue;
        }
        let worst = off.iter().copied().max().unwrap_or(0);
        println!("{rel}: {} channel(s) differ, by at most {worst}", off.len());
        differ.push(rel);
    }
    println!(
        "{identical} of {} sampled files byte-identical",
        sample.len()
    );
    assert!(
        offscreen >= 25,
        "only {offscreen} sampled files hold filters or patterns"
    );
    assert!(differ.is_empty(), "GPU and CPU bytes differ: {differ:?}");
}
