//! Encoder features beyond geometry: paint order, stream sharing, styles,
//! paints, groups, clips, unsupported features, and our testdata files.

use strokex_encode::{
    bits, decode, encode, Cap, EncodeOptions, Encoding, FillRule, GradientKind, Join, Paint,
    Spread, Style, Transform,
};

use crate::model::{encode_tree, parse};

fn svg(body: &str) -> String {
    format!(
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="100" height="100" viewBox="0 0 100 100">{body}</svg>"#
    )
}

fn enc(body: &str) -> Encoding {
    encode_tree(&parse(&svg(body)))
}

fn testdata_tree(rel: &str) -> usvg::Tree {
    let p = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../testdata")
        .join(rel);
    let text = std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
    parse(&text)
}

/// A whole SVG document, encoded with nothing culled.
fn full(svg: &str) -> Encoding {
    encode_tree(&parse(svg))
}

fn testdata(rel: &str) -> Encoding {
    encode_tree(&testdata_tree(rel))
}

fn strokes(e: &Encoding) -> Vec<strokex_encode::Stroke> {
    e.styles_per_path()
        .into_iter()
        .filter_map(|s| match s {
            Style::Stroke(s) => Some(s.clone()),
            Style::Fill(_) => None,
        })
        .collect()
}

fn close(a: [f32; 6], b: [f32; 6]) -> bool {
    a.iter()
        .zip(b)
        .all(|(x, y)| (x - y).abs() <= 1e-4 * (1.0 + y.abs()))
}

#[test]
fn fill_and_stroke_follow_paint_order() {
    let e = enc(
        r#"<rect id="a" x="1" y="1" width="9" height="9" fill="red" stroke="blue"/>
                   <rect id="b" x="1" y="1" width="9" height="9" fill="red" stroke="blue" paint-order="stroke"/>"#,
    );
    let kinds: Vec<(String, bool)> = e
        .draws
        .iter()
        .zip(e.styles_per_path())
        .map(|(d, s)| (d.id.clone(), s.is_stroke()))
        .collect();
    assert_eq!(
        kinds,
        vec![
            ("a".into(), false),
            ("a".into(), true),
            ("b".into(), true),
            ("b".into(), false)
        ]
    );
    // Both encoded paths of one element share its transform entry.
    assert_eq!(e.transforms.len(), 1);
}

