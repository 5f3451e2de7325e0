//! `strokex compare EXPECTED.png ACTUAL.png` and `render --expect`:
//! thresholds, the summary line, the diff image, and clear errors.

use std::path::Path;

use crate::util::{dir_entries, strokex_in, Png, TempDir, SCENE};

/// Write a `w` x `h` PNG of `px`, with pixel `(x, y)` set to `changed` if
/// given.
fn write_png(path: &Path, w: u32, h: u32, px: [u8; 4], changed: Option<(u32, u32, [u8; 4])>) {
    let mut img = image::RgbaImage::from_pixel(w, h, image::Rgba(px));
    if let Some((x, y, c)) = changed {
        img.put_pixel(x, y, image::Rgba(c));
    }
    img.save(path).unwrap();
}

const BASE: [u8; 4] = [100, 150, 200, 255];
/// `BASE` with green changed by 50.
const OFF50: [u8; 4] = [100, 200, 200, 255];

#[test]
fn identical_images_pass() {
    let t = TempDir::new();
    write_png(&t.path().join("e.png"), 10, 10, BASE, None);
    write_png(&t.path().join("a.png"), 10, 10, BASE, None);
    let r = strokex_in(t.path(), &["compare", "e.png", "a.png"]);
    r.expect_code(0);
    assert_eq!(
        r.stdout,
        "differing pixels: 0 of 100 (0.00%), max channel difference: 0\n"
    );
    assert!(r.strokex_lines().is_empty(), "{}", r.stderr);
    assert_eq!(dir_entries(t.path()), vec!["a.png", "e.png"]);
}

#[test]
fn one_pixel_off_by_50() {
    let t = TempDir::new();
    write_png(&t.path().join("e.png"), 10, 10, BASE, None);
    write_png(&t.path().join("a.png"), 10, 10, BASE, Some((3, 4, OFF50)));

    // Default thresholds: fails, writes the diff next to ACTUAL.
    let r = strokex_in(t.path(), &["compare", "e.png", "a.png"]);
    r.expect_code(1);
    assert_eq!(
        r.stdout,
        "differing pixels: 1 of 100 (1.00%), max channel difference: 50\n"
    );
    let lines = r.strokex_lines();
    assert_eq!(lines.len(), 1, "{}", r.stderr);
    assert!(
        lines[0].starts_with("strokex: a.png: differs from e.png beyond the thresholds"),
        "{}",
        lines[0]
    );
    assert!(lines[0].ends_with("diff image: a.diff.png"), "{}", lines[0]);
    let diff = Png::read(&t.path().join("a.diff.png"));
    assert_eq!((diff.width, diff.height), (30, 10));
    assert_eq!(diff.pixel(3, 4), BASE); // expected
                                        // The difference, amplified: 128 + 127 * 49 / 254.
    assert_eq!(diff.pixel(13, 4), [152, 0, 0, 255]);
    assert_eq!(diff.pixel(14, 4), [0, 0, 0, 255]); // no difference
    assert_eq!(diff.pixel(23, 4), OFF50); // actual
    assert_eq!(dir_entries(t.path()), vec!["a.diff.png", "a.png", "e.png"]);

    // One pixel in 100 allowed: passes.
    let r = strokex_in(
        t.path(),
        &["compare", "e.png", "a.png", "--max-diff-share", "0.01"],
    );
    r.expect_code(0);
    assert!(r.stdout.contains("1 of 100 (1.00%)"), "{}", r.stdout);
    let r = strokex_in(
        t.path(),
        &["compare", "e.png", "a.png", "--max-diff-share", "0.009"],
    );
    r.expect_code(1);

    // The channel tolerance: 50 allows the change, 49 does not.
    let r = strokex_in(
        t.path(),
        &["compare", "e.png", "a.png", "--channel-tolerance", "50"],
    );
    r.expect_code(0);
    assert!(
        r.stdout.starts_with("differing pixels: 0 of 100"),
        "{}",
        r.stdout
    );
    assert!(
        r.stdout.contains("max channel difference: 50"),
        "{}",
        r.stdout
    );
    strokex_in(
        t.path(),
        &["compare", "e.png", "a.png", "--channel-tolerance", "49"],
    )
    .expect_code(1);

    // --diff chooses where the diff goes.
    std::fs::create_dir(t.path().join("d")).unwrap();
    let r = strokex_in(
        t.path(),
        &["compare", "e.png", "a.png", "--diff", "d/x.png"],
    );
    r.expect_code(1);
    assert_eq!(Png::read(&t.path().join("d/x.png")).width, 30);
    assert_eq!(dir_entries(&t.path().join("d")), vec!["x.png"]);
    // ... but never over an input.
    let before = std::fs::read(t.path().join("e.png")).unwrap();
    let r = strokex_in(t.path(), &["compare", "e.png", "a.png", "--diff", "e.png"]);
    r.expect_code(2);
    assert!(r.stderr.contains("would overwrite e.png"), "{}", r.stderr);
    assert_eq!(std::fs::read(t.path().join("e.png")).unwrap(), before);
}

