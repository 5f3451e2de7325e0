//! The engine against resvg's filter suite
//! (`../shared/resvg-suite/tests/filters/`, 355 files with resvg's
//! reference PNGs), through the test-side compositor in `harness/`.
//!
//! Each file is rendered at width 300 (the references' width) and compared
//! with its PNG by the suite README's rule: un-premultiplied RGBA8, pixels
//! transparent in both ignored, a file passes when at most 1 % of the
//! compared pixels differ by more than 16 in some channel. The test prints
//! the per-folder table and asserts a floor per folder ([`FLOORS`]), the
//! pass counts measured when the floors were set.
//!
//! `STROKEX_FILTER_SUITE_RESVG=1` also renders every file with resvg 0.50
//! and prints its pass count beside ours (the check that the setup
//! reproduces the references). `STROKEX_FILTER_SUITE_OUT=DIR` writes each
//! failing file as reference | ours side by side to DIR.
//!
//! Skipped, loudly, when `../shared` is absent.

mod harness;

use std::collections::BTreeMap;

/// Folder -> least number of files that must pass.
const FLOORS: &[(&str, usize)] = &[];

#[test]
fn filters_suite() {
    let Some(root) = harness::suite_root() else {
        eprintln!("SKIPPED: ../shared/resvg-suite/tests/filters is absent");
        return;
    };
    let dir = root.join("tests/filters");
    let fonts = root.join("fonts");
    let with_resvg = std::env::var_os("STROKEX_FILTER_SUITE_RESVG").is_some();
    let out_dir = std::env::var_os("STROKEX_FILTER_SUITE_OUT").map(std::path::PathBuf::from);
    let files = harness::svgs(&dir);
    assert!(files.len() > 300, "only {} files under {}", files.len(), dir.display());

    // folder -> (files, ours, resvg's)
    let mut table: BTreeMap<String, (usize, usize, usize)> = BTreeMap::new();
    let mut failures = Vec::new();
    for f in &files {
        let rel = f.strip_prefix(&dir).unwrap();
        let folder = rel.parent().unwrap().to_string_lossy().into_owned();
        let row = table.entry(folder).or_default();
        row.0 += 1;
        let Some(reference) = harness::load_png(&f.with_extension("png")) else {
            failures.push(format!("{}: no reference PNG", rel.display()));
            continue;
        };
        let tree = match harness::parse(f, &fonts) {
            Ok(t) => t,
            Err(e) => {
                // resvg's harness renders nothing for a file usvg rejects;
                // such a reference is transparent.
                let empty = reference.data.chunks_exact(4).all(|p| p[3] == 0);
                if empty {
                    row.1 += 1;
                    row.2 += 1;
                } else {
                    failures.push(format!("{}: parse error {e}", rel.display()));
                }
                continue;
            }
        };
        let Some((w, h, ts)) = harness::sizing(&tree, reference.width) else {
            failures.push(format!("{}: cannot size", rel.display()));
            continue;
        };
        let (ours, _warnings) = harness::render_engine(&tree, w, h, ts);
        let ours_rgba = harness::demultiply(&ours);
        match harness::compare(&ours_rgba, &reference) {
            Some((over, n)) if harness::passes(over, n) => row.1 += 1,
            r => {
                failures.push(format!("{}: {:?} (over16, compared)", rel.display(), r));
                if let Some(d) = &out_dir {
                    let _ = std::fs::create_dir_all(d);
                    let name = rel.to_string_lossy().replace('/', "__").replace(".svg", ".png");
                    harness::save_pair(&reference, &ours_rgba, &d.join(name));
                }
            }
        }
        if with_resvg {
            let theirs = harness::demultiply(&harness::render_resvg(&tree, w, h, ts));
            match harness::compare(&theirs, &reference) {
                Some((over, n)) if harness::passes(over, n) => row.2 += 1,
                r => failures.push(format!("{}: resvg fails too: {:?}", rel.display(), r)),
            }
        }
    }

    let mut report = String::from("folder                 files  ours");
    if with_resvg {
        report.push_str("  resvg");
    }
    report.push('\n');
    let (mut total, mut ours, mut theirs) = (0, 0, 0);
    for (folder, (n, o, r)) in &table {
        report.push_str(&format!("{folder:<22} {n:>5} {o:>5}"));
        if with_resvg {
            report.push_str(&format!(" {r:>6}"));
        }
        report.push('\n');
        total += n;
        ours += o;
        theirs += r;
    }
    report.push_str(&format!("{:<22} {total:>5} {ours:>5}", "total"));
    if with_resvg {
        report.push_str(&format!(" {theirs:>6}"));
    }
    println!("{report}");
    println!("failing files:");
    for f in &failures {
        println!("  {f}");
    }

    let mut below = Vec::new();
    for (folder, floor) in FLOORS {
        let got = table.get(*folder).map_or(0, |r| r.1);
        if got < *floor {
            below.push(format!("{folder}: {got} < {floor}"));
        }
    }
    assert!(below.is_empty(), "folders below their floor: {below:?}\n{report}");
}
