//! Culling and skipping invisible paint must not change a pixel: every SVG
//! in testdata/ renders byte-identically from `encode` (which culls) and
//! `encode_all` (which keeps everything), and at a zoom that pushes most
//! of each scene out of the output.

use crate::util::{renderer, svgs, workspace};

use strokex_encode::{encode, encode_all, EncodeOptions, Encoding, Transform};

fn pixels(enc: &Encoding) -> Vec<u8> {
    let options = strokex::Options {
        tolerance: 0.25,
        backend: strokex::Backend::Cpu,
        ..strokex::Options::default()
    };
    let image = renderer().render_encoding(enc, &options).unwrap();
    image.pixels().to_vec()
}

#[test]
fn culling_changes_no_pixel() {
    let mut files = Vec::new();
    svgs(&workspace().join("testdata"), &mut files);
    assert!(files.len() >= 20);
    let mut culled_total = 0;
    for f in &files {
        let text = std::fs::read_to_string(f).unwrap();
        if text.contains("<text") {
            continue; // depends on the machine's fonts
        }
        let tree = usvg::Tree::from_str(&text, &usvg::Options::default()).unwrap();
        let size = tree.size();
        // As is, and zoomed 4× about the centre so most paths leave the
        // output.
        let (w, h) = (size.width().ceil() as u32, size.height().ceil() as u32);
        let zoomed = Transform([
            4.0,
            0.0,
            0.0,
            4.0,
            -1.5 * size.width(),
            -1.5 * size.height(),
        ]);
        for root in [Transform::IDENTITY, zoomed] {
            let opts = EncodeOptions {
                width: w,
                height: h,
                root_transform: root,
                anti_aliased: Default::default(),
            };
            let culled = encode(&tree, &opts).unwrap();
            let all = encode_all(&tree, &opts).unwrap();
            culled_total += culled.skipped.culled;
            assert!(culled.draws.len() <= all.draws.len());
            assert_eq!(
                pixels(&culled),
                pixels(&all),
                "{} (root {root:?}): culling changed the picture",
                f.display()
            );
        }
    }
    // The zoomed renders must actually exercise culling.
    assert!(culled_total > 10, "only {culled_total} paths culled");
    println!("{culled_total} paths culled over testdata/, no pixel changed");
}
