//! The text folders of resvg's suite (`../shared/resvg-suite/tests/text`)
//! rendered by the command line as a user would, with the font flags of
//! the README's "Golden-image tests" section (the suite README's fonts and
//! family mapping):
//!
//! ```sh
//! strokex render tests/text -o OUT -w 300 --skip-system-fonts \
//!     --use-fonts-dir fonts --serif-family 'Noto Serif' \
//!     --sans-serif-family 'Noto Sans' --monospace-family 'Noto Mono' \
//!     --cursive-family Yellowtail --fantasy-family 'Sedgwick Ave Display'
//! ```
//!
//! and judged by the suite README's rule (at most 1 % of a file's pixels
//! off by more than 16 in some channel; pixels transparent in both never
//! differ). resvg 0.50 passes 97 of these 98 files: color-font 9 of 10,
//! font-family 13 of 13, text 44 of 44, tspan 31 of 31 (`cargo run -p
//! strokex --example suite -- --resvg --depth 2 --fails tests/text`,
//! 2026-12-18). strokex passes 95 ([`FLOORS`], measured the same way on
//! the CPU twins, and by this test, after filters and patterns were drawn);
//! the issue asks for resvg's counts minus one, which every folder meets.
//! The files that fail ([`KNOWN_FAILURES`], with their causes; a failure
//! not listed there fails the test):
//!
//! * color-font/sbix: resvg 0.50 fails it too (5,448 pixels off; strokex
//!   5,450): both draw the bitmap glyph lower than the reference does.
//! * text/xml-lang=ja (1,795 pixels, 1.99 %, off by at most 45) and
//!   tspan/pseudo-multi-line (916, 1.02 %, at most 44): glyph edges. The
//!   references carry tiny-skia's anti-aliasing, which samples 4
//!   sub-scanlines per pixel (`SUPERSAMPLE_SHIFT = 2` in its
//!   `scan/path_aa.rs`), so a horizontal edge's coverage moves in steps of
//!   a quarter; strokex's coverage is the exact area. Measured: each file
//!   rendered at 16x the size (`-w 4800`) and box-filtered back to 300
//!   px, as the coverage truth; on the pixels where strokex and the
//!   reference differ by more than 16, strokex's alpha is off the truth
//!   by 2.6 (xml-lang=ja) and 3.5 (pseudo-multi-line) levels on average,
//!   the reference by 23 and 24. Dense CJK strokes and small serif text
//!   have enough such edges to cross 1 %. Matching would take tiny-skia's
//!   sampling in the rasterizer, not a text change.
//!
//! Without the font flags (system fonts, whatever they are) the counts
//! drop, which the last assertion checks, so the flags are what makes text
//! render as the references do.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use crate::util::{strokex_in, Png, TempDir};

/// Pass floors per folder (module docs): strokex's counts, measured.
const FLOORS: &[(&str, usize)] = &[
    ("color-font", 9),
    ("font-family", 13),
    ("text", 43),
    ("tspan", 30),
];

/// resvg 0.50's passes per folder (module docs), printed beside strokex's.
const RESVG: &[(&str, usize)] = &[
    ("color-font", 9),
    ("font-family", 13),
    ("text", 44),
    ("tspan", 31),
];

/// The files that fail, `folder/name` (module docs give the causes).
const KNOWN_FAILURES: &[&str] = &[
    "color-font/sbix",
    "text/xml-lang=ja",
    "tspan/pseudo-multi-line",
];

fn suite() -> Option<PathBuf> {
    let d = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/resvg-suite");
    if d.join("tests/text").is_dir() && d.join("fonts").is_dir() {
        Some(d.canonicalize().unwrap())
    } else {
        eprintln!("skipped: {} is absent (resvg's suite)", d.display());
        None
    }
}

