//! `strokex info` for every SVG in `testdata/`, held as insta snapshots in
//! the top-level `snapshots/info/`: a change to what the encoder sees in a
//! scene (paths, segments, styles, stages needed) shows up in review.
//! Files with `<text>` are left out: their outlines depend on the system
//! fonts of the machine.

use std::path::Path;

use crate::util::{strokex_in, svgs};

#[test]
fn info_of_every_testdata_svg() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let root = root.canonicalize().unwrap();
    let mut files = Vec::new();
    svgs(&root.join("testdata"), &mut files);
    assert!(files.len() >= 20, "testdata/ has only {} SVGs", files.len());
    let mut settings = insta::Settings::clone_current();
    settings.set_snapshot_path(root.join("snapshots/info"));
    settings.set_prepend_module_to_snapshot(false);
    settings.bind(|| {
        for f in &files {
            let text = std::fs::read_to_string(f).unwrap();
            if text.contains("<text") {
                continue;
            }
            let rel = f
                .strip_prefix(&root)
                .unwrap()
                .to_string_lossy()
                .into_owned();
            let run = strokex_in(&root, &["info", &rel]);
            run.expect_code(0);
            let name = rel
                .trim_start_matches("testdata/")
                .trim_end_matches(".svg")
                .replace('/', "__");
            insta::assert_snapshot!(name, run.stdout);
        }
    });
}
