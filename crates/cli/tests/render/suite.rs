//! resvg's regression suite (`../shared/resvg-suite/tests`, 1397 files
//! with resvg's reference PNGs), rendered by strokex (either backend) or
//! resvg 0.50 and judged by the suite README's rule.
//!
//! As resvg's harness renders it: width 300 (the reference PNG's width;
//! height by aspect, `IntSize::scale_to_width`, with the scale of each axis
//! from the rounded size), only the fonts in `resvg-suite/fonts`, with the
//! generic families mapped as its README says (serif = Noto Serif,
//! sans-serif = Noto Sans, monospace = Noto Mono, cursive = Yellowtail,
//! fantasy = Sedgwick Ave Display), relative references against the file's
//! folder. A file passes when at most 1 % of its pixels differ from the
//! reference by more than 16 in some channel (un-premultiplied RGBA8;
//! pixels transparent in both never differ); a file usvg refuses passes
//! when its reference is transparent (resvg's harness renders nothing for
//! it). (The filter crate's own suite test is stricter: 1 % of the pixels
//! not transparent in both.)
//!
//! Shared by the `suite` test of this binary and by the `suite` example
//! (`cargo run --release -p strokex --example suite`), which prints the
//! per-folder table of BENCHMARKS.md.

#![allow(dead_code)]

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// The suite's folder next to the workspace, if there.
pub fn suite_root() -> Option<PathBuf> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/resvg-suite");
    root.join("tests")
        .is_dir()
        .then(|| root.canonicalize().unwrap())
}

/// Who renders.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Renderer {
    /// strokex on a backend, with exact-area or resvg-like anti-aliasing.
    Strokex(strokex::Backend, strokex::AntiAlias),
    Resvg,
}

