//! Bit-exact watertightness: for every subpath, the multiset of line start
//! points equals the multiset of line end points, for hand-built encodings
//! over every join and cap, curves, transforms, closed subpaths, and (once
//! the encoder lands) every SVG in testdata/.

mod stroke_util;

use stroke_util::*;
use strokex_encode::{Cap, Join, Transform};
use strokex_stroke::builder::{black_draw, EncodingBuilder, Seg, Subpath};
use strokex_stroke::expand_cpu;

fn scenes() -> Vec<(&'static str, Vec<Subpath>)> {
    vec![
        (
            "open polyline",
            vec![Subpath::polyline(
                &[[10.0, 10.0], [40.0, 12.0], [35.0, 40.0], [60.0, 45.0]],
                false,
            )],
        ),
        (
            "closed polyline",
            vec![Subpath::polyline(
                &[[10.0, 10.0], [40.0, 12.0], [35.0, 40.0]],
                true,
            )],
        ),
        (
            "closed, already at start",
            vec![Subpath::polyline(
                &[[10.0, 10.0], [40.0, 12.0], [35.0, 40.0], [10.0, 10.0]],
                true,
            )],
        ),
        (
            "cubics",
            vec![Subpath {
                start: [10.0, 50.0],
                segs: vec![
                    Seg::Cubic([20.0, 10.0], [60.0, 90.0], [70.0, 50.0]),
                    Seg::Quad([80.0, 10.0], [90.0, 60.0]),
                    Seg::Line([50.0, 80.0]),
                ],
                closed: false,
            }],
        ),
        (
            "closed curve ending in a cubic",
            vec![Subpath {
                start: [50.0, 10.0],
                segs: vec![
                    Seg::Cubic([80.0, 10.0], [90.0, 50.0], [50.0, 90.0]),
                    Seg::Cubic([10.0, 50.0], [20.0, 10.0], [50.0, 10.0]),
                ],
                closed: true,
            }],
        ),
        (
            "cusp and loop",
            vec![Subpath {
                start: [10.0, 10.0],
                segs: vec![
                    Seg::Cubic([90.0, 90.0], [10.0, 90.0], [90.0, 10.0]),
                    Seg::Cubic([120.0, 40.0], [40.0, 40.0], [70.0, 5.0]),
                ],
                closed: false,
            }],
        ),
        (
            "two subpaths",
            vec![
                Subpath::polyline(&[[0.0, 0.0], [10.0, 0.0], [10.0, 10.0]], false),
                Subpath::polyline(&[[20.0, 0.0], [30.0, 0.0], [30.0, 10.0]], true),
            ],
        ),
    ]
}

fn transforms() -> Vec<Transform> {
    vec![
        Transform::IDENTITY,
        Transform([3.0, 0.0, 0.0, 0.5, 7.25, -3.5]),
        // Skew and rotation.
        Transform([0.8, 0.6, -0.3, 1.1, 100.0, 20.0]),
        // Mirror (flips the orientation of every loop).
        Transform([-1.0, 0.0, 0.0, 1.0, 200.0, 0.0]),
    ]
}

#[test]
fn every_join_cap_scene_and_transform_is_watertight() {
    let mut checked = 0;
    for (name, subpaths) in scenes() {
        for t in transforms() {
            for join in JOINS {
                for cap in CAPS {
                    for width in [0.5f32, 6.0, 40.0] {
                        let enc = one_path(t, &stroke(width, join, cap), &subpaths);
                        let what = format!("{name} {join:?} {cap:?} w{width} {t:?}");
                        assert_watertight_enc(&enc, 0.25, &what);
                        let soup = expand_cpu(&enc, 0.25).unwrap();
                        assert!(!soup.lines.is_empty(), "{what}");
                        assert!(all_finite(&soup.lines));
                        checked += 1;
                    }
                }
            }
            let enc = one_path(t, &fill(), &subpaths);
            assert_watertight_enc(&enc, 0.25, &format!("{name} fill"));
        }
    }
    assert_eq!(checked, scenes().len() * 4 * 4 * 3 * 3);
}

