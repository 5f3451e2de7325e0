//! Hostile filters end to end, through `strokex::render_svg` (the filter
//! crate's own tests cover each primitive's bounds): a render finishes,
//! says what it did not draw in a named warning, and never panics.

fn render(svg: &str) -> strokex::Image {
    let opts = strokex::Options {
        backend: strokex::Backend::Cpu,
        ..strokex::Options::default()
    };
    strokex::render_svg(svg.as_bytes(), &opts).expect("renders")
}

fn alpha_in(img: &strokex::Image, x0: u32, y0: u32, x1: u32, y1: u32) -> u64 {
    let mut sum = 0;
    for y in y0..y1 {
        for x in x0..x1 {
            sum += u64::from(img.pixel(x, y)[3]);
        }
    }
    sum
}

/// Deviations of 10⁹ and more blur a shape to nothing (its alpha spread
/// over a box far wider than the layer rounds to zero), in time linear in
/// the layer's pixels; the unfiltered shape beside it is drawn.
#[test]
fn a_huge_blur_renders_to_nothing_beside_what_it_does_not_touch() {
    for dev in ["1e9", "3e38", "0 1e12"] {
        let img = render(&format!(
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="200" height="100">
                 <filter id="f"><feGaussianBlur stdDeviation="{dev}"/></filter>
                 <rect x="10" y="10" width="80" height="80" fill="green" filter="url(#f)"/>
                 <rect x="110" y="10" width="80" height="80" fill="blue"/>
               </svg>"#
        ));
        assert_eq!(alpha_in(&img, 0, 0, 100, 100), 0, "{dev}");
        assert_eq!(alpha_in(&img, 110, 10, 190, 90), 255 * 80 * 80, "{dev}");
        assert!(img.warnings().is_empty(), "{dev}: {:?}", img.warnings());
    }
}

/// A filter region of 10⁹ px (100 000 x 10 000 user units at scale 1) is
/// cut to 5 canvas sizes a side (resvg's bound); on a canvas that leaves
/// more than `strokex_filter::Limits::max_image_pixels` the layer is
/// refused before any pixel is allocated: the filtered element is not
/// drawn, a `Warning::Filter` names the filter and the size, and the rest
/// of the file is drawn.
#[test]
fn a_billion_pixel_filter_region_is_refused_with_a_warning() {
    let img = render(
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="1200" height="1200">
             <filter id="flood" filterUnits="userSpaceOnUse"
                     x="-50000" y="-5000" width="100000" height="10000">
               <feFlood flood-color="red"/>
             </filter>
             <rect width="10" height="10" filter="url(#flood)"/>
             <rect x="100" y="100" width="50" height="50" fill="blue"/>
           </svg>"#,
    );
    assert_eq!(img.pixel(500, 500), [0, 0, 0, 0], "the flood is not drawn");
    assert_eq!(img.pixel(120, 120), [0, 0, 255, 255]);
    let w: Vec<_> = img
        .warnings()
        .iter()
        .filter(|w| matches!(w, strokex::Warning::Filter { id, .. } if id == "flood"))
        .collect();
    assert_eq!(w.len(), 1, "{:?}", img.warnings());
    let text = w[0].to_string();
    assert!(
        text.contains("6000 x 6000") && text.contains("not drawn"),
        "{text}"
    );

    // The same region on a small canvas is cut to 1000 x 1000 and drawn.
    let img = render(
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="200" height="200">
             <filter id="flood" filterUnits="userSpaceOnUse"
                     x="-50000" y="-5000" width="100000" height="10000">
               <feFlood flood-color="red"/>
             </filter>
             <rect width="10" height="10" filter="url(#flood)"/>
           </svg>"#,
    );
    assert!(img.warnings().is_empty(), "{:?}", img.warnings());
    assert_eq!(img.pixel(199, 199), [255, 0, 0, 255]);
}

/// A pattern zoomed a million times would need a tile of 10¹⁴ px: it is
/// drawn at a lower resolution, within `offscreen::MAX_TILE_PIXELS`, and a
/// `Warning::Offscreen` says so.
#[test]
fn a_pattern_zoomed_a_million_times_is_bounded_and_warned() {
    let img = render(
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="100" height="100">
             <pattern id="p" width="10" height="10" patternUnits="userSpaceOnUse"
                      patternTransform="scale(1000000)">
               <rect width="10" height="10" fill="green"/>
             </pattern>
             <rect width="100" height="100" fill="url(#p)"/>
           </svg>"#,
    );
    assert_eq!(img.pixel(50, 50), [0, 128, 0, 255]);
    assert!(
        img.warnings().iter().any(
            |w| matches!(w, strokex::Warning::Offscreen { element, .. } if element == "pattern p")
        ),
        "{:?}",
        img.warnings()
    );
    assert!(img.stats().offscreen.pixels <= strokex_encode::offscreen::MAX_TILE_PIXELS);
}

/// usvg 0.50 panics (an unwrap in its filter region code) on a filter
/// region in bounding-box units whose size overflows f32 once scaled by
/// the element's box; the library turns that into a parse error that
/// names the parser, never a panic of the caller.
#[test]
fn a_parser_panic_is_an_error() {
    let svg = br#"<svg xmlns="http://www.w3.org/2000/svg" width="20" height="20">
  <filter id="f" width="1e38" height="1e38"><feFlood flood-color="red"/></filter>
  <rect width="100" height="100" filter="url(#f)"/>
</svg>"#;
    let e = strokex::render_svg(svg, &strokex::Options::default())
        .expect_err("usvg 0.50 cannot parse this file");
    assert!(e.to_string().contains("parser (usvg) failed"), "{e}");
}
