//! Which part of the picture a render covers: [`Area`], as resvg's CLI
//! offers it (`--export-area-drawing`, `--export-id`).
//!
//! * [`Area::Page`]: the SVG's own size, scaled as the size options say
//!   ([`crate::size`]).
//! * [`Area::Drawing`]: the page, cropped to the pixels the drawing covers:
//!   the root's layer bounding box (usvg's `abs_layer_bounding_box`: fills,
//!   strokes, filter regions; in SVG units) scaled to output pixels and
//!   rounded outwards to whole pixels, then kept inside the page. Pixels
//!   are those of the page render (the crop is a whole-pixel translation).
//!   resvg 0.50 rounds the box's origin down and its *size* up, which can
//!   cut the last column or row of a box that does not start on a pixel;
//!   strokex keeps it. A drawing with no extent, or none on the page,
//!   gives the whole page, as in resvg.
//! * [`Area::Element`]: one element alone, found by id as usvg's
//!   `Tree::node_by_id` finds it (groups searched depth first, text not
//!   entered), on an image the size of its box scaled by the size options
//!   (`--width`, `--height` and `--zoom` apply to the box, as in resvg),
//!   the box's corner at the image's origin. The box is usvg's layer
//!   bounding box, except for a path, whose box is the one with its stroke
//!   (usvg's layer box of a path is its fill's, which cuts a stroke in
//!   half: resvg 0.50 does that). The element is drawn inside its
//!   ancestors (their transforms, opacity, clips), with every other
//!   element of the document left out. resvg 0.50 draws the element with
//!   none of its ancestors' transforms, which misplaces an element inside a
//!   transformed group; for unstroked elements whose ancestors have no
//!   transform the two agree.
//!
//! How the element is isolated: usvg's writer (`Tree::to_string`, text as
//! paths) writes the parsed tree back as plain SVG, one XML element per
//! tree node with every resource in one `<defs>`; the elements that are not
//! the target's ancestors or descendants are cut out of that text, and the
//! rest parsed again. The written SVG needs no fonts and no files (images
//! are inlined), so the second parse sees the same geometry.

use crate::size::{output_size, OutputSize};
use crate::svg_elements::SVG_NS;
use crate::{Error, Options};

/// The part of the picture a render covers (module docs).
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub enum Area {
    /// The whole page (default).
    #[default]
    Page,
    /// The page cropped to the drawing's bounding box.
    Drawing,
    /// The element with this id, alone, on an image of its bounding box.
    Element(String),
}

/// Where a render of `tree` goes: the output size and offset, and for
/// [`Area::Element`] the tree that holds the element alone.
pub(crate) struct Placed {
    pub size: OutputSize,
    pub tree: Option<usvg::Tree>,
}

/// The placement `options.area` asks for (module docs).
pub(crate) fn place(tree: &usvg::Tree, options: &Options) -> Result<Placed, Error> {
    let svg = (tree.size().width(), tree.size().height());
    match &options.area {
        Area::Page => Ok(Placed {
            size: output_size(svg, options)?,
            tree: None,
        }),
        Area::Drawing => {
            let page = output_size(svg, options)?;
            let size = tree
                .root()
                .abs_layer_bounding_box()
                .and_then(|b| crop(&page, [b.left(), b.top(), b.right(), b.bottom()]))
                .unwrap_or(page);
            Ok(Placed { size, tree: None })
        }
        Area::Element(id) => {
            let node = tree
                .node_by_id(id)
                .ok_or_else(|| Error::Options(format!("the SVG has no element with id {id:?}")))?;
            let b = match node {
                usvg::Node::Path(p) => p
                    .abs_stroke_bounding_box()
                    .and_then(|r| r.to_non_zero_rect()),
                _ => node.abs_layer_bounding_box(),
            };
            let b = b.ok_or_else(|| {
                Error::Options(format!(
                    "element {id:?} has no area to export (it draws nothing)"
                ))
            })?;
            let mut size = output_size((b.width(), b.height()), options)?;
            size.offset_x = -b.left() * size.scale_x;
            size.offset_y = -b.top() * size.scale_y;
            if !(size.offset_x.is_finite() && size.offset_y.is_finite()) {
                return Err(Error::Size(format!(
                    "element {id:?} lies too far from the origin"
                )));
            }
            Ok(Placed {
                size,
                tree: Some(isolate(tree, node, options)?),
            })
        }
    }
}

