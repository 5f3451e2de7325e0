//! The filter primitives (Filter Effects 1, §15), one module each, working
//! on region-sized premultiplied RGBA8 buffers. [`crate::engine`] resolves
//! inputs, colour spaces and subregions around them.

pub mod blend;
pub mod blur;
pub mod color_matrix;
pub mod component_transfer;
pub mod composite;
pub mod convolve;
pub mod displacement;
pub mod drop_shadow;
pub mod flood;
pub mod lighting;
pub mod morphology;
pub mod offset;
pub mod tile;
pub mod turbulence;
pub mod util;

#[cfg(test)]
pub mod test_util {
    //! Primitives parsed by usvg from SVG snippets (their fields are
    //! private to usvg).

    /// The first primitive of `<filter id="f">snippet</filter>` applied to
    /// a 10 x 10 rect.
    pub fn primitive(snippet: &str) -> usvg::filter::Kind {
        let svg = format!(
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="10" height="10">
            <filter id="f">{snippet}</filter>
            <rect width="10" height="10" filter="url(#f)"/></svg>"#
        );
        let tree = usvg::Tree::from_str(&svg, &usvg::Options::default()).unwrap();
        fn find(g: &usvg::Group) -> Option<usvg::filter::Kind> {
            if let Some(f) = g.filters().first() {
                return Some(f.primitives()[0].kind().clone());
            }
            g.children().iter().find_map(|n| match n {
                usvg::Node::Group(g) => find(g),
                _ => None,
            })
        }
        find(tree.root()).expect("no filter in the parsed tree")
    }
}
