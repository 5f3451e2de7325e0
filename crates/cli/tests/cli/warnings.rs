//! usvg's warnings reach the user: an image that is missing or not an
//! image, an unknown element, text with no font (`fonts.rs`); once per
//! file, named, silenced by `-q`; in a batch each with its own file.

use crate::util::{strokex_in, TempDir};

const IMAGES: &str = r#"<svg xmlns="http://www.w3.org/2000/svg" xmlns:xlink="http://www.w3.org/1999/xlink" width="10" height="10">
  <image width="5" height="5" xlink:href="missing.png"/>
  <image width="5" height="5" xlink:href="missing.png"/>
  <image x="5" width="5" height="5" xlink:href="notes.txt"/>
  <rect width="2" height="2"/>
</svg>"#;

const UNKNOWN: &str = r#"<svg xmlns="http://www.w3.org/2000/svg" xmlns:i="urn:x-inkscape" width="10" height="10">
  <rectt width="5" height="5"/><i:layer/><rectt/><rect width="2" height="2"/>
</svg>"#;

#[test]
fn missing_and_unreadable_images_are_named_once() {
    let t = TempDir::new();
    t.write("img.svg", IMAGES);
    t.write("notes.txt", "not an image");
    let r = strokex_in(t.path(), &["render", "img.svg", "o.png"]);
    r.expect_code(0);
    let lines = r.strokex_lines();
    assert_eq!(lines.len(), 1, "one warning line per file: {}", r.stderr);
    let l = lines[0];
    assert!(l.starts_with("strokex: warning: img.svg: "), "{l}");
    assert_eq!(
        l.matches(r#"image "missing.png" not drawn: no such file"#)
            .count(),
        1,
        "{l}"
    );
    assert!(
        l.contains(r#"image "notes.txt" not drawn: not a PNG, JPEG, GIF, WebP or SVG(Z) image"#),
        "{l}"
    );
    let r = strokex_in(t.path(), &["-q", "render", "img.svg", "o.png"]);
    r.expect_code(0);
    assert!(r.stderr.is_empty(), "{}", r.stderr);
}

/// An image usvg loads (its header says PNG) whose data strokex cannot
/// decode is worded like one usvg could not load: "image … not drawn: why".
#[test]
fn an_image_that_does_not_decode_reads_like_one_that_is_missing() {
    let t = TempDir::new();
    let mut png = strokex::encode_png(2, 2, &[0, 0, 255, 255].repeat(4));
    // Keep the signature and IHDR (usvg reads the size there); break the
    // pixel data after it.
    let idat = png.windows(4).position(|w| w == b"IDAT").unwrap();
    for b in &mut png[idat + 4..idat + 12] {
        *b ^= 0x5a;
    }
    t.write("broken.png", &png);
    t.write(
        "b.svg",
        r#"<svg xmlns="http://www.w3.org/2000/svg" xmlns:xlink="http://www.w3.org/1999/xlink" width="10" height="10">
  <image width="5" height="5" xlink:href="broken.png"/>
  <image x="5" width="5" height="5" xlink:href="missing.png"/>
</svg>"#,
    );
    let r = strokex_in(t.path(), &["render", "b.svg", "o.png"]);
    r.expect_code(0);
    let lines = r.strokex_lines();
    assert_eq!(lines.len(), 1, "one warning line per file: {}", r.stderr);
    let l = lines[0];
    assert!(
        l.starts_with(r#"strokex: warning: b.svg: image "missing.png" not drawn: no such file"#),
        "{l}"
    );
    assert!(
        l.contains("; image not drawn: its PNG data does not decode: "),
        "{l}"
    );
    let r = strokex_in(t.path(), &["-q", "render", "b.svg", "o.png"]);
    r.expect_code(0);
    assert!(r.stderr.is_empty(), "{}", r.stderr);
}

#[test]
fn unknown_elements_are_named() {
    let t = TempDir::new();
    t.write("u.svg", UNKNOWN);
    let r = strokex_in(t.path(), &["render", "u.svg", "o.png"]);
    r.expect_code(0);
    assert_eq!(
        r.strokex_lines(),
        ["strokex: warning: u.svg: unknown element <rectt> ignored"],
        "{}",
        r.stderr
    );
    // `info` and `expand` warn too.
    let r = strokex_in(t.path(), &["expand", "u.svg", "-o", "o.json"]);
    r.expect_code(0);
    assert!(
        r.stderr.contains("u.svg: unknown element <rectt>"),
        "{}",
        r.stderr
    );
}

#[test]
fn batch_warnings_name_their_own_file() {
    let t = TempDir::new();
    std::fs::create_dir(t.path().join("in")).unwrap();
    for i in 0..6 {
        let (name, svg) = if i % 2 == 0 {
            (format!("in/img{i}.svg"), IMAGES)
        } else {
            (format!("in/unk{i}.svg"), UNKNOWN)
        };
        t.write(&name, svg);
    }
    let r = strokex_in(t.path(), &["render", "in", "-o", "out", "-j", "2"]);
    r.expect_code(0);
    let warnings: Vec<&str> = r
        .strokex_lines()
        .into_iter()
        .filter(|l| l.starts_with("strokex: warning: "))
        .collect();
    assert_eq!(warnings.len(), 6, "{}", r.stderr);
    for w in warnings {
        if w.contains("/img") {
            assert!(w.contains("missing.png") && !w.contains("rectt"), "{w}");
        } else {
            assert!(w.contains("rectt") && !w.contains("missing.png"), "{w}");
        }
    }
}
