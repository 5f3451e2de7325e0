//! SVG bytes to a usvg tree, with the options of [`crate::Options`], and
//! the warnings of the parse.
//!
//! Order: a file that starts like another format ([`crate::sniff`]: a PNG
//! renamed `.svg`) is refused as "not an SVG (PNG data)"; SVGZ is
//! decompressed; the XML is parsed once (roxmltree, with usvg's options),
//! checked for elements SVG does not define ([`crate::svg_elements`]) and
//! for text, and handed to usvg (`Tree::from_xmltree`). What usvg logs
//! meanwhile comes back as [`Warning`]s ([`crate::log_capture`],
//! [`crate::warnings`]).
//!
//! Fonts: usvg turns text into paths at parse time, so the font database
//! must be ready before parsing. Loading the system fonts is slow (tens to
//! hundreds of milliseconds), so it happens at most once per process and
//! only for documents with an SVG `text` element (`<text>`, or a prefixed
//! `<svg:text>`; `textPath` and `tspan` only occur inside one). A file
//! without one parses with an empty database. Font databases built from
//! files and folders are kept per process too, keyed by the font options
//! that made them ([`font_database`]). What fontdb logs while loading fonts
//! is not attributed to the file that happened to trigger the load.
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
use crate::svg_elements::SVG_NS;
use crate::{Error, Warning};

/// Whether the bytes may hold an SVG text element (`<text` somewhere): a
/// quick test for callers that have not parsed the XML.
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

/// The font database `fonts` asks for (built once per process for each
/// distinct `FontOptions`): what text is laid out with, e.g. to list its
/// faces and generic families.
pub fn font_database(fonts: &FontOptions) -> Arc<usvg::fontdb::Database> {
    load_font_database(fonts).0
}

/// [`font_database`], and how many faces it had to load now (0 when it was
/// ready) in what time.
fn load_font_database(fonts: &FontOptions) -> (Arc<usvg::fontdb::Database>, usize, Duration) {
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
        let (db, n, t) = load_font_database(&options.fonts);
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

/// [`parse_svg`], with the warnings of the parse (text without a matching
/// font, images not loaded, unknown elements, anything else usvg logged).
pub fn parse_svg_with_warnings(
    data: &[u8],
    options: &Options,
) -> Result<(usvg::Tree, Vec<Warning>), Error> {
    parse(data, options).map(|p| (p.tree, p.warnings))
}

/// What a parse gave, with the figures of [`crate::RenderStats`] it fills.
pub(crate) struct Parsed {
    pub tree: usvg::Tree,
    pub warnings: Vec<Warning>,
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
    if let Some(format) = crate::sniff::foreign_format(data) {
        return Err(Error::Parse(format!("not an SVG ({format} data)")));
    }
    let t = Instant::now();
    let mut parsed = match options.parse_timeout {
        None => parse_here(data, options)?,
        Some(limit) => parse_with_timeout(data.to_vec(), options.clone(), limit)?,
    };
    parsed.took = t.elapsed();
    Ok(parsed)
}

/// The XML options usvg's own `Tree::from_str` parses with.
fn xml_options<'a>() -> usvg::roxmltree::ParsingOptions<'a> {
    usvg::roxmltree::ParsingOptions {
        allow_dtd: true,
        ..usvg::roxmltree::ParsingOptions::default()
    }
}

/// Parses on the calling thread, catching what usvg logs.
fn parse_here(data: &[u8], options: &Options) -> Result<Parsed, Error> {
    let unzipped;
    let bytes = if data.starts_with(&[0x1f, 0x8b]) {
        unzipped = usvg::decompress_svgz(data).map_err(|e| Error::Parse(e.to_string()))?;
        if let Some(format) = crate::sniff::foreign_format(&unzipped) {
            return Err(Error::Parse(format!(
                "not an SVG ({format} data, gzip-compressed)"
            )));
        }
        &unzipped[..]
    } else {
        data
    };
    let text = std::str::from_utf8(bytes)
        .map_err(|_| Error::Parse(usvg::Error::NotAnUtf8Str.to_string()))?;
    let (doc, mut records) = crate::log_capture::capture(|| {
        usvg::roxmltree::Document::parse_with_options(text, xml_options())
    });
    let doc = doc.map_err(|e| Error::Parse(usvg::Error::ParsingFailed(e).to_string()))?;
    let has_text = doc.descendants().any(|n| n.has_tag_name((SVG_NS, "text")));
    let unknown = crate::svg_elements::unknown_elements(&doc);
    // Outside the capture: see the module docs on font loading.
    let (opt, fonts_loaded, font_load) = usvg_options(options, has_text);
    // usvg 0.50 can panic on hostile input (an unwrap in its filter
    // region code, found by the fuzz test): that is a parse error of the
    // file here, never a panic of the caller.
    let (tree, more) = crate::log_capture::capture(|| {
        std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            usvg::Tree::from_xmltree(&doc, &opt)
        }))
    });
    records.extend(more);
    let tree = tree
        .map_err(|_| Error::Parse("the SVG parser (usvg) failed on this file".into()))?
        .map_err(|e| Error::Parse(e.to_string()))?;
    Ok(Parsed {
        tree,
        warnings: crate::warnings::collect(unknown, &records),
        took: Duration::ZERO,
        fonts_loaded,
        font_load,
    })
}