/// The README rule on two images: passed, and the figures.
fn judge(out: &Png, reference: &Png) -> (bool, String) {
    if (out.width, out.height) != (reference.width, reference.height) {
        return (false, "size differs from the reference".into());
    }
    let mut over = 0u64;
    for (p, q) in out.rgba.chunks_exact(4).zip(reference.rgba.chunks_exact(4)) {
        if p[3] == 0 && q[3] == 0 {
            continue;
        }
        if p.iter().zip(q).any(|(a, b)| a.abs_diff(*b) > 16) {
            over += 1;
        }
    }
    let all = u64::from(out.width) * u64::from(out.height);
    (over * 100 <= all, format!("{over} of {all} px off by > 16"))
}

/// Renders the text folders with `flags` and returns the passes per
/// folder, and the failures.
fn run(suite: &Path, flags: &[&str]) -> (BTreeMap<String, (usize, usize)>, Vec<String>) {
    let t = TempDir::new();
    let text = suite.join("tests/text");
    let mut args = vec![
        "-q",
        "render",
        text.to_str().unwrap(),
        "-o",
        "out",
        "-w",
        "300",
    ];
    args.extend_from_slice(flags);
    let r = strokex_in(t.path(), &args);
    // A file usvg refuses would fail the batch; none of these does.
    r.expect_code(0);
    let mut tally: BTreeMap<String, (usize, usize)> = BTreeMap::new();
    let mut failures = Vec::new();
    for folder in ["color-font", "font-family", "text", "tspan"] {
        let mut svgs: Vec<PathBuf> = std::fs::read_dir(text.join(folder))
            .unwrap()
            .map(|e| e.unwrap().path())
            .filter(|p| p.extension().is_some_and(|e| e == "svg"))
            .collect();
        svgs.sort();
        for svg in svgs {
            let name = svg.file_stem().unwrap().to_string_lossy().into_owned();
            let out = Png::read(
                &t.path()
                    .join("out")
                    .join(folder)
                    .join(format!("{name}.png")),
            );
            let reference = Png::read(&svg.with_extension("png"));
            let (passed, note) = judge(&out, &reference);
            let e = tally.entry(folder.to_string()).or_default();
            e.0 += 1;
            e.1 += usize::from(passed);
            if !passed {
                failures.push(format!("{folder}/{name}: {note}"));
            }
        }
    }
    (tally, failures)
}

#[test]
fn text_folders_render_as_the_references_with_the_font_flags() {
    let Some(suite) = suite() else { return };
    let fonts = suite.join("fonts");
    let flags = [
        "--skip-system-fonts",
        "--use-fonts-dir",
        fonts.to_str().unwrap(),
        "--serif-family",
        "Noto Serif",
        "--sans-serif-family",
        "Noto Sans",
        "--monospace-family",
        "Noto Mono",
        "--cursive-family",
        "Yellowtail",
        "--fantasy-family",
        "Sedgwick Ave Display",
    ];
    let (tally, failures) = run(&suite, &flags);
    for ((folder, floor), (_, resvg)) in FLOORS.iter().zip(RESVG) {
        let (files, passed) = tally.get(*folder).copied().unwrap_or_default();
        eprintln!("text/{folder}: {files} files, strokex {passed}, resvg 0.50 {resvg}");
        assert!(
            passed >= *floor,
            "{folder}: {passed} of {files} pass, below the floor of {floor}"
        );
    }
    for f in &failures {
        eprintln!("  FAIL {f}");
    }
    let unknown: Vec<&String> = failures
        .iter()
        .filter(|f| {
            !KNOWN_FAILURES
                .iter()
                .any(|k| f.starts_with(&format!("{k}: ")))
        })
        .collect();
    assert!(
        unknown.is_empty(),
        "failures with no known cause: {unknown:?}"
    );
    // System fonts instead (CI machines may have none): fewer passes.
    let (plain, _) = run(&suite, &[]);
    let with: usize = tally.values().map(|v| v.1).sum();
    let without: usize = plain.values().map(|v| v.1).sum();
    assert!(
        without < with,
        "{without} pass without the font flags, {with} with"
    );
}