/// The page cropped to `b` (SVG units: left, top, right, bottom), rounded
/// outwards to whole pixels; `None` when nothing of `b` is on the page.
fn crop(page: &OutputSize, b: [f32; 4]) -> Option<OutputSize> {
    let (w, h) = (page.width as f32, page.height as f32);
    let l = (b[0] * page.scale_x).floor().max(0.0);
    let t = (b[1] * page.scale_y).floor().max(0.0);
    let r = (b[2] * page.scale_x).ceil().min(w);
    let bt = (b[3] * page.scale_y).ceil().min(h);
    if !(r > l && bt > t) {
        return None;
    }
    Some(OutputSize {
        width: (r - l) as u32,
        height: (bt - t) as u32,
        scale_x: page.scale_x,
        scale_y: page.scale_y,
        offset_x: -l,
        offset_y: -t,
    })
}

/// The child indices from the root down to `target` (compared by address),
/// searched as `Tree::node_by_id` searches.
fn index_path(parent: &usvg::Group, target: &usvg::Node, path: &mut Vec<usize>) -> bool {
    for (i, child) in parent.children().iter().enumerate() {
        path.push(i);
        if std::ptr::eq(child, target) {
            return true;
        }
        if let usvg::Node::Group(g) = child {
            if index_path(g, target, path) {
                return true;
            }
        }
        path.pop();
    }
    false
}

/// How many XML elements usvg's writer writes for the children of `node`
/// (one per child; a text node is written as its flattened group).
fn written_children(node: Option<&usvg::Node>, root: &usvg::Group) -> usize {
    match node {
        None => root.children().len(),
        Some(usvg::Node::Group(g)) => g.children().len(),
        Some(usvg::Node::Text(t)) => t.flattened().children().len(),
        Some(_) => 0,
    }
}

