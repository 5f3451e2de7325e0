//! The engine's geometry and plumbing, against values worked out by hand:
//! layer placement ([`strokex_filter::filter_layer`]), region and
//! subregion rounding, feOffset/feTile regions, named results, colour
//! spaces, feImage placement, failure handling and determinism.

mod harness;

use strokex_filter::{FilterLayer, Limits, Pixmap};
use usvg::Transform;

/// The first group with filters.
fn find_filtered(g: &usvg::Group) -> Option<&usvg::Group> {
    if !g.filters().is_empty() {
        return Some(g);
    }
    g.children().iter().find_map(|n| match n {
        usvg::Node::Group(g) => find_filtered(g),
        _ => None,
    })
}

fn tree(body: &str) -> usvg::Tree {
    let svg = format!(
        r#"<svg xmlns="http://www.w3.org/2000/svg" xmlns:xlink="http://www.w3.org/1999/xlink"
            width="100" height="100">{body}</svg>"#
    );
    usvg::Tree::from_str(&svg, &usvg::Options::default()).unwrap()
}

/// The filtered group's layer after its filters, at device transform `ts`
/// (which already includes the group's own transform: usvg puts the
/// element's transform on the group).
fn filtered(body: &str, ts: Transform) -> (FilterLayer, Pixmap) {
    let t = tree(body);
    let g = find_filtered(t.root()).unwrap();
    let ts = ts.pre_concat(g.transform());
    let limits = Limits::default();
    let fl = strokex_filter::filter_layer(g, ts, (100, 100), &limits).unwrap();
    let mut layer = tiny_skia::Pixmap::new(fl.rect.width, fl.rect.height).unwrap();
    let c = harness::Compositor::new((100, 100));
    c.render_nodes(g, fl.layer_transform, &mut layer);
    let mut px = harness::to_filter_pixmap(layer);
    let w = strokex_filter::apply(g.filters(), fl.layer_transform, &mut px, &c, &limits);
    assert!(w.is_empty(), "{w:?}");
    (fl, px)
}

fn pixel(p: &Pixmap, x: u32, y: u32) -> [u8; 4] {
    let i = ((y * p.width() + x) * 4) as usize;
    p.data()[i..i + 4].try_into().unwrap()
}

#[test]
fn layer_is_the_filter_region_without_rotation() {
    // Filter region: bbox (10, 10, 40, 20) grown by 10 % each side
    // -> (6, 8, 48, 24).
    let body = r#"<filter id="f"><feFlood flood-color="red"/></filter>
        <rect x="10" y="10" width="40" height="20" filter="url(#f)"/>"#;
    let (fl, _) = filtered(body, Transform::from_scale(2.0, 2.0));
    assert_eq!(
        (fl.rect.x, fl.rect.y, fl.rect.width, fl.rect.height),
        (12, 16, 96, 48)
    );
    assert_eq!(fl.rest, Transform::identity());
    let lt = fl.layer_transform;
    assert_eq!(
        (lt.sx, lt.sy, lt.kx, lt.ky, lt.tx, lt.ty),
        (2.0, 2.0, 0.0, 0.0, -12.0, -16.0)
    );

    // Rotated by 90° and scaled by 3: the rest is the rotation, the layer a
    // pure scale.
    let ts = Transform::from_row(0.0, 3.0, -3.0, 0.0, 100.0, 0.0);
    let (fl, _) = filtered(body, ts);
    let r = fl.rest;
    assert!(
        (r.sx.abs() + r.sy.abs()) < 1e-6 && (r.ky - 1.0).abs() < 1e-6 && (r.kx + 1.0).abs() < 1e-6
    );
    let lt = fl.layer_transform;
    assert!((lt.sx - 3.0).abs() < 1e-6 && (lt.sy - 3.0).abs() < 1e-6);
    assert!(lt.kx.abs() < 1e-6 && lt.ky.abs() < 1e-6);
    assert_eq!((fl.rect.width, fl.rect.height), (144, 72));
    // Layer pixel (0, 0) lands where the device maps the region's corner
    // (6, 8): (100 - 3 * 8, 3 * 6) = (76, 18).
    let (x, y) = map(fl.layer_to_device(), 0.0, 0.0);
    assert!(
        (x - 76.0).abs() < 1e-3 && (y - 18.0).abs() < 1e-3,
        "{x} {y}"
    );
}

fn map(t: Transform, x: f32, y: f32) -> (f32, f32) {
    (t.sx * x + t.kx * y + t.tx, t.ky * x + t.sy * y + t.ty)
}

