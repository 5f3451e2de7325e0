//! Hostile filters: huge deviations, a region of 10⁹ px, a kernel of 10⁶
//! entries, chains of 10⁴ primitives, circular references. Each must end
//! (the test finishing is the time bound; nothing here is timed), must not
//! panic, must keep its memory bounded by [`Limits`], and where a limit
//! stops the filter the warning must say so.

mod harness;

use strokex_filter::{Limits, Pixmap, Problem};

/// Parses `svg` and renders it with the engine at its own size; returns the
/// image and the warnings.
fn render(svg: &str) -> (tiny_skia::Pixmap, Vec<strokex_filter::Warning>) {
    render_with(svg, Limits::default())
}

/// [`render`] under other limits.
fn render_with(svg: &str, limits: Limits) -> (tiny_skia::Pixmap, Vec<strokex_filter::Warning>) {
    let tree = usvg::Tree::from_str(svg, &usvg::Options::default()).expect("usvg parses it");
    let s = tree.size().to_int_size();
    let mut p = tiny_skia::Pixmap::new(s.width(), s.height()).unwrap();
    let mut c = harness::Compositor::new((s.width(), s.height()));
    c.limits = limits;
    c.render_tree(&tree, tiny_skia::Transform::identity(), &mut p);
    (p, c.warnings.into_inner())
}

fn svg(filter: &str, shape: &str) -> String {
    format!(
        r#"<svg xmlns="http://www.w3.org/2000/svg" xmlns:xlink="http://www.w3.org/1999/xlink"
            width="200" height="200">{filter}{shape}</svg>"#
    )
}

fn alpha_sum(p: &tiny_skia::Pixmap) -> u64 {
    p.data().iter().skip(3).step_by(4).map(|&a| a as u64).sum()
}

