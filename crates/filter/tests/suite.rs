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
use std::path::Path;

use rayon::prelude::*;

/// One file's result.
struct Outcome {
    folder: String,
    ours: bool,
    resvg: bool,
    notes: Vec<String>,
}

fn evaluate(
    f: &Path,
    dir: &Path,
    fonts: &Path,
    with_resvg: bool,
    out_dir: Option<&Path>,
) -> Outcome {
    let rel = f.strip_prefix(dir).unwrap();
    let mut o = Outcome {
        folder: rel.parent().unwrap().to_string_lossy().into_owned(),
        ours: false,
        resvg: false,
        notes: Vec::new(),
    };
    let Some(reference) = harness::load_png(&f.with_extension("png")) else {
        o.notes.push(format!("{}: no reference PNG", rel.display()));
        return o;
    };
    let tree = match harness::parse(f, fonts) {
        Ok(t) => t,
        Err(e) => {
            // resvg's harness renders nothing for a file usvg rejects; such
            // a reference is transparent.
            if reference.data.chunks_exact(4).all(|p| p[3] == 0) {
                o.ours = true;
                o.resvg = true;
            } else {
                o.notes.push(format!("{}: parse error {e}", rel.display()));
            }
            return o;
        }
    };
    let Some((w, h, ts)) = harness::sizing(&tree, reference.width) else {
        o.notes.push(format!("{}: cannot size", rel.display()));
        return o;
    };
    let (ours, _warnings) = harness::render_engine(&tree, w, h, ts);
    let ours_rgba = harness::demultiply(&ours);
    match harness::compare(&ours_rgba, &reference) {
        Some((over, n)) if harness::passes(over, n) => o.ours = true,
        r => {
            o.notes
                .push(format!("{}: {:?} (over16, compared)", rel.display(), r));
            if let Some(d) = out_dir {
                let _ = std::fs::create_dir_all(d);
                let name = rel
                    .to_string_lossy()
                    .replace('/', "__")
                    .replace(".svg", ".png");
                harness::save_pair(&reference, &ours_rgba, &d.join(name));
            }
        }
    }
    if with_resvg {
        let theirs = harness::demultiply(&harness::render_resvg(&tree, w, h, ts));
        match harness::compare(&theirs, &reference) {
            Some((over, n)) if harness::passes(over, n) => o.resvg = true,
            r => o
                .notes
                .push(format!("{}: resvg fails too: {:?}", rel.display(), r)),
        }
    }
    o
}

/// Folder -> least number of files that must pass: the counts measured
/// when they were set (337 of 355; resvg 0.50 itself passes 338). The 18
/// files below the count:
///
/// - 17 that resvg 0.50 fails too (the references come from a newer
///   resvg): the nine `complex-transform.svg` files, feImage
///   `link-on-an-element-with-complex-transform`, `transform-on-shape*`
///   and `with-multiple-transforms-1`, whose references look filtered in
///   device space (feFlood's flood is an axis-aligned rectangle under a
///   skew), where 0.50 and this engine filter in the rotation-free space
///   of [`strokex_filter::FilterLayer`]; and feImage `with-subregion-5`,
///   feMorphology `source-with-opacity`, `subregion-and-primitiveUnits=
///   objectBoundingBox-1/2`;
/// - feTurbulence `stitchTiles=stitch` (titled "UB" in the suite): resvg
///   fits the stitching tile in layer pixels while sampling noise in user
///   units; this engine fits it in user units, as the specification's
///   code does, so tiles meet without a seam at any zoom.
const FLOORS: &[(&str, usize)] = &[
    ("enable-background", 21),
    ("feBlend", 10),
    ("feColorMatrix", 16),
    ("feComponentTransfer", 22),
    ("feComposite", 19),
    ("feConvolveMatrix", 25),
    ("feDiffuseLighting", 21),
    ("feDisplacementMap", 1),
    ("feDistantLight", 4),
    ("feDropShadow", 8),
    ("feFlood", 7),
    ("feGaussianBlur", 12),
    ("feImage", 25),
    ("feMerge", 2),
    ("feMorphology", 13),
    ("feOffset", 8),
    ("fePointLight", 3),
    ("feSpecularLighting", 8),
    ("feSpotLight", 11),
    ("feTile", 6),
    ("feTurbulence", 17),
    ("filter", 69),
    ("flood-color", 7),
    ("flood-opacity", 2),
];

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
    assert!(
        files.len() > 300,
        "only {} files under {}",
        files.len(),
        dir.display()
    );

    // Files in parallel; the results are gathered in file order.
    let results: Vec<Outcome> = files
        .par_iter()
        .map(|f| evaluate(f, &dir, &fonts, with_resvg, out_dir.as_deref()))
        .collect();

    // folder -> (files, ours, resvg's)
    let mut table: BTreeMap<String, (usize, usize, usize)> = BTreeMap::new();
    let mut failures = Vec::new();
    for r in results {
        let row = table.entry(r.folder).or_default();
        row.0 += 1;
        row.1 += r.ours as usize;
        row.2 += r.resvg as usize;
        failures.extend(r.notes);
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
    assert!(
        below.is_empty(),
        "folders below their floor: {below:?}\n{report}"
    );
    assert_eq!(
        FLOORS.len(),
        table.len(),
        "a folder without a floor:\n{report}"
    );
}
