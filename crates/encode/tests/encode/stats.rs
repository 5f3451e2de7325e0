//! SceneStats counts, checked against counts taken from the decoder.

use strokex_encode::{decode, SceneStats, Segment};

use crate::model::{encode_tree, parse};

fn stats(body: &str) -> (SceneStats, strokex_encode::Encoding) {
    let e = encode_tree(&parse(&format!(
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="100" height="100" viewBox="0 0 100 100">{body}</svg>"#
    )));
    (SceneStats::from_encoding(&e), e)
}

#[test]
fn counts_match_the_decoded_scene() {
    let (st, e) = stats(
        r#"<path d="M 0 0 L 9 9 Q 20 0 30 9 C 40 0 50 0 60 9 M 70 70 L 80 80" fill="red" stroke="blue"
                 stroke-linejoin="round" stroke-dasharray="3 1"/>
           <path d="M 5 5 Z" stroke="black" stroke-linecap="square"/>
           <circle cx="50" cy="50" r="20" fill="none" stroke="green"/>"#,
    );
    let dec = decode(&e).unwrap();
    let segs = || {
        dec.iter()
            .flat_map(|p| p.subpaths.iter().flat_map(|s| &s.segments))
    };
    let n = |f: fn(&Segment) -> bool| segs().filter(|s| f(s)).count();
    assert_eq!(st.paths, dec.len());
    assert_eq!(st.paths, 4);
    assert_eq!(st.fill_paths, 1);
    assert_eq!(st.stroke_paths, 3);
    assert_eq!(
        st.subpaths,
        dec.iter().map(|p| p.subpaths.len()).sum::<usize>()
    );
    assert_eq!(st.lines, n(|s| matches!(s, Segment::Line(_))));
    assert_eq!(st.quads, n(|s| matches!(s, Segment::Quad(_))));
    assert_eq!(st.cubics, n(|s| matches!(s, Segment::Cubic(_))));
    assert!(st.quads >= 1 && st.cubics >= 5, "{st:?}");
    assert_eq!(
        st.cap_markers,
        dec.iter()
            .flat_map(|p| &p.subpaths)
            .filter(|s| s.marker.is_some())
            .count()
    );
    assert_eq!(st.joins.get("round"), Some(&1));
    assert_eq!(st.joins.get("miter"), Some(&2));
    assert_eq!(st.caps.get("butt"), Some(&2));
    assert_eq!(st.caps.get("square"), Some(&1));
    assert_eq!(st.dashed, 1);
    assert_eq!(st.max_transform_scale, 1.0);
    let stages = st.stages();
    assert!(stages.flatten && stages.fill && stages.stroke && stages.euler && stages.dash);
}

#[test]
fn lines_only_scene_skips_euler_and_dash() {
    let (st, _) = stats(r#"<polygon points="0,0 10,0 5,9" fill="black"/>"#);
    assert_eq!(
        (st.lines, st.quads, st.cubics, st.cap_markers),
        (3, 0, 0, 0)
    );
    let s = st.stages();
    assert!(s.flatten && s.fill && !s.stroke && !s.euler && !s.dash);
    let (st, _) = stats("");
    assert_eq!(st.stages(), strokex_encode::Stages::default());
}

#[test]
fn max_scale_and_unsupported() {
    let (st, _) = stats(
        r#"<path d="M 0 0 L 9 9" stroke="black" transform="rotate(30) scale(3 2)"/>
           <filter id="f"><feFlood/></filter>
           <g filter="url(#f)"><path d="M 0 0 L 9 9" stroke="black"/></g>"#,
    );
    assert!(
        (st.max_transform_scale - 3.0).abs() < 1e-5,
        "{}",
        st.max_transform_scale
    );
    // Filters are drawn (offscreen), so nothing is unsupported.
    assert!(st.unsupported.is_empty(), "{:?}", st.unsupported);
}