#[test]
fn huge_deviations_blur_to_nothing() {
    for dev in ["1e6", "1e30", "3e38", "1e6 0", "0 1e9"] {
        let s = svg(
            &format!(r#"<filter id="f"><feGaussianBlur stdDeviation="{dev}"/></filter>"#),
            r#"<rect x="50" y="50" width="100" height="100" fill="green" filter="url(#f)"/>"#,
        );
        let (p, w) = render(&s);
        assert!(w.is_empty(), "{dev}: {w:?}");
        // The whole rect's alpha spread over a box far wider than the
        // region rounds to zero everywhere.
        assert_eq!(alpha_sum(&p), 0, "{dev}");
    }
    // feDropShadow and a CSS blur() the same way.
    let s = svg(
        r#"<filter id="f"><feDropShadow stdDeviation="1e20" dx="1e20" dy="-1e20"/></filter>"#,
        r#"<rect x="50" y="50" width="100" height="100" fill="green" filter="url(#f)"/>"#,
    );
    let (p, w) = render(&s);
    assert!(w.is_empty(), "{w:?}");
    // The shadow is gone; the source stays.
    assert_eq!(alpha_sum(&p), 255 * 100 * 100);
    let s = svg(
        "",
        r#"<rect width="100" height="100" style="filter: blur(1e25px)"/>"#,
    );
    let (p, _) = render(&s);
    assert_eq!(alpha_sum(&p), 0);
}

#[test]
fn billion_pixel_region_is_cut_to_the_canvas_bound() {
    // A 100 000 x 10 000 user-unit region (10⁹ px at scale 1) flooded.
    let s = svg(
        r#"<filter id="f" filterUnits="userSpaceOnUse" x="-50000" y="-5000" width="100000" height="10000">
             <feFlood flood-color="blue"/></filter>"#,
        r#"<rect width="10" height="10" filter="url(#f)"/>"#,
    );
    let tree = usvg::Tree::from_str(&s, &usvg::Options::default()).unwrap();
    let g = find_filtered(tree.root()).unwrap();
    let limits = Limits::default();
    let layer =
        strokex_filter::filter_layer(g, tiny_skia::Transform::identity(), (200, 200), &limits)
            .unwrap();
    // -2 .. +3 canvas sizes: at most 1000 x 1000.
    assert_eq!((layer.rect.x, layer.rect.y), (-400, -400));
    assert_eq!((layer.rect.width, layer.rect.height), (1000, 1000));
    let (p, w) = render(&s);
    assert!(w.is_empty(), "{w:?}");
    // The canvas is all flood.
    assert_eq!(alpha_sum(&p), 255 * 200 * 200);

    // On a canvas large enough not to cut it, the region is refused before
    // anything is allocated.
    let e = strokex_filter::try_filter_layer(
        g,
        tiny_skia::Transform::identity(),
        (1_000_000, 1_000_000),
        &limits,
    )
    .unwrap_err();
    assert!(
        matches!(
            e,
            Problem::ImageTooLarge {
                width: 100000,
                height: 10000,
                ..
            }
        ),
        "{e:?}"
    );
    assert!(e.to_string().contains("100000 x 10000"), "{e}");
}

#[test]
fn million_entry_kernel_is_refused() {
    let n = 1000;
    let kernel = vec!["1"; n * n].join(" ");
    let s = svg(
        &format!(
            r#"<filter id="f"><feConvolveMatrix order="{n}" kernelMatrix="{kernel}"/></filter>"#
        ),
        r#"<rect x="50" y="50" width="100" height="100" fill="green" filter="url(#f)"/>"#,
    );
    let (p, w) = render(&s);
    assert_eq!(w.len(), 1, "{w:?}");
    assert!(
        matches!(
            w[0].problem,
            Problem::KernelTooLarge {
                entries: 1_000_000,
                ..
            }
        ),
        "{:?}",
        w[0]
    );
    let msg = w[0].to_string();
    assert!(
        msg.contains("filter 'f'") && msg.contains("1000000 kernel entries"),
        "{msg}"
    );
    // The element is not drawn, as resvg clears a layer whose filter fails.
    assert_eq!(alpha_sum(&p), 0);
}

#[test]
fn long_chains_run_in_bounded_memory_or_stop_at_the_work_limit() {
    // 10 000 offsets, each reading the previous result: only two images
    // are ever alive, and the offsets cancel out.
    let mut prims = String::new();
    for i in 0..10_000 {
        let d = if i % 2 == 0 { 1 } else { -1 };
        prims.push_str(&format!(r#"<feOffset dx="{d}"/>"#));
    }
    let s = svg(
        &format!(r#"<filter id="f" x="0" y="0" width="1" height="1">{prims}</filter>"#),
        r#"<rect x="50" y="50" width="20" height="20" fill="green" filter="url(#f)"/>"#,
    );
    let (p, w) = render(&s);
    assert!(w.is_empty(), "{w:?}");
    // The region is the rect (20 x 20). The first shift right pushes its
    // last column out of the region; after that each pair of shifts moves
    // the remaining 19 columns out and back.
    assert_eq!(alpha_sum(&p), 255 * 19 * 20);

    // 10 000 blurs over a 180 x 180 region pass the work limit. (Under
    // 1/64 of the default limit, to keep the test short: the default stops
    // it 64 times later, at the same work per primitive.)
    let prims = r#"<feGaussianBlur stdDeviation="3"/>"#.repeat(10_000);
    let s = svg(
        &format!(r#"<filter id="f" x="0" y="0" width="1" height="1">{prims}</filter>"#),
        r#"<rect x="10" y="10" width="180" height="180" fill="green" filter="url(#f)"/>"#,
    );
    let limits = Limits {
        max_work: Limits::default().max_work / 64,
        ..Limits::default()
    };
    let (p, w) = render_with(&s, limits);
    assert_eq!(w.len(), 1, "{w:?}");
    match w[0].problem {
        Problem::WorkLimit {
            primitive, kind, ..
        } => {
            assert_eq!(kind, "feGaussianBlur");
            // 2^27 units / (32 400 px x 96 units a pixel) = 43.2: the 44th
            // blur would pass the limit.
            assert_eq!(primitive, 43);
        }
        ref p => panic!("{p:?}"),
    }
    assert_eq!(alpha_sum(&p), 0);

    // 10 000 named results all merged at the end: every one stays alive,
    // and the live-image limit stops it (here 2^22 px: 128 results of
    // 32 400 px; the default allows 64 times as many).
    let mut prims = String::new();
    let mut merge = String::new();
    for i in 0..10_000 {
        prims.push_str(&format!(r#"<feFlood flood-color="red" result="r{i}"/>"#));
        merge.push_str(&format!(r#"<feMergeNode in="r{i}"/>"#));
    }
    let s = svg(
        &format!(
            r#"<filter id="f" x="0" y="0" width="1" height="1">{prims}<feMerge>{merge}</feMerge></filter>"#
        ),
        r#"<rect x="10" y="10" width="180" height="180" filter="url(#f)"/>"#,
    );
    let limits = Limits {
        max_live_pixels: 1 << 22,
        ..Limits::default()
    };
    let (_, w) = render_with(&s, limits);
    assert_eq!(w.len(), 1, "{w:?}");
    // (live + 3) x 32 400 > 2^22 first at live = 127.
    assert!(
        matches!(w[0].problem, Problem::MemoryLimit { primitive: 127, .. }),
        "{:?}",
        w[0]
    );
}

#[test]
fn circular_references_end() {
    // A filter that links to itself, and two that link to each other
    // (usvg stops following the links: no primitives, no filter).
    for filters in [
        r##"<filter id="f" xlink:href="#f"/>"##,
        r##"<filter id="f" xlink:href="#g"/><filter id="g" xlink:href="#f"/>"##,
    ] {
        let s = svg(
            filters,
            r#"<rect width="100" height="100" filter="url(#f)"/>"#,
        );
        let _ = render(&s);
    }
    // feImage pointing at the element that has the filter, directly and
    // through a group. usvg leaves the self-reference out of the feImage
    // content, so the render ends.
    for body in [
        r##"<filter id="f"><feImage xlink:href="#r"/></filter>
            <rect id="r" width="50" height="50" fill="green" filter="url(#f)"/>"##,
        r##"<filter id="f"><feImage xlink:href="#g"/></filter>
            <g id="g"><rect width="50" height="50" fill="green" filter="url(#f)"/></g>"##,
    ] {
        let s = svg("", body);
        let _ = render(&s);
    }
}

#[test]
fn hostile_parameters_stay_finite() {
    let cases = [
        r#"<feTurbulence baseFrequency="0.05" numOctaves="1000000000"/>"#,
        r#"<feTurbulence baseFrequency="1e30" numOctaves="40" stitchTiles="stitch"/>"#,
        r#"<feMorphology operator="dilate" radius="1e30"/>"#,
        r#"<feOffset dx="1e38" dy="-1e38"/>"#,
        r#"<feDisplacementMap in2="SourceGraphic" scale="1e38"/>"#,
        r#"<feComponentTransfer><feFuncR type="gamma" exponent="-1e30"/><feFuncA type="table" tableValues="1e30 -1e30"/></feComponentTransfer>"#,
        r#"<feComposite operator="arithmetic" k1="1e38" k2="-1e38" k3="1e38" k4="1e38"/>"#,
        r#"<feConvolveMatrix order="3" kernelMatrix="1e38 1e38 1e38 1e38 -1e38 1e38 1e38 1e38 1e38" bias="1e38"/>"#,
        r#"<feColorMatrix values="1e38 1e38 1e38 1e38 1e38 -1e38 -1e38 -1e38 -1e38 -1e38 1 1 1 1 1 1e38 -1e38 1e38 -1e38 1e38"/>"#,
        r#"<feSpecularLighting surfaceScale="1e38" specularExponent="128"><fePointLight x="1e38" y="-1e38" z="1e38"/></feSpecularLighting>"#,
        r#"<feDiffuseLighting surfaceScale="-1e38"><feSpotLight x="0" y="0" z="0" pointsAtX="0" pointsAtY="0" pointsAtZ="0" specularExponent="1e30" limitingConeAngle="1e30"/></feDiffuseLighting>"#,
    ];
    for prim in cases {
        let s = svg(
            &format!(r#"<filter id="f">{prim}</filter>"#),
            r#"<rect x="20" y="20" width="150" height="150" fill="green" fill-opacity="0.5" filter="url(#f)"/>"#,
        );
        let (p, w) = render(&s);
        // Premultiplied output stays valid: no colour above its alpha.
        for px in p.data().chunks_exact(4) {
            assert!(
                px[0] <= px[3] && px[1] <= px[3] && px[2] <= px[3],
                "{prim}: {px:?}"
            );
        }
        // Only the turbulence with a billion octaves is expensive, and it
        // costs at most 32 octaves.
        assert!(w.is_empty(), "{prim}: {w:?}");
    }
}

#[test]
fn tight_limits_stop_filters_with_a_warning() {
    let s = svg(
        r#"<filter id="shadow"><feGaussianBlur stdDeviation="5"/></filter>"#,
        r#"<rect x="20" y="20" width="150" height="150" fill="green" filter="url(#shadow)"/>"#,
    );
    let tree = usvg::Tree::from_str(&s, &usvg::Options::default()).unwrap();
    let g = find_filtered(tree.root()).unwrap();
    let limits = Limits {
        max_work: 1000,
        ..Limits::default()
    };
    let fl = strokex_filter::filter_layer(g, tiny_skia::Transform::identity(), (200, 200), &limits)
        .unwrap();
    let mut layer = Pixmap::new(fl.rect.width, fl.rect.height).unwrap();
    layer.data_mut().fill(255);
    let c = harness::Compositor::new((200, 200));
    let w = strokex_filter::apply(g.filters(), fl.layer_transform, &mut layer, &c, &limits);
    assert_eq!(w.len(), 1);
    assert_eq!(w[0].filter_id, "shadow");
    let msg = w[0].to_string();
    assert!(
        msg.starts_with("filter 'shadow': primitive #0 (feGaussianBlur)"),
        "{msg}"
    );
    assert!(layer.data().iter().all(|&b| b == 0));

    // A layer whose bytes do not match its size is refused, not read.
    let limits = Limits::default();
    let mut odd = Pixmap::new(3, 3).unwrap();
    let w = strokex_filter::apply(
        g.filters(),
        tiny_skia::Transform::from_row(f32::NAN, 0.0, 0.0, 1.0, 0.0, 0.0),
        &mut odd,
        &c,
        &limits,
    );
    assert!(matches!(w[0].problem, Problem::InvalidTransform), "{w:?}");
}

fn find_filtered(g: &usvg::Group) -> Option<&usvg::Group> {
    if !g.filters().is_empty() {
        return Some(g);
    }
    g.children().iter().find_map(|n| match n {
        usvg::Node::Group(g) => find_filtered(g),
        _ => None,
    })
}
