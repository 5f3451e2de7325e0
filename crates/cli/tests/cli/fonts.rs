//! Font options as resvg names them, through the library's `FontOptions`:
//! `--skip-system-fonts`, `--use-fonts-dir`, `--use-font-file`, the generic
//! family mapping, `--font-family`, `--font-size`, `--list-fonts`; and the
//! warning when no font matches. Uses the resvg suite's fonts (skipped,
//! saying so, when absent).

use crate::util::{strokex_in, suite_fonts, Png, TempDir};

/// One line of text in `family`, with an id for `--query-all`.
fn text_svg(family: Option<&str>, size: Option<&str>) -> String {
    let mut attrs = String::new();
    if let Some(f) = family {
        attrs.push_str(&format!(r#" font-family="{f}""#));
    }
    if let Some(s) = size {
        attrs.push_str(&format!(r#" font-size="{s}""#));
    }
    format!(
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="120" height="40"><text id="t" x="4" y="28"{attrs}>Hallo</text></svg>"#
    )
}

fn inked(png: &Png) -> usize {
    png.rgba.chunks(4).filter(|p| p[3] > 0).count()
}

#[test]
fn no_matching_font_is_a_warning_naming_the_file() {
    let t = TempDir::new();
    t.write("t.svg", text_svg(Some("sans-serif"), Some("20")));
    let r = strokex_in(
        t.path(),
        &["render", "t.svg", "o.png", "--skip-system-fonts"],
    );
    r.expect_code(0);
    let lines = r.strokex_lines();
    assert_eq!(lines.len(), 1, "{}", r.stderr);
    assert_eq!(
        lines[0],
        "strokex: warning: t.svg: no loaded font matches font-family 'sans-serif': that text is \
         not drawn"
    );
    assert_eq!(inked(&Png::read(&t.path().join("o.png"))), 0);
    let r = strokex_in(
        t.path(),
        &["-q", "render", "t.svg", "o.png", "--skip-system-fonts"],
    );
    r.expect_code(0);
    assert!(r.strokex_lines().is_empty(), "{}", r.stderr);
}

#[test]
fn fonts_dir_and_generic_families() {
    let Some(fonts) = suite_fonts() else { return };
    let fonts = fonts.to_str().unwrap();
    let t = TempDir::new();
    for (generic, flag, family) in [
        ("serif", "--serif-family", "Noto Serif"),
        ("sans-serif", "--sans-serif-family", "Noto Sans"),
        ("monospace", "--monospace-family", "Noto Mono"),
        ("cursive", "--cursive-family", "Noto Sans"),
        ("fantasy", "--fantasy-family", "Sedgwick Ave Display"),
    ] {
        t.write("t.svg", text_svg(Some(generic), Some("20")));
        let base = [
            "render",
            "t.svg",
            "o.png",
            "--skip-system-fonts",
            "--use-fonts-dir",
            fonts,
        ];
        // Without the mapping, the generic name means fontdb's default
        // family (Times New Roman, Arial, ...), which the folder lacks.
        let r = strokex_in(t.path(), &base);
        r.expect_code(0);
        assert!(
            r.stderr.contains("no loaded font matches"),
            "{generic}: {}",
            r.stderr
        );
        let mut args = base.to_vec();
        args.extend_from_slice(&[flag, family]);
        let r = strokex_in(t.path(), &args);
        r.expect_code(0);
        assert!(r.strokex_lines().is_empty(), "{generic}: {}", r.stderr);
        assert!(
            inked(&Png::read(&t.path().join("o.png"))) > 50,
            "{generic}: no text"
        );
    }
}

#[test]
fn font_file_default_family_and_size() {
    let Some(fonts) = suite_fonts() else { return };
    let t = TempDir::new();
    let file = fonts.join("NotoSans-Regular.ttf");
    let file = file.to_str().unwrap();
    // No font-family: --font-family names the default.
    t.write("t.svg", text_svg(None, None));
    let base = ["--skip-system-fonts", "--use-font-file", file];
    let r = strokex_in(
        t.path(),
        &[&["render", "t.svg", "o.png"][..], &base].concat(),
    );
    r.expect_code(0);
    assert!(r.stderr.contains("Times New Roman"), "{}", r.stderr);
    let family = [
        &["render", "t.svg", "o.png"][..],
        &base,
        &["--font-family", "Noto Sans"],
    ]
    .concat();
    let r = strokex_in(t.path(), &family);
    r.expect_code(0);
    assert!(r.strokex_lines().is_empty(), "{}", r.stderr);
    // No font-size: 12 by default, --font-size otherwise; the text's
    // height grows with it.
    let height = |extra: &[&str]| -> f64 {
        let args = [
            &["render", "--query-all", "t.svg"][..],
            &base,
            &["--font-family", "Noto Sans"],
            extra,
        ]
        .concat();
        let r = strokex_in(t.path(), &args);
        r.expect_code(0);
        let line = r
            .stdout
            .lines()
            .find(|l| l.starts_with("t,"))
            .unwrap()
            .to_string();
        line.rsplit(',').next().unwrap().parse().unwrap()
    };
    let (h12, h24) = (height(&[]), height(&["--font-size", "24"]));
    assert!((h24 / h12 - 2.0).abs() < 0.1, "{h12} -> {h24}");
    strokex_in(t.path(), &["render", "t.svg", "o.png", "--font-size", "0"]).expect_code(2);
}

#[test]
fn missing_font_paths_are_errors() {
    let t = TempDir::new();
    t.write("t.svg", text_svg(None, None));
    let r = strokex_in(
        t.path(),
        &["render", "t.svg", "o.png", "--use-font-file", "nope.ttf"],
    );
    r.expect_code(1);
    assert!(
        r.stderr
            .contains("nope.ttf: --use-font-file: no such font file"),
        "{}",
        r.stderr
    );
    let r = strokex_in(
        t.path(),
        &["render", "t.svg", "-o", "out", "--use-fonts-dir", "nodir"],
    );
    r.expect_code(1);
    assert!(
        r.stderr.contains("nodir: --use-fonts-dir: no such folder"),
        "{}",
        r.stderr
    );
    assert!(!t.path().join("o.png").exists() && !t.path().join("out").exists());
}

#[test]
fn list_fonts_shows_families_and_faces() {
    let Some(fonts) = suite_fonts() else { return };
    let t = TempDir::new();
    let r = strokex_in(
        t.path(),
        &[
            "render",
            "--list-fonts",
            "--skip-system-fonts",
            "--use-fonts-dir",
            fonts.to_str().unwrap(),
            "--serif-family",
            "Noto Serif",
        ],
    );
    r.expect_code(0);
    let lines: Vec<&str> = r.stdout.lines().collect();
    assert_eq!(lines[0], "serif: Noto Serif");
    assert_eq!(lines[1], "sans-serif: Arial");
    let regular = fonts.join("NotoSans-Regular.ttf");
    assert!(
        lines
            .iter()
            .any(|l| l.starts_with(&format!("{}: 'Noto Sans'", regular.display()))),
        "{}",
        r.stdout
    );
    // Without system fonts and folders: the families only.
    let r = strokex_in(t.path(), &["render", "--list-fonts", "--skip-system-fonts"]);
    r.expect_code(0);
    assert_eq!(r.stdout.lines().count(), 5, "{}", r.stdout);
}
