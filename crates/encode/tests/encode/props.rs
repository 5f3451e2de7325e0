//! Property tests over random paths: many subpaths, open and closed, lines,
//! quadratics, cubics, moveto-only and zero-length subpaths, on a small
//! integer grid so that coincident points are common. Each path is written
//! as SVG text, parsed by usvg, encoded, and checked against the model
//! (roundtrip) and the structural invariants, plus direct counts.

use proptest::prelude::*;

use crate::invariants::check_structure;
use crate::model::{check_roundtrip, encode_tree, expected_paths, parse};

#[derive(Clone, Debug)]
enum Seg {
    L(u8, u8),
    Q(u8, u8, u8, u8),
    C(u8, u8, u8, u8, u8, u8),
}

#[derive(Clone, Debug)]
struct Sub {
    start: (u8, u8),
    segs: Vec<Seg>,
    closed: bool,
}

fn coord() -> impl Strategy<Value = u8> {
    0u8..4
}

fn seg() -> impl Strategy<Value = Seg> {
    prop_oneof![
        (coord(), coord()).prop_map(|(a, b)| Seg::L(a, b)),
        (coord(), coord(), coord(), coord()).prop_map(|(a, b, c, d)| Seg::Q(a, b, c, d)),
        (coord(), coord(), coord(), coord(), coord(), coord())
            .prop_map(|(a, b, c, d, e, f)| Seg::C(a, b, c, d, e, f)),
    ]
}

fn sub() -> impl Strategy<Value = Sub> {
    // 0 segments gives moveto-only (open) or `M x y Z` (closed) subpaths.
    (
        (coord(), coord()),
        prop::collection::vec(seg(), 0..5),
        any::<bool>(),
    )
        .prop_map(|(start, segs, closed)| Sub {
            start,
            segs,
            closed,
        })
}

fn d_attr(subs: &[Sub]) -> String {
    let mut d = String::new();
    for s in subs {
        d += &format!("M {} {} ", s.start.0, s.start.1);
        for g in &s.segs {
            d += &match g {
                Seg::L(a, b) => format!("L {a} {b} "),
                Seg::Q(a, b, c, e) => format!("Q {a} {b} {c} {e} "),
                Seg::C(a, b, c, e, f, g) => format!("C {a} {b} {c} {e} {f} {g} "),
            };
        }
        if s.closed {
            d += "Z ";
        }
    }
    d
}

#[derive(Clone, Copy, Debug)]
enum PaintKind {
    Fill,
    Stroke,
    Both,
    BothStrokeFirst,
}

fn paint_attrs(k: PaintKind) -> &'static str {
    match k {
        PaintKind::Fill => r#"fill="black""#,
        PaintKind::Stroke => r#"fill="none" stroke="black" stroke-linecap="round""#,
        PaintKind::Both => r#"fill="red" stroke="black""#,
        PaintKind::BothStrokeFirst => r#"fill="red" stroke="black" paint-order="stroke""#,
    }
}

fn paint_kind() -> impl Strategy<Value = PaintKind> {
    prop_oneof![
        Just(PaintKind::Fill),
        Just(PaintKind::Stroke),
        Just(PaintKind::Both),
        Just(PaintKind::BothStrokeFirst)
    ]
}

fn svg(paths: &[(Vec<Sub>, PaintKind)]) -> String {
    let mut s = String::from(
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="64" height="64" viewBox="0 0 8 8">"#,
    );
    for (subs, k) in paths {
        s += &format!(r#"<path d="{}" {}/>"#, d_attr(subs), paint_attrs(*k));
    }
    s + "</svg>"
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 200, ..ProptestConfig::default() })]

    #[test]
    fn random_paths_roundtrip(
        paths in prop::collection::vec(
            (prop::collection::vec(sub(), 0..6), paint_kind()), 1..5)
    ) {
        let text = svg(&paths);
        // usvg drops paths whose data has no segment at all.
        let Ok(tree) = usvg::Tree::from_str(&text, &usvg::Options::default()) else {
            return Err(TestCaseError::fail(format!("usvg rejected {text}")));
        };
        let enc = encode_tree(&tree);
        check_structure(&enc).map_err(TestCaseError::fail)?;
        check_roundtrip(&tree, &enc).map_err(|e| TestCaseError::fail(format!("{e}\n{text}")))?;

        // Direct counts from the model: tags = segments (+1 marker per
        // stroked subpath); subpath-end bits = subpaths; CLOSED bits =
        // closed stroke subpaths.
        let exp = expected_paths(&tree);
        let segs: usize = exp.iter().map(|p| p.subpaths.iter().map(|s| s.segs.len()).sum::<usize>()).sum();
        let markers: usize = exp.iter().filter(|p| p.stroke).map(|p| p.subpaths.len()).sum();
        let closed: usize = exp.iter().filter(|p| p.stroke)
            .map(|p| p.subpaths.iter().filter(|s| s.closed).count()).sum();
        let subpaths: usize = exp.iter().map(|p| p.subpaths.len()).sum();
        prop_assert_eq!(enc.path_tags.len(), segs + markers);
        prop_assert_eq!(enc.path_tags.iter().filter(|t| t.is_subpath_end()).count(), subpaths);
        prop_assert_eq!(enc.path_tags.iter().filter(|t| t.is_closed()).count(), closed);
    }
}

/// The generator does produce the cases it is meant to cover: a fixed
/// sample with a moveto-only, an `M x y Z`, a zero-length line and an open
/// and closed subpath decodes as the model says.
#[test]
fn generator_cases_are_meaningful() {
    let tree = parse(
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="64" height="64" viewBox="0 0 8 8">
        <path d="M 1 1 M 2 2 Z M 3 3 L 3 3 M 0 0 L 4 0 Q 4 4 0 4 Z M 5 5 C 6 5 6 6 7 7"
              fill="none" stroke="black" stroke-linecap="round"/></svg>"#,
    );
    let enc = encode_tree(&tree);
    check_structure(&enc).unwrap();
    check_roundtrip(&tree, &enc).unwrap();
    let dec = strokex_encode::decode(&enc).unwrap();
    assert_eq!(dec.len(), 1);
    let subs = &dec[0].subpaths;
    // M 1 1 (moveto-only) is gone; M 2 2 Z, M 3 3 L 3 3, the closed
    // quadratic shape, the open cubic remain.
    assert_eq!(subs.len(), 4);
    assert!(!subs[0].closed && subs[0].segments.len() == 1);
    assert!(!subs[1].closed);
    assert!(subs[2].closed);
    assert_eq!(
        subs[2].segments.len(),
        3,
        "line, quad, inserted closing line"
    );
    assert!(!subs[3].closed);
    assert_eq!(subs[0].marker.unwrap().tangent, [1.0, 0.0]);
}
