//! `strokex render` with the CPU twin: PNG output of the right size and
//! content, byte-identical across runs, written atomically; `--backend gpu`
//! expands and rasterizes on the GPU like the CPU twin, is an error without
//! an adapter (never a silent CPU fallback), and draws a scene too deep for
//! the GPU rasterizer with the CPU twin, saying so under `-v`.

use crate::util::{
    dir_entries, hello_svg, pixels_differing, resvg_png, strokex_in, Png, TempDir, SCENE,
};

fn render_hello(t: &TempDir, out: &str, extra: &[&str]) -> Png {
    let svg = hello_svg();
    let svg = svg.to_str().unwrap();
    let mut args = vec!["render", svg, out];
    args.extend_from_slice(extra);
    let r = strokex_in(t.path(), &args);
    r.expect_code(0);
    assert!(r.stdout.is_empty(), "{}", r.stdout);
    assert!(r.strokex_lines().is_empty(), "{}", r.stderr);
    Png::read(&t.path().join(out))
}

#[test]
fn hello_renders_at_the_svg_size() {
    let t = TempDir::new();
    for backend in ["cpu", "auto"] {
        let png = render_hello(&t, "out.png", &["--backend", backend]);
        assert_eq!((png.width, png.height), (200, 120));
        assert!(
            png.rgba.chunks(4).any(|p| p[3] != 0),
            "every pixel is transparent"
        );
        // Outside the rounded rect (x, y >= 4): transparent.
        assert_eq!(png.pixel(0, 0), [0, 0, 0, 0]);
        // Inside the teal triangle (112,100 124,76 136,100): its fill
        // #2a9d8f, opaque.
        let p = png.pixel(124, 93);
        let want = [0x2a, 0x9d, 0x8f, 255];
        assert!(
            p.iter().zip(want).all(|(a, b)| a.abs_diff(b) <= 2),
            "{p:?} vs {want:?}"
        );
        assert_eq!(dir_entries(t.path()), vec!["out.png".to_string()]);
    }
}

/// The library's `render_svg` with default options gives the bytes the
/// command line writes (the CLI is a thin layer over it).
#[test]
fn the_library_renders_what_the_command_writes() {
    let t = TempDir::new();
    render_hello(&t, "cli.png", &[]);
    let svg = std::fs::read(hello_svg()).unwrap();
    let image = strokex::render_svg(&svg, &strokex::Options::default()).unwrap();
    assert!(image.warnings().is_empty(), "{:?}", image.warnings());
    let png = Png::read(&t.path().join("cli.png"));
    assert_eq!((image.width(), image.height()), (png.width, png.height));
    assert!(image.pixels() == png.rgba.as_slice(), "pixels differ");
    assert!(
        image.to_png() == std::fs::read(t.path().join("cli.png")).unwrap(),
        "PNG bytes differ"
    );
}

#[test]
fn output_is_byte_identical_across_runs() {
    let t = TempDir::new();
    render_hello(&t, "a.png", &[]);
    render_hello(&t, "b.png", &[]);
    // Overwriting an existing output works too.
    render_hello(&t, "b.png", &[]);
    let a = std::fs::read(t.path().join("a.png")).unwrap();
    let b = std::fs::read(t.path().join("b.png")).unwrap();
    assert!(!a.is_empty());
    assert!(a == b, "two renders of the same file differ");
    assert_eq!(
        dir_entries(t.path()),
        vec!["a.png".to_string(), "b.png".to_string()]
    );
}

#[test]
fn width_scales_the_output() {
    let t = TempDir::new();
    let png = render_hello(&t, "w.png", &["--width", "100"]);
    assert_eq!((png.width, png.height), (100, 60));
    let png = render_hello(&t, "z.png", &["--zoom", "2"]);
    assert_eq!((png.width, png.height), (400, 240));
    // The triangle scales with the image.
    assert_eq!(png.pixel(248, 186)[3], 255);
}

#[test]
fn background_fills_every_pixel() {
    let t = TempDir::new();
    let png = render_hello(&t, "white.png", &["--background", "white"]);
    assert!(
        png.rgba.chunks(4).all(|p| p[3] == 255),
        "a pixel is not opaque"
    );
    assert_eq!(png.pixel(0, 0), [255, 255, 255, 255]);
    let png = render_hello(&t, "hex.png", &["--background", "#102030"]);
    assert_eq!(png.pixel(0, 0), [0x10, 0x20, 0x30, 255]);
    let png = render_hello(&t, "alpha.png", &["--background", "#ff000080"]);
    assert_eq!(png.pixel(0, 0), [255, 0, 0, 0x80]);
    let png = render_hello(&t, "none.png", &["--background", "transparent"]);
    assert_eq!(png.pixel(0, 0), [0, 0, 0, 0]);
}

