//! Helpers for `resvg_compare`: rendering one SVG with resvg/tiny-skia and
//! with the strokex CPU pipeline at the same size, and the per-file
//! difference figures. Shared by several test binaries, each using part.
#![allow(dead_code)]

use std::path::{Path, PathBuf};

use strokex_encode::{encode, EncodeOptions, Encoding, Transform};
use strokex_raster::render;
use strokex_stroke::expand_cpu;

/// Flattening tolerance of the strokex pipeline, in output pixels: what
/// `strokex render` uses by default.
pub const TOL: f32 = strokex_stroke::DEFAULT_TOLERANCE;

/// The workspace root.
pub fn workspace() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .canonicalize()
        .unwrap()
}

/// Every `.svg` below `dir`, sorted by path.
pub fn svgs(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(rd) = std::fs::read_dir(dir) else {
        return;
    };
    let mut entries: Vec<PathBuf> = rd.filter_map(|e| e.ok().map(|e| e.path())).collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            svgs(&p, out);
        } else if p.extension().is_some_and(|e| e == "svg") {
            out.push(p);
        }
    }
}

/// How the output size is chosen.
#[derive(Clone, Copy, Debug)]
pub enum Sizing {
    /// The SVG's own size (rounded up to whole pixels).
    Own,
    /// This width, the height by aspect ratio rounded up (resvg's harness:
    /// `IntSize::scale_to_width`).
    Width(u32),
}

/// Un-premultiplied RGBA8 image.
#[derive(Clone, Debug)]
pub struct Rgba {
    pub width: u32,
    pub height: u32,
    pub data: Vec<u8>,
}

/// The two renders of one file.
#[derive(Debug)]
pub struct Pair {
    /// resvg/tiny-skia.
    pub expected: Rgba,
    /// strokex CPU.
    pub actual: Rgba,
    /// `Encoding::unsupported` and `Rendered::warnings`, sorted and unique.
    pub warnings: Vec<&'static str>,
}

/// Difference figures of one file.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Diff {
    /// Pixels whose largest channel difference is above 1.
    pub over1: usize,
    /// Pixels whose largest channel difference is above 16.
    pub over16: usize,
    /// Mean absolute channel difference over all channels of the compared
    /// pixels.
    pub mean: f64,
    /// Pixels not transparent in both images.
    pub compared: usize,
    /// Pixels off by more than 16 outside the anti-aliasing band: not on
    /// an edge of both images (see [`edge_mask`]).
    pub interior16: usize,
}

/// Parse `svg` with an empty font database (text renders nothing in either
/// renderer, so the figures do not depend on this machine's fonts); relative
/// references resolve against its folder.
pub fn parse_svg(svg: &Path) -> Result<usvg::Tree, String> {
    let data = std::fs::read(svg).map_err(|e| format!("read: {e}"))?;
    let opt = usvg::Options {
        resources_dir: std::fs::canonicalize(svg)
            .ok()
            .and_then(|p| p.parent().map(Path::to_path_buf)),
        ..usvg::Options::default()
    };
    let tree = usvg::Tree::from_data(&data, &opt).map_err(|e| format!("usvg: {e}"))?;
    Ok(tree)
}

/// The strokex side of a comparison: the CPU twins, or the GPU stroker and
/// rasterizer (what `strokex render --backend gpu` runs).
#[derive(Clone, Copy, Debug)]
pub enum Backend<'a> {
    Cpu,
    Gpu(
        &'a strokex_stroke::gpu::expand::GpuStroker,
        &'a strokex_raster::gpu::GpuRasterizer,
    ),
}

/// Parse `svg` ([`parse_svg`]) and render it with both renderers at the
/// same size, strokex with its CPU twins.
pub fn render_pair(svg: &Path, sizing: Sizing) -> Result<Pair, String> {
    render_pair_with(svg, sizing, Backend::Cpu)
}

