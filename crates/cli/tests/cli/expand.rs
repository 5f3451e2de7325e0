//! `strokex expand`: the line soup of the CPU stroke twin as JSON or as an
//! SVG of filled outlines ("stroke to path"), written atomically;
//! `--backend gpu` is an error (no GPU stroke kernel yet).

use std::collections::HashMap;

use serde_json::Value;

use crate::util::{
    dir_entries, hello_svg, pixels_differing, resvg_png, strokex_in, Png, TempDir, SCENE,
};

/// One stroked line `M10 10 L50 10`, width 4, butt caps; and an unnamed
/// fill after it.
const LINE: &str = r#"<svg xmlns="http://www.w3.org/2000/svg" width="60" height="20">
  <path id="bar" d="M10 10 L50 10" fill="none" stroke="black" stroke-width="4"/>
  <path d="M0 0 H5 V5 Z" fill="red"/>
</svg>
"#;

fn expand_json(t: &TempDir, svg: &str, extra: &[&str]) -> Value {
    let mut args = vec!["expand", svg, "-o", "out.json"];
    args.extend_from_slice(extra);
    let r = strokex_in(t.path(), &args);
    r.expect_code(0);
    assert!(r.stdout.is_empty(), "{}", r.stdout);
    assert!(r.strokex_lines().is_empty(), "{}", r.stderr);
    let bytes = std::fs::read(t.path().join("out.json")).unwrap();
    serde_json::from_slice(&bytes).unwrap_or_else(|e| panic!("{e}"))
}

/// The segments of a JSON path entry as `[x0, y0, x1, y1]`.
fn segments(path: &Value) -> Vec<[f64; 4]> {
    path["segments"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| {
            let s = s.as_array().unwrap();
            assert_eq!(s.len(), 4, "{s:?}");
            [0, 1, 2, 3].map(|i| s[i].as_f64().unwrap())
        })
        .collect()
}

/// Every point is left by as many segments as arrive at it (exact
/// values): the segments form closed loops.
fn assert_closed(segs: &[[f64; 4]]) {
    let mut balance: HashMap<(u64, u64), i64> = HashMap::new();
    for s in segs {
        *balance.entry((s[0].to_bits(), s[1].to_bits())).or_default() += 1;
        *balance.entry((s[2].to_bits(), s[3].to_bits())).or_default() -= 1;
    }
    let open: Vec<_> = balance.iter().filter(|(_, &n)| n != 0).collect();
    assert!(open.is_empty(), "outline not closed at {open:?}");
}

#[test]
fn json_of_a_butt_capped_line() {
    let t = TempDir::new();
    t.write("line.svg", LINE);
    let j = expand_json(&t, "line.svg", &["--tolerance", "0.5", "--backend", "cpu"]);
    let keys: Vec<&String> = j.as_object().unwrap().keys().collect();
    assert_eq!(keys.len(), 4, "{j}");
    assert_eq!(j["tolerance"], 0.5);
    assert_eq!(
        (j["width"].as_u64(), j["height"].as_u64()),
        (Some(60), Some(20))
    );
    let paths = j["paths"].as_array().unwrap();
    assert_eq!(paths.len(), 2, "{j}");
    assert_eq!(paths[0]["id"], "bar");
    // No id: the path index, as a string.
    assert_eq!(paths[1]["id"], "1");
    for p in paths {
        assert_eq!(p.as_object().unwrap().len(), 6, "{p}");
    }
    // What each path is and how it is painted.
    assert_eq!(paths[0]["kind"], "stroke");
    assert_eq!(paths[0]["fill_rule"], "nonzero");
    assert_eq!(paths[0]["opacity"], 1.0);
    assert_eq!(
        paths[0]["paint"],
        serde_json::json!({"type": "solid", "rgba": [0.0, 0.0, 0.0, 1.0]})
    );
    assert_eq!(paths[1]["kind"], "fill");
    assert_eq!(
        paths[1]["paint"],
        serde_json::json!({"type": "solid", "rgba": [1.0, 0.0, 0.0, 1.0]})
    );

    let segs = segments(&paths[0]);
    assert!(segs.len() >= 4, "{segs:?}");
    assert_closed(&segs);
    let (mut lo, mut hi) = ([f64::MAX; 2], [f64::MIN; 2]);
    for s in &segs {
        for p in [[s[0], s[1]], [s[2], s[3]]] {
            for k in 0..2 {
                lo[k] = lo[k].min(p[k]);
                hi[k] = hi[k].max(p[k]);
            }
        }
    }
    for (got, want) in lo.iter().chain(&hi).zip([10.0, 8.0, 50.0, 12.0]) {
        assert!((got - want).abs() <= 1e-3, "bbox {lo:?}..{hi:?}");
    }

    // The fill is its own outline: the triangle's 3 sides.
    let fill = segments(&paths[1]);
    assert_eq!(fill.len(), 3, "{fill:?}");
    assert_closed(&fill);
}

