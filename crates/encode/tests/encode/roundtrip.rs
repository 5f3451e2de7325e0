//! Every SVG under testdata/: the streams decode (through the monoid) back to
//! usvg's own segments, and satisfy the structural invariants.

use std::path::{Path, PathBuf};

use crate::invariants::check_structure;
use crate::model::{check_roundtrip, encode_tree};

pub fn svg_files(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        let Ok(rd) = std::fs::read_dir(&d) else {
            continue;
        };
        for e in rd.flatten() {
            let p = e.path();
            if p.is_dir() {
                stack.push(p);
            } else if p.extension().is_some_and(|x| x == "svg") {
                out.push(p);
            }
        }
    }
    out.sort();
    out
}

fn testdata() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../testdata")
}

#[test]
fn testdata_roundtrips() {
    let files = svg_files(&testdata());
    assert!(
        files.len() >= 30,
        "expected our ~30 testdata SVGs, found {}",
        files.len()
    );
    let mut failures = Vec::new();
    for f in &files {
        let text = std::fs::read_to_string(f).unwrap();
        let tree = usvg::Tree::from_str(&text, &usvg::Options::default())
            .unwrap_or_else(|e| panic!("{}: {e}", f.display()));
        let enc = encode_tree(&tree);
        assert!(!enc.draws.is_empty(), "{}: nothing encoded", f.display());
        let checked = check_structure(&enc).and_then(|_| check_roundtrip(&tree, &enc));
        if let Err(e) = checked {
            failures.push(format!("{}: {e}", f.display()));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// Each feature directory holds what its name says.
#[test]
fn testdata_layout_covers_features() {
    let root = testdata();
    for rel in [
        "stroke/linecap/butt.svg",
        "stroke/linecap/square.svg",
        "stroke/linecap/round.svg",
        "stroke/linejoin/bevel.svg",
        "stroke/linejoin/miter.svg",
        "stroke/linejoin/miter-clip.svg",
        "stroke/linejoin/round.svg",
        "stroke/dasharray/odd-count.svg",
        "stroke/dasharray/negative-offset.svg",
        "stroke/dasharray/zero-sum.svg",
        "stroke/dasharray/negative-value.svg",
        "stroke/zero-length/round-cap-dot.svg",
        "stroke/zero-length/square-cap.svg",
        "stroke/curves/cubic.svg",
        "stroke/curves/quad.svg",
        "stroke/curves/cusp.svg",
        "stroke/curves/loop.svg",
        "fill/fill-rule/nonzero.svg",
        "fill/fill-rule/evenodd.svg",
        "fill/shapes/rect.svg",
        "fill/shapes/circle.svg",
        "fill/shapes/ellipse.svg",
        "fill/shapes/polygon.svg",
        "gradients/linear.svg",
        "gradients/radial.svg",
        "gradients/spread-reflect.svg",
        "gradients/spread-repeat.svg",
        "gradients/bbox-units.svg",
        "gradients/gradient-transform.svg",
        "opacity/fill-opacity.svg",
        "opacity/stroke-opacity.svg",
        "opacity/group-opacity.svg",
        "transforms/nested.svg",
        "transforms/skew.svg",
        "transforms/non-uniform-scale.svg",
        "clip/clip-path.svg",
        "clip/nested-clip.svg",
        "examples/hello.svg",
    ] {
        assert!(root.join(rel).is_file(), "missing testdata/{rel}");
    }
}
