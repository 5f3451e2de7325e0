//! Reading and parsing an SVG file, then encoding it.
//!
//! Fonts: usvg turns text into paths at parse time, so the font database
//! must be ready before parsing. Loading the system fonts is slow (tens to
//! hundreds of milliseconds), so it happens at most once per process and
//! only when the file's bytes contain `<text` (which every SVG text element
//! needs: `<text`, and `<textPath`/`<tspan` only occur inside one). A file
//! without it parses with an empty database. A false positive (the bytes in
//! a comment) only costs the load; a namespaced `<svg:text` is not detected
//! and renders no text.
//!
//! Parsing has a time limit ([`parse_timeout`], 30 s unless
//! `STROKEX_PARSE_TIMEOUT_S` says otherwise). usvg's path parser (svgtypes
//! 0.16) takes time quadratic in the number of curves it makes of an arc, so
//! an arc far from the origin (`M0 0 L1e38 0 A5 5 0 0 1 10 10`, found by the
//! fuzzer in `tests/cli/fuzz.rs`) never finishes. Parsing runs on its own
//! thread; past the limit the file fails with an error that says so, and the
//! stuck thread is abandoned (it ends with the process).

use std::path::{Path, PathBuf};
use std::sync::{Arc, OnceLock};

use anyhow::{anyhow, Context as _, Result};
use strokex_encode::Encoding;

use crate::args::SizeArgs;
use crate::context::Context;
use crate::size::{default_size, output_size, OutputSize};

/// A parsed and encoded scene, with what the commands report about it.
#[derive(Debug)]
pub struct Scene {
    pub path: PathBuf,
    pub svg_size: (f32, f32),
    pub size: OutputSize,
    pub encoding: Encoding,
}

fn system_fonts() -> Arc<usvg::fontdb::Database> {
    static FONTS: OnceLock<Arc<usvg::fontdb::Database>> = OnceLock::new();
    FONTS
        .get_or_init(|| {
            let mut db = usvg::fontdb::Database::new();
            db.load_system_fonts();
            Arc::new(db)
        })
        .clone()
}

/// Whether the bytes may hold an SVG text element.
pub fn may_have_text(bytes: &[u8]) -> bool {
    bytes.windows(5).any(|w| w == b"<text")
}

/// Parse SVG bytes. `path` gives the resources directory for relative
/// image references.
pub fn parse(bytes: &[u8], path: &Path, size: &SizeArgs, ctx: &Context) -> Result<usvg::Tree> {
    if bytes.iter().all(u8::is_ascii_whitespace) {
        return Err(anyhow!("the file is empty"));
    }
    let mut opt = usvg::Options {
        // Like resvg: relative hrefs resolve against the file's directory.
        resources_dir: std::fs::canonicalize(path)
            .ok()
            .and_then(|p| p.parent().map(Path::to_path_buf)),
        ..usvg::Options::default()
    };
    let (dw, dh) = default_size(size);
    if let Some(s) = usvg::Size::from_wh(dw, dh) {
        opt.default_size = s;
    }
    if may_have_text(bytes) {
        let t = std::time::Instant::now();
        opt.fontdb = system_fonts();
        ctx.note(format_args!(
            "loaded {} system font faces in {:.0?}",
            opt.fontdb.len(),
            t.elapsed()
        ));
    }
    usvg::Tree::from_data(bytes, &opt).map_err(|e| anyhow!("{e}"))
}

/// How long parsing one file may take: `STROKEX_PARSE_TIMEOUT_S` seconds
/// (a positive number), else 30 s.
pub fn parse_timeout() -> std::time::Duration {
    std::env::var("STROKEX_PARSE_TIMEOUT_S")
        .ok()
        .and_then(|v| v.trim().parse::<f64>().ok())
        .filter(|s| s.is_finite() && *s > 0.0)
        .map_or(
            std::time::Duration::from_secs(30),
            std::time::Duration::from_secs_f64,
        )
}

/// [`parse`] on its own thread, giving up after [`parse_timeout`].
fn parse_with_timeout(
    bytes: Vec<u8>,
    path: &Path,
    size: &SizeArgs,
    ctx: &Context,
) -> Result<usvg::Tree> {
    let limit = parse_timeout();
    let (tx, rx) = std::sync::mpsc::channel();
    let (path_owned, size_owned, ctx_owned) = (path.to_path_buf(), size.clone(), *ctx);
    std::thread::Builder::new()
        .name("strokex-parse".into())
        .spawn(move || {
            // The receiver may have given up; then nobody needs the tree.
            let _ = tx.send(parse(&bytes, &path_owned, &size_owned, &ctx_owned));
        })
        .map_err(|e| anyhow!("cannot start the parser thread: {e}"))?;
    match rx.recv_timeout(limit) {
        Ok(result) => result,
        Err(std::sync::mpsc::RecvTimeoutError::Timeout) => Err(anyhow!(
            "parsing took longer than {:.0?} and was abandoned (usvg is very slow on some \
             path data, e.g. an arc far from the origin; STROKEX_PARSE_TIMEOUT_S sets the limit)",
            limit
        )),
        Err(std::sync::mpsc::RecvTimeoutError::Disconnected) => {
            Err(anyhow!("the parser thread stopped without a result"))
        }
    }
}