#[test]
fn size_options_scale_the_outlines() {
    let t = TempDir::new();
    t.write("line.svg", LINE);
    let j = expand_json(&t, "line.svg", &["--zoom", "2"]);
    // The f32 default, written in its shortest round-trip form.
    assert_eq!(
        j["tolerance"].as_f64().unwrap() as f32,
        strokex_stroke::DEFAULT_TOLERANCE
    );
    let segs = segments(&j["paths"][0]);
    let xmax = segs.iter().map(|s| s[0].max(s[2])).fold(f64::MIN, f64::max);
    let ymin = segs.iter().map(|s| s[1].min(s[3])).fold(f64::MAX, f64::min);
    assert!((xmax - 100.0).abs() <= 1e-3, "{xmax}");
    assert!((ymin - 16.0).abs() <= 1e-3, "{ymin}");
}

#[test]
fn every_path_of_a_scene_is_closed() {
    let t = TempDir::new();
    let hello = hello_svg();
    let j = expand_json(&t, hello.to_str().unwrap(), &[]);
    let paths = j["paths"].as_array().unwrap();
    // rect, 2 strokes, circle fill + dashed stroke, polygon fill + stroke.
    assert_eq!(paths.len(), 7, "{j}");
    for p in paths {
        let segs = segments(p);
        assert!(!segs.is_empty(), "{p}");
        assert_closed(&segs);
    }
}

/// Count the paths of a usvg tree, and collect their fill colours and rules.
fn usvg_paths(g: &usvg::Group, out: &mut Vec<([u8; 3], f32, usvg::FillRule)>) {
    for n in g.children() {
        match n {
            usvg::Node::Group(g) => usvg_paths(g, out),
            usvg::Node::Path(p) => {
                let f = p.fill().expect("every path is filled");
                let usvg::Paint::Color(c) = f.paint() else {
                    panic!("not a solid fill")
                };
                assert!(p.stroke().is_none());
                out.push(([c.red, c.green, c.blue], f.opacity().get(), f.rule()));
            }
            _ => panic!("unexpected node {n:?}"),
        }
    }
}

fn expand_svg(t: &TempDir, svg: &str, extra: &[&str]) -> String {
    let mut args = vec!["expand", svg, "-o", "out.svg"];
    args.extend_from_slice(extra);
    let r = strokex_in(t.path(), &args);
    r.expect_code(0);
    assert!(r.strokex_lines().is_empty(), "{}", r.stderr);
    std::fs::read_to_string(t.path().join("out.svg")).unwrap()
}

#[test]
fn svg_output_has_one_filled_path_per_input_path() {
    let t = TempDir::new();
    t.write("a.svg", SCENE);
    let text = expand_svg(&t, "a.svg", &[]);
    let tree = usvg::Tree::from_str(&text, &usvg::Options::default()).unwrap();
    assert_eq!((tree.size().width(), tree.size().height()), (100.0, 80.0));
    let mut paths = Vec::new();
    usvg_paths(tree.root(), &mut paths);
    assert_eq!(
        paths,
        vec![
            ([255, 0, 0], 1.0, usvg::FillRule::NonZero),
            ([0, 0, 255], 1.0, usvg::FillRule::NonZero),
            ([0, 128, 0], 1.0, usvg::FillRule::NonZero),
        ]
    );
    assert_eq!(dir_entries(t.path()), vec!["a.svg", "out.svg"]);
}