#[test]
fn size_mismatch_and_unreadable_files_are_clear_errors() {
    let t = TempDir::new();
    write_png(&t.path().join("e.png"), 10, 10, BASE, None);
    write_png(&t.path().join("a.png"), 10, 9, BASE, None);
    t.write("junk.png", "not a png");
    let r = strokex_in(t.path(), &["compare", "e.png", "a.png"]);
    r.expect_code(1);
    let lines = r.strokex_lines();
    assert_eq!(
        lines,
        vec!["strokex: a.png: sizes differ: e.png is 10x10, a.png is 10x9"],
        "{}",
        r.stderr
    );
    assert!(r.stdout.is_empty());
    for (args, file, what) in [
        (
            ["compare", "missing.png", "a.png"],
            "missing.png",
            "cannot read",
        ),
        (
            ["compare", "e.png", "missing.png"],
            "missing.png",
            "cannot read",
        ),
        (["compare", "e.png", "junk.png"], "junk.png", "not a PNG"),
        (["compare", "e.png", "."], ".", "is a directory"),
    ] {
        // Trouble, not a difference: exit 2, as `cmp`.
        let r = strokex_in(t.path(), &args);
        r.expect_code(2);
        let lines = r.strokex_lines();
        assert_eq!(lines.len(), 1, "{}", r.stderr);
        assert!(
            lines[0].starts_with(&format!("strokex: {file}: {what}")),
            "{}",
            lines[0]
        );
    }
    // No diff image for errors.
    assert_eq!(dir_entries(t.path()), vec!["a.png", "e.png", "junk.png"]);
    // Out-of-range thresholds are usage errors.
    for bad in [
        &["--channel-tolerance", "256"][..],
        &["--channel-tolerance", "-1"],
        &["--max-diff-share", "1.5"],
        &["--max-diff-share", "nan"],
    ] {
        let mut args = vec!["compare", "e.png", "e.png"];
        args.extend_from_slice(bad);
        strokex_in(t.path(), &args).expect_code(2);
    }
}

#[test]
fn render_expect_passes_against_its_own_output() {
    let t = TempDir::new();
    t.write("a.svg", SCENE);
    strokex_in(t.path(), &["render", "a.svg", "golden.png"]).expect_code(0);
    let r = strokex_in(
        t.path(),
        &["render", "a.svg", "out.png", "--expect", "golden.png"],
    );
    r.expect_code(0);
    assert_eq!(
        r.stdout,
        "differing pixels: 0 of 8000 (0.00%), max channel difference: 0\n"
    );
    assert_eq!(
        dir_entries(t.path()),
        vec!["a.svg", "golden.png", "out.png"]
    );
}

#[test]
fn render_expect_fails_against_a_different_image() {
    let t = TempDir::new();
    t.write("a.svg", SCENE);
    strokex_in(t.path(), &["render", "a.svg", "golden.png"]).expect_code(0);
    let r = strokex_in(
        t.path(),
        &[
            "render",
            "a.svg",
            "out.png",
            "--background",
            "white",
            "--expect",
            "golden.png",
        ],
    );
    r.expect_code(1);
    assert!(r.stdout.starts_with("differing pixels: "), "{}", r.stdout);
    let lines = r.strokex_lines();
    assert_eq!(lines.len(), 1, "{}", r.stderr);
    assert!(
        lines[0].starts_with("strokex: out.png: differs from golden.png beyond the thresholds"),
        "{}",
        lines[0]
    );
    // The output is written anyway, and the diff next to it.
    assert_eq!(Png::read(&t.path().join("out.png")).pixel(99, 79), [255; 4]);
    assert_eq!(Png::read(&t.path().join("out.diff.png")).width, 300);
    // Thresholds loose enough to accept a white background pass.
    let r = strokex_in(
        t.path(),
        &[
            "render",
            "a.svg",
            "out.png",
            "--background",
            "white",
            "--expect",
            "golden.png",
            "--max-diff-share",
            "1",
        ],
    );
    r.expect_code(0);
    // A different size, a missing reference: clear errors.
    let r = strokex_in(
        t.path(),
        &[
            "render",
            "a.svg",
            "w.png",
            "--width",
            "50",
            "--expect",
            "golden.png",
        ],
    );
    r.expect_code(1);
    assert!(
        r.stderr.contains("strokex: w.png: sizes differ"),
        "{}",
        r.stderr
    );
    // A missing golden: the output is written anyway, and the message
    // says how to accept it (golden.rs has the rest).
    let r = strokex_in(
        t.path(),
        &["render", "a.svg", "m.png", "--expect", "missing.png"],
    );
    r.expect_code(1);
    assert!(
        r.stderr
            .starts_with("strokex: missing.png: no such golden image; the output is m.png"),
        "{}",
        r.stderr
    );
    assert!(t.path().join("m.png").exists());
}