#[test]
fn subregions_floor_the_origin_and_ceil_the_size() {
    // Region (0, 0, 100, 100) in user units; flood subregion x = 10.5,
    // width 10 -> pixels 10..20 (the size is rounded up, not the edge).
    let body = r#"<filter id="f" filterUnits="userSpaceOnUse" x="0" y="0" width="100" height="100">
          <feFlood flood-color="blue" x="10.5" y="20" width="10" height="5"/></filter>
        <rect width="100" height="100" filter="url(#f)"/>"#;
    let (_, p) = filtered(body, Transform::identity());
    assert_eq!(pixel(&p, 9, 22), [0; 4]);
    assert_eq!(pixel(&p, 10, 22), [0, 0, 255, 255]);
    assert_eq!(pixel(&p, 19, 22), [0, 0, 255, 255]);
    assert_eq!(pixel(&p, 20, 22), [0; 4]);
    assert_eq!(pixel(&p, 15, 19), [0; 4]);
    assert_eq!(pixel(&p, 15, 24), [0, 0, 255, 255]);
    assert_eq!(pixel(&p, 15, 25), [0; 4]);
}

#[test]
fn offset_passes_its_input_subregion_to_tile() {
    // A 10 x 10 flood at (0, 0), moved right by 5 (not clipped: feOffset
    // keeps its input's subregion 0..10), then tiled: the tile is columns
    // 0..10 of the offset result, i.e. 5 empty then 5 full, repeated.
    let body = r#"<filter id="f" filterUnits="userSpaceOnUse" x="0" y="0" width="100" height="100">
          <feFlood flood-color="lime" x="0" y="0" width="10" height="10" result="a"/>
          <feOffset in="a" dx="5"/>
          <feTile/></filter>
        <rect width="100" height="100" filter="url(#f)"/>"#;
    let (_, p) = filtered(body, Transform::identity());
    for x in 0..100 {
        let want = if x % 10 >= 5 {
            [0, 255, 0, 255]
        } else {
            [0; 4]
        };
        assert_eq!(pixel(&p, x, 3), want, "x = {x}");
        assert_eq!(pixel(&p, x, 93), want, "x = {x}");
    }
}

#[test]
fn names_refer_to_the_latest_result() {
    // Two results called "a": the merge reads the second (blue), and the
    // first (red) is dropped once nothing reads it.
    let body = r#"<filter id="f" filterUnits="userSpaceOnUse" x="0" y="0" width="100" height="100">
          <feFlood flood-color="red" result="a"/>
          <feFlood flood-color="blue" result="a"/>
          <feFlood flood-color="lime" flood-opacity="0" result="b"/>
          <feMerge><feMergeNode in="b"/><feMergeNode in="a"/></feMerge></filter>
        <rect width="100" height="100" filter="url(#f)"/>"#;
    let (_, p) = filtered(body, Transform::identity());
    assert_eq!(pixel(&p, 50, 50), [0, 0, 255, 255]);
}

#[test]
fn colour_space_decides_where_the_maths_happens() {
    // Opaque white, slope 0.5. In sRGB: 255 * 0.5 = 127.5, truncated 127.
    // In linearRGB: linear 255 -> 127, back to sRGB: 1.055 * (127/255)^(1/2.4)
    // - 0.055 = 0.73407 -> 187.2 -> 187.
    for (cs, want) in [("sRGB", 127), ("linearRGB", 187)] {
        let body = format!(
            r#"<filter id="f" color-interpolation-filters="{cs}">
                  <feComponentTransfer><feFuncR type="linear" slope="0.5"/></feComponentTransfer></filter>
               <rect x="10" y="10" width="80" height="80" fill="white" filter="url(#f)"/>"#
        );
        let (fl, p) = filtered(&body, Transform::identity());
        let (x, y) = ((50 - fl.rect.x) as u32, (50 - fl.rect.y) as u32);
        assert_eq!(pixel(&p, x, y), [want, 255, 255, 255], "{cs}");
    }
}

#[test]
fn source_alpha_is_black_with_the_source_alpha() {
    let body = r#"<filter id="f" x="0" y="0" width="1" height="1"><feOffset in="SourceAlpha" dx="0.5"/></filter>
        <rect x="10" y="10" width="80" height="80" fill="yellow" fill-opacity="0.5" filter="url(#f)"/>"#;
    let (_, p) = filtered(body, Transform::identity());
    assert_eq!(pixel(&p, 40, 40), [0, 0, 0, 128]);
}

#[test]
fn blur_and_offset_scale_with_the_layer() {
    // dx = 10 user units at scale 2 is 20 layer pixels.
    let body = r#"<filter id="f" filterUnits="userSpaceOnUse" x="0" y="0" width="50" height="50">
          <feOffset dx="10"/></filter>
        <rect x="0" y="0" width="10" height="50" fill="black" filter="url(#f)"/>"#;
    let (_, p) = filtered(body, Transform::from_scale(2.0, 2.0));
    assert_eq!(pixel(&p, 19, 10), [0; 4]);
    assert_eq!(pixel(&p, 20, 10), [0, 0, 0, 255]);
    assert_eq!(pixel(&p, 39, 10), [0, 0, 0, 255]);
    assert_eq!(pixel(&p, 40, 10), [0; 4]);
}