/// "Stroke to path": resvg draws the expanded SVG like the original.
#[test]
fn svg_output_renders_like_the_original() {
    let t = TempDir::new();
    t.write("a.svg", SCENE);
    let text = expand_svg(&t, "a.svg", &["--tolerance", "0.1"]);
    let original = resvg_png(SCENE.as_bytes());
    let expanded = resvg_png(text.as_bytes());
    let total = (original.width * original.height) as usize;
    // Anti-aliasing differs along edges by up to ~64 levels; more than
    // that is a missing or misplaced shape (the 1-px dashed stroke alone
    // covers about 30 pixels).
    let over64 = pixels_differing(&original, &expanded, 64);
    assert!(
        over64 * 400 <= total,
        "{over64} of {total} pixels differ by more than 64"
    );
    // The stroke is there: a pixel on the blue curve's middle (y ~ 2.5).
    assert_eq!(original.pixel(25, 2), [0, 0, 255, 255]);
    assert_eq!(expanded.pixel(25, 2), [0, 0, 255, 255]);
    let blank = Png {
        width: original.width,
        height: original.height,
        rgba: vec![0; total * 4],
    };
    assert!(pixels_differing(&expanded, &blank, 16) * 10 > total);
}

/// Fill opacity and even-odd fills carry over; gradients become black.
#[test]
fn svg_output_keeps_opacity_and_fill_rule() {
    let t = TempDir::new();
    t.write(
        "o.svg",
        r##"<svg xmlns="http://www.w3.org/2000/svg" width="40" height="40">
  <defs><linearGradient id="g"><stop offset="0" stop-color="red"/><stop offset="1" stop-color="blue"/></linearGradient></defs>
  <path id="a&amp;b" d="M0 0 H30 V30 H0 Z M10 10 H20 V20 H10 Z" fill="#336699" fill-opacity="0.5" fill-rule="evenodd"/>
  <path d="M5 35 H35" stroke="url(#g)" stroke-width="2"/>
</svg>"##,
    );
    let text = expand_svg(&t, "o.svg", &[]);
    let tree = usvg::Tree::from_str(&text, &usvg::Options::default()).unwrap();
    let mut paths = Vec::new();
    usvg_paths(tree.root(), &mut paths);
    assert_eq!(
        paths,
        vec![
            ([0x33, 0x66, 0x99], 0.5, usvg::FillRule::EvenOdd),
            ([0, 0, 0], 1.0, usvg::FillRule::NonZero),
        ]
    );
    assert!(tree.node_by_id("a&b").is_some(), "{text}");
}

/// `--backend gpu` without an adapter: one clear error, nothing written,
/// never a silent CPU fallback.
#[test]
fn backend_gpu_without_an_adapter_is_an_error_and_writes_nothing() {
    let t = TempDir::new();
    t.write("a.svg", SCENE);
    for out in ["out.json", "out.svg"] {
        let r = crate::util::strokex_env(
            t.path(),
            &["-v", "expand", "a.svg", "-o", out, "--backend", "gpu"],
            crate::util::NO_ADAPTER_ENV,
        );
        r.expect_code(1);
        let lines = r.strokex_lines();
        assert_eq!(lines.len(), 1, "{}", r.stderr);
        assert!(
            lines[0].starts_with(&format!(
                "strokex: a.svg: {out} was not written: --backend gpu: no wgpu adapter"
            )),
            "{}",
            lines[0]
        );
        assert!(!r.stderr.contains("CPU twin"), "{}", r.stderr);
        assert_eq!(dir_entries(t.path()), vec!["a.svg"]);
    }
}