/// Parses on its own thread, giving up after `limit`.
fn parse_with_timeout(data: Vec<u8>, options: Options, limit: Duration) -> Result<Parsed, Error> {
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::Builder::new()
        .name("strokex-parse".into())
        .spawn(move || {
            // The receiver may have given up; then nobody needs the tree.
            let _ = tx.send(parse_here(&data, &options));
        })
        .map_err(|e| Error::Parse(format!("cannot start the parser thread: {e}")))?;
    match rx.recv_timeout(limit) {
        Ok(result) => result,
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
    fn other_formats_are_named() {
        let png = crate::encode_png(1, 1, &[0, 0, 0, 0]);
        let e = parse(&png, &Options::default()).err().unwrap();
        assert_eq!(e.to_string(), "not an SVG (PNG data)");
        // The same PNG inside gzip, as an SVGZ would be.
        let mut gz = Vec::new();
        {
            use std::io::Write as _;
            let mut enc = flate2_like_gzip(&mut gz);
            enc.write_all(&png).unwrap();
        }
        let e = parse(&gz, &Options::default()).err().unwrap();
        assert_eq!(e.to_string(), "not an SVG (PNG data, gzip-compressed)");
    }

    /// A gzip stream of stored (uncompressed) deflate blocks, written by
    /// hand (RFC 1952 header and trailer, RFC 1951 stored blocks), so the
    /// test needs no compressor.
    fn flate2_like_gzip(out: &mut Vec<u8>) -> GzipStored<'_> {
        GzipStored {
            out,
            data: Vec::new(),
        }
    }

    struct GzipStored<'a> {
        out: &'a mut Vec<u8>,
        data: Vec<u8>,
    }

    impl std::io::Write for GzipStored<'_> {
        fn write(&mut self, b: &[u8]) -> std::io::Result<usize> {
            self.data.extend_from_slice(b);
            Ok(b.len())
        }
        fn flush(&mut self) -> std::io::Result<()> {
            Ok(())
        }
    }

    impl Drop for GzipStored<'_> {
        fn drop(&mut self) {
            let d = &self.data;
            self.out
                .extend_from_slice(&[0x1f, 0x8b, 8, 0, 0, 0, 0, 0, 0, 255]);
            let chunks: Vec<&[u8]> = if d.is_empty() {
                vec![&[]]
            } else {
                d.chunks(65535).collect()
            };
            for (i, c) in chunks.iter().enumerate() {
                self.out.push(u8::from(i + 1 == chunks.len()));
                let n = c.len() as u16;
                self.out.extend_from_slice(&n.to_le_bytes());
                self.out.extend_from_slice(&(!n).to_le_bytes());
                self.out.extend_from_slice(c);
            }
            self.out.extend_from_slice(&crc32(d).to_le_bytes());
            self.out.extend_from_slice(&(d.len() as u32).to_le_bytes());
        }
    }

    /// CRC-32 (ISO 3309, reflected polynomial 0xEDB88320), bit by bit.
    fn crc32(d: &[u8]) -> u32 {
        let mut c = !0u32;
        for &b in d {
            c ^= u32::from(b);
            for _ in 0..8 {
                c = if c & 1 != 0 {
                    (c >> 1) ^ 0xEDB8_8320
                } else {
                    c >> 1
                };
            }
        }
        !c
    }

    #[test]
    fn svgz_with_prefixed_elements_parses() {
        let svg = br#"<s:svg xmlns:s="http://www.w3.org/2000/svg" width="10" height="10"><s:rect width="5" height="5"/></s:svg>"#;
        let mut gz = Vec::new();
        {
            use std::io::Write as _;
            flate2_like_gzip(&mut gz).write_all(svg).unwrap();
        }
        let p = parse(&gz, &Options::default()).unwrap();
        assert_eq!(p.tree.root().children().len(), 1);
        assert!(p.warnings.is_empty());
    }

    #[test]
    fn unknown_elements_are_warned_about() {
        let svg = br#"<svg xmlns="http://www.w3.org/2000/svg" width="10" height="10"><rectt/><rect width="5" height="5"/></svg>"#;
        let p = parse(svg, &Options::default()).unwrap();
        assert_eq!(p.warnings, [Warning::UnknownElement("rectt".into())]);
    }

    /// dpi, languages and the rendering hints reach usvg.
    #[test]
    fn options_reach_usvg() {
        let svg = br#"<svg xmlns="http://www.w3.org/2000/svg" width="1in" height="1in"><switch><rect systemLanguage="ru" width="5" height="5"/><circle r="2"/></switch></svg>"#;
        let opts = Options {
            dpi: 300.0,
            languages: Some(vec!["ru".into()]),
            shape_rendering: usvg::ShapeRendering::CrispEdges,
            ..Options::default()
        };
        let tree = parse(svg, &opts).unwrap().tree;
        assert_eq!(tree.size().width(), 300.0);
        fn first_path(g: &usvg::Group) -> Option<&usvg::Path> {
            g.children().iter().find_map(|n| match n {
                usvg::Node::Path(p) => Some(&**p),
                usvg::Node::Group(g) => first_path(g),
                _ => None,
            })
        }
        let p = first_path(tree.root()).expect("a path");
        // The rect (5 wide), not the circle, and crisp edges.
        assert_eq!(p.bounding_box().map(|b| b.width()), Some(5.0));
        assert_eq!(p.rendering_mode(), usvg::ShapeRendering::CrispEdges);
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