#[test]
fn transforms_and_styles_are_shared_one_to_many() {
    let e = enc(r#"<g transform="translate(5 5)">
          <path d="M 0 0 L 9 9" fill="none" stroke="black"/>
          <path d="M 0 0 L 8 9" fill="none" stroke="black"/>
          <path d="M 0 0 L 7 9" fill="none" stroke="black" stroke-width="3"/>
        </g>
        <path d="M 0 0 L 7 9" fill="none" stroke="black" stroke-width="3" transform="scale(2)"/>"#);
    assert_eq!(e.draws.len(), 4);
    assert_eq!(e.transforms.len(), 2);
    assert_eq!(e.styles.len(), 2);
    let firsts: Vec<_> = (0..e.path_tags.len())
        .filter(|&i| i == 0 || e.path_tags[i - 1].is_path_end())
        .map(|i| e.path_tags[i])
        .collect();
    let t: Vec<bool> = firsts.iter().map(|t| t.has_transform()).collect();
    let s: Vec<bool> = firsts.iter().map(|t| t.has_style()).collect();
    assert_eq!(t, vec![true, false, false, true]);
    assert_eq!(s, vec![true, false, true, false]);
    let dec = decode(&e).unwrap();
    assert_eq!(dec[0].transform, Transform([1.0, 0.0, 0.0, 1.0, 5.0, 5.0]));
    assert_eq!(dec[3].transform, Transform([2.0, 0.0, 0.0, 2.0, 0.0, 0.0]));
    assert!(e.path_tags.iter().all(|t| t.0 & bits::F32 != 0));
}

#[test]
fn root_transform_premultiplies() {
    let tree = parse(&svg(
        r#"<path d="M 0 0 L 9 9" stroke="black" transform="translate(3 4)"/>"#,
    ));
    let opts = EncodeOptions {
        width: 200,
        height: 200,
        root_transform: Transform([2.0, 0.0, 0.0, 2.0, 0.0, 0.0]),
        anti_aliased: Default::default(),
    };
    let e = encode(&tree, &opts).unwrap();
    assert_eq!(
        e.transforms,
        vec![Transform([2.0, 0.0, 0.0, 2.0, 6.0, 8.0])]
    );
    assert_eq!((e.width, e.height), (200, 200));
    // The view box maps into usvg's root: abs_transform includes it.
    let tree = parse(
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="100" height="100" viewBox="0 0 50 50">
           <path d="M 0 0 L 9 9" stroke="black"/></svg>"#,
    );
    let e = encode_tree(&tree);
    assert_eq!(
        e.transforms,
        vec![Transform([2.0, 0.0, 0.0, 2.0, 0.0, 0.0])]
    );
}

#[test]
fn stroke_style_attributes() {
    let e = enc(
        r#"<path d="M 0 0 L 9 9" stroke="black" stroke-width="3" stroke-linejoin="miter-clip"
                         stroke-linecap="square" stroke-miterlimit="7"/>
                   <path d="M 0 0 L 9 9" stroke="black" stroke-linejoin="round" stroke-linecap="round"/>
                   <path d="M 0 0 L 9 9" stroke="black" stroke-linejoin="bevel"/>
                   <path d="M 0 0 L 9 9" stroke="black" fill="none"/>"#,
    );
    let s = strokes(&e);
    assert_eq!(s.len(), 4);
    assert_eq!(
        (
            s[0].width,
            s[0].join,
            s[0].start_cap,
            s[0].end_cap,
            s[0].miter_limit
        ),
        (3.0, Join::MiterClip, Cap::Square, Cap::Square, 7.0)
    );
    assert_eq!((s[1].join, s[1].start_cap), (Join::Round, Cap::Round));
    assert_eq!(s[2].join, Join::Bevel);
    // SVG defaults.
    assert_eq!(
        (s[3].width, s[3].join, s[3].start_cap, s[3].miter_limit),
        (1.0, Join::Miter, Cap::Butt, 4.0)
    );
}

#[test]
fn dash_rules_from_testdata() {
    assert_eq!(
        strokes(&testdata("stroke/dasharray/odd-count.svg"))[0].dash_array,
        vec![12.0, 6.0, 3.0, 12.0, 6.0, 3.0]
    );
    let neg = strokes(&testdata("stroke/dasharray/negative-offset.svg"));
    assert_eq!(
        (neg[0].dash_array.clone(), neg[0].dash_offset),
        (vec![16.0, 8.0], -10.0)
    );
    assert_eq!(neg[1].dash_offset, -23.5);
    assert!(strokes(&testdata("stroke/dasharray/zero-sum.svg"))[0]
        .dash_array
        .is_empty());
    assert!(strokes(&testdata("stroke/dasharray/negative-value.svg"))[0]
        .dash_array
        .is_empty());
}

#[test]
fn miter_limits_and_joins_from_testdata() {
    for (f, lim) in [("limit-1", 1.0), ("limit-4", 4.0), ("limit-10", 10.0)] {
        let s = strokes(&testdata(&format!("stroke/miterlimit/{f}.svg")));
        assert!(
            s.iter()
                .all(|s| s.miter_limit == lim && s.join == Join::Miter),
            "{f}"
        );
    }
    for (f, j) in [
        ("bevel", Join::Bevel),
        ("miter", Join::Miter),
        ("miter-clip", Join::MiterClip),
        ("round", Join::Round),
    ] {
        let s = strokes(&testdata(&format!("stroke/linejoin/{f}.svg")));
        assert!(!s.is_empty() && s.iter().all(|s| s.join == j), "{f}");
    }
    for (f, c) in [
        ("butt", Cap::Butt),
        ("square", Cap::Square),
        ("round", Cap::Round),
    ] {
        let s = strokes(&testdata(&format!("stroke/linecap/{f}.svg")));
        assert!(
            s.iter().filter(|s| s.width > 1.0).all(|s| s.start_cap == c),
            "{f}"
        );
    }
}

#[test]
fn fill_rules() {
    let e = testdata("fill/fill-rule/evenodd.svg");
    assert!(e
        .styles
        .iter()
        .all(|s| *s == Style::Fill(FillRule::EvenOdd)));
    let e = testdata("fill/fill-rule/nonzero.svg");
    assert!(e
        .styles
        .iter()
        .all(|s| *s == Style::Fill(FillRule::NonZero)));
}

#[test]
fn solid_paint_and_opacities() {
    let e = enc(
        r##"<path d="M 0 0 L 9 9 L 0 9 Z" fill="#ff8000" fill-opacity="0.5"
                          stroke="#0000ff" stroke-opacity="0.25"/>"##,
    );
    let Paint::Solid(c) = e.draws[0].paint.clone() else {
        panic!()
    };
    assert_eq!((c.r, c.g, c.b, c.a), (1.0, 128.0 / 255.0, 0.0, 1.0));
    assert_eq!(e.draws[0].opacity, 0.5);
    assert_eq!(e.draws[1].opacity, 0.25);
}

#[test]
fn linear_gradient_stops_and_transform() {
    let e = testdata("gradients/linear.svg");
    let Paint::Gradient(g) = &e.draws[0].paint else {
        panic!("{:?}", e.draws[0].paint)
    };
    assert_eq!(
        g.kind,
        GradientKind::Linear {
            x1: 8.0,
            y1: 0.0,
            x2: 120.0,
            y2: 0.0
        }
    );
    assert_eq!(g.spread, Spread::Pad);
    let offs: Vec<f32> = g.stops.iter().map(|s| s.offset).collect();
    assert_eq!(offs, vec![0.0, 0.5, 1.0]);
    assert_eq!(g.stops[1].color.a, 0.5, "stop-opacity folded into alpha");
    assert_eq!(g.stops[0].color.a, 1.0);
    assert_eq!(g.transform, Transform::IDENTITY);
}

#[test]
fn gradient_bbox_units_and_transform() {
    // objectBoundingBox: (0,0) and (1,1) of gradient space land on the
    // rect's corners (8,8) and (120,48) in pixels.
    let e = testdata("gradients/bbox-units.svg");
    let Paint::Gradient(g) = &e.draws[0].paint else {
        panic!()
    };
    let GradientKind::Linear { x1, y1, x2, y2 } = g.kind else {
        panic!()
    };
    assert_eq!(g.transform.apply([x1, y1]), [8.0, 8.0]);
    assert_eq!(g.transform.apply([x2, y2]), [120.0, 48.0]);
    // gradientTransform rotate(45) scale(1.5 1) under translate(8 8).
    let e = testdata("gradients/gradient-transform.svg");
    let Paint::Gradient(g) = &e.draws[0].paint else {
        panic!()
    };
    let (s, c) = 45f32.to_radians().sin_cos();
    let want = [1.5 * c, 1.5 * s, -s, c, 8.0, 8.0];
    assert!(close(g.transform.0, want), "{:?} vs {want:?}", g.transform);
    // Spread methods and radial geometry.
    let e = testdata("gradients/spread-reflect.svg");
    let Paint::Gradient(g) = &e.draws[0].paint else {
        panic!()
    };
    assert_eq!(g.spread, Spread::Reflect);
    let e = testdata("gradients/spread-repeat.svg");
    let Paint::Gradient(g) = &e.draws[0].paint else {
        panic!()
    };
    assert_eq!(g.spread, Spread::Repeat);
    let e = testdata("gradients/radial.svg");
    assert_eq!(e.draws.len(), 2);
    for d in &e.draws {
        let Paint::Gradient(g) = &d.paint else {
            panic!()
        };
        assert_eq!(
            g.kind,
            GradientKind::Radial {
                cx: 64.0,
                cy: 64.0,
                r: 56.0,
                fx: 48.0,
                fy: 48.0,
                fr: 0.0
            }
        );
    }
}

#[test]
fn patterns_and_filters_are_offscreen_scenes_masks_and_blending_are_encoded() {
    let e = testdata("unsupported/pattern-mask-filter.svg");
    assert!(e.unsupported.is_empty(), "{:?}", e.unsupported);
    // The pattern fill: its 16 x 16 tile (a scale-1 canvas) repeated,
    // bicubic, through the pattern's place (userSpaceOnUse, at 0, 0).
    let Paint::Image(tile) = &e.draws[0].paint else {
        panic!("{:?}", e.draws[0].paint);
    };
    assert_eq!(tile.extend, strokex_encode::Extend::Repeat);
    assert_eq!(tile.quality, strokex_encode::ImageQuality::Bicubic);
    assert_eq!(tile.transform, strokex_encode::Transform::IDENTITY);
    let strokex_encode::ImageSource::Scene(sub) = &e.images[tile.image as usize] else {
        panic!("not a sub-scene");
    };
    assert!(!sub.is_filter_layer());
    assert_eq!((sub.encoding.width, sub.encoding.height), (16, 16));
    assert_eq!(sub.encoding.draws.len(), 1, "the circle");
    // The filtered group: one layer image, padded, bilinear, with the blur.
    let layers: Vec<_> = e
        .images
        .iter()
        .filter_map(|i| match i {
            strokex_encode::ImageSource::Scene(s) if s.is_filter_layer() => Some(s),
            _ => None,
        })
        .collect();
    assert_eq!(layers.len(), 1);
    assert_eq!(layers[0].filters.len(), 1);
    assert_eq!(layers[0].encoding.draws.len(), 1, "the green rect");
    let with =
        |f: &dyn Fn(&strokex_encode::Group) -> bool| e.groups.iter().filter(|g| f(g)).count();
    assert_eq!(with(&|g| g.masked), 1);
    assert_eq!(with(&|g| g.blend != strokex_encode::BlendMode::Normal), 1);
    assert!(e.groups.iter().all(|g| g.unsupported.is_empty()));
    let tree = testdata_tree("unsupported/pattern-mask-filter.svg");
    crate::model::check_roundtrip(&tree, &encode_tree(&tree)).unwrap();
}

/// A pattern painted by many paths is drawn once; a nested pattern is a
/// tile inside the tile; a tile rounding to 0 px paints nothing.
#[test]
fn pattern_tiles_are_shared_nested_and_bounded() {
    let e = full(
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="100" height="100">
          <pattern id="inner" width="2" height="2" patternUnits="userSpaceOnUse">
            <rect width="1" height="1" fill="red"/>
          </pattern>
          <pattern id="outer" width="10" height="10" patternUnits="userSpaceOnUse">
            <rect width="5" height="5" fill="url(#inner)"/>
          </pattern>
          <pattern id="tiny" width="0.2" height="0.2" patternUnits="userSpaceOnUse">
            <rect width="1" height="1" fill="blue"/>
          </pattern>
          <rect width="50" height="50" fill="url(#outer)"/>
          <rect x="50" width="50" height="50" fill="url(#outer)"/>
          <rect y="50" width="50" height="50" fill="url(#tiny)"/>
        </svg>"#,
    );
    assert_eq!(e.draws.len(), 2, "the tiny pattern paints nothing");
    assert_eq!(e.images.len(), 1, "one tile for both rects");
    let strokex_encode::ImageSource::Scene(outer) = &e.images[0] else {
        panic!()
    };
    assert_eq!((outer.encoding.width, outer.encoding.height), (10, 10));
    assert!(matches!(
        outer.encoding.images.as_slice(),
        [strokex_encode::ImageSource::Scene(inner)] if inner.encoding.width == 2
    ));
    assert!(e.warnings.is_empty(), "{:?}", e.warnings);
}

/// A tile that would pass the size limit is drawn smaller, with a warning;
/// the offscreen images of a scene stay within their total.
#[test]
fn huge_pattern_tiles_are_reduced_and_warned() {
    let e = full(
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="100" height="100">
          <pattern id="big" width="100" height="100" patternUnits="userSpaceOnUse"
                   patternTransform="scale(1000)">
            <rect width="50" height="50" fill="red"/>
          </pattern>
          <rect width="100" height="100" fill="url(#big)"/>
        </svg>"#,
    );
    let strokex_encode::ImageSource::Scene(tile) = &e.images[0] else {
        panic!()
    };
    let px = u64::from(tile.encoding.width) * u64::from(tile.encoding.height);
    assert!(px <= strokex_encode::offscreen::MAX_TILE_PIXELS, "{px}");
    assert!(
        e.warnings
            .iter()
            .any(|w| w.to_string().contains("pattern big")),
        "{:?}",
        e.warnings
    );
}

#[test]
fn a_raster_image_is_a_rectangle_painted_with_its_pixels() {
    // A 1x1 PNG data URL.
    let png = "iVBORw0KGgoAAAANSUhEUgAAAAEAAAABCAYAAAAfFcSJAAAADUlEQVR42mNk+M9QDwADhgGAWjR9awAAAABJRU5ErkJggg==";
    let e = enc(&format!(
        r#"<image width="10" height="10" href="data:image/png;base64,{png}"/>
           <path d="M 0 0 L 9 9" fill="none" stroke="black"/>"#
    ));
    assert!(e.unsupported.is_empty(), "{:?}", e.unsupported);
    // The image is one rectangle whose paint samples the undecoded PNG
    // (the renderer decodes it), then the line.
    assert_eq!(e.draws.len(), 2);
    let Paint::Image(paint) = &e.draws[0].paint else {
        panic!("the image is drawn with {:?}", e.draws[0].paint);
    };
    assert_eq!(paint.extend, strokex_encode::Extend::Pad);
    assert!(matches!(
        &e.images[paint.image as usize],
        strokex_encode::ImageSource::Encoded { kind, width: 1, height: 1 }
            if matches!(**kind, usvg::ImageKind::PNG(_))
    ));
    // One image pixel covers 10x10 user units.
    let p = paint.transform.apply([1.0, 1.0]);
    assert!(
        (p[0] - 10.0).abs() < 1e-4 && (p[1] - 10.0).abs() < 1e-4,
        "{p:?}"
    );
    assert!(matches!(e.draws[1].paint, Paint::Solid(_)));
}

#[test]
fn text_is_walked_as_paths_when_fonts_load() {
    let mut opt = usvg::Options::default();
    opt.fontdb_mut().load_system_fonts();
    if opt.fontdb.is_empty() {
        eprintln!("SKIPPED text_is_walked_as_paths_when_fonts_load: no system fonts");
        return;
    }
    // usvg's default family (Times New Roman) may be missing: name one
    // that is installed.
    let family = opt.fontdb.faces().next().unwrap().families[0].0.clone();
    let tree = usvg::Tree::from_str(
        &svg(&format!(
            r#"<text x="10" y="50" font-size="20" font-family="{family}" fill="black">Hi</text>"#
        )),
        &opt,
    )
    .unwrap();
    let e = encode_tree(&tree);
    assert!(!e.draws.is_empty(), "glyph outlines encode as fills");
    assert!(e.unsupported.is_empty(), "{:?}", e.unsupported);
    crate::model::check_roundtrip(&tree, &e).unwrap();
}

#[test]
fn invisible_paths_are_skipped() {
    let e = testdata("paint/paint-order.svg");
    assert_eq!(e.draws.len(), 4, "hidden rect skipped");
    assert!(e.draws.iter().all(|d| d.paint
        != Paint::Solid(strokex_encode::Color {
            r: 1.0,
            g: 0.0,
            b: 0.0,
            a: 1.0
        })));
}

/// The scene stream's items with each group's opacity and clip flag
/// written out: `B(opacity, clipped)`, `D(path)`, `E`, `C` and `/C`.
fn scene_shape(e: &strokex_encode::Encoding) -> Vec<String> {
    use strokex_encode::SceneItem;
    e.scene
        .iter()
        .map(|item| match *item {
            SceneItem::Begin(g) => {
                let g = &e.groups[g as usize];
                format!("B({}, {})", g.opacity, g.clipped)
            }
            SceneItem::Draw(i) => format!("D({i})"),
            SceneItem::End => "E".into(),
            SceneItem::BeginClip => "C".into(),
            SceneItem::EndClip => "/C".into(),
            SceneItem::BeginMask(_) => "M".into(),
            SceneItem::EndMask => "/M".into(),
        })
        .collect()
}

#[test]
fn groups_nest_in_the_scene_stream() {
    let e = testdata("opacity/group-opacity.svg");
    // root ( g 0.75 ( rect, g 0.5 ( circle, circle ) ) )
    assert_eq!(
        scene_shape(&e),
        [
            "B(1, false)",
            "B(0.75, false)",
            "D(0)",
            "B(0.5, false)",
            "D(1)",
            "D(2)",
            "E",
            "E",
            "E"
        ]
    );
}

#[test]
fn clip_paths_encode_fill_only_in_pixels() {
    let e = testdata("clip/clip-path.svg");
    // root ( g clipped ( rect, line fill, line stroke ) [circle],
    //        g clipped ( rect ) [triangle] )
    // (usvg wraps the clipped rect in a group of its own.)
    let shape = scene_shape(&e);
    assert_eq!(shape.iter().filter(|s| *s == "C").count(), 2, "{shape:?}");
    let clip = e.clip_paths();
    assert_eq!(clip, [false, false, false, true, false, true], "{shape:?}");
    let styles = e.styles_per_path();
    for (i, c) in clip.iter().enumerate() {
        if *c {
            assert!(!styles[i].is_stroke(), "clip path {i} is a fill");
        }
    }
    // objectBoundingBox clip on rect (72,64,48,56): clip path point (0.5, 0)
    // maps to the top middle of the rect, (0,1) (scaled by 0.9) to x=72,
    // y = 64 + 0.9 * 56.
    let d = decode(&e).unwrap();
    let t = d[5].transform;
    let p = t.apply([0.5, 0.0]);
    assert!(
        (p[0] - 96.0).abs() < 1e-3 && (p[1] - 64.0).abs() < 1e-3,
        "{p:?}"
    );
    let p = t.apply([0.0, 1.0]);
    assert!(
        (p[0] - 72.0).abs() < 1e-3 && (p[1] - (64.0 + 0.9 * 56.0)).abs() < 1e-3,
        "{p:?}"
    );
}

#[test]
fn clip_on_clip_path_nests_inside_the_clip() {
    let e = testdata("clip/nested-clip.svg");
    assert_eq!(
        scene_shape(&e),
        [
            "B(1, false)",
            "B(1, true)",
            "D(0)",
            "C",
            "B(1, false)",
            "D(1)",
            "E",
            "C",
            "B(1, false)",
            "D(2)",
            "E",
            "/C",
            "/C",
            "E",
            "E"
        ]
    );
    let styles = e.styles_per_path();
    assert_eq!(
        *styles[1],
        Style::Fill(FillRule::EvenOdd),
        "the inner clip's rule"
    );
    assert_eq!(
        *styles[2],
        Style::Fill(FillRule::NonZero),
        "the outer clip's rule"
    );
}
