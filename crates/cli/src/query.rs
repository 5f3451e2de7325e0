//! The elements of a parsed SVG that have an id, with their bounding boxes:
//! what `strokex render --query-all` prints, one `id,x,y,w,h` line each, as
//! resvg's `--query-all` does.
//!
//! The walk is usvg's `Tree::node_by_id` order: the root's children depth
//! first, groups entered, text not (a text element is one entry). The box
//! is usvg's layer bounding box (for a group: its content with strokes and
//! filter regions; for a path: its fill's box, without the stroke, as
//! resvg prints it), else the plain bounding box, in SVG user units of the
//! whole document (after every transform, before any output scaling);
//! elements with neither are counted but have no box.

/// One element with an id.
#[derive(Debug, Clone, PartialEq)]
pub struct ElementBox {
    pub id: String,
    /// `[x, y, width, height]`, or `None` when the element has no extent.
    pub bbox: Option<[f32; 4]>,
}

impl ElementBox {
    /// `id,x,y,w,h` with each number rounded to 3 decimals and written
    /// without trailing zeros (`10`, `10.5`, `0.333`), as resvg prints
    /// them; `None` without a box.
    pub fn line(&self) -> Option<String> {
        let b = self.bbox?;
        let n = |v: f32| {
            let r = (f64::from(v) * 1000.0).round() / 1000.0;
            // -0 prints as "-0"; a box edge at -0.0004 is 0.
            if r == 0.0 {
                "0".to_string()
            } else {
                r.to_string()
            }
        };
        Some(format!(
            "{},{},{},{},{}",
            self.id,
            n(b[0]),
            n(b[1]),
            n(b[2]),
            n(b[3])
        ))
    }
}

/// Every element with an id, in walk order (module docs).
pub fn element_boxes(tree: &usvg::Tree) -> Vec<ElementBox> {
    let mut out = Vec::new();
    walk(tree.root(), &mut out);
    out
}

fn walk(g: &usvg::Group, out: &mut Vec<ElementBox>) {
    for node in g.children() {
        if !node.id().is_empty() {
            let bbox = node
                .abs_layer_bounding_box()
                .map(|r| r.to_rect())
                .or_else(|| node.abs_bounding_box())
                .map(|r| [r.x(), r.y(), r.width(), r.height()]);
            out.push(ElementBox {
                id: node.id().to_string(),
                bbox,
            });
        }
        if let usvg::Node::Group(child) = node {
            walk(child, out);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ids_boxes_and_rounding() {
        let svg = r#"<svg xmlns="http://www.w3.org/2000/svg" width="100" height="80" viewBox="0 0 50 40">
            <rect id="r" x="1" y="2" width="3" height="4"/>
            <g id="g" transform="translate(10 0)">
                <path id="p" d="M0 0 L1 0 L1 0.3333333 Z" stroke="black" stroke-width="0"/>
                <circle cx="5" cy="5" r="1"/>
            </g>
            <path id="empty" d="M0 0"/>
        </svg>"#;
        let tree = usvg::Tree::from_str(svg, &usvg::Options::default()).unwrap();
        let boxes = element_boxes(&tree);
        let ids: Vec<&str> = boxes.iter().map(|b| b.id.as_str()).collect();
        // usvg drops the empty path.
        assert_eq!(ids, ["r", "g", "p"]);
        // The viewBox scales by 2: user units of the whole document.
        assert_eq!(boxes[0].line().unwrap(), "r,2,4,6,8");
        assert_eq!(boxes[2].line().unwrap(), "p,20,0,2,0.667");
        assert_eq!(boxes[1].line().unwrap(), "g,20,0,12,12");
    }
}
