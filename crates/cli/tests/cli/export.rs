//! `--query-all` (`id,x,y,w,h` per element with an id, as resvg prints
//! it), `--export-id ID` (one element alone, as resvg renders it) and
//! `--export-area-drawing` (the page cropped to the drawing).

use crate::util::{pixels_differing, strokex_in, Png, TempDir};

const DOC: &str = r##"<svg xmlns="http://www.w3.org/2000/svg" width="100" height="80">
  <rect id="back" x="0" y="0" width="100" height="80" fill="#eee"/>
  <rect id="box" x="10.5" y="20" width="30" height="10" fill="teal" stroke="black" stroke-width="2"/>
  <g id="moved" transform="translate(50 10)">
    <circle id="dot" cx="20" cy="30" r="8" fill="orange"/>
  </g>
  <path d="M60 5 L70 5" stroke="red"/>
</svg>"##;

#[test]
fn query_all_prints_resvgs_lines() {
    let t = TempDir::new();
    t.write("d.svg", DOC);
    let r = strokex_in(t.path(), &["render", "--query-all", "d.svg"]);
    r.expect_code(0);
    // Boxes in SVG units, rounded to 3 decimals, in document order, groups
    // entered; as in resvg, a path's box is its fill's (the stroke of
    // "box" is not in it), a group's covers strokes.
    assert_eq!(
        r.stdout,
        "back,0,0,100,80\nbox,10.5,20,30,10\nmoved,62,32,16,16\ndot,62,32,16,16\n"
    );
    // Sizes do not change the boxes; the query renders nothing.
    let r = strokex_in(t.path(), &["render", "--query-all", "d.svg", "-w", "300"]);
    assert!(r.stdout.starts_with("back,0,0,100,80\n"), "{}", r.stdout);
    assert_eq!(crate::util::dir_entries(t.path()), vec!["d.svg"]);
    t.write("n.svg", r#"<svg xmlns="http://www.w3.org/2000/svg" width="5" height="5"><rect width="5" height="5"/></svg>"#);
    let r = strokex_in(t.path(), &["render", "--query-all", "n.svg"]);
    r.expect_code(1);
    assert!(
        r.stderr.contains("n.svg: no element has an id"),
        "{}",
        r.stderr
    );
}

/// resvg 0.50's `--export-id`: a pixmap of the node's layer box, rounded
/// up, the node drawn with its box's corner at the origin.
fn resvg_export(svg: &str, id: &str) -> Png {
    let tree = usvg::Tree::from_str(svg, &usvg::Options::default()).unwrap();
    let node = tree.node_by_id(id).unwrap();
    let b = node.abs_layer_bounding_box().unwrap();
    let (w, h) = (b.width().ceil() as u32, b.height().ceil() as u32);
    let mut pixmap = tiny_skia::Pixmap::new(w, h).unwrap();
    resvg::render_node(node, tiny_skia::Transform::default(), &mut pixmap.as_mut());
    Png {
        width: w,
        height: h,
        rgba: pixmap.take_demultiplied(),
    }
}

#[test]
fn export_id_renders_one_element_like_resvg() {
    let t = TempDir::new();
    t.write("d.svg", DOC);
    // A group at the top level: the same image as resvg's.
    strokex_in(
        t.path(),
        &["render", "d.svg", "g.png", "--export-id", "moved"],
    )
    .expect_code(0);
    let got = Png::read(&t.path().join("g.png"));
    let want = resvg_export(DOC, "moved");
    assert_eq!((got.width, got.height), (16, 16));
    assert_eq!((got.width, got.height), (want.width, want.height));
    // The pixels are the page's own (strokex's page render, cropped) ...
    strokex_in(t.path(), &["render", "d.svg", "page.png"]).expect_code(0);
    let page = Png::read(&t.path().join("page.png"));
    let no_back = Png {
        width: 16,
        height: 16,
        rgba: (0..16 * 16)
            .flat_map(|i| page.pixel(62 + i % 16, 32 + i / 16))
            .collect(),
    };
    // (the page has the grey background under the dot; compare the dot)
    assert_eq!(got.pixel(8, 8), no_back.pixel(8, 8));
    // ... and resvg's up to anti-aliasing (the two rasterizers differ by
    // up to a few tens of levels along edges).
    assert_eq!(pixels_differing(&got, &want, 64), 0, "differs from resvg");
    assert!(pixels_differing(&got, &want, 16) * 20 <= 256);
    // A stroked path: its box includes the stroke (resvg's is the fill's
    // box and cuts the stroke in half); only the element is drawn, not the
    // background or the red line beside it.
    strokex_in(
        t.path(),
        &["render", "d.svg", "box.png", "--export-id", "box"],
    )
    .expect_code(0);
    let got = Png::read(&t.path().join("box.png"));
    assert_eq!((got.width, got.height), (32, 12));
    assert_eq!(got.pixel(16, 6), [0, 128, 128, 255]);
    assert_eq!(got.pixel(0, 6), [0, 0, 0, 255]);
    // Sizes apply to the element's box.
    strokex_in(
        t.path(),
        &["render", "d.svg", "z.png", "--export-id", "box", "-z", "2"],
    )
    .expect_code(0);
    let z = Png::read(&t.path().join("z.png"));
    assert_eq!((z.width, z.height), (64, 24));
}

/// An element inside a transformed group keeps its ancestors' transform
/// (resvg 0.50 drops it and misses the element; strokex draws it).
#[test]
fn export_id_inside_a_transformed_group() {
    let t = TempDir::new();
    t.write("d.svg", DOC);
    strokex_in(
        t.path(),
        &["render", "d.svg", "dot.png", "--export-id", "dot"],
    )
    .expect_code(0);
    let dot = Png::read(&t.path().join("dot.png"));
    assert_eq!((dot.width, dot.height), (16, 16));
    assert_eq!(dot.pixel(8, 8), [255, 165, 0, 255]);
    assert_eq!(dot.pixel(0, 0)[3], 0);
    let r = strokex_in(
        t.path(),
        &["render", "d.svg", "x.png", "--export-id", "nope"],
    );
    r.expect_code(1);
    assert!(
        r.stderr
            .contains(r#"d.svg: the SVG has no element with id "nope""#),
        "{}",
        r.stderr
    );
    assert!(!t.path().join("x.png").exists());
}

#[test]
fn export_area_drawing_crops_the_page() {
    let t = TempDir::new();
    // No invisible full-page rect here: the drawing is the box, the dot
    // and the red line.
    let doc = DOC.replace(
        r##"<rect id="back" x="0" y="0" width="100" height="80" fill="#eee"/>"##,
        "",
    );
    t.write("d.svg", &doc);
    strokex_in(t.path(), &["render", "d.svg", "page.png"]).expect_code(0);
    strokex_in(
        t.path(),
        &["render", "d.svg", "crop.png", "--export-area-drawing"],
    )
    .expect_code(0);
    let page = Png::read(&t.path().join("page.png"));
    let crop = Png::read(&t.path().join("crop.png"));
    // Box 9.5..41.5 x 19..31, dot 62..78 x 32..48, line 60..70 x 4.5..5.5:
    // x 9..78, y 4..48, rounded outwards.
    assert_eq!((crop.width, crop.height), (69, 44));
    let mut worst = 0;
    for y in 0..crop.height {
        for x in 0..crop.width {
            let (a, b) = (crop.pixel(x, y), page.pixel(x + 9, y + 4));
            for k in 0..4 {
                worst = worst.max(a[k].abs_diff(b[k]));
            }
        }
    }
    assert!(worst <= 1, "the crop differs from the page by {worst}");
}