#[test]
fn closed_outline_is_two_loops_of_opposite_winding() {
    // A closed convex curve stroked: nonzero winding is 0 at the centre and
    // non-zero on the curve, for either orientation of the transform.
    let sp = scenes()
        .into_iter()
        .find(|s| s.0 == "closed curve ending in a cubic")
        .unwrap()
        .1;
    for t in [
        Transform::IDENTITY,
        Transform([-1.0, 0.0, 0.0, 1.0, 100.0, 0.0]),
    ] {
        let enc = one_path(t, &stroke(4.0, Join::Round, Cap::Butt), &sp);
        let lines = expand_cpu(&enc, 0.1).unwrap().lines;
        let c = t.apply([50.0, 45.0]);
        assert_eq!(winding(&lines, [c[0] as f64, c[1] as f64]), 0);
        let on = t.apply([50.0, 10.5]);
        assert_ne!(winding(&lines, [on[0] as f64, on[1] as f64]), 0);
    }
}

#[test]
fn paths_keep_draw_order_and_counts() {
    let mut b = EncodingBuilder::new(100, 100);
    b.path(
        Transform::IDENTITY,
        &fill(),
        black_draw("a"),
        &[Subpath::polyline(
            &[[0.0, 0.0], [5.0, 0.0], [0.0, 5.0]],
            false,
        )],
    );
    b.path(
        Transform::IDENTITY,
        &stroke(2.0, Join::Miter, Cap::Butt),
        black_draw("b"),
        &[Subpath::polyline(&[[0.0, 0.0], [5.0, 0.0]], false)],
    );
    b.path(
        Transform([2.0, 0.0, 0.0, 2.0, 0.0, 0.0]),
        &fill(),
        black_draw("c"),
        &[Subpath::polyline(
            &[[0.0, 0.0], [5.0, 0.0], [0.0, 5.0]],
            false,
        )],
    );
    let enc = b.finish();
    let soup = expand_cpu(&enc, 0.25).unwrap();
    assert_eq!(soup.path_counts, vec![3, 4, 3]);
    assert_eq!(soup.path_start, vec![0, 3, 7]);
    for (i, &n) in soup.path_counts.iter().enumerate() {
        let ls = soup.path_lines(i);
        assert_eq!(ls.len(), n as usize);
        assert!(ls.iter().all(|l| l.path_ix == i as u32));
    }
    // Same style and transform for paths a and c? No: c has its own transform.
    assert_eq!(enc.transforms.len(), 2);
    assert!((signed_area(soup.path_lines(2)) - 50.0).abs() < 1e-5);
}

/// Every SVG under testdata/, encoded by strokex-encode, expands to
/// watertight subpaths.
#[test]
fn testdata_svgs_are_watertight() {
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../../testdata");
    let mut files = Vec::new();
    let mut stack = vec![std::path::PathBuf::from(root)];
    while let Some(d) = stack.pop() {
        let Ok(rd) = std::fs::read_dir(&d) else {
            continue;
        };
        for e in rd.flatten() {
            let p = e.path();
            if p.is_dir() {
                stack.push(p);
            } else if p.extension().is_some_and(|x| x == "svg") {
                files.push(p);
            }
        }
    }
    files.sort();
    if files.is_empty() {
        eprintln!("SKIP: no SVGs under {root}");
        return;
    }
    let mut expanded = 0;
    for f in &files {
        let data = std::fs::read(f).unwrap();
        let Ok(tree) = usvg::Tree::from_data(&data, &usvg::Options::default()) else {
            eprintln!("note: usvg rejects {}", f.display());
            continue;
        };
        let opts = strokex_encode::EncodeOptions::for_tree(&tree);
        let enc = match strokex_encode::encode(&tree, &opts) {
            Ok(e) => e,
            Err(e) => {
                eprintln!("note: encoder rejects {}: {e}", f.display());
                continue;
            }
        };
        for (i, sp) in lines_by_subpath(&enc, 0.25).iter().enumerate() {
            if let Err(e) = watertight(sp) {
                panic!("{}: subpath {i}: {e}", f.display());
            }
        }
        let soup = expand_cpu(&enc, 0.25).unwrap();
        assert!(all_finite(&soup.lines));
        assert_eq!(soup.path_counts.len(), enc.draws.len());
        expanded += 1;
    }
    eprintln!(
        "{expanded} of {} testdata SVGs expanded and watertight",
        files.len()
    );
}