#[test]
fn bad_background_is_a_usage_error() {
    let t = TempDir::new();
    t.write("a.svg", SCENE);
    for bad in ["nope", "#12", "#gggggg", ""] {
        let r = strokex_in(
            t.path(),
            &["render", "a.svg", "out.png", "--background", bad],
        );
        r.expect_code(2);
        assert!(r.stderr.contains("--background"), "{bad}: {}", r.stderr);
        assert!(r.stderr.contains("not a CSS colour"), "{bad}: {}", r.stderr);
    }
    assert_eq!(dir_entries(t.path()), vec!["a.svg".to_string()]);
}

/// Solid fills and strokes (round joins and caps, a dashed stroke): the
/// CPU twin matches resvg except along anti-aliased edges.
#[test]
fn matches_resvg_on_solid_paints() {
    let t = TempDir::new();
    t.write("a.svg", SCENE);
    let r = strokex_in(t.path(), &["render", "a.svg", "out.png"]);
    r.expect_code(0);
    let ours = Png::read(&t.path().join("out.png"));
    let reference = resvg_png(SCENE.as_bytes());
    let total = (ours.width * ours.height) as usize;
    // Anti-aliasing differs along edges by up to ~64 levels; more than
    // that is a missing or misplaced shape (the 1-px dashed stroke alone
    // covers about 30 pixels).
    let over64 = pixels_differing(&ours, &reference, 64);
    assert!(
        over64 * 400 <= total,
        "{over64} of {total} pixels differ by more than 64"
    );
    // Something was drawn: the red fill.
    assert_eq!(ours.pixel(25, 30), [255, 0, 0, 255]);
}

/// Input errors are reported, and nothing is written.
#[test]
fn render_reports_input_errors() {
    let t = TempDir::new();
    t.write("bad.svg", "<svg");
    let r = strokex_in(
        t.path(),
        &["render", "bad.svg", "out.png", "--backend", "cpu"],
    );
    r.expect_code(1);
    let lines = r.strokex_lines();
    assert_eq!(lines.len(), 1, "{}", r.stderr);
    assert!(lines[0].starts_with("strokex: bad.svg: "), "{}", lines[0]);
    assert!(lines[0].contains("SVG data parsing failed"), "{}", r.stderr);
    assert_eq!(dir_entries(t.path()), vec!["bad.svg".to_string()]);
}

#[test]
fn bad_output_directory_fails_cleanly() {
    let t = TempDir::new();
    t.write("a.svg", SCENE);
    t.write("file", "x");
    for out in ["no/such/dir/out.png", "file/out.png"] {
        let r = strokex_in(t.path(), &["render", "a.svg", out]);
        r.expect_code(1);
        let lines = r.strokex_lines();
        assert_eq!(lines.len(), 1, "{}", r.stderr);
        assert!(
            lines[0].starts_with(&format!("strokex: {out}: cannot create the output")),
            "{}",
            lines[0]
        );
    }
    assert_eq!(
        dir_entries(t.path()),
        vec!["a.svg".to_string(), "file".to_string()]
    );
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
    r.expect_code(0);
    assert!(
        r.stderr.contains("backend: CPU twin (--backend cpu)"),
        "{}",
        r.stderr
    );
    assert!(r.stderr.contains("output 200x160 px"), "{}", r.stderr);
    assert!(r.stderr.contains("wrote out.png"), "{}", r.stderr);
    let r = strokex_in(t.path(), &["-v", "render", "a.svg", "out.png"]);
    r.expect_code(0);
    assert!(
        r.stderr.contains(
            "backend: auto: the CPU twin for scenes under 10000 segments, \
             a hardware GPU (probed when first needed) for larger ones"
        ),
        "{}",
        r.stderr
    );
    // Without -v, a clean run prints nothing.
    let r = strokex_in(t.path(), &["render", "a.svg", "out.png"]);
    r.expect_code(0);
    assert!(r.stderr.is_empty(), "{}", r.stderr);
}

/// `--backend gpu` without an adapter: an error, never a silent CPU
/// fallback, and no output file.
#[test]
fn backend_gpu_without_an_adapter_is_an_error_without_fallback() {
    let t = TempDir::new();
    t.write("a.svg", SCENE);
    let r = crate::util::strokex_env(
        t.path(),
        &["-v", "render", "a.svg", "out.png", "--backend", "gpu"],
        crate::util::NO_ADAPTER_ENV,
    );
    r.expect_code(1);
    let errors = r.strokex_lines();
    assert_eq!(errors.len(), 1, "{}", r.stderr);
    assert!(
        errors[0].starts_with(
            "strokex: a.svg: out.png was not written: --backend gpu: no wgpu adapter found"
        ),
        "{}",
        errors[0]
    );
    assert!(errors[0].contains("mesa-vulkan-drivers"), "{}", errors[0]);
    assert!(!r.stderr.contains("CPU twin"), "{}", r.stderr);
    assert_eq!(dir_entries(t.path()), vec!["a.svg".to_string()]);
}