/// `--backend gpu` writes the CPU backend's JSON format: the same keys, the
/// same paths with the same ids in the same order, and per path a line
/// count within 1 % of the CPU twin's.
#[test]
fn backend_gpu_writes_the_cpu_json_format() {
    if !crate::util::have_gpu() {
        return;
    }
    let t = TempDir::new();
    t.write("a.svg", SCENE);
    let mut docs = Vec::new();
    for backend in ["cpu", "gpu"] {
        let out = format!("{backend}.json");
        let r = strokex_in(
            t.path(),
            &["-v", "expand", "a.svg", "-o", &out, "--backend", backend],
        );
        r.expect_code(0);
        if backend == "gpu" {
            assert!(
                r.stderr
                    .contains("backend: GPU stroke expansion and rasterizing on "),
                "{}",
                r.stderr
            );
        }
        let text = std::fs::read_to_string(t.path().join(&out)).unwrap();
        docs.push(serde_json::from_str::<serde_json::Value>(&text).unwrap());
    }
    let (cpu, gpu) = (&docs[0], &docs[1]);
    let keys = |v: &serde_json::Value| {
        let mut k: Vec<String> = v.as_object().unwrap().keys().cloned().collect();
        k.sort();
        k
    };
    assert_eq!(keys(cpu), keys(gpu));
    assert_eq!(cpu["tolerance"], gpu["tolerance"]);
    let (cp, gp) = (
        cpu["paths"].as_array().unwrap(),
        gpu["paths"].as_array().unwrap(),
    );
    assert_eq!(cp.len(), 3);
    assert_eq!(cp.len(), gp.len());
    for (c, g) in cp.iter().zip(gp) {
        assert_eq!(keys(c), keys(g));
        assert_eq!(c["id"], g["id"]);
        let (cs, gs) = (
            c["segments"].as_array().unwrap(),
            g["segments"].as_array().unwrap(),
        );
        assert!(!cs.is_empty());
        assert!(
            cs.len().abs_diff(gs.len()) as f64 <= 0.01 * cs.len() as f64,
            "path {}: {} CPU lines, {} GPU lines",
            c["id"],
            cs.len(),
            gs.len()
        );
        for seg in gs {
            let v = seg.as_array().unwrap();
            assert_eq!(v.len(), 4);
            assert!(v.iter().all(|x| x.as_f64().is_some_and(f64::is_finite)));
        }
    }
}

/// auto: a scene of 10,000 segments or more probes for a hardware GPU
/// (once) and says what it found: on lavapipe-only CI, none.
#[test]
fn auto_probes_for_a_gpu_only_for_large_scenes() {
    let t = TempDir::new();
    let mut d = String::from("M0 0");
    for i in 0..10_000 {
        d.push_str(&format!(" L{} {}", i % 100, (i / 100) % 2 * 5));
    }
    t.write(
        "big.svg",
        format!(
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="100" height="10"><path d="{d}" fill="none" stroke="black"/></svg>"#
        ),
    );
    let r = strokex_in(t.path(), &["-v", "expand", "big.svg", "-o", "out.json"]);
    r.expect_code(0);
    assert!(
        r.stderr
            .contains("backend: auto: CPU twin for every scene (")
            || r.stderr
                .contains("backend: auto: GPU stroke expansion and rasterizing on "),
        "{}",
        r.stderr
    );
}

#[test]
fn verbose_names_the_backend_that_ran() {
    let t = TempDir::new();
    t.write("a.svg", SCENE);
    let r = strokex_in(t.path(), &["-v", "expand", "a.svg", "-o", "out.json"]);
    r.expect_code(0);
    // auto: a small scene runs on the CPU twin without probing for a
    // device (which would cost ~50 ms per process).
    assert!(
        !r.stderr.contains("backend: auto: GPU") && !r.stderr.contains("for every scene"),
        "{}",
        r.stderr
    );
    assert!(
        r.stderr.contains(
            "backend: auto: the CPU twin for scenes under 10000 segments, \
             a hardware GPU (probed when first needed) for larger ones"
        ),
        "{}",
        r.stderr
    );
    assert!(r.stderr.contains("wrote out.json"), "{}", r.stderr);
    let r = strokex_in(t.path(), &["expand", "a.svg", "-o", "out.json"]);
    r.expect_code(0);
    assert!(r.stderr.is_empty(), "{}", r.stderr);
}

#[test]
fn png_output_is_rejected() {
    let t = TempDir::new();
    t.write("a.svg", SCENE);
    for out in ["out.png", "out", "out.json.tmp"] {
        let r = strokex_in(t.path(), &["expand", "a.svg", "-o", out]);
        r.expect_code(1);
        let lines = r.strokex_lines();
        assert_eq!(lines.len(), 1, "{}", r.stderr);
        assert_eq!(
            lines[0],
            format!("strokex: {out}: output must end in .json or .svg")
        );
    }
    assert_eq!(dir_entries(t.path()), vec!["a.svg"]);
}