/// [`render_pair`] with strokex on `backend`.
pub fn render_pair_with(svg: &Path, sizing: Sizing, backend: Backend) -> Result<Pair, String> {
    let tree = parse_svg(svg)?;
    let size = tree.size();
    let (w, h) = match sizing {
        Sizing::Own => {
            let o = EncodeOptions::for_tree(&tree);
            (o.width, o.height)
        }
        Sizing::Width(w) => {
            let s = size.to_int_size();
            let s = s
                .scale_to_width(w)
                .ok_or_else(|| format!("cannot scale {}x{} to width {w}", s.width(), s.height()))?;
            (s.width(), s.height())
        }
    };
    let (sx, sy) = match sizing {
        Sizing::Own => (1.0, 1.0),
        Sizing::Width(_) => (w as f32 / size.width(), h as f32 / size.height()),
    };

    let mut pixmap =
        tiny_skia::Pixmap::new(w, h).ok_or_else(|| format!("cannot allocate {w}x{h} pixmap"))?;
    resvg::render(
        &tree,
        tiny_skia::Transform::from_scale(sx, sy),
        &mut pixmap.as_mut(),
    );
    let expected = Rgba {
        width: w,
        height: h,
        data: pixmap.take_demultiplied(),
    };

    let opts = EncodeOptions {
        width: w,
        height: h,
        root_transform: Transform([sx, 0.0, 0.0, sy, 0.0, 0.0]),
    };
    let enc = encode(&tree, &opts).map_err(|e| format!("strokex encode: {e}"))?;
    let r = match backend {
        Backend::Cpu => {
            let soup = expand_cpu(&enc, TOL).map_err(|e| format!("strokex stroke: {e}"))?;
            render(&enc, &soup, |e: &Encoding| expand_cpu(e, TOL), None)
                .map_err(|e| format!("strokex raster: {e}"))?
        }
        Backend::Gpu(stroker, raster) => {
            let opts = strokex_stroke::ExpandOptions {
                tol: TOL,
                max_lines: strokex_stroke::MAX_LINES,
            };
            let expand = |e: &Encoding| stroker.expand(e, &opts);
            let soup = expand(&enc).map_err(|e| format!("strokex GPU stroke: {e}"))?;
            raster
                .render(stroker.gpu(), &enc, &soup, expand, None)
                .map_err(|e| format!("strokex GPU raster: {e}"))?
                .0
        }
    };
    if (r.image.width, r.image.height) != (w, h) {
        return Err(format!(
            "strokex rendered {}x{}, expected {w}x{h}",
            r.image.width, r.image.height
        ));
    }
    let mut warnings: Vec<&'static str> = enc.unsupported.clone();
    warnings.extend(r.warnings.iter().copied());
    warnings.sort_unstable();
    warnings.dedup();
    Ok(Pair {
        expected,
        actual: Rgba {
            width: w,
            height: h,
            data: r.image.rgba,
        },
        warnings,
    })
}

fn max_channel_diff(a: &[u8], b: &[u8]) -> u8 {
    a.iter()
        .zip(b)
        .map(|(x, y)| x.abs_diff(*y))
        .max()
        .unwrap_or(0)
}

fn ignored(a: &[u8], b: &[u8]) -> bool {
    a[3] == 0 && b[3] == 0
}

/// Pixels on an edge of `img`: some pixel of the 3 x 3 neighbourhood
/// (clamped at the border) differs from the pixel by more than 16 in some
/// channel. Everywhere else the image is locally flat: the inside of a
/// fill, stroke or gradient, or the background. (A gradient steeper than
/// 16 levels per pixel counts as edge everywhere; none of the test files
/// has one that steep over a large area.)
pub fn edge_mask(img: &Rgba) -> Vec<bool> {
    let (w, h) = (img.width as i64, img.height as i64);
    let at = |x: i64, y: i64| {
        let i = 4 * (y.clamp(0, h - 1) * w + x.clamp(0, w - 1)) as usize;
        &img.data[i..i + 4]
    };
    let mut m = vec![false; (w * h) as usize];
    for y in 0..h {
        for x in 0..w {
            let p = at(x, y);
            m[(y * w + x) as usize] = (-1..=1)
                .flat_map(|dy| (-1..=1).map(move |dx| (dx, dy)))
                .any(|(dx, dy)| max_channel_diff(p, at(x + dx, y + dy)) > 16);
        }
    }
    m
}

/// The figures for two images of the same size. Pixels transparent in both
/// are ignored, as resvg's harness does.
pub fn diff(expected: &Rgba, actual: &Rgba) -> Diff {
    assert_eq!(
        (expected.width, expected.height),
        (actual.width, actual.height)
    );
    let mut d = Diff::default();
    let mut sum = 0u64;
    let (ee, ea) = (edge_mask(expected), edge_mask(actual));
    for (i, (a, b)) in expected
        .data
        .chunks(4)
        .zip(actual.data.chunks(4))
        .enumerate()
    {
        if ignored(a, b) {
            continue;
        }
        d.compared += 1;
        sum += a
            .iter()
            .zip(b)
            .map(|(x, y)| u64::from(x.abs_diff(*y)))
            .sum::<u64>();
        let m = max_channel_diff(a, b);
        if m > 1 {
            d.over1 += 1;
        }
        if m > 16 {
            d.over16 += 1;
            if !(ee[i] && ea[i]) {
                d.interior16 += 1;
            }
        }
    }
    if d.compared > 0 {
        let mean = sum as f64 / (4 * d.compared) as f64;
        d.mean = (mean * 1000.0).round() / 1000.0;
    }
    d
}

/// expected | diff | actual side by side. The diff panel is white where the
/// pixels agree or are ignored, red with intensity by the largest channel
/// difference otherwise (pure red above 16).
pub fn side_by_side(expected: &Rgba, actual: &Rgba) -> image::RgbaImage {
    let (w, h) = (expected.width, expected.height);
    let mut out = image::RgbaImage::new(3 * w, h);
    for y in 0..h {
        for x in 0..w {
            let i = 4 * (y * w + x) as usize;
            let a = &expected.data[i..i + 4];
            let b = &actual.data[i..i + 4];
            out.put_pixel(x, y, image::Rgba([a[0], a[1], a[2], a[3]]));
            out.put_pixel(2 * w + x, y, image::Rgba([b[0], b[1], b[2], b[3]]));
            let d = if ignored(a, b) {
                0
            } else {
                max_channel_diff(a, b)
            };
            let px = if d > 16 {
                [255, 0, 0, 255]
            } else {
                let g = 255 - (u16::from(d) * 15).min(255) as u8;
                [255, g, g, 255]
            };
            out.put_pixel(w + x, y, image::Rgba(px));
        }
    }
    out
}
