//! SVG bytes to a usvg tree, with the options of [`crate::Options`].
//!
//! Fonts: usvg turns text into paths at parse time, so the font database
//! must be ready before parsing. Loading the system fonts is slow (tens to
//! hundreds of milliseconds), so it happens at most once per process and
//! only when the bytes contain `<text` (which every SVG text element needs:
//! `<text`, and `<textPath`/`<tspan` only occur inside one). A file without
//! it parses with an empty database. A false positive (the bytes in a
//! comment) only costs the load; a namespaced `<svg:text` is not detected
//! and renders no text. Font databases built from files and folders are
//! kept per process too, keyed by the font options that made them.
//!
//! Parsing has a time limit ([`crate::Options::parse_timeout`], 30 s by
//! default). usvg's path parser (svgtypes 0.16) takes time quadratic in the
//! number of curves it makes of an arc, so an arc far from the origin
//! (`M0 0 L1e38 0 A5 5 0 0 1 10 10`, found by the CLI's fuzzer) never
//! finishes. Parsing then runs on its own thread; past the limit the parse
//! fails with an error that says so, and the stuck thread is abandoned (it
//! ends with the process).

use std::sync::{Arc, Mutex, OnceLock};
use std::time::{Duration, Instant};

use crate::options::{FontOptions, Options};
use crate::Error;

/// Whether the bytes may hold an SVG text element.
pub fn may_have_text(bytes: &[u8]) -> bool {
    bytes.windows(5).any(|w| w == b"<text")
}

/// The system's fonts, loaded once per process.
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

/// The font database `fonts` asks for, and how many faces it had to load
/// now (0 when it was ready) in what time.
pub(crate) fn font_database(fonts: &FontOptions) -> (Arc<usvg::fontdb::Database>, usize, Duration) {
    static BUILT: Mutex<Vec<(FontOptions, Arc<usvg::fontdb::Database>)>> = Mutex::new(Vec::new());
    let mut built = BUILT.lock().unwrap_or_else(|e| e.into_inner());
    if let Some((_, db)) = built.iter().find(|(o, _)| o == fonts) {
        return (db.clone(), 0, Duration::ZERO);
    }
    let t = Instant::now();
    let mut db = match &fonts.database {
        Some(db) => db.clone(),
        None if fonts.system_fonts => system_fonts(),
        None => Arc::new(usvg::fontdb::Database::new()),
    };
    let own_sources =
        fonts.database.is_none() && (!fonts.font_files.is_empty() || !fonts.font_dirs.is_empty());
    let families = [
        &fonts.serif,
        &fonts.sans_serif,
        &fonts.cursive,
        &fonts.fantasy,
        &fonts.monospace,
    ];
    if own_sources || families.iter().any(|f| f.is_some()) {
        let d = Arc::make_mut(&mut db);
        if own_sources {
            for f in &fonts.font_files {
                // A file that cannot be loaded adds no face; fontdb logs it.
                let _ = d.load_font_file(f);
            }
            for dir in &fonts.font_dirs {
                d.load_fonts_dir(dir);
            }
        }
        if let Some(f) = &fonts.serif {
            d.set_serif_family(f);
        }
        if let Some(f) = &fonts.sans_serif {
            d.set_sans_serif_family(f);
        }
        if let Some(f) = &fonts.cursive {
            d.set_cursive_family(f);
        }
        if let Some(f) = &fonts.fantasy {
            d.set_fantasy_family(f);
        }
        if let Some(f) = &fonts.monospace {
            d.set_monospace_family(f);
        }
    }
    let faces = db.len();
    built.push((fonts.clone(), db.clone()));
    (db, faces, t.elapsed())
}

/// The usvg options for `options`, with fonts when `text` (see the module
/// docs), and how many font faces were loaded for it in what time.
pub(crate) fn usvg_options(
    options: &Options,
    text: bool,
) -> (usvg::Options<'static>, usize, Duration) {
    let mut opt = usvg::Options {
        resources_dir: options.resources_dir.clone(),
        dpi: options.dpi,
        shape_rendering: options.shape_rendering,
        text_rendering: options.text_rendering,
        image_rendering: options.image_rendering,
        ..usvg::Options::default()
    };
    if let Some(l) = &options.languages {
        opt.languages = l.clone();
    }
    if let Some(f) = &options.fonts.default_family {
        opt.font_family = f.clone();
    }
    if let Some(s) = options.fonts.default_size {
        opt.font_size = s;
    }
    let (dw, dh) = crate::size::default_size(options);
    if let Some(s) = usvg::Size::from_wh(dw, dh) {
        opt.default_size = s;
    }
    let (mut faces, mut took) = (0, Duration::ZERO);
    if text {
        let (db, n, t) = font_database(&options.fonts);
        opt.fontdb = db;
        (faces, took) = (n, t);
    }
    (opt, faces, took)
}

