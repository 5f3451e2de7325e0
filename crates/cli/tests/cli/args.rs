//! Usage errors: clap's exit code 2 and a message naming the option.

use crate::util::{strokex_in, TempDir, SCENE};

#[test]
fn tolerance_must_be_finite_and_positive() {
    let t = TempDir::new();
    t.write("a.svg", SCENE);
    for bad in ["0", "-1", "nan", "inf", "1e40", "abc"] {
        let r = strokex_in(t.path(), &["render", "a.svg", "o.png", "--tolerance", bad]);
        r.expect_code(2);
        assert!(r.stderr.contains("--tolerance"), "{bad}: {}", r.stderr);
        assert!(
            r.stderr.contains("tolerance must be"),
            "{bad}: {}",
            r.stderr
        );
        let r = strokex_in(
            t.path(),
            &["expand", "a.svg", "-o", "o.json", "--tolerance", bad],
        );
        r.expect_code(2);
    }
    assert!(!t.path().join("o.png").exists());
}

/// A valid tolerance gets past argument parsing and is used: the run
/// succeeds and writes its output.
#[test]
fn valid_tolerance_is_accepted() {
    let t = TempDir::new();
    t.write("a.svg", SCENE);
    let r = strokex_in(
        t.path(),
        &[
            "render",
            "a.svg",
            "o.png",
            "--tolerance",
            "0.1",
            "--backend",
            "cpu",
        ],
    );
    r.expect_code(0);
    assert!(t.path().join("o.png").is_file());
    let r = strokex_in(
        t.path(),
        &["expand", "a.svg", "-o", "o.json", "--tolerance", "0.1"],
    );
    r.expect_code(0);
    let j: serde_json::Value =
        serde_json::from_slice(&std::fs::read(t.path().join("o.json")).unwrap()).unwrap();
    assert_eq!(j["tolerance"].as_f64().map(|v| v as f32), Some(0.1f32));
}

#[test]
fn size_options_are_validated() {
    let t = TempDir::new();
    t.write("a.svg", SCENE);
    for args in [
        &["info", "a.svg", "--width", "0"][..],
        &["info", "a.svg", "-w", "-5"],
        &["info", "a.svg", "--height", "0"],
        &["info", "a.svg", "--zoom", "0"],
        &["info", "a.svg", "--zoom", "-2"],
        &["info", "a.svg", "--zoom", "nan"],
        &["info", "a.svg", "--zoom", "2", "--width", "10"],
    ] {
        let r = strokex_in(t.path(), args);
        r.expect_code(2);
        assert!(r.stdout.is_empty(), "{args:?}");
    }
}

#[test]
fn usage_errors_exit_2() {
    let t = TempDir::new();
    for args in [
        &[][..],
        &["render"],
        &["render", "a.svg"],
        &["expand", "a.svg"],
        &["frobnicate"],
        &["info", "a.svg", "--backend", "quantum"],
        &["render", "a.svg", "b.png", "--backend", "quantum"],
        &["-v", "-q", "info", "a.svg"],
    ] {
        strokex_in(t.path(), args).expect_code(2);
    }
}

#[test]
fn help_and_version_exit_0() {
    let t = TempDir::new();
    let r = strokex_in(t.path(), &["--help"]);
    r.expect_code(0);
    for cmd in ["render", "info", "expand"] {
        assert!(r.stdout.contains(cmd), "{}", r.stdout);
    }
    let r = strokex_in(t.path(), &["render", "--help"]);
    r.expect_code(0);
    for opt in [
        "--width",
        "--height",
        "--zoom",
        "--tolerance",
        "--backend",
        "--background",
    ] {
        assert!(r.stdout.contains(opt), "{opt} missing from:\n{}", r.stdout);
    }
    let r = strokex_in(t.path(), &["--version"]);
    r.expect_code(0);
    assert!(r.stdout.contains(env!("CARGO_PKG_VERSION")));
}

#[test]
fn expand_checks_output_extension() {
    let t = TempDir::new();
    t.write("a.svg", SCENE);
    let r = strokex_in(t.path(), &["expand", "a.svg", "-o", "out.png"]);
    r.expect_code(1);
    assert!(
        r.stderr
            .contains("out.png: output must end in .json or .svg"),
        "{}",
        r.stderr
    );
}
