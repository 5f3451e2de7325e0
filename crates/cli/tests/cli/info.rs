//! `strokex info`: counts must match the SVG written here, under the
//! encoding contract of crates/encode/src/streams.rs (fill subpaths gain a
//! closing line when open at the end; each stroked subpath ends with a cap
//! marker, counted apart from segments).

use serde_json::Value;

use crate::util::{strokex_in, TempDir, SCENE};

fn info_json(t: &TempDir, file: &str, extra: &[&str]) -> Value {
    let mut args = vec!["info", "--json", file];
    args.extend_from_slice(extra);
    let r = strokex_in(t.path(), &args);
    r.expect_code(0);
    serde_json::from_str(&r.stdout).unwrap_or_else(|e| panic!("{e}: {}", r.stdout))
}

/// SCENE: a fill `M0 0 H50 V40 H0 Z` (3 lines + the closing line), a
/// round-joined round-capped stroke with 1 cubic, and a bevel-joined
/// butt-capped dashed stroke with 1 quad and 1 line.
#[test]
fn counts_match_the_svg() {
    let t = TempDir::new();
    t.write("a.svg", SCENE);
    let j = info_json(&t, "a.svg", &[]);
    assert_eq!(j["paths"], 3, "{j:#}");
    assert_eq!(j["fill_paths"], 1);
    assert_eq!(j["stroke_paths"], 2);
    assert_eq!(j["subpaths"], 3);
    assert_eq!(j["segments"]["line"], 5);
    assert_eq!(j["segments"]["quad"], 1);
    assert_eq!(j["segments"]["cubic"], 1);
    assert_eq!(j["cap_markers"], 2);
    assert_eq!(j["joins"]["round"], 1);
    assert_eq!(j["joins"]["bevel"], 1);
    assert_eq!(j["caps"]["round"], 1);
    assert_eq!(j["caps"]["butt"], 1);
    assert_eq!(j["dashed"], 1);
    assert_eq!(j["max_transform_scale"], 1.0);
    assert_eq!(j["unsupported"], Value::Array(vec![]));
    for stage in ["flatten", "fill", "stroke", "euler", "dash"] {
        assert_eq!(j["stages"][stage]["needed"], true, "{stage}");
    }
    assert_eq!(j["output_size"], serde_json::json!([100, 80]));
}

#[test]
fn text_output_has_the_same_counts() {
    let t = TempDir::new();
    t.write("a.svg", SCENE);
    let r = strokex_in(t.path(), &["info", "a.svg"]);
    r.expect_code(0);
    for line in [
        "file: a.svg",
        "paths: 3 (fill 1, stroke 2; clip paths 0)",
        "subpaths: 3",
        "segments: 7 (line 5, quad 1, cubic 1)",
        "stroke cap markers: 2",
        "joins: bevel 1, round 1",
        "caps: butt 1, round 1",
        "dashed strokes: 1",
        "largest transform scale: 1",
        "unsupported: none",
        "  euler: needed (curves: 2)",
        "  dash: needed (dashed strokes: 1)",
    ] {
        assert!(
            r.stdout.lines().any(|l| l == line),
            "no line {line:?} in:\n{}",
            r.stdout
        );
    }
}

/// A lines-only fill scene skips the Euler, stroke and dash stages.
#[test]
fn lines_only_skips_euler() {
    let t = TempDir::new();
    t.write(
        "lines.svg",
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="10" height="10"><path d="M0 0 L10 0 L10 10 Z"/></svg>"#,
    );
    let r = strokex_in(t.path(), &["info", "lines.svg"]);
    r.expect_code(0);
    for line in [
        "paths: 1 (fill 1, stroke 0; clip paths 0)",
        "segments: 3 (line 3, quad 0, cubic 0)",
        "  flatten: needed (paths: 1)",
        "  fill: needed (fills: 1)",
        "  stroke: skipped (no strokes)",
        "  euler: skipped (no curves)",
        "  dash: skipped (no dashed strokes)",
    ] {
        assert!(
            r.stdout.lines().any(|l| l == line),
            "no line {line:?} in:\n{}",
            r.stdout
        );
    }
}

/// An SVG with nothing drawn: every stage skipped, no transforms.
#[test]
fn empty_scene() {
    let t = TempDir::new();
    t.write(
        "e.svg",
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="10" height="20"/>"#,
    );
    let j = info_json(&t, "e.svg", &[]);
    assert_eq!(j["paths"], 0);
    assert_eq!(j["max_transform_scale"], Value::Null);
    assert_eq!(j["output_size"], serde_json::json!([10, 20]));
    for stage in ["flatten", "fill", "stroke", "euler", "dash"] {
        assert_eq!(j["stages"][stage]["needed"], false, "{stage}");
    }
}

