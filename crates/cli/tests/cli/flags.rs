//! Flags resvg and rsvg-convert users type: `-w`/`-h`/`-z` (`-h` is the
//! height, help is `--help`), `--dpi`, `-` for standard input and output,
//! CSS colours for `--background`, `--resources-dir`, `--languages` and the
//! rendering hints.

use std::io::Write as _;
use std::process::{Command, Stdio};

use crate::util::{dir_entries, strokex_in, Png, TempDir, SCENE};

#[test]
fn short_h_is_the_height_and_help_is_long_only() {
    let t = TempDir::new();
    t.write("a.svg", SCENE);
    let r = strokex_in(t.path(), &["render", "a.svg", "out.png", "-h", "60"]);
    r.expect_code(0);
    assert!(r.stdout.is_empty(), "help printed: {}", r.stdout);
    let png = Png::read(&t.path().join("out.png"));
    assert_eq!((png.width, png.height), (75, 60));
    let r = strokex_in(t.path(), &["render", "a.svg", "w.png", "-w", "50"]);
    r.expect_code(0);
    assert_eq!(Png::read(&t.path().join("w.png")).height, 40);
    let r = strokex_in(t.path(), &["render", "a.svg", "z.png", "-z", "0.5"]);
    r.expect_code(0);
    assert_eq!(Png::read(&t.path().join("z.png")).width, 50);
    for args in [
        &["--help"][..],
        &["render", "--help"],
        &["expand", "--help"],
    ] {
        let r = strokex_in(t.path(), args);
        r.expect_code(0);
        assert!(r.stdout.contains("Usage"), "{args:?}: {}", r.stdout);
    }
    // The help names the height's short form.
    let r = strokex_in(t.path(), &["render", "--help"]);
    assert!(r.stdout.contains("-h, --height"), "{}", r.stdout);
    strokex_in(t.path(), &["-h"]).expect_code(2);
}

#[test]
fn dpi_sizes_physical_units() {
    let t = TempDir::new();
    t.write(
        "in.svg",
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="1in" height="0.5in"><rect width="100%" height="100%"/></svg>"#,
    );
    strokex_in(t.path(), &["render", "in.svg", "a.png"]).expect_code(0);
    assert_eq!(Png::read(&t.path().join("a.png")).width, 96);
    strokex_in(t.path(), &["render", "in.svg", "b.png", "--dpi", "300"]).expect_code(0);
    let png = Png::read(&t.path().join("b.png"));
    assert_eq!((png.width, png.height), (300, 150));
    for bad in ["5", "5000", "x"] {
        strokex_in(t.path(), &["render", "in.svg", "c.png", "--dpi", bad]).expect_code(2);
    }
}

fn run_stdin(t: &TempDir, args: &[&str], stdin: &[u8]) -> std::process::Output {
    let mut child = Command::new(env!("CARGO_BIN_EXE_strokex"))
        .args(args)
        .current_dir(t.path())
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    child.stdin.take().unwrap().write_all(stdin).unwrap();
    child.wait_with_output().unwrap()
}

#[test]
fn dash_is_standard_input_and_output() {
    let t = TempDir::new();
    t.write("a.svg", SCENE);
    strokex_in(t.path(), &["render", "a.svg", "file.png"]).expect_code(0);
    let file = std::fs::read(t.path().join("file.png")).unwrap();
    // cat a.svg | strokex render - - > a.png
    let out = run_stdin(&t, &["render", "-", "-"], SCENE.as_bytes());
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        out.stdout == file,
        "stdout is not the PNG the file render wrote"
    );
    // From a file to stdout, from stdin to a file.
    let out = run_stdin(&t, &["render", "a.svg", "-"], b"");
    assert!(out.stdout == file);
    let out = run_stdin(&t, &["render", "-", "in.png"], SCENE.as_bytes());
    assert_eq!(out.status.code(), Some(0));
    assert!(std::fs::read(t.path().join("in.png")).unwrap() == file);
    // Errors name standard input.
    let out = run_stdin(&t, &["render", "-", "-"], b"<svg");
    assert_eq!(out.status.code(), Some(1));
    assert!(out.stdout.is_empty());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("strokex: <stdin>: SVG data parsing failed"),
        "{err}"
    );
    assert_eq!(dir_entries(t.path()), vec!["a.svg", "file.png", "in.png"]);
}