#[test]
fn fe_image_draws_at_the_subregion_origin() {
    // The referenced 10 x 10 rect, drawn with the layer's scale (2) at the
    // subregion's origin (user 20, 30 -> layer 40, 60).
    let body = r##"<defs><rect id="r" width="10" height="10" fill="blue"/></defs>
        <filter id="f" filterUnits="userSpaceOnUse" x="0" y="0" width="100" height="100">
          <feImage xlink:href="#r" x="20" y="30" width="50" height="50"/></filter>
        <rect width="100" height="100" fill="red" filter="url(#f)"/>"##;
    let (_, p) = filtered(body, Transform::from_scale(2.0, 2.0));
    assert_eq!(pixel(&p, 39, 61), [0; 4]);
    assert_eq!(pixel(&p, 40, 60), [0, 0, 255, 255]);
    assert_eq!(pixel(&p, 59, 79), [0, 0, 255, 255]);
    assert_eq!(pixel(&p, 60, 70), [0; 4]);
}

#[test]
fn a_failing_filter_clears_the_layer_and_the_next_one_still_runs() {
    // Filter a has a kernel over the entry limit (300 x 300); filter b
    // floods half-transparent lime over the (cleared) layer.
    let kernel = vec!["1"; 300 * 300].join(" ");
    let t = tree(&format!(
        r#"<filter id="a"><feConvolveMatrix order="300" kernelMatrix="{kernel}"/></filter>
           <filter id="b"><feFlood flood-color="lime" flood-opacity="0.5"/></filter>
           <rect x="10" y="10" width="80" height="80" filter="url(#a) url(#b)"/>"#
    ));
    let g = find_filtered(t.root()).unwrap();
    assert_eq!(g.filters().len(), 2);
    let limits = Limits::default();
    let fl = strokex_filter::filter_layer(g, Transform::identity(), (100, 100), &limits).unwrap();
    let mut px = Pixmap::new(fl.rect.width, fl.rect.height).unwrap();
    px.data_mut().fill(200);
    let c = harness::Compositor::new((100, 100));
    let w = strokex_filter::apply(g.filters(), fl.layer_transform, &mut px, &c, &limits);
    assert_eq!(w.len(), 1, "{w:?}");
    assert_eq!(w[0].filter_id, "a");
    assert_eq!(pixel(&px, 20, 20), [0, 128, 0, 128]);
}

#[test]
fn the_work_budget_is_shared_by_a_groups_filters() {
    // A blur (96 units a pixel), then a flood (10 units a pixel).
    let t = tree(
        r#"<filter id="a"><feGaussianBlur stdDeviation="2"/></filter>
           <filter id="b"><feFlood flood-color="lime" flood-opacity="0.5"/></filter>
           <rect x="10" y="10" width="80" height="80" filter="url(#a) url(#b)"/>"#,
    );
    let g = find_filtered(t.root()).unwrap();
    let limits = Limits::default();
    let fl = strokex_filter::filter_layer(g, Transform::identity(), (100, 100), &limits).unwrap();
    let c = harness::Compositor::new((100, 100));
    let area = fl.rect.width as u64 * fl.rect.height as u64;
    let mut px = Pixmap::new(fl.rect.width, fl.rect.height).unwrap();
    // Budget for the flood alone: the blur is refused, and the flood after
    // it too, since the refused blur's estimate was spent.
    let tight = Limits {
        max_work: area * 8,
        ..limits
    };
    let w = strokex_filter::apply(g.filters(), fl.layer_transform, &mut px, &c, &tight);
    let ids: Vec<&str> = w.iter().map(|w| w.filter_id.as_str()).collect();
    assert_eq!(ids, ["a", "b"]);
    assert!(px.data().iter().all(|&b| b == 0));
    // Budget for both.
    let loose = Limits {
        max_work: area * 106,
        ..limits
    };
    let w = strokex_filter::apply(g.filters(), fl.layer_transform, &mut px, &c, &loose);
    assert!(w.is_empty(), "{w:?}");
    assert_eq!(pixel(&px, 20, 20), [0, 128, 0, 128]);
}

