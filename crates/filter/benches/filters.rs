//! A blur-heavy and a lighting-heavy filter on a 1000 x 1000 layer:
//! `strokex_filter::apply` alone (the layer is drawn once, outside the
//! timing; each iteration filters a fresh copy), and resvg 0.50 rendering
//! the same SVG (shapes and filter) for comparison.
//!
//! ```sh
//! cargo bench -p strokex-filter --bench filters
//! ```

#[path = "../tests/harness/mod.rs"]
mod harness;

use criterion::{criterion_group, criterion_main, BatchSize, Criterion};
use strokex_filter::Limits;

/// Three blurs (deviations 12, 4 x 30 and 1.5, the last by the recursive
/// filter) and a drop shadow, over a 1000 x 1000 region.
const BLUR: &str = r##"<svg xmlns="http://www.w3.org/2000/svg" width="1000" height="1000">
  <filter id="f" filterUnits="userSpaceOnUse" x="0" y="0" width="1000" height="1000">
    <feGaussianBlur stdDeviation="12" result="a"/>
    <feGaussianBlur in="SourceGraphic" stdDeviation="4 30" result="b"/>
    <feGaussianBlur in="SourceGraphic" stdDeviation="1.5" result="c"/>
    <feMerge result="m"><feMergeNode in="a"/><feMergeNode in="b"/><feMergeNode in="c"/></feMerge>
    <feDropShadow in="m" dx="8" dy="8" stdDeviation="6"/>
  </filter>
  <g filter="url(#f)">
    <circle cx="300" cy="300" r="200" fill="seagreen"/>
    <rect x="450" y="450" width="400" height="300" fill="orange" fill-opacity="0.7"/>
    <path d="M100 900 L500 600 L900 950 Z" fill="navy"/>
  </g>
</svg>"##;

/// A bump map from blurred shapes lit by a spot light (diffuse) and a
/// point light (specular), composited over the source.
const LIGHTING: &str = r##"<svg xmlns="http://www.w3.org/2000/svg" width="1000" height="1000">
  <filter id="f" filterUnits="userSpaceOnUse" x="0" y="0" width="1000" height="1000">
    <feGaussianBlur in="SourceAlpha" stdDeviation="6" result="bump"/>
    <feDiffuseLighting in="bump" surfaceScale="8" diffuseConstant="1.2" lighting-color="#ffeecc" result="d">
      <feSpotLight x="200" y="100" z="400" pointsAtX="500" pointsAtY="500" specularExponent="4" limitingConeAngle="50"/>
    </feDiffuseLighting>
    <feSpecularLighting in="bump" surfaceScale="8" specularConstant="1" specularExponent="24" result="s">
      <fePointLight x="700" y="200" z="300"/>
    </feSpecularLighting>
    <feComposite in="d" in2="SourceGraphic" operator="arithmetic" k1="1" result="lit"/>
    <feComposite in="s" in2="lit" operator="arithmetic" k2="1" k3="1"/>
  </filter>
  <g filter="url(#f)">
    <circle cx="300" cy="300" r="200" fill="seagreen"/>
    <rect x="450" y="450" width="400" height="300" fill="orange"/>
    <path d="M100 900 L500 600 L900 950 Z" fill="navy"/>
  </g>
</svg>"##;

fn find_filtered(g: &usvg::Group) -> Option<&usvg::Group> {
    if !g.filters().is_empty() {
        return Some(g);
    }
    g.children().iter().find_map(|n| match n {
        usvg::Node::Group(g) => find_filtered(g),
        _ => None,
    })
}

fn bench_one(c: &mut Criterion, name: &str, svg: &str) {
    let tree = usvg::Tree::from_str(svg, &usvg::Options::default()).unwrap();
    let g = find_filtered(tree.root()).unwrap();
    let limits = Limits::default();
    let ts = g.transform();
    let fl = strokex_filter::filter_layer(g, ts, (1000, 1000), &limits).unwrap();
    assert_eq!((fl.rect.width, fl.rect.height), (1000, 1000));
    let compositor = harness::Compositor::new((1000, 1000));
    let mut layer = tiny_skia::Pixmap::new(1000, 1000).unwrap();
    compositor.render_nodes(g, fl.layer_transform, &mut layer);
    let layer = harness::to_filter_pixmap(layer);

    let mut group = c.benchmark_group(format!("filter/{name}"));
    group.sample_size(10);
    group.bench_function("strokex-filter apply", |b| {
        b.iter_batched(
            || layer.clone(),
            |mut px| {
                let w = strokex_filter::apply(
                    g.filters(),
                    fl.layer_transform,
                    &mut px,
                    &compositor,
                    &limits,
                );
                assert!(w.is_empty());
                px
            },
            BatchSize::LargeInput,
        )
    });
    group.bench_function("resvg 0.50 render (shapes + filter)", |b| {
        let mut pixmap = tiny_skia::Pixmap::new(1000, 1000).unwrap();
        b.iter(|| {
            pixmap.fill(tiny_skia::Color::TRANSPARENT);
            resvg::render(
                &tree,
                tiny_skia::Transform::identity(),
                &mut pixmap.as_mut(),
            );
        })
    });
    group.finish();
}

fn filters(c: &mut Criterion) {
    bench_one(c, "blur", BLUR);
    bench_one(c, "lighting", LIGHTING);
}

criterion_group!(benches, filters);
criterion_main!(benches);
