//! Bad input and bad output paths: exit 1, `strokex: <file>: <problem>`,
//! no panic.

use crate::util::{strokex_in, TempDir, SCENE};

/// The one line strokex printed, checked to start with `strokex: <file>: `.
fn error_line<'a>(run: &'a crate::util::Run, file: &str) -> &'a str {
    let lines = run.strokex_lines();
    assert_eq!(
        lines.len(),
        1,
        "expected one error line, got:\n{}",
        run.stderr
    );
    let prefix = format!("strokex: {file}: ");
    assert!(
        lines[0].starts_with(&prefix),
        "{:?} does not start with {prefix:?}",
        lines[0]
    );
    lines[0]
}

#[test]
fn missing_file() {
    let t = TempDir::new();
    for cmd in ["info", "render"] {
        let mut args = vec![cmd, "missing.svg"];
        if cmd == "render" {
            args.push("out.png");
        }
        let r = strokex_in(t.path(), &args);
        r.expect_code(1);
        let line = error_line(&r, "missing.svg");
        assert!(line.contains("cannot read"), "{line}");
        assert!(r.stdout.is_empty());
    }
}

#[test]
fn malformed_xml_shows_usvg_message() {
    let t = TempDir::new();
    t.write(
        "bad.svg",
        "<svg xmlns='http://www.w3.org/2000/svg'><path d='M0 0'",
    );
    let r = strokex_in(t.path(), &["info", "bad.svg"]);
    r.expect_code(1);
    let line = error_line(&r, "bad.svg");
    assert!(line.contains("SVG data parsing failed"), "{line}");
}

#[test]
fn empty_file() {
    let t = TempDir::new();
    t.write("empty.svg", "");
    let r = strokex_in(t.path(), &["info", "empty.svg"]);
    r.expect_code(1);
    assert!(error_line(&r, "empty.svg").ends_with("the file is empty"));
}

#[test]
fn non_utf8_bytes() {
    let t = TempDir::new();
    t.write("latin1.svg", b"<svg>\xff\xfe\xe9</svg>");
    let r = strokex_in(t.path(), &["info", "latin1.svg"]);
    r.expect_code(1);
    assert!(
        error_line(&r, "latin1.svg").contains("UTF-8"),
        "{}",
        r.stderr
    );
}

#[test]
fn invalid_svg_size() {
    let t = TempDir::new();
    t.write(
        "zero.svg",
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="0" height="10"/>"#,
    );
    let r = strokex_in(t.path(), &["info", "zero.svg"]);
    r.expect_code(1);
    assert!(
        error_line(&r, "zero.svg").contains("invalid size"),
        "{}",
        r.stderr
    );
}

#[test]
fn input_is_a_directory() {
    let t = TempDir::new();
    std::fs::create_dir(t.path().join("dir.svg")).unwrap();
    let r = strokex_in(t.path(), &["info", "dir.svg"]);
    r.expect_code(1);
    assert!(error_line(&r, "dir.svg").contains("directory"));
}

#[test]
fn output_in_missing_directory() {
    let t = TempDir::new();
    t.write("a.svg", SCENE);
    let r = strokex_in(t.path(), &["render", "a.svg", "no/such/dir/out.png"]);
    r.expect_code(1);
    let line = error_line(&r, "no/such/dir/out.png");
    assert!(line.contains("cannot create the output"), "{line}");
    assert!(!t.path().join("no").exists());
}

/// Running as root defeats permission bits, so "unwritable" is made with a
/// regular file where the output directory should be.
#[test]
fn output_directory_is_a_file() {
    let t = TempDir::new();
    t.write("a.svg", SCENE);
    t.write("file", "x");
    let r = strokex_in(t.path(), &["render", "a.svg", "file/out.png"]);
    r.expect_code(1);
    assert!(error_line(&r, "file/out.png").contains("is not a directory"));
}

#[test]
fn output_is_a_directory() {
    let t = TempDir::new();
    t.write("a.svg", SCENE);
    std::fs::create_dir(t.path().join("out.png")).unwrap();
    let r = strokex_in(t.path(), &["render", "a.svg", "out.png"]);
    r.expect_code(1);
    assert!(error_line(&r, "out.png").contains("is a directory"));
}

#[test]
fn quiet_does_not_silence_errors() {
    let t = TempDir::new();
    let r = strokex_in(t.path(), &["-q", "info", "missing.svg"]);
    r.expect_code(1);
    error_line(&r, "missing.svg");
}
