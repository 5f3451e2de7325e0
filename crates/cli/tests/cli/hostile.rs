//! Hostile input (issue 6, part 3): each case ends with a clear error that
//! names the file and exit 1, or renders (exit 0); never a panic, never a
//! partial output file. (Memory and time bounds are not asserted here; the
//! 1,000,000-segment case doubles as a check that the pipeline finishes, and
//! the usvg arc case checks the parse time limit.)

use crate::util::{strokex_in, TempDir};

fn svg(body: &str) -> String {
    format!(r#"<svg xmlns="http://www.w3.org/2000/svg" width="100" height="100">{body}</svg>"#)
}

/// Render `bytes` as `name`; returns the run and whether the PNG exists.
fn render(name: &str, bytes: impl AsRef<[u8]>) -> (crate::util::Run, bool) {
    let t = TempDir::new();
    let input = t.write(name, bytes);
    let out = t.path().join("out.png");
    let run = strokex_in(
        t.path(),
        &["render", input.to_str().unwrap(), out.to_str().unwrap()],
    );
    assert!(!run.stderr.contains("panicked"), "panic:\n{}", run.stderr);
    let written = out.exists();
    (run, written)
}

/// Exit 1, the file named in the error, no output.
fn rejected(name: &str, bytes: impl AsRef<[u8]>, what: &str) {
    let (run, written) = render(name, bytes);
    run.expect_code(1);
    let err = run.strokex_lines().join("\n");
    assert!(
        err.contains(name),
        "{name}: error does not name the file: {err}"
    );
    assert!(
        err.to_lowercase().contains(what),
        "{name}: error does not say {what:?}: {err}"
    );
    assert!(!written, "{name}: an output was written");
}

/// Exit 0 and a PNG.
fn rendered(name: &str, bytes: impl AsRef<[u8]>) {
    let (run, written) = render(name, bytes);
    run.expect_code(0);
    assert!(written, "{name}: no output");
}

#[test]
fn malformed_and_empty_files_are_errors() {
    rejected(
        "malformed.svg",
        "<svg xmlns=\"http://www.w3.org/2000/svg\"><g></svg>",
        "",
    );
    rejected("empty.svg", "", "empty");
    rejected("not-utf8.svg", b"\xff\xfe<svg>\x00\x81".as_slice(), "utf-8");
    rejected("not-svg.svg", "hello, world", "");
}

#[test]
fn unknown_elements_are_ignored() {
    rendered(
        "unknown.svg",
        svg(r#"<frobnicate/><rect width="10" height="10"/><x:y xmlns:x="urn:x"/>"#),
    );
}

#[test]
fn bad_sizes_are_errors() {
    rejected(
        "gigantic.svg",
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="100000000" height="100000000"><rect width="5" height="5"/></svg>"#,
        "limit",
    );
    rejected(
        "zero.svg",
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="0" height="10"/>"#,
        "size",
    );
    rejected(
        "negative.svg",
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="-5" height="10"><rect width="3" height="3"/></svg>"#,
        "size",
    );
}

#[test]
fn extreme_coordinates_never_panic() {
    for (name, d) in [
        ("nan.svg", "M 0 0 L NaN 5 L 5 5"),
        ("inf.svg", "M 0 0 L inf 5 L 5 5"),
        ("1e38.svg", "M 0 0 L 1e38 1e38 L 5 5"),
        ("-1e38.svg", "M -1e38 0 C 1e38 1e38 -1e38 5 5 5"),
    ] {
        let body = svg(&format!(
            r#"<path d="{d}" fill="red" stroke="black" stroke-width="3"/>"#
        ));
        let (run, written) = render(name, body);
        // usvg drops what it cannot parse, or the encoder rejects the
        // overflow with an error naming the file; both are fine.
        match run.code {
            Some(0) => assert!(written, "{name}: exit 0 without output"),
            Some(1) => {
                assert!(!written, "{name}: error with output");
                assert!(run.strokex_lines().join("\n").contains(name));
            }
            c => panic!("{name}: exit {c:?}\n{}", run.stderr),
        }
    }
}

#[test]
fn extreme_stroke_widths_render() {
    for (name, w) in [("thin.svg", "1e-9"), ("fat.svg", "1e9")] {
        rendered(
            name,
            svg(&format!(
                r#"<path d="M 10 10 C 50 90 90 10 50 50" fill="none" stroke="black" stroke-width="{w}"/>"#
            )),
        );
    }
}

#[test]
fn a_million_segments_render() {
    let mut d = String::from("M 0 0");
    for i in 0..1_000_000u32 {
        d.push_str(&format!(" L {} {}", i % 100, (i * 7) % 100));
    }
    rendered(
        "million.svg",
        svg(&format!(r#"<path d="{d}" fill="none" stroke="black"/>"#)),
    );
}

#[test]
fn deep_nesting_is_an_error_not_a_crash() {
    let n = 10_000;
    let body = format!(
        "{}<rect width=\"50\" height=\"50\"/>{}",
        "<g>".repeat(n),
        "</g>".repeat(n)
    );
    let (run, written) = render("nested.svg", svg(&body));
    // usvg refuses trees beyond its node limit; either way, no crash.
    match run.code {
        Some(0) => assert!(written),
        Some(1) => assert!(run.strokex_lines().join("\n").contains("nested.svg")),
        c => panic!("exit {c:?}\n{}", run.stderr),
    }
}

#[test]
fn a_batch_goes_on_past_unreadable_entries() {
    let t = TempDir::new();
    let dir = t.path().join("in");
    std::fs::create_dir_all(dir.join("sub")).unwrap();
    std::fs::write(
        dir.join("good.svg"),
        svg(r#"<rect width="10" height="10"/>"#),
    )
    .unwrap();
    // A folder named like an SVG and a dangling symlink: neither can be read
    // as a file (root can read any mode, so permissions cannot be used).
    std::fs::create_dir_all(dir.join("sub/folder.svg")).unwrap();
    #[cfg(unix)]
    std::os::unix::fs::symlink(dir.join("missing.svg"), dir.join("sub/dangling.svg")).unwrap();
    let out = t.path().join("out");
    let run = strokex_in(
        t.path(),
        &["render", dir.to_str().unwrap(), "-o", out.to_str().unwrap()],
    );
    assert!(!run.stderr.contains("panicked"), "{}", run.stderr);
    assert!(out.join("good.png").exists(), "{}", run.stderr);
    if cfg!(unix) {
        run.expect_code(1);
        assert!(run.stderr.contains("dangling.svg"), "{}", run.stderr);
    }
}

#[test]
fn the_pixel_limit_refuses_and_a_flag_moves_it() {
    // 20000 x 20000 is above the default limit (8192 x 8192 pixels).
    rejected(
        "big-declared.svg",
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="20000" height="20000"><rect width="5" height="5"/></svg>"#,
        "--max-pixels",
    );
    let t = TempDir::new();
    let input = t.write(
        "small.svg",
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="20" height="20"><rect width="5" height="5"/></svg>"#,
    );
    let out = t.path().join("small.png");
    let args = |limit: &str| {
        vec![
            "render".to_string(),
            input.to_str().unwrap().to_string(),
            out.to_str().unwrap().to_string(),
            "--max-pixels".to_string(),
            limit.to_string(),
        ]
    };
    let run = |limit: &str| {
        let a = args(limit);
        let a: Vec<&str> = a.iter().map(String::as_str).collect();
        strokex_in(t.path(), &a)
    };
    let r = run("399");
    r.expect_code(1);
    assert!(r
        .strokex_lines()
        .join("\n")
        .contains("above the limit of 399"));
    assert!(!out.exists());
    run("400").expect_code(0);
    assert!(out.exists());
}

/// An arc far from the origin hangs usvg's path parser (svgtypes 0.16,
/// quadratic in the arc's curve count; found by `fuzz.rs`). The CLI bounds
/// parsing time: the file fails with a clear error once the limit passes,
/// writes nothing, and in a batch the other files still render.
#[test]
fn an_arc_that_hangs_usvg_fails_within_the_parse_limit() {
    let t = TempDir::new();
    let bad = svg(r#"<path d="M0 0 L1e38 0 A5 5 0 0 1 10 10" fill="red" stroke="blue"/>"#);
    t.write("arc.svg", &bad);
    t.write("ok.svg", svg(r#"<rect width="10" height="10"/>"#));
    let limit = [("STROKEX_PARSE_TIMEOUT_S", "1")];
    let started = std::time::Instant::now();
    let r = crate::util::strokex_env(t.path(), &["render", "arc.svg", "arc.png"], &limit);
    r.expect_code(1);
    let err = r.strokex_lines().join("\n");
    assert!(
        err.contains("arc.svg: parsing took longer than 1s and was abandoned"),
        "{err}"
    );
    assert!(!t.path().join("arc.png").exists());
    // Generous: the limit is 1 s; a hang would never return at all.
    assert!(started.elapsed().as_secs() < 20, "{:?}", started.elapsed());
    let r = crate::util::strokex_env(
        t.path(),
        &["render", "arc.svg", "ok.svg", "-o", "out"],
        &limit,
    );
    r.expect_code(1);
    assert!(r.stderr.contains("1 rendered, 1 failed"), "{}", r.stderr);
    assert!(t.path().join("out/ok.png").exists());
}
