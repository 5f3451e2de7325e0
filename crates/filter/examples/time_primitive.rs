//! Debug aid: times one filter snippet over a 1000 x 1000 layer.
//! `time_primitive '<feGaussianBlur stdDeviation="12"/>'`
#[path = "../tests/harness/mod.rs"]
mod harness;

fn main() {
    let snippet = std::env::args().nth(1).unwrap();
    let svg = format!(
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="1000" height="1000">
  <filter id="f" filterUnits="userSpaceOnUse" x="0" y="0" width="1000" height="1000">{snippet}</filter>
  <g filter="url(#f)"><circle cx="300" cy="300" r="200" fill="seagreen"/>
    <rect x="450" y="450" width="400" height="300" fill="orange" fill-opacity="0.7"/></g></svg>"#
    );
    let tree = usvg::Tree::from_str(&svg, &usvg::Options::default()).unwrap();
    let g = match &tree.root().children()[0] {
        usvg::Node::Group(g) => g,
        _ => panic!(),
    };
    let limits = strokex_filter::Limits::default();
    let fl = strokex_filter::filter_layer(g, g.transform(), (1000, 1000), &limits).unwrap();
    let c = harness::Compositor::new((1000, 1000));
    let mut layer = tiny_skia::Pixmap::new(1000, 1000).unwrap();
    c.render_nodes(g, fl.layer_transform, &mut layer);
    let layer = harness::to_filter_pixmap(layer);
    // The minimum of 15 runs: the machine is shared.
    let mut best = std::time::Duration::MAX;
    for _ in 0..15 {
        let mut px = layer.clone();
        let t = std::time::Instant::now();
        let w = strokex_filter::apply(g.filters(), fl.layer_transform, &mut px, &c, &limits);
        best = best.min(t.elapsed());
        assert!(w.is_empty(), "{w:?}");
    }
    println!("min of 15: {best:?}");
}