/// Pixels transparent in both images never differ, whatever their colour
/// channels hold (as resvg's test harness compares); a pixel transparent in
/// one image only does.
#[test]
fn pixels_transparent_in_both_are_ignored() {
    let t = TempDir::new();
    write_png(&t.path().join("e.png"), 10, 10, [10, 20, 30, 0], None);
    write_png(&t.path().join("a.png"), 10, 10, [200, 100, 50, 0], None);
    let r = strokex_in(
        t.path(),
        &["compare", "e.png", "a.png", "--channel-tolerance", "0"],
    );
    r.expect_code(0);
    assert_eq!(
        r.stdout,
        "differing pixels: 0 of 100 (0.00%), max channel difference: 0\n"
    );
    write_png(
        &t.path().join("b.png"),
        10,
        10,
        [200, 100, 50, 0],
        Some((2, 2, [10, 20, 30, 1])),
    );
    let r = strokex_in(
        t.path(),
        &["compare", "e.png", "b.png", "--channel-tolerance", "0"],
    );
    r.expect_code(1);
    assert!(
        r.stdout.starts_with("differing pixels: 1 of 100"),
        "{}",
        r.stdout
    );
}

/// A file at the diff path that strokex did not write (here a user's own
/// `a.diff.png`) is never lost: a match leaves it with a note, a mismatch
/// refuses with exit 2 rather than overwrite it. A diff image strokex wrote
/// is replaced by the next failure and removed by the next match.
#[test]
fn a_users_file_at_the_diff_path_is_never_lost() {
    let t = TempDir::new();
    let p = |n: &str| t.path().join(n);
    write_png(&p("e.png"), 10, 10, BASE, None);
    write_png(&p("a.png"), 10, 10, BASE, None);
    write_png(&p("a.diff.png"), 4, 4, OFF50, None);
    let mine = std::fs::read(p("a.diff.png")).unwrap();

    let r = strokex_in(t.path(), &["compare", "e.png", "a.png"]);
    r.expect_code(0);
    assert!(r.stderr.contains("left alone"), "{}", r.stderr);
    assert_eq!(std::fs::read(p("a.diff.png")).unwrap(), mine);

    write_png(&p("a.png"), 10, 10, BASE, Some((3, 4, OFF50)));
    let r = strokex_in(t.path(), &["compare", "e.png", "a.png"]);
    r.expect_code(2);
    assert!(
        r.stderr.contains("not a diff image strokex wrote"),
        "{}",
        r.stderr
    );
    assert_eq!(std::fs::read(p("a.diff.png")).unwrap(), mine);
    // The same through an explicit --diff.
    let r = strokex_in(
        t.path(),
        &["compare", "e.png", "a.png", "--diff", "a.diff.png"],
    );
    r.expect_code(2);
    assert_eq!(std::fs::read(p("a.diff.png")).unwrap(), mine);

    // strokex's own diff images: written, replaced, removed.
    std::fs::remove_file(p("a.diff.png")).unwrap();
    strokex_in(t.path(), &["compare", "e.png", "a.png"]).expect_code(1);
    assert_eq!(Png::read(&p("a.diff.png")).width, 30);
    write_png(&p("a.png"), 10, 10, BASE, Some((5, 5, OFF50)));
    strokex_in(t.path(), &["compare", "e.png", "a.png"]).expect_code(1);
    assert_eq!(Png::read(&p("a.diff.png")).pixel(25, 5), OFF50);
    write_png(&p("a.png"), 10, 10, BASE, None);
    let r = strokex_in(t.path(), &["compare", "e.png", "a.png"]);
    r.expect_code(0);
    assert!(r.stderr.is_empty(), "{}", r.stderr);
    assert_eq!(dir_entries(t.path()), vec!["a.png", "e.png"]);
}