/// Every `*.svg` under `dir`, sorted.
pub fn svgs(dir: &Path) -> Vec<PathBuf> {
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

/// The library options resvg's harness corresponds to, for `svg`.
pub fn options(root: &Path, svg: &Path, backend: strokex::Backend) -> strokex::Options {
    let fonts = strokex::FontOptions {
        system_fonts: false,
        font_dirs: vec![root.join("fonts")],
        serif: Some("Noto Serif".into()),
        sans_serif: Some("Noto Sans".into()),
        monospace: Some("Noto Mono".into()),
        cursive: Some("Yellowtail".into()),
        fantasy: Some("Sedgwick Ave Display".into()),
        ..strokex::FontOptions::default()
    };
    strokex::Options {
        backend,
        fonts,
        resources_dir: svg.parent().map(Path::to_path_buf),
        ..strokex::Options::default()
    }
}

/// Un-premultiplied RGBA8.
#[derive(Clone, Debug)]
pub struct Rgba {
    pub width: u32,
    pub height: u32,
    pub data: Vec<u8>,
}

fn load_png(p: &Path) -> Option<Rgba> {
    let img = image::open(p).ok()?.to_rgba8();
    Some(Rgba {
        width: img.width(),
        height: img.height(),
        data: img.into_raw(),
    })
}

/// Pixels off by more than 16 in some channel, and pixels compared (not
/// transparent in both); `None` for different sizes.
pub fn compare(a: &Rgba, b: &Rgba) -> Option<(u64, u64)> {
    if (a.width, a.height) != (b.width, b.height) {
        return None;
    }
    let (mut over, mut compared) = (0, 0);
    for (p, q) in a.data.chunks_exact(4).zip(b.data.chunks_exact(4)) {
        if p[3] == 0 && q[3] == 0 {
            continue;
        }
        compared += 1;
        if p.iter().zip(q).any(|(x, y)| x.abs_diff(*y) > 16) {
            over += 1;
        }
    }
    Some((over, compared))
}

/// What became of one file.
#[derive(Clone, Debug)]
pub struct Outcome {
    /// The file's folder relative to `tests/` (`masking/mask`).
    pub folder: String,
    pub file: String,
    pub passed: bool,
    /// Why not (or the figures), for listings.
    pub note: String,
    /// The image, when one was rendered (for cross-backend checks).
    pub image: Option<Rgba>,
}

/// Renders one file with `who` and judges it against its reference.
pub fn evaluate(root: &Path, svg: &Path, who: Renderer, keep_image: bool) -> Outcome {
    let tests = root.join("tests");
    let rel = svg.strip_prefix(&tests).unwrap_or(svg);
    let mut o = Outcome {
        folder: rel
            .parent()
            .map(|p| p.to_string_lossy().into_owned())
            .unwrap_or_default(),
        file: rel
            .file_name()
            .map(|f| f.to_string_lossy().into_owned())
            .unwrap_or_default(),
        passed: false,
        note: String::new(),
        image: None,
    };
    let Some(reference) = load_png(&svg.with_extension("png")) else {
        o.note = "no reference PNG".into();
        return o;
    };
    let opts = options(root, svg, strokex::Backend::Cpu);
    let data = match std::fs::read(svg) {
        Ok(d) => d,
        Err(e) => {
            o.note = format!("read: {e}");
            return o;
        }
    };
    let tree = match strokex::parse_svg(&data, &opts) {
        Ok(t) => t,
        Err(e) => {
            o.passed = reference.data.chunks_exact(4).all(|p| p[3] == 0);
            o.note = format!("parse: {e}");
            return o;
        }
    };
    let Some(size) = tree.size().to_int_size().scale_to_width(reference.width) else {
        o.note = "cannot size".into();
        return o;
    };
    let (w, h) = (size.width(), size.height());
    let (sx, sy) = (
        w as f32 / tree.size().width(),
        h as f32 / tree.size().height(),
    );
    let image = match who {
        Renderer::Resvg => {
            let Some(mut pixmap) = tiny_skia::Pixmap::new(w, h) else {
                o.note = "cannot allocate".into();
                return o;
            };
            resvg::render(
                &tree,
                tiny_skia::Transform::from_scale(sx, sy),
                &mut pixmap.as_mut(),
            );
            Rgba {
                width: w,
                height: h,
                data: pixmap.take_demultiplied(),
            }
        }
        Renderer::Strokex(backend, anti_alias) => {
            let enc = strokex_encode::EncodeOptions {
                width: w,
                height: h,
                root_transform: strokex_encode::Transform([sx, 0.0, 0.0, sy, 0.0, 0.0]),
                anti_aliased: anti_alias.coverage(),
            };
            let opts = strokex::Options {
                anti_alias,
                ..options(root, svg, backend)
            };
            let rendered = strokex_encode::encode(&tree, &enc)
                .map_err(strokex::Error::from)
                .and_then(|e| shared_renderer().render_encoding(&e, &opts));
            match rendered {
                Ok(img) => Rgba {
                    width: img.width(),
                    height: img.height(),
                    data: img.pixels().to_vec(),
                },
                Err(e) => {
                    o.note = format!("strokex: {e}");
                    return o;
                }
            }
        }
    };
    match compare(&image, &reference) {
        Some((over, n)) => {
            // "At most 1 % of a file's pixels": of all its pixels.
            let all = u64::from(w) * u64::from(h);
            o.passed = over * 100 <= all;
            o.note = format!("{over} of {all} px off by > 16 ({n} not transparent in both)");
        }
        None => o.note = "size differs from the reference".into(),
    }
    if keep_image {
        o.image = Some(image);
    }
    o
}

/// One renderer for every file, so the GPU device is made once.
pub fn shared_renderer() -> &'static strokex::Renderer {
    static R: std::sync::OnceLock<strokex::Renderer> = std::sync::OnceLock::new();
    R.get_or_init(strokex::Renderer::new)
}

/// Pass counts per folder: (files, passed).
pub fn tally(outcomes: &[Outcome]) -> BTreeMap<String, (usize, usize)> {
    let mut t: BTreeMap<String, (usize, usize)> = BTreeMap::new();
    for o in outcomes {
        let e = t.entry(o.folder.clone()).or_default();
        e.0 += 1;
        e.1 += usize::from(o.passed);
    }
    t
}
