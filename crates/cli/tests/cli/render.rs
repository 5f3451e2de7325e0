//! `strokex render` before the rasterizer: load and encode, then say that
//! rendering is not available, exit 1, and write nothing.

use crate::util::{strokex_in, TempDir, SCENE};

#[test]
fn render_reports_not_available_and_writes_no_file() {
    let t = TempDir::new();
    t.write("a.svg", SCENE);
    for backend in ["cpu", "auto"] {
        let r = strokex_in(
            t.path(),
            &["render", "a.svg", "out.png", "--backend", backend],
        );
        r.expect_code(1);
        let lines = r.strokex_lines();
        assert_eq!(lines.len(), 1, "{}", r.stderr);
        assert!(
            lines[0].starts_with("strokex: a.svg: rendering is not available yet"),
            "{}",
            lines[0]
        );
        assert!(
            !t.path().join("out.png").exists(),
            "render created its output"
        );
        assert!(r.stdout.is_empty());
    }
}

/// Input errors come before the not-available message, so they are real.
#[test]
fn render_reports_input_errors_first() {
    let t = TempDir::new();
    t.write("bad.svg", "<svg");
    let r = strokex_in(
        t.path(),
        &["render", "bad.svg", "out.png", "--backend", "cpu"],
    );
    r.expect_code(1);
    assert!(r.stderr.contains("SVG data parsing failed"), "{}", r.stderr);
    assert!(!r.stderr.contains("not available"), "{}", r.stderr);
}

#[test]
fn verbose_reports_backend_and_sizes() {
    let t = TempDir::new();
    t.write("a.svg", SCENE);
    let r = strokex_in(
        t.path(),
        &[
            "-v",
            "render",
            "a.svg",
            "out.png",
            "--backend",
            "cpu",
            "--zoom",
            "2",
        ],
    );
    r.expect_code(1);
    assert!(
        r.stderr.contains("backend: CPU twin (--backend cpu)"),
        "{}",
        r.stderr
    );
    assert!(r.stderr.contains("output 200x160 px"), "{}", r.stderr);
}

/// `--backend gpu` takes any adapter; without one it is an error, never a
/// silent CPU fallback. Which of the two happens depends on the machine, so
/// the test checks whichever applies.
#[test]
fn backend_gpu_uses_an_adapter_or_fails() {
    let t = TempDir::new();
    t.write("a.svg", SCENE);
    let r = strokex_in(
        t.path(),
        &["-v", "render", "a.svg", "out.png", "--backend", "gpu"],
    );
    r.expect_code(1);
    let on_gpu = r.stderr.contains("backend: GPU, ");
    let no_adapter = r.stderr.contains("no wgpu adapter");
    assert!(on_gpu ^ no_adapter, "{}", r.stderr);
    assert!(!r.stderr.contains("CPU twin"), "{}", r.stderr);
}

#[test]
fn unsupported_features_warn_unless_quiet() {
    let t = TempDir::new();
    t.write(
        "mask.svg",
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="10" height="10">
  <mask id="m"><rect width="5" height="5" fill="white"/></mask>
  <rect width="10" height="10" mask="url(#m)"/>
</svg>"#,
    );
    let r = strokex_in(
        t.path(),
        &["render", "mask.svg", "out.png", "--backend", "cpu"],
    );
    r.expect_code(1);
    assert!(
        r.stderr
            .contains("strokex: warning: mask.svg: not drawn yet: mask"),
        "{}",
        r.stderr
    );
    let r = strokex_in(
        t.path(),
        &["-q", "render", "mask.svg", "out.png", "--backend", "cpu"],
    );
    r.expect_code(1);
    assert!(!r.stderr.contains("warning"), "{}", r.stderr);
    assert!(r.stderr.contains("not available yet"), "{}", r.stderr);
}
