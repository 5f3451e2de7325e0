//! The element names SVG defines, to tell an unknown element (a typo such
//! as `<rectt>`, or an element of some other vocabulary put in the SVG
//! namespace) from one usvg knows and maybe ignores on purpose (`<title>`,
//! `<script>`, animation elements).
//!
//! The list is the union of the element indexes of SVG 1.1 (Second Edition,
//! Appendix A "Element Index") and SVG 2 (Appendix "Element Index"), plus
//! the elements of the Filter Effects Module Level 1 (`feDropShadow`) and
//! the SVG 2 drafts' paint servers (`mesh*`, `hatch*`, `solidcolor`) that
//! tools such as Inkscape write. Names are case-sensitive, as in XML.

/// SVG element names, sorted (checked by a test) for binary search.
const NAMES: &[&str] = &[
    "a",
    "altGlyph",
    "altGlyphDef",
    "altGlyphItem",
    "animate",
    "animateColor",
    "animateMotion",
    "animateTransform",
    "circle",
    "clipPath",
    "color-profile",
    "cursor",
    "defs",
    "desc",
    "discard",
    "ellipse",
    "feBlend",
    "feColorMatrix",
    "feComponentTransfer",
    "feComposite",
    "feConvolveMatrix",
    "feDiffuseLighting",
    "feDisplacementMap",
    "feDistantLight",
    "feDropShadow",
    "feFlood",
    "feFuncA",
    "feFuncB",
    "feFuncG",
    "feFuncR",
    "feGaussianBlur",
    "feImage",
    "feMerge",
    "feMergeNode",
    "feMorphology",
    "feOffset",
    "fePointLight",
    "feSpecularLighting",
    "feSpotLight",
    "feTile",
    "feTurbulence",
    "filter",
    "font",
    "font-face",
    "font-face-format",
    "font-face-name",
    "font-face-src",
    "font-face-uri",
    "foreignObject",
    "g",
    "glyph",
    "glyphRef",
    "hatch",
    "hatchpath",
    "hkern",
    "image",
    "line",
    "linearGradient",
    "marker",
    "mask",
    "mesh",
    "meshgradient",
    "meshpatch",
    "meshrow",
    "metadata",
    "missing-glyph",
    "mpath",
    "path",
    "pattern",
    "polygon",
    "polyline",
    "radialGradient",
    "rect",
    "script",
    "set",
    "solidcolor",
    "stop",
    "style",
    "svg",
    "switch",
    "symbol",
    "text",
    "textPath",
    "title",
    "tref",
    "tspan",
    "unknown",
    "use",
    "view",
    "vkern",
];

/// The SVG namespace.
pub const SVG_NS: &str = "http://www.w3.org/2000/svg";

/// Whether `name` is an element SVG defines.
pub fn is_svg_element(name: &str) -> bool {
    NAMES.binary_search(&name).is_ok()
}

/// The unknown elements of the SVG namespace in `doc`, each name once, in
/// document order. Elements of other namespaces (Inkscape's, Sodipodi's,
/// RDF metadata) are not SVG's business and not reported.
pub fn unknown_elements(doc: &usvg::roxmltree::Document) -> Vec<String> {
    let mut out: Vec<String> = Vec::new();
    for n in doc.descendants().filter(|n| n.is_element()) {
        let tag = n.tag_name();
        if tag.namespace() == Some(SVG_NS)
            && !is_svg_element(tag.name())
            && !out.iter().any(|o| o == tag.name())
        {
            out.push(tag.name().to_string());
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_sorted_and_unique() {
        // Byte order, which `binary_search` on `&str` uses.
        assert!(NAMES.windows(2).all(|w| w[0] < w[1]));
    }

    #[test]
    fn known_and_unknown() {
        for ok in ["svg", "rect", "feDropShadow", "clipPath", "font-face-uri"] {
            assert!(is_svg_element(ok), "{ok}");
        }
        for bad in [
            "rectt",
            "Rect",
            "clippath",
            "",
            "html",
            "sodipodi:namedview",
        ] {
            assert!(!is_svg_element(bad), "{bad}");
        }
    }

    #[test]
    fn only_the_svg_namespace_is_checked() {
        let text = r#"<svg xmlns="http://www.w3.org/2000/svg" xmlns:i="urn:inkscape">
            <rectt/><i:layer/><g><rectt/><blob/></g><rect/></svg>"#;
        let doc = usvg::roxmltree::Document::parse(text).unwrap();
        assert_eq!(unknown_elements(&doc), ["rectt", "blob"]);
    }
}