/// A tree with `target`, its ancestors and every resource, and no other
/// element (module docs).
fn isolate(tree: &usvg::Tree, target: &usvg::Node, options: &Options) -> Result<usvg::Tree, Error> {
    let internal = |what: &str| Error::Parse(format!("cannot isolate the element: {what}"));
    let mut path = Vec::new();
    if !index_path(tree.root(), target, &mut path) {
        return Err(internal("it is not in the tree"));
    }
    let written = tree.to_string(&usvg::WriteOptions {
        preserve_text: false,
        indent: usvg::Indent::None,
        ..usvg::WriteOptions::default()
    });
    let doc = usvg::roxmltree::Document::parse_with_options(
        &written,
        usvg::roxmltree::ParsingOptions {
            allow_dtd: true,
            ..usvg::roxmltree::ParsingOptions::default()
        },
    )
    .map_err(|e| internal(&e.to_string()))?;
    let mut cuts = Vec::new();
    let mut xml = doc.root_element();
    let mut node: Option<&usvg::Node> = None;
    for (depth, &i) in path.iter().enumerate() {
        let kids: Vec<_> = xml
            .children()
            .filter(|n| n.is_element() && !(depth == 0 && n.has_tag_name((SVG_NS, "defs"))))
            .collect();
        if kids.len() != written_children(node, tree.root()) || i >= kids.len() {
            return Err(internal("the written SVG does not match the tree"));
        }
        for (j, k) in kids.iter().enumerate() {
            if j != i {
                cuts.push(k.range());
            }
        }
        xml = kids[i];
        let siblings = match node {
            None => tree.root().children(),
            Some(usvg::Node::Group(g)) => g.children(),
            Some(_) => return Err(internal("an ancestor is not a group")),
        };
        node = siblings.get(i);
    }
    cuts.sort_by_key(|r| r.start);
    let mut kept = String::with_capacity(written.len());
    let mut at = 0;
    for r in cuts {
        kept.push_str(&written[at..r.start]);
        at = r.end;
    }
    kept.push_str(&written[at..]);
    // The written SVG has absolute sizes, inlined images and text as
    // paths: no fonts, resources or size defaults are needed.
    let plain = Options {
        fonts: crate::FontOptions {
            system_fonts: false,
            ..crate::FontOptions::default()
        },
        resources_dir: None,
        area: Area::Page,
        ..options.clone()
    };
    crate::parse::parse(kept.as_bytes(), &plain).map(|p| p.tree)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tree(svg: &str) -> usvg::Tree {
        usvg::Tree::from_str(svg, &usvg::Options::default()).unwrap()
    }

    fn placed(svg: &str, area: Area, zoom: Option<f32>) -> Result<Placed, Error> {
        let opts = Options {
            area,
            zoom,
            ..Options::default()
        };
        place(&tree(svg), &opts)
    }

    const TWO: &str = r#"<svg xmlns="http://www.w3.org/2000/svg" width="100" height="80">
        <rect id="a" x="10.5" y="20" width="30" height="10" fill="red"/>
        <g id="g" transform="translate(50 0)"><circle id="c" cx="20" cy="40" r="5" fill="blue"/></g>
    </svg>"#;

    #[test]
    fn drawing_crops_outwards() {
        let p = placed(TWO, Area::Drawing, None).unwrap();
        // Rect 10.5..40.5 x 20..30, circle 65..75 x 35..45.
        assert_eq!((p.size.width, p.size.height), (65, 25));
        assert_eq!((p.size.offset_x, p.size.offset_y), (-10.0, -20.0));
        let p = placed(TWO, Area::Drawing, Some(2.0)).unwrap();
        assert_eq!((p.size.width, p.size.height), (129, 50));
        assert_eq!((p.size.offset_x, p.size.offset_y), (-21.0, -40.0));
    }

    #[test]
    fn empty_drawing_is_the_page() {
        let svg = r#"<svg xmlns="http://www.w3.org/2000/svg" width="30" height="20"/>"#;
        let p = placed(svg, Area::Drawing, None).unwrap();
        assert_eq!((p.size.width, p.size.height), (30, 20));
        assert_eq!((p.size.offset_x, p.size.offset_y), (0.0, 0.0));
    }

    #[test]
    fn element_is_alone_at_the_origin() {
        let p = placed(TWO, Area::Element("c".into()), None).unwrap();
        assert_eq!((p.size.width, p.size.height), (10, 10));
        assert_eq!((p.size.offset_x, p.size.offset_y), (-65.0, -35.0));
        let t = p.tree.unwrap();
        // Only the circle (inside its group) is left.
        assert_eq!(t.root().children().len(), 1);
        let b = t.root().abs_layer_bounding_box().unwrap();
        assert_eq!(
            (b.left(), b.top(), b.width(), b.height()),
            (65.0, 35.0, 10.0, 10.0)
        );
        let p = placed(TWO, Area::Element("a".into()), Some(2.0)).unwrap();
        assert_eq!((p.size.width, p.size.height), (60, 20));
        assert_eq!((p.size.offset_x, p.size.offset_y), (-21.0, -40.0));
    }

    #[test]
    fn missing_or_empty_elements_are_errors() {
        let e = placed(TWO, Area::Element("nope".into()), None)
            .err()
            .unwrap();
        assert_eq!(e.to_string(), r#"the SVG has no element with id "nope""#);
        let svg = r#"<svg xmlns="http://www.w3.org/2000/svg" width="30" height="20"><g id="e"/><rect id="r" width="5" height="5"/></svg>"#;
        // usvg drops the empty group, so it is not found at all.
        assert!(placed(svg, Area::Element("e".into()), None).is_err());
        assert!(placed(svg, Area::Element("r".into()), None).is_ok());
    }
}