#[test]
fn input_and_output_errors_name_the_file() {
    let t = TempDir::new();
    t.write("a.svg", SCENE);
    t.write("bad.svg", "<svg");
    t.write("file", "x");
    std::fs::create_dir(t.path().join("dir.json")).unwrap();
    for (args, file, what) in [
        (
            &["expand", "missing.svg", "-o", "o.json"][..],
            "missing.svg",
            "cannot read",
        ),
        (
            &["expand", "bad.svg", "-o", "o.svg"],
            "bad.svg",
            "SVG data parsing failed",
        ),
        (
            &["expand", "a.svg", "-o", "no/dir/o.json"],
            "no/dir/o.json",
            "cannot create the output",
        ),
        (
            &["expand", "a.svg", "-o", "file/o.svg"],
            "file/o.svg",
            "is not a directory",
        ),
        (
            &["expand", "a.svg", "-o", "dir.json"],
            "dir.json",
            "is a directory",
        ),
    ] {
        let r = strokex_in(t.path(), args);
        r.expect_code(1);
        let lines = r.strokex_lines();
        assert_eq!(lines.len(), 1, "{args:?}: {}", r.stderr);
        assert!(
            lines[0].starts_with(&format!("strokex: {file}: ")) && lines[0].contains(what),
            "{args:?}: {}",
            lines[0]
        );
    }
    assert_eq!(
        dir_entries(t.path()),
        vec!["a.svg", "bad.svg", "dir.json", "file"]
    );
}

#[test]
fn unsupported_features_warn_once() {
    let t = TempDir::new();
    t.write(
        "pattern.svg",
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="10" height="10">
  <pattern id="p" width="4" height="4" patternUnits="userSpaceOnUse"><rect width="2" height="2"/></pattern>
  <rect width="10" height="10" fill="url(#p)"/>
</svg>"#,
    );
    let r = strokex_in(t.path(), &["expand", "pattern.svg", "-o", "out.json"]);
    r.expect_code(0);
    assert_eq!(
        r.stderr
            .matches("strokex: warning: pattern.svg: the outlines leave out: pattern")
            .count(),
        1,
        "{}",
        r.stderr
    );
    let r = strokex_in(t.path(), &["-q", "expand", "pattern.svg", "-o", "out.json"]);
    r.expect_code(0);
    assert!(r.stderr.is_empty(), "{}", r.stderr);
}

/// Outlines are geometry: no raster limit and no culling.
#[test]
fn huge_canvases_and_paths_outside_the_view_box_expand() {
    let t = TempDir::new();
    t.write(
        "huge.svg",
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="100000" height="80000">
  <path id="far" d="M90000 70000 H99000" fill="none" stroke="black" stroke-width="100"/>
</svg>"#,
    );
    // Rendering it is refused by the pixel limit ...
    let r = strokex_in(t.path(), &["render", "huge.svg", "huge.png"]);
    r.expect_code(1);
    assert!(r.stderr.contains("limit"), "{}", r.stderr);
    // ... expanding it is not.
    let j = expand_json(&t, "huge.svg", &[]);
    assert_eq!(
        (j["width"].as_u64(), j["height"].as_u64()),
        (Some(100000), Some(80000))
    );
    assert_eq!(j["paths"][0]["id"], "far");
    assert!(segments(&j["paths"][0]).len() >= 4);

    t.write(
        "out.svg",
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="20" height="20" viewBox="0 0 20 20">
  <rect id="inside" width="5" height="5"/>
  <rect id="outside" x="100" y="-50" width="5" height="5"/>
</svg>"#,
    );
    let j = expand_json(&t, "out.svg", &[]);
    let ids: Vec<&str> = j["paths"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p["id"].as_str().unwrap())
        .collect();
    assert_eq!(ids, ["inside", "outside"]);
    let segs = segments(&j["paths"][1]);
    assert!(
        segs.iter().all(|s| s[0] >= 100.0 && s[1] <= -45.0),
        "{segs:?}"
    );
}