#[test]
fn background_takes_any_css_colour() {
    let t = TempDir::new();
    t.write(
        "e.svg",
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="4" height="4"/>"#,
    );
    for (colour, want) in [
        ("cornflowerblue", [100, 149, 237, 255]),
        ("rgb(255 0 0 / 50%)", [255, 0, 0, 128]),
        ("#0f08", [0, 255, 0, 136]),
        ("hsl(240, 100%, 50%)", [0, 0, 255, 255]),
    ] {
        strokex_in(
            t.path(),
            &["render", "e.svg", "o.png", "--background", colour],
        )
        .expect_code(0);
        assert_eq!(
            Png::read(&t.path().join("o.png")).pixel(1, 1),
            want,
            "{colour}"
        );
    }
}

#[test]
fn resources_dir_and_standard_input_images() {
    let t = TempDir::new();
    std::fs::create_dir(t.path().join("res")).unwrap();
    image::RgbaImage::from_pixel(2, 2, image::Rgba([0, 0, 255, 255]))
        .save(t.path().join("res/dot.png"))
        .unwrap();
    let svg = r#"<svg xmlns="http://www.w3.org/2000/svg" xmlns:xlink="http://www.w3.org/1999/xlink" width="4" height="4"><image width="4" height="4" xlink:href="dot.png"/></svg>"#;
    t.write("in.svg", svg);
    // Relative to the SVG's folder (none here): not found, with a warning.
    let r = strokex_in(t.path(), &["render", "in.svg", "a.png"]);
    r.expect_code(0);
    assert!(
        r.stderr.contains(r#"image "dot.png" not drawn"#),
        "{}",
        r.stderr
    );
    // --resources-dir points elsewhere; the image loads (no image warning).
    let r = strokex_in(
        t.path(),
        &["render", "in.svg", "b.png", "--resources-dir", "res"],
    );
    r.expect_code(0);
    assert!(!r.stderr.contains("dot.png"), "{}", r.stderr);
}

#[test]
fn languages_choose_the_switch_branch() {
    let t = TempDir::new();
    t.write(
        "s.svg",
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="4" height="4"><switch>
            <rect systemLanguage="ru" width="4" height="4" fill="red"/>
            <rect width="4" height="4" fill="blue"/></switch></svg>"#,
    );
    strokex_in(t.path(), &["render", "s.svg", "en.png"]).expect_code(0);
    assert_eq!(
        Png::read(&t.path().join("en.png")).pixel(1, 1),
        [0, 0, 255, 255]
    );
    strokex_in(
        t.path(),
        &["render", "s.svg", "ru.png", "--languages", "de, ru"],
    )
    .expect_code(0);
    assert_eq!(
        Png::read(&t.path().join("ru.png")).pixel(1, 1),
        [255, 0, 0, 255]
    );
}

/// The hints are defaults for elements that set none, as in resvg.
/// `--image-rendering optimizeSpeed` samples images nearest-neighbour (an
/// image upscaled 4x keeps its 4 colours), an element's own attribute
/// wins. `--shape-rendering crispEdges` and `--text-rendering optimizeSpeed`
/// (which usvg turns into crispEdges for glyphs) turn anti-aliasing off, as
/// in resvg: every pixel wholly painted or untouched, and no warning. Bad
/// names are usage errors.
#[test]
fn rendering_hints_are_defaults_as_in_resvg() {
    let t = TempDir::new();
    image::RgbaImage::from_fn(2, 2, |x, y| {
        image::Rgba([255 * x as u8, 255 * y as u8, 0, 255])
    })
    .save(t.path().join("quad.png"))
    .unwrap();
    let img = |attr: &str| {
        format!(
            r#"<svg xmlns="http://www.w3.org/2000/svg" xmlns:xlink="http://www.w3.org/1999/xlink" width="8" height="8"><image width="8" height="8" xlink:href="quad.png"{attr}/></svg>"#
        )
    };
    t.write("i.svg", img(""));
    t.write("own.svg", img(r#" image-rendering="optimizeQuality""#));
    let corners = [
        [0, 0, 0, 255],
        [255, 0, 0, 255],
        [0, 255, 0, 255],
        [255, 255, 0, 255],
    ];
    let only_corners = |png: &Png| {
        png.rgba
            .chunks(4)
            .all(|p| corners.contains(&[p[0], p[1], p[2], p[3]]))
    };
    strokex_in(t.path(), &["render", "i.svg", "smooth.png"]).expect_code(0);
    assert!(!only_corners(&Png::read(&t.path().join("smooth.png"))));
    for (file, flag_wins) in [("i.svg", true), ("own.svg", false)] {
        strokex_in(
            t.path(),
            &[
                "render",
                file,
                "near.png",
                "--image-rendering",
                "optimizeSpeed",
            ],
        )
        .expect_code(0);
        assert_eq!(
            only_corners(&Png::read(&t.path().join("near.png"))),
            flag_wins,
            "{file}"
        );
    }

    t.write(
        "c.svg",
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="10" height="10"><rect x="0.5" y="0.5" width="5" height="5"/><rect x="6" width="2" height="2" shape-rendering="geometricPrecision"/></svg>"#,
    );
    // Alpha 0 or 255 everywhere: drawn without anti-aliasing.
    let aliased = |png: &Png| png.rgba.chunks(4).all(|p| p[3] == 0 || p[3] == 255);
    let r = strokex_in(t.path(), &["render", "c.svg", "o.png"]);
    r.expect_code(0);
    assert!(r.stderr.is_empty(), "{}", r.stderr);
    assert!(!aliased(&Png::read(&t.path().join("o.png"))));
    let r = strokex_in(
        t.path(),
        &[
            "render",
            "c.svg",
            "o.png",
            "--shape-rendering",
            "crispEdges",
        ],
    );
    r.expect_code(0);
    assert!(r.stderr.is_empty(), "{}", r.stderr);
    assert!(aliased(&Png::read(&t.path().join("o.png"))));
    if let Some(fonts) = crate::util::suite_fonts() {
        t.write(
            "t.svg",
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="60" height="30"><text x="2" y="20" font-family="Noto Sans">Hi</text></svg>"#,
        );
        let base = [
            "render",
            "t.svg",
            "o.png",
            "--skip-system-fonts",
            "--use-fonts-dir",
            fonts.to_str().unwrap(),
        ];
        let r = strokex_in(t.path(), &base);
        r.expect_code(0);
        assert!(r.stderr.is_empty(), "{}", r.stderr);
        let smooth = Png::read(&t.path().join("o.png"));
        assert!(!aliased(&smooth));
        let mut args = base.to_vec();
        args.extend(["--text-rendering", "optimizeSpeed"]);
        let r = strokex_in(t.path(), &args);
        r.expect_code(0);
        assert!(r.stderr.is_empty(), "{}", r.stderr);
        let crisp = Png::read(&t.path().join("o.png"));
        assert!(aliased(&crisp));
        // The same glyphs: the two renders differ only at their edges.
        assert!(crate::util::pixels_differing(&smooth, &crisp, 16) > 0);
    }
    for (flag, v) in [
        ("--shape-rendering", "optimizeSpeed"),
        ("--text-rendering", "geometricPrecision"),
        ("--image-rendering", "pixelated"),
    ] {
        strokex_in(t.path(), &["render", "c.svg", "o.png", flag, v]).expect_code(0);
        strokex_in(t.path(), &["render", "c.svg", "o.png", flag, "blurry"]).expect_code(2);
    }
}

/// `--anti-alias resvg` draws tiny-skia's 4 x 4 samples: a rectangle whose
/// top edge lies on the last sample row of a pixel (y = 1.875) leaves that
/// pixel empty, where exact area (the default, and `--anti-alias exact`)
/// covers it by 1/8; its bottom edge on a sample row (y = 5.625) takes
/// three sub-scanlines whole (192) where exact area gives 5/8 (159). A
/// value outside the two is refused with exit code 2.
#[test]
fn anti_alias_resvg_samples_as_tiny_skia() {
    let t = TempDir::new();
    t.write(
        "r.svg",
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="8" height="8"><rect x="1" y="1.875" width="5" height="3.75"/></svg>"#,
    );
    let alpha = |png: &Png, x: usize, y: usize| png.rgba[4 * (y * 8 + x) + 3];
    for (args, top, bottom) in [
        (&[][..], 32, 159),
        (&["--anti-alias", "exact"][..], 32, 159),
        (&["--anti-alias", "resvg"][..], 0, 192),
    ] {
        let mut a = vec!["render", "r.svg", "o.png"];
        a.extend(args);
        let r = strokex_in(t.path(), &a);
        r.expect_code(0);
        assert!(r.stderr.is_empty(), "{}", r.stderr);
        let png = Png::read(&t.path().join("o.png"));
        assert_eq!(
            (alpha(&png, 3, 1), alpha(&png, 3, 3), alpha(&png, 3, 5)),
            (top, 255, bottom),
            "{args:?}"
        );
    }
    let r = strokex_in(
        t.path(),
        &["render", "r.svg", "o.png", "--anti-alias", "4x4"],
    );
    r.expect_code(2);
    assert!(r.stderr.contains("expected exact or resvg"), "{}", r.stderr);
}