/// Parses SVG bytes (or gzip-compressed SVGZ) into a usvg tree as `options`
/// say (fonts, resources folder, languages, defaults, time limit): the tree
/// [`crate::render_svg`] would draw, for [`crate::render_tree`] or for
/// inspection.
pub fn parse_svg(data: &[u8], options: &Options) -> Result<usvg::Tree, Error> {
    parse(data, options).map(|p| p.tree)
}

/// What a parse gave, with the figures of [`crate::RenderStats`] it fills.
pub(crate) struct Parsed {
    pub tree: usvg::Tree,
    pub took: Duration,
    pub fonts_loaded: usize,
    pub font_load: Duration,
}

/// Parses SVG bytes (or gzip-compressed SVGZ) as `options` say, within the
/// time limit.
pub(crate) fn parse(data: &[u8], options: &Options) -> Result<Parsed, Error> {
    if data.iter().all(u8::is_ascii_whitespace) {
        return Err(Error::Parse("the file is empty".into()));
    }
    let t = Instant::now();
    let (opt, fonts_loaded, font_load) = usvg_options(options, may_have_text(data));
    let tree = match options.parse_timeout {
        None => usvg::Tree::from_data(data, &opt).map_err(|e| Error::Parse(e.to_string()))?,
        Some(limit) => parse_with_timeout(data.to_vec(), opt, limit)?,
    };
    Ok(Parsed {
        tree,
        took: t.elapsed(),
        fonts_loaded,
        font_load,
    })
}

/// Parses on its own thread, giving up after `limit`.
fn parse_with_timeout(
    data: Vec<u8>,
    opt: usvg::Options<'static>,
    limit: Duration,
) -> Result<usvg::Tree, Error> {
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::Builder::new()
        .name("strokex-parse".into())
        .spawn(move || {
            // The receiver may have given up; then nobody needs the tree.
            let _ = tx.send(usvg::Tree::from_data(&data, &opt).map_err(|e| e.to_string()));
        })
        .map_err(|e| Error::Parse(format!("cannot start the parser thread: {e}")))?;
    match rx.recv_timeout(limit) {
        Ok(result) => result.map_err(Error::Parse),
        Err(std::sync::mpsc::RecvTimeoutError::Timeout) => Err(Error::Parse(format!(
            "parsing took longer than {limit:.0?} and was abandoned (usvg is very slow on some \
             path data, e.g. an arc far from the origin; the limit is the `parse_timeout` option, \
             STROKEX_PARSE_TIMEOUT_S for the CLI)"
        ))),
        Err(std::sync::mpsc::RecvTimeoutError::Disconnected) => Err(Error::Parse(
            "the parser thread stopped without a result".into(),
        )),
    }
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
        for bytes in [&b""[..], b"  \n\t"] {
            let e = parse(bytes, &Options::default()).err().unwrap();
            assert_eq!(e.to_string(), "the file is empty");
        }
    }

    #[test]
    fn usvg_message_is_kept() {
        let e = parse(b"<svg", &Options::default()).err().unwrap();
        assert!(e.to_string().contains("SVG data parsing failed"), "{e}");
    }

    /// usvg applies the viewBox inside the tree: the tree size is the
    /// width/height, not the viewBox (the size module relies on this).
    #[test]
    fn tree_size_is_width_height_not_viewbox() {
        let svg = br#"<svg xmlns="http://www.w3.org/2000/svg" width="100" height="80" viewBox="0 0 10 8"><rect width="10" height="8"/></svg>"#;
        let tree = parse(svg, &Options::default()).unwrap().tree;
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
        let opts = Options {
            width: Some(30),
            height: Some(40),
            ..Options::default()
        };
        let svg = br#"<svg xmlns="http://www.w3.org/2000/svg"><rect width="10" height="8"/></svg>"#;
        let tree = parse(svg, &opts).unwrap().tree;
        assert_eq!((tree.size().width(), tree.size().height()), (10.0, 8.0));
        let empty = br#"<svg xmlns="http://www.w3.org/2000/svg"></svg>"#;
        let tree = parse(empty, &opts).unwrap().tree;
        assert_eq!((tree.size().width(), tree.size().height()), (100.0, 100.0));
    }
}