/// A fill and a stroke of one element get `ID` and `ID-stroke`; ids stay
/// unique even when the document repeats one.
#[test]
fn ids_are_unique() {
    let t = TempDir::new();
    t.write(
        "d.svg",
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="40" height="20">
  <circle id="dot" cx="10" cy="10" r="5" fill="red" stroke="blue" stroke-width="2"/>
  <rect id="dot-stroke" x="20" width="5" height="5"/>
  <rect id="r" x="30" width="5" height="5" stroke="black"/>
</svg>"#,
    );
    let j = expand_json(&t, "d.svg", &[]);
    let ids: Vec<&str> = j["paths"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p["id"].as_str().unwrap())
        .collect();
    assert_eq!(ids, ["dot", "dot-stroke", "dot-stroke-2", "r", "r-stroke"]);
    let text = expand_svg(&t, "d.svg", &[]);
    let tree = usvg::Tree::from_str(&text, &usvg::Options::default()).unwrap();
    for id in ids {
        assert!(tree.node_by_id(id).is_some(), "{id} missing:\n{text}");
    }
}

/// Gradients are kept (in output pixels), so the SVG renders like the
/// input; the JSON records them.
#[test]
fn gradients_are_kept() {
    let t = TempDir::new();
    let svg = r##"<svg xmlns="http://www.w3.org/2000/svg" width="80" height="60" viewBox="0 0 40 30">
  <defs>
    <linearGradient id="l" x1="0" y1="0" x2="1" y2="0"><stop offset="0" stop-color="red"/><stop offset="1" stop-color="blue" stop-opacity="0.5"/></linearGradient>
    <radialGradient id="r" cx="0.5" cy="0.5" r="0.5" fx="0.3" spreadMethod="reflect"><stop offset="0" stop-color="#fff"/><stop offset="1" stop-color="green"/></radialGradient>
  </defs>
  <rect x="2" y="2" width="36" height="10" fill="url(#l)"/>
  <path d="M4 16 H36 V24" stroke="url(#r)" stroke-width="6" fill="none"/>
</svg>"##;
    t.write("g.svg", svg);
    let j = expand_json(&t, "g.svg", &[]);
    assert_eq!(j["paths"][0]["paint"]["type"], "linear");
    assert_eq!(j["paths"][0]["paint"]["stops"][1]["rgba"][3], 0.5);
    assert_eq!(j["paths"][1]["paint"]["type"], "radial");
    assert_eq!(j["paths"][1]["paint"]["spread"], "reflect");
    let text = expand_svg(&t, "g.svg", &[]);
    let original = resvg_png(svg.as_bytes());
    let expanded = resvg_png(text.as_bytes());
    let total = (original.width * original.height) as usize;
    let over = pixels_differing(&original, &expanded, 24);
    assert!(
        over * 100 <= total,
        "{over} of {total} pixels differ by more than 24"
    );
    // A pixel in the middle of the linear fill is the gradient's colour,
    // not black.
    assert_eq!(expanded.pixel(40, 14), original.pixel(40, 14));
}

#[test]
fn what_the_outlines_drop_is_named() {
    let t = TempDir::new();
    t.write(
        "g.svg",
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="20" height="20">
  <clipPath id="c"><rect width="10" height="10"/></clipPath>
  <g opacity="0.5"><rect width="5" height="5"/></g>
  <g clip-path="url(#c)"><rect width="20" height="20"/></g>
</svg>"#,
    );
    let r = strokex_in(t.path(), &["expand", "g.svg", "-o", "o.svg"]);
    r.expect_code(0);
    assert_eq!(
        r.strokex_lines(),
        ["strokex: warning: g.svg: the outlines leave out: clip-path, group opacity"],
        "{}",
        r.stderr
    );
    // A mask is named (not its region's clip), and its content is no
    // outline: only the masked rect is.
    t.write(
        "m.svg",
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="20" height="20">
  <mask id="m"><rect id="inside-mask" width="10" height="10" fill="white"/></mask>
  <rect id="masked" width="20" height="20" mask="url(#m)"/>
</svg>"#,
    );
    let r = strokex_in(t.path(), &["expand", "m.svg", "-o", "m.json"]);
    r.expect_code(0);
    assert_eq!(
        r.strokex_lines(),
        ["strokex: warning: m.svg: the outlines leave out: mask"],
        "{}",
        r.stderr
    );
    let j: Value =
        serde_json::from_str(&std::fs::read_to_string(t.path().join("m.json")).unwrap()).unwrap();
    let paths = j["paths"].as_array().unwrap();
    assert_eq!(paths.len(), 1, "{j}");
    assert_eq!(
        paths[0]["paint"],
        serde_json::json!({"type": "solid", "rgba": [0.0, 0.0, 0.0, 1.0]})
    );
}