/// A busy scene: every kind of primitive in one filter.
const BUSY: &str = r##"<defs><rect id="r" width="10" height="10" fill="blue"/></defs>
    <filter id="f">
      <feTurbulence baseFrequency="0.05" numOctaves="3" result="t"/>
      <feGaussianBlur in="SourceGraphic" stdDeviation="3 1.5" result="b"/>
      <feDiffuseLighting in="t" surfaceScale="4" lighting-color="orange" result="l">
        <feSpotLight x="50" y="20" z="40" pointsAtX="50" pointsAtY="60" limitingConeAngle="40"/>
      </feDiffuseLighting>
      <feMorphology in="b" operator="dilate" radius="2" result="m"/>
      <feConvolveMatrix in="m" order="3" kernelMatrix="0 -1 0 -1 5 -1 0 -1 0" result="c"/>
      <feDisplacementMap in="c" in2="t" scale="8" xChannelSelector="R" yChannelSelector="G" result="d"/>
      <feComposite in="d" in2="l" operator="arithmetic" k1="0.5" k2="0.5" k3="0.5" result="k"/>
      <feImage xlink:href="#r" result="i"/>
      <feBlend in="k" in2="i" mode="multiply" result="e"/>
      <feColorMatrix in="e" type="hueRotate" values="90" result="h"/>
      <feComponentTransfer in="h"><feFuncG type="gamma" exponent="2"/></feComponentTransfer>
      <feDropShadow dx="2" dy="3" stdDeviation="1"/>
      <feTile/>
    </filter>
    <circle cx="50" cy="50" r="30" fill="seagreen" filter="url(#f)"/>"##;

#[test]
fn bytes_are_the_same_on_every_run_and_thread_count() {
    let (_, a) = filtered(BUSY, Transform::from_scale(1.3, 1.3));
    let (_, b) = filtered(BUSY, Transform::from_scale(1.3, 1.3));
    assert_eq!(a, b);
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    let (_, c) = one.install(|| filtered(BUSY, Transform::from_scale(1.3, 1.3)));
    assert_eq!(a, c);
    let three = rayon::ThreadPoolBuilder::new()
        .num_threads(3)
        .build()
        .unwrap();
    let (_, d) = three.install(|| filtered(BUSY, Transform::from_scale(1.3, 1.3)));
    assert_eq!(a, d);
    // Something was drawn, and every pixel is valid premultiplied colour.
    assert!(a.data().iter().skip(3).step_by(4).any(|&v| v > 0));
    for p in a.data().chunks_exact(4) {
        assert!(p[0] <= p[3] && p[1] <= p[3] && p[2] <= p[3], "{p:?}");
    }
}

#[test]
fn lighting_colour_is_taken_to_the_working_space() {
    // A flat opaque surface under a light from straight above: N · L = 1,
    // so the result is the lighting colour itself. In linearRGB the colour
    // is converted there first (Filter Effects 1, §17.8), so after the
    // final conversion back it is seagreen (46, 139, 87) again, to within
    // the 8-bit round trip.
    let body = r#"<filter id="f" x="0" y="0" width="1" height="1">
          <feDiffuseLighting lighting-color="seagreen"><feDistantLight elevation="90"/></feDiffuseLighting></filter>
        <rect x="10" y="10" width="80" height="80" filter="url(#f)"/>"#;
    let (_, p) = filtered(body, Transform::identity());
    let got = pixel(&p, 40, 40);
    for (g, want) in got.iter().zip([46u8, 139, 87, 255]) {
        assert!(g.abs_diff(want) <= 2, "{got:?}");
    }
}

#[test]
fn css_filter_functions_arrive_as_primitives() {
    // grayscale(100%) on opaque red, in sRGB (CSS functions' default):
    // 0.2126 * 255 = 54.2 -> 54 for every channel.
    let body = r#"<rect x="10" y="10" width="80" height="80" fill="red" style="filter: grayscale(100%)"/>"#;
    let (fl, p) = filtered(body, Transform::identity());
    let at = |x: i32, y: i32| pixel(&p, (x - fl.rect.x) as u32, (y - fl.rect.y) as u32);
    assert_eq!(at(50, 50), [54, 54, 54, 255]);
    // opacity(50%): alpha through the table (0, 0.5): 127.5 -> 127.
    let body =
        r#"<rect x="10" y="10" width="80" height="80" fill="blue" style="filter: opacity(50%)"/>"#;
    let (fl, p) = filtered(body, Transform::identity());
    let at = |x: i32, y: i32| pixel(&p, (x - fl.rect.x) as u32, (y - fl.rect.y) as u32);
    assert_eq!(at(50, 50), [0, 0, 127, 127]);
    // drop-shadow(5px 0 0 lime): the shadow is a lime copy 5 px right.
    let body = r#"<rect x="10" y="10" width="30" height="30" fill="blue" style="filter: drop-shadow(5px 0 0 lime)"/>"#;
    let (fl, p) = filtered(body, Transform::identity());
    let at = |x: i32, y: i32| pixel(&p, (x - fl.rect.x) as u32, (y - fl.rect.y) as u32);
    assert_eq!(at(20, 20), [0, 0, 255, 255]);
    assert_eq!(at(42, 20), [0, 255, 0, 255]);
    assert_eq!(at(46, 20), [0; 4]);
}