/// Read, parse and encode `path` at the size `size` asks for. Errors carry
/// the file name as their outer context.
pub fn load_scene(path: &Path, size: &SizeArgs, ctx: &Context) -> Result<Scene> {
    let shown = path.display().to_string();
    load_scene_inner(path, size, ctx).with_context(|| shown)
}

fn load_scene_inner(path: &Path, size_args: &SizeArgs, ctx: &Context) -> Result<Scene> {
    if path.is_dir() {
        return Err(anyhow!("is a directory, not an SVG file"));
    }
    let bytes = std::fs::read(path).map_err(|e| anyhow!("cannot read: {e}"))?;
    let t = std::time::Instant::now();
    let tree = parse_with_timeout(bytes, path, size_args, ctx)?;
    ctx.note(format_args!("parsed in {:.1?}", t.elapsed()));
    let svg_size = (tree.size().width(), tree.size().height());
    let size = output_size(svg_size, size_args)?;
    let t = std::time::Instant::now();
    let encoding = strokex_encode::encode(&tree, &size.encode_options())
        .map_err(|e| anyhow!("encoding: {e}"))?;
    ctx.note(format_args!(
        "encoded {} paths, {} segments in {:.1?}; output {}x{} px",
        encoding.n_paths(),
        encoding.path_tags.len(),
        t.elapsed(),
        size.width,
        size.height
    ));
    Ok(Scene {
        path: path.to_path_buf(),
        svg_size,
        size,
        encoding,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn text_detection() {
        assert!(may_have_text(b"<svg><text>hi</text></svg>"));
        assert!(may_have_text(b"<svg><textPath/></svg>"));
        assert!(!may_have_text(b"<svg><rect/></svg>"));
        assert!(!may_have_text(b"<tex"));
        assert!(!may_have_text(b""));
    }

    #[test]
    fn empty_and_blank_input_is_an_error() {
        let ctx = Context::default();
        for bytes in [&b""[..], b"  \n\t"] {
            let e = parse(bytes, Path::new("x.svg"), &SizeArgs::default(), &ctx).unwrap_err();
            assert_eq!(e.to_string(), "the file is empty");
        }
    }

    #[test]
    fn usvg_message_is_kept() {
        let ctx = Context::default();
        let e = parse(b"<svg", Path::new("x.svg"), &SizeArgs::default(), &ctx).unwrap_err();
        assert!(e.to_string().contains("SVG data parsing failed"), "{e}");
    }

    /// usvg applies the viewBox inside the tree: the tree size is the
    /// width/height, not the viewBox (the module docs rely on this).
    #[test]
    fn tree_size_is_width_height_not_viewbox() {
        let ctx = Context::default();
        let svg = br#"<svg xmlns="http://www.w3.org/2000/svg" width="100" height="80" viewBox="0 0 10 8"><rect width="10" height="8"/></svg>"#;
        let tree = parse(svg, Path::new("x.svg"), &SizeArgs::default(), &ctx).unwrap();
        assert_eq!((tree.size().width(), tree.size().height()), (100.0, 80.0));
        // The rect spans the whole image in tree coordinates.
        let bb = tree.root().abs_bounding_box().unwrap();
        assert_eq!((bb.width(), bb.height()), (100.0, 80.0));
    }

    /// Without width/height/viewBox, usvg 0.50 sizes the image to the
    /// content's bounding box (`calculate_svg_bbox`). We still pass the
    /// default size from the size options as resvg does, but usvg 0.50's
    /// `resolve_svg_size` resolves the percentages against a fixed 100 x 100
    /// box in that branch, so an empty sizeless SVG is 100 x 100 either way
    /// (checked here so an usvg upgrade that changes it is noticed).
    #[test]
    fn sizeless_svg_uses_content_box() {
        let ctx = Context::default();
        let args = SizeArgs {
            width: Some(30),
            height: Some(40),
            zoom: None,
            max_pixels: None,
        };
        let svg = br#"<svg xmlns="http://www.w3.org/2000/svg"><rect width="10" height="8"/></svg>"#;
        let tree = parse(svg, Path::new("x.svg"), &args, &ctx).unwrap();
        assert_eq!((tree.size().width(), tree.size().height()), (10.0, 8.0));
        let empty = br#"<svg xmlns="http://www.w3.org/2000/svg"></svg>"#;
        let tree = parse(empty, Path::new("x.svg"), &args, &ctx).unwrap();
        assert_eq!((tree.size().width(), tree.size().height()), (100.0, 100.0));
    }
}