/// Size options reach the encoding: the root transform scales every path,
/// and usvg's viewBox scale composes with it.
#[test]
fn size_options_scale_the_scene() {
    let t = TempDir::new();
    t.write("a.svg", SCENE);
    let j = info_json(&t, "a.svg", &["--zoom", "2"]);
    assert_eq!(j["output_size"], serde_json::json!([200, 160]));
    assert_eq!(j["max_transform_scale"], 2.0);
    let j = info_json(&t, "a.svg", &["--width", "50"]);
    assert_eq!(j["output_size"], serde_json::json!([50, 40]));
    assert_eq!(j["max_transform_scale"], 0.5);
    let j = info_json(&t, "a.svg", &["--height", "160"]);
    assert_eq!(j["output_size"], serde_json::json!([200, 160]));
    let j = info_json(&t, "a.svg", &["--width", "50", "--height", "500"]);
    assert_eq!(j["output_size"], serde_json::json!([50, 40]));

    // viewBox 10 x 8 drawn at 100 x 80: usvg's root group scales by 10.
    t.write(
        "vb.svg",
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="100" height="80" viewBox="0 0 10 8"><path d="M0 0 H5 V4 Z"/></svg>"#,
    );
    let j = info_json(&t, "vb.svg", &[]);
    assert_eq!(j["max_transform_scale"], 10.0);
    let j = info_json(&t, "vb.svg", &["--zoom", "0.5"]);
    assert_eq!(j["max_transform_scale"], 5.0);
}

/// `unsupported` lists what the encoder met but cannot draw. Nothing usvg
/// gives it is left now: `crispEdges`, the last such feature, is drawn
/// aliased as resvg draws it, and listed among the features instead (text
/// with no font is dropped by usvg and is a warning of its own).
#[test]
fn unsupported_features_are_listed() {
    let t = TempDir::new();
    t.write(
        "p.svg",
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="10" height="10">
  <rect width="10" height="10" shape-rendering="crispEdges"/>
  <text x="1" y="8" font-family="Noto Sans">Hi</text>
</svg>"#,
    );
    let j = info_json(&t, "p.svg", &["--skip-system-fonts"]);
    assert_eq!(j["paths"], 1, "{j:#}");
    let strs = |v: &Value| -> Vec<String> {
        v.as_array()
            .unwrap()
            .iter()
            .filter_map(Value::as_str)
            .map(str::to_string)
            .collect()
    };
    assert!(strs(&j["unsupported"]).is_empty(), "{j:#}");
    assert!(
        strs(&j["features"]).contains(&"aliased".to_string()),
        "{j:#}"
    );
    assert_eq!(j["aliased_paths"], 1, "{j:#}");
    assert_eq!(j["sampled_paths"], 0, "{j:#}");
}

/// `--anti-alias resvg` is named by `info`: the anti-aliased paths are
/// sampled, an aliased one stays aliased, a hairline keeps exact area.
#[test]
fn info_counts_sampled_paths() {
    let t = TempDir::new();
    t.write(
        "p.svg",
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="10" height="10">
  <rect width="10" height="10" shape-rendering="crispEdges"/>
  <rect width="5" height="5" fill="red"/>
  <path d="M0 0 L9 9" fill="none" stroke="blue" stroke-width="3"/>
  <path d="M0 9 L9 0" fill="none" stroke="blue" stroke-width="0.5"/>
</svg>"#,
    );
    let j = info_json(&t, "p.svg", &["--anti-alias", "resvg"]);
    assert_eq!(j["paths"], 4, "{j:#}");
    assert_eq!(j["aliased_paths"], 1, "{j:#}");
    assert_eq!(j["sampled_paths"], 2, "{j:#}");
    assert!(
        j["features"]
            .as_array()
            .unwrap()
            .iter()
            .any(|f| f == "sampled"),
        "{j:#}"
    );
    let j = info_json(&t, "p.svg", &[]);
    assert_eq!(j["sampled_paths"], 0, "{j:#}");
}

/// Text goes through the lazily loaded system fonts; the file must load
/// whether or not the machine has fonts (without fonts the text is empty).
#[test]
fn text_loads_system_fonts_lazily() {
    let t = TempDir::new();
    t.write(
        "t.svg",
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="100" height="20"><text x="0" y="15">Hi</text></svg>"#,
    );
    let r = strokex_in(t.path(), &["-v", "info", "t.svg"]);
    r.expect_code(0);
    assert!(r.stderr.contains("system font faces"), "{}", r.stderr);
    // A file without "<text" never loads them.
    t.write("a.svg", SCENE);
    let r = strokex_in(t.path(), &["-v", "info", "a.svg"]);
    r.expect_code(0);
    assert!(!r.stderr.contains("system font faces"), "{}", r.stderr);
}

/// `info | head -1` closes the pipe early: strokex must not panic.
#[test]
fn closed_stdout_is_not_a_panic() {
    use std::process::{Command, Stdio};
    let t = TempDir::new();
    t.write("a.svg", SCENE);
    let mut child = Command::new(env!("CARGO_BIN_EXE_strokex"))
        .args(["info", "a.svg"])
        .current_dir(t.path())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let out = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert_eq!(out.status.code(), Some(0), "{stderr}");
}

