//! The external corpus (../shared/corpus, see its README): every file that
//! usvg parses encodes, decodes back to usvg's segments and satisfies the
//! structural invariants. Skips loudly when the corpus is absent.

use std::path::Path;

use crate::invariants::check_structure;
use crate::model::check_roundtrip;
use crate::roundtrip::svg_files;

#[test]
fn corpus_roundtrips() {
    let root = Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../../shared/corpus"
    ));
    if !root.is_dir() {
        eprintln!(
            "SKIPPED corpus_roundtrips: corpus not found at {}",
            root.display()
        );
        return;
    }
    let files = svg_files(root);
    let (mut ok, mut unparsed, mut draws, mut tags, mut clips) = (0, 0, 0, 0, 0);
    let mut failures = Vec::new();
    for f in &files {
        let Ok(data) = std::fs::read(f) else { continue };
        let Ok(tree) = usvg::Tree::from_data(&data, &usvg::Options::default()) else {
            unparsed += 1;
            continue;
        };
        let opts = strokex_encode::EncodeOptions::for_tree(&tree);
        match strokex_encode::encode_all(&tree, &opts) {
            Ok(enc) => match check_structure(&enc).and_then(|_| check_roundtrip(&tree, &enc)) {
                Ok(()) => {
                    ok += 1;
                    draws += enc.draws.len();
                    tags += enc.path_tags.len();
                    clips += enc
                        .scene
                        .iter()
                        .filter(|i| **i == strokex_encode::SceneItem::BeginClip)
                        .count();
                }
                Err(e) => failures.push(format!("{}: {e}", f.display())),
            },
            Err(e) => failures.push(format!("{}: encode error {e}", f.display())),
        }
    }
    eprintln!(
        "corpus: {} files, {ok} roundtrip ({draws} encoded paths, {tags} tags, {clips} clips), {unparsed} not parsed by usvg",
        files.len()
    );
    assert!(ok > 0);
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
