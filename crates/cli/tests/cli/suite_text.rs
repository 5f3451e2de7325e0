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
//! differ). resvg 0.50 passes 97 of these 98 files (color-font 9, font-family
//! 13, text 44, tspan 31). The floors below are strokex's counts when they
//! were set; the files that fail, and why (measured 2026-12 on the CPU
//! twins, before issue 13's composed transforms, images and overlap
//! coverage):
//!
//! * color-font (1 of 10): `cbdt` and `sbix` draw bitmap glyphs, which
//!   usvg makes image nodes (`strokex info`: "unsupported: image"; images
//!   are not drawn yet); `colrv0`, `colrv1` (COLR), `svg`,
//!   `compound-emojis`, `compound-emojis-and-coordinates-list`,
//!   `mixed-text` (SVG-in-OpenType, Twitter Color Emoji) and
//!   `writing-mode=tb` draw colour glyphs as nested groups with transforms
//!   of their own, which the encoder does not compose yet (issue 13).
//! * text (41 of 44): `filter-bbox` needs a filter,
//!   `rotate-with-multiple-values-underline-and-pattern` a pattern;
//!   `xml-lang=ja` (CJK glyphs, 2.0 % of pixels off by at most 45) is
//!   edge coverage of overlapping glyph contours.
//! * tspan (30 of 31): `pseudo-multi-line`, 1.02 % off by at most 44, the
//!   same edge coverage.
//!
//! Without the font flags (system fonts, whatever they are) the counts
//! drop, which the last assertion checks, so the flags are what makes text
//! render as the references do.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use crate::util::{strokex_in, Png, TempDir};

/// Pass floors per folder (module docs).
const FLOORS: &[(&str, usize)] = &[
    ("color-font", 1),
    ("font-family", 13),
    ("text", 41),
    ("tspan", 30),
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
    eprintln!("text folders through the CLI: {tally:?}");
    for f in &failures {
        eprintln!("  FAIL {f}");
    }
    for (folder, floor) in FLOORS {
        let (files, passed) = tally.get(*folder).copied().unwrap_or_default();
        assert!(
            passed >= *floor,
            "{folder}: {passed} of {files} pass, below the floor of {floor}"
        );
    }
    // System fonts instead (CI machines may have none): fewer passes.
    let (plain, _) = run(&suite, &[]);
    let with: usize = tally.values().map(|v| v.1).sum();
    let without: usize = plain.values().map(|v| v.1).sum();
    assert!(
        without < with,
        "{without} pass without the font flags, {with} with"
    );
}