/// A pattern-filled rectangle (two circles in its tile) and a blurred
/// group of three rectangles: two paths in the scene, five offscreen.
const OFFSCREEN: &str = r#"<svg xmlns="http://www.w3.org/2000/svg" width="60" height="40">
  <defs>
    <pattern id="p" width="10" height="10" patternUnits="userSpaceOnUse">
      <circle cx="3" cy="3" r="2" fill="red"/>
      <circle cx="7" cy="7" r="2" fill="blue"/>
    </pattern>
    <filter id="f"><feGaussianBlur stdDeviation="1"/></filter>
  </defs>
  <rect width="30" height="40" fill="url(#p)"/>
  <g filter="url(#f)">
    <rect x="32" y="2" width="8" height="8"/>
    <rect x="42" y="12" width="8" height="8"/>
    <rect x="52" y="22" width="6" height="8"/>
  </g>
</svg>"#;

/// `runs` names where each stage would run under `--backend`, and why:
/// parsing, encoding, the dash pass, offscreen scenes and filters on the
/// CPU; expansion and rasterizing where the backend says, except that a
/// scene painting offscreen content is drawn on the CPU twins whole, and
/// `auto` keeps a small scene on the CPU twins.
#[test]
fn runs_lists_where_each_stage_runs() {
    let t = TempDir::new();
    t.write("a.svg", SCENE);
    t.write("o.svg", OFFSCREEN);
    let on = |j: &Value, stage: &str| {
        j["runs"]["stages"][stage]["on"]
            .as_str()
            .unwrap()
            .to_string()
    };
    let why = |j: &Value, stage: &str| {
        j["runs"]["stages"][stage]["why"]
            .as_str()
            .unwrap()
            .to_string()
    };

    let j = info_json(&t, "a.svg", &["--backend", "cpu"]);
    assert_eq!(j["runs"]["backend"], "cpu", "{j:#}");
    for (stage, want) in [
        ("parse", "cpu"),
        ("encode", "cpu"),
        ("images", "-"),
        ("offscreen", "-"),
        ("filters", "-"),
        ("dash", "cpu"),
        ("expand", "cpu"),
        ("raster", "cpu"),
    ] {
        assert_eq!(on(&j, stage), want, "{stage}: {j:#}");
    }
    assert_eq!(why(&j, "expand"), "--backend cpu");
    assert!(why(&j, "dash").starts_with("1 dashed stroke(s)"), "{j:#}");

    // auto: 13 segments stay on the CPU twins without looking for a device.
    let j = info_json(&t, "a.svg", &[]);
    assert_eq!(j["runs"]["backend"], "auto");
    assert_eq!(on(&j, "expand"), "cpu");
    assert!(
        why(&j, "raster").contains("fewer than 10000 segments"),
        "{j:#}"
    );

    let j = info_json(&t, "o.svg", &["--backend", "cpu"]);
    assert_eq!(j["paths"], 2, "{j:#}");
    assert_eq!(j["offscreen"]["paths"], 5, "{j:#}");
    assert_eq!(on(&j, "offscreen"), "cpu");
    assert_eq!(on(&j, "filters"), "cpu");
    assert_eq!(on(&j, "dash"), "-");
    let features: Vec<&str> = j["features"]
        .as_array()
        .unwrap()
        .iter()
        .filter_map(Value::as_str)
        .collect();
    for f in ["fill", "curves", "filter", "pattern"] {
        assert!(features.contains(&f), "{f}: {j:#}");
    }
    assert!(!features.contains(&"stroke"), "{j:#}");

    let r = strokex_in(t.path(), &["info", "o.svg"]);
    r.expect_code(0);
    for line in [
        "offscreen paths: 5 (inside those layers and tiles; not in the counts above)",
        "runs (--backend auto):",
        "  filters: cpu (strokex-filter runs on the CPU)",
        "  dash: skipped (no dashed strokes)",
    ] {
        assert!(
            r.stdout.lines().any(|l| l == line),
            "no line {line:?} in:\n{}",
            r.stdout
        );
    }

    if crate::util::have_gpu() {
        let j = info_json(&t, "a.svg", &["--backend", "gpu"]);
        assert_eq!(on(&j, "expand"), "gpu", "{j:#}");
        assert_eq!(on(&j, "raster"), "gpu", "{j:#}");
        assert!(why(&j, "raster").starts_with("adapter: "), "{j:#}");
        assert_eq!(on(&j, "dash"), "cpu");
        // Offscreen content puts the whole scene on the CPU twins.
        let j = info_json(&t, "o.svg", &["--backend", "gpu"]);
        for stage in ["expand", "raster"] {
            assert_eq!(on(&j, stage), "cpu", "{stage}: {j:#}");
            assert!(why(&j, stage).contains("filters or patterns"), "{j:#}");
        }
    }
}

/// `--backend gpu` where no adapter exists is the same error as for
/// `render`, not a silent CPU answer.
#[test]
fn runs_with_gpu_and_no_adapter_is_an_error() {
    let t = TempDir::new();
    t.write("a.svg", SCENE);
    let r = crate::util::strokex_env(
        t.path(),
        &["info", "a.svg", "--backend", "gpu"],
        crate::util::NO_ADAPTER_ENV,
    );
    assert_ne!(r.code, Some(0), "{}", r.stdout);
}
