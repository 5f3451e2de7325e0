//! Bad input: non-finite values are an error naming the element, never
//! encoded; empty input encodes nothing.

use strokex_encode::{encode, EncodeError, EncodeOptions, Transform};

use crate::model::parse;

fn svg(body: &str) -> String {
    format!(
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="100" height="100" viewBox="0 0 100 100">{body}</svg>"#
    )
}

fn encode_err(body: &str) -> EncodeError {
    let tree = parse(&svg(body));
    encode(&tree, &EncodeOptions::for_tree(&tree)).expect_err("must be rejected")
}

fn non_finite(element: &str, what: &'static str) -> EncodeError {
    EncodeError::NonFinite {
        element: element.into(),
        what,
    }
}

#[test]
fn nested_huge_scales_overflow_the_transform() {
    let e = encode_err(
        r#"<g transform="scale(1e30)"><g transform="scale(1e30)">
           <path id="big" d="M 0 0 L 1 1" stroke="black"/></g></g>"#,
    );
    assert_eq!(e, non_finite("big", "transform"));
    assert!(e.to_string().contains("big"), "{e}");
}

#[test]
fn coordinates_overflow_in_output_pixels() {
    let e = encode_err(r#"<path d="M 1e38 0 L 0 1" stroke="black" transform="scale(10)"/>"#);
    assert_eq!(e, non_finite("path #0", "coordinate in output pixels"));
    assert!(e.to_string().contains("path #0"), "{e}");
}

#[test]
fn unnamed_paths_are_numbered_in_walk_order() {
    let e = encode_err(
        r#"<path d="M 0 0 L 1 1" stroke="black"/>
           <g><path d="M 0 0 L 2 2" fill="red"/></g>
           <path d="M 1e38 0 L 0 1" fill="black" transform="scale(10)"/>"#,
    );
    assert_eq!(e, non_finite("path #2", "coordinate in output pixels"));
}

// A start tangent that overflows f32 needs two points whose difference
// overflows, so the path's bounds overflow too and usvg drops the path at
// parse time; the encoder's own check is unit-tested in src/walk.rs.

#[test]
fn stroke_width_overflow_in_output_pixels() {
    let e = encode_err(
        r#"<path id="fat" d="M 0 0 L 1e-20 1e-20" stroke="black" stroke-width="1e30"
                 transform="scale(1e10)"/>"#,
    );
    assert_eq!(e, non_finite("fat", "stroke width in output pixels"));
}

#[test]
fn gradient_transform_overflow() {
    let e = encode_err(
        r#"<linearGradient id="g" gradientUnits="userSpaceOnUse" x1="0" x2="1"
                           gradientTransform="scale(1e30)">
             <stop offset="0" stop-color="red"/><stop offset="1" stop-color="blue"/>
           </linearGradient>
           <path id="gp" d="M 0 0 L 1e-25 0 L 0 1e-25 Z" fill="url(#g)" transform="scale(1e20)"/>"#,
    );
    assert_eq!(e, non_finite("gp", "gradient transform"));
}

#[test]
fn clip_children_are_checked_too() {
    let e = encode_err(
        r#"<clipPath id="c"><path id="cp" d="M 1e38 0 L 0 1 L 1 1 Z"/></clipPath>
           <g clip-path="url(#c)" transform="scale(10)"><path d="M 0 0 L 1 1 L 0 1 Z"/></g>"#,
    );
    assert_eq!(e, non_finite("cp", "coordinate in output pixels"));
}

#[test]
fn non_finite_root_transform() {
    let tree = parse(&svg(r#"<path d="M 0 0 L 1 1" stroke="black"/>"#));
    for bad in [f32::INFINITY, f32::NAN] {
        let opts = EncodeOptions {
            root_transform: Transform([bad, 0.0, 0.0, 1.0, 0.0, 0.0]),
            anti_aliased: Default::default(),
            ..EncodeOptions::for_tree(&tree)
        };
        let e = encode(&tree, &opts).unwrap_err();
        assert!(
            matches!(
                e,
                EncodeError::NonFinite {
                    what: "transform",
                    ..
                }
            ),
            "{e}"
        );
    }
    // Finite but overflowing once composed with a path transform.
    let tree = parse(&svg(
        r#"<path id="p" d="M 0 0 L 1 1" stroke="black" transform="scale(1e30)"/>"#,
    ));
    let opts = EncodeOptions {
        root_transform: Transform([1e30, 0.0, 0.0, 1e30, 0.0, 0.0]),
        anti_aliased: Default::default(),
        ..EncodeOptions::for_tree(&tree)
    };
    assert_eq!(
        encode(&tree, &opts).unwrap_err(),
        non_finite("p", "transform")
    );
}

#[test]
fn empty_and_moveto_only_paths_encode_nothing() {
    for d in ["", "M 10 10", "M 1 1 M 2 2", "M 1 1 M 2 2 M 3 3"] {
        for paint in [r#"fill="black""#, r#"fill="none" stroke="black""#] {
            let tree = parse(&svg(&format!(r#"<path d="{d}" {paint}/>"#)));
            let enc = encode(&tree, &EncodeOptions::for_tree(&tree)).unwrap();
            assert!(enc.path_tags.is_empty(), "{d:?}: {:?}", enc.path_tags);
            assert!(enc.path_data.is_empty() && enc.draws.is_empty(), "{d:?}");
            assert!(enc.transforms.is_empty() && enc.styles.is_empty(), "{d:?}");
        }
    }
}

#[test]
fn zero_length_subpaths_kept_for_strokes_dropped_for_fills() {
    for d in ["M 5 5 L 5 5", "M 5 5 Z", "M 5 5 Q 5 5 5 5 Z"] {
        let tree = parse(&svg(&format!(r#"<path d="{d}" fill="black"/>"#)));
        let enc = encode(&tree, &EncodeOptions::for_tree(&tree)).unwrap();
        assert!(enc.draws.is_empty(), "fill {d:?}");
        let tree = parse(&svg(&format!(
            r#"<path d="{d}" fill="none" stroke="black" stroke-linecap="round"/>"#
        )));
        let enc = encode(&tree, &EncodeOptions::for_tree(&tree)).unwrap();
        assert_eq!(enc.draws.len(), 1, "stroke {d:?}");
        let last = enc.path_tags.last().unwrap();
        assert!(
            last.is_subpath_end() && last.count() == 2,
            "marker for {d:?}"
        );
        assert!(
            !last.is_closed(),
            "zero-length subpaths are encoded open: {d:?}"
        );
        assert_eq!(
            enc.path_data[enc.path_data.len() - 1],
            [1.0, 0.0],
            "+x direction"
        );
    }
}

/// A trailing moveto after real segments vanishes, the rest stays.
#[test]
fn trailing_moveto_is_dropped() {
    let tree = parse(&svg(
        r#"<path d="M 0 0 L 5 5 M 9 9" fill="none" stroke="black"/>"#,
    ));
    let enc = encode(&tree, &EncodeOptions::for_tree(&tree)).unwrap();
    assert_eq!(enc.path_tags.len(), 2, "one line and one marker");
    assert_eq!(
        enc.path_data,
        vec![[0.0, 0.0], [5.0, 5.0], [0.0, 0.0], [5.0, 5.0]]
    );
}

mod garbage {
    use proptest::prelude::*;
    use strokex_encode::{decode, Encoding, FillRule, PathTag, SceneStats, Style, Transform};

    proptest! {
        /// Corrupt streams make `decode` fail (or succeed), never panic, and
        /// `SceneStats` stays total.
        #[test]
        fn decode_and_stats_never_panic(
            tags in prop::collection::vec(any::<u8>(), 0..40),
            n_points in 0usize..60,
            n_transforms in 0usize..3,
            n_styles in 0usize..3,
        ) {
            let enc = Encoding {
                path_tags: tags.into_iter().map(PathTag).collect(),
                path_data: vec![[1.0, 2.0]; n_points],
                transforms: vec![Transform::IDENTITY; n_transforms],
                styles: vec![Style::Fill(FillRule::NonZero); n_styles],
                ..Encoding::default()
            };
            let _ = decode(&enc);
            let _ = SceneStats::from_encoding(&enc);
        }
    }

    #[test]
    fn decode_rejects_16_bit_tags() {
        let enc = Encoding {
            path_tags: vec![PathTag(0b0111_0101)],
            path_data: vec![[0.0; 2]; 3],
            transforms: vec![Transform::IDENTITY],
            styles: vec![Style::Fill(FillRule::NonZero)],
            ..Encoding::default()
        };
        assert!(decode(&enc).is_err());
    }
}
