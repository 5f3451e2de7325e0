//! Paint that cannot change a pixel is left out before expansion: fills and
//! strokes wholly outside the output (stroke extent included), and fills
//! and strokes with opacity 0 or zero width. The counts are reported in
//! `Encoding::skipped`.

use strokex_encode::Encoding;

use crate::model::{encode_culled, encode_tree, parse};

fn tree(body: &str) -> usvg::Tree {
    parse(&format!(
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="100" height="100" viewBox="0 0 100 100">{body}</svg>"#
    ))
}

fn enc(body: &str) -> Encoding {
    encode_culled(&tree(body))
}

#[test]
fn paths_outside_the_output_are_culled() {
    let e = enc(r#"<rect x="10" y="10" width="20" height="20"/>
        <rect x="200" y="10" width="20" height="20"/>
        <rect x="-50" y="-50" width="20" height="20"/>
        <path d="M 10 150 L 90 150" stroke="black" stroke-width="4" fill="none"/>"#);
    assert_eq!(e.draws.len(), 1);
    assert_eq!(e.skipped.culled, 3);
    assert_eq!(e.skipped.invisible, 0);
}

#[test]
fn stroke_extent_keeps_paths_that_reach_in() {
    // A line 5 px below the bottom edge: a 12 px stroke reaches 1 px in.
    let e = enc(r#"<path d="M 10 105 L 90 105" fill="none" stroke="black" stroke-width="12"/>"#);
    assert_eq!((e.draws.len(), e.skipped.culled), (1, 0));
    // A 4 px stroke with round joins there does not (2 px of stroke + 1 px
    // of anti-aliasing < 5 px). (With the default miter join the bound
    // allows for a miter tip 4 half-widths out, so it is kept.)
    let e = enc(
        r#"<path d="M 10 105 L 90 105" fill="none" stroke="black" stroke-width="4" stroke-linejoin="round"/>"#,
    );
    assert_eq!((e.draws.len(), e.skipped.culled), (0, 1));
    // A miter join whose tip may reach in is kept: the corner is 10 px
    // out, and with miter limit 10 the tip can be 10 half-widths = 20 px
    // beyond it.
    let e = enc(
        r#"<path d="M 20 130 L 50 110 L 80 130" fill="none" stroke="black" stroke-width="4" stroke-miterlimit="10"/>"#,
    );
    assert_eq!((e.draws.len(), e.skipped.culled), (1, 0));
    // The same with a round join is culled.
    let e = enc(
        r#"<path d="M 20 130 L 50 110 L 80 130" fill="none" stroke="black" stroke-width="4" stroke-linejoin="round"/>"#,
    );
    assert_eq!((e.draws.len(), e.skipped.culled), (0, 1));
}

#[test]
fn transforms_are_applied_before_culling() {
    // Outside in user space, moved inside by the transform.
    let e = enc(
        r#"<g transform="translate(-200 0)"><rect x="210" y="10" width="20" height="20"/></g>"#,
    );
    assert_eq!((e.draws.len(), e.skipped.culled), (1, 0));
    // Inside in user space, scaled out of the output.
    let e = enc(r#"<g transform="scale(10)"><rect x="20" y="20" width="5" height="5"/></g>"#);
    assert_eq!((e.draws.len(), e.skipped.culled), (0, 1));
}

#[test]
fn invisible_paint_is_skipped() {
    let e = enc(
        r#"<rect x="10" y="10" width="20" height="20" fill-opacity="0"/>
        <path d="M 10 50 L 90 50" fill="none" stroke="black" stroke-opacity="0"/>
        <path d="M 10 60 L 90 60" fill="none" stroke="black" stroke-width="0"/>
        <rect x="10" y="70" width="20" height="20" fill="red" stroke="blue" stroke-opacity="0"/>"#,
    );
    assert_eq!(e.draws.len(), 1, "only the red fill is drawn");
    assert_eq!(e.skipped.invisible, 3);
    assert_eq!(e.skipped.culled, 0);
}

#[test]
fn encode_all_keeps_what_encode_skips() {
    let t = tree(
        r#"<rect x="200" y="10" width="20" height="20"/>
        <rect x="10" y="10" width="20" height="20" fill-opacity="0"/>"#,
    );
    let all = encode_tree(&t);
    assert_eq!((all.draws.len(), all.skipped), (2, Default::default()));
    let culled = encode_culled(&t);
    assert_eq!(culled.draws.len(), 0);
    assert_eq!((culled.skipped.culled, culled.skipped.invisible), (1, 1));
}