/// `--backend gpu` on any adapter (lavapipe in CI): the image matches the
/// CPU twin's within 1 per channel (the soups agree to f32 rounding), and
/// two GPU runs give the same bytes.
#[test]
fn backend_gpu_renders_like_the_cpu_twin() {
    if !crate::util::have_gpu() {
        return;
    }
    let t = TempDir::new();
    t.write("a.svg", SCENE);
    for (backend, out) in [("cpu", "cpu.png"), ("gpu", "gpu.png"), ("gpu", "gpu2.png")] {
        let r = strokex_in(
            t.path(),
            &["-v", "render", "a.svg", out, "--backend", backend],
        );
        r.expect_code(0);
        // "strokex: rasterized WxH px in T (backend)"
        let line = r
            .stderr
            .lines()
            .find(|l| l.contains("rasterized") && l.contains("px in"))
            .unwrap_or_else(|| panic!("no rasterized note: {}", r.stderr));
        assert!(line.ends_with(&format!("({backend})")), "{line}");
    }
    let cpu = crate::util::Png::read(&t.path().join("cpu.png"));
    let gpu = crate::util::Png::read(&t.path().join("gpu.png"));
    assert_eq!(crate::util::pixels_differing(&cpu, &gpu, 1), 0);
    assert_eq!(
        std::fs::read(t.path().join("gpu.png")).unwrap(),
        std::fs::read(t.path().join("gpu2.png")).unwrap()
    );
}

/// A scene nesting more layers than the GPU rasterizer holds (9 groups with
/// opacity): `--backend gpu` draws it with the CPU twin, says why under
/// `-v`, and matches the CPU backend.
#[test]
fn backend_gpu_falls_back_to_the_cpu_rasterizer_for_deep_scenes() {
    if !crate::util::have_gpu() {
        return;
    }
    let t = TempDir::new();
    let mut svg =
        String::from(r#"<svg xmlns="http://www.w3.org/2000/svg" width="40" height="40">"#);
    svg.push_str(&r#"<g opacity="0.9">"#.repeat(9));
    svg.push_str(r#"<rect x="5" y="5" width="20" height="20" fill="red"/>"#);
    svg.push_str(&"</g>".repeat(9));
    svg.push_str("</svg>");
    t.write("deep.svg", &svg);
    let r = strokex_in(
        t.path(),
        &["-v", "render", "deep.svg", "gpu.png", "--backend", "gpu"],
    );
    r.expect_code(0);
    assert!(
        r.stderr
            .contains("(cpu: groups and clips nest 9 layers deep"),
        "{}",
        r.stderr
    );
    strokex_in(
        t.path(),
        &["render", "deep.svg", "cpu.png", "--backend", "cpu"],
    )
    .expect_code(0);
    let cpu = crate::util::Png::read(&t.path().join("cpu.png"));
    let gpu = crate::util::Png::read(&t.path().join("gpu.png"));
    assert_eq!(crate::util::pixels_differing(&cpu, &gpu, 1), 0);
}

/// What is not drawn is named once in a warning, unless `-q`. The encoder
/// now draws every feature it meets (crispEdges, the last one named "not
/// drawn yet", is drawn aliased), so the example is text with no font to
/// lay it out with (`--skip-system-fonts` and no font directory).
#[test]
fn unsupported_features_warn_once_unless_quiet() {
    let t = TempDir::new();
    t.write(
        "text.svg",
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="10" height="10">
  <rect width="10" height="10"/>
  <text x="1" y="8" font-family="Noto Sans">Hi</text>
</svg>"#,
    );
    let args = [
        "render",
        "text.svg",
        "out.png",
        "--backend",
        "cpu",
        "--skip-system-fonts",
    ];
    let r = strokex_in(t.path(), &args);
    r.expect_code(0);
    assert_eq!(
        r.strokex_lines(),
        [
            "strokex: warning: text.svg: no loaded font matches font-family '\"Noto Sans\"': \
          that text is not drawn"
        ],
        "{}",
        r.stderr
    );
    assert!(t.path().join("out.png").exists());
    let mut quiet = vec!["-q"];
    quiet.extend(args);
    let r = strokex_in(t.path(), &quiet);
    r.expect_code(0);
    assert!(r.stderr.is_empty(), "{}", r.stderr);
}
