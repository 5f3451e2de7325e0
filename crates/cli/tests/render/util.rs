//! Helpers of the render tests: rendering one SVG with resvg/tiny-skia and
//! with strokex (the library, on either backend) at the same size, and the
//! per-file difference figures.

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use strokex_encode::{encode, EncodeOptions, Transform};

/// Flattening tolerance of the strokex pipeline, in output pixels: what
/// `strokex render` uses by default.
pub const TOL: f32 = strokex::DEFAULT_TOLERANCE;

/// The workspace root.
pub fn workspace() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .canonicalize()
        .unwrap()
}

/// The renderer every test of this binary shares, so that the GPU device
/// and its pipelines are made once.
pub fn renderer() -> &'static strokex::Renderer {
    static R: OnceLock<strokex::Renderer> = OnceLock::new();
    R.get_or_init(strokex::Renderer::new)
}

/// Whether the GPU backend can run here: the shared renderer's device for
/// `Backend::Gpu` is made (any adapter, lavapipe included). Without an
/// adapter the calling test says it skipped and why, or fails under
/// `STROKEX_REQUIRE_GPU=1`; an adapter whose device cannot be made fails it
/// either way (`strokex_gpu::test_support`'s policy).
pub fn gpu_or_skip() -> bool {
    use strokex_gpu::test_support::{require_gpu, REQUIRE_GPU_ENV};
    match renderer().prepare(strokex::Backend::Gpu) {
        Ok(adapter) => {
            eprintln!("GPU test runs on: {}", adapter.unwrap_or_default());
            true
        }
        Err(strokex::Error::NoAdapter(why)) if !require_gpu() => {
            let msg = format!(
                "skipped: no wgpu adapter ({why}); set {REQUIRE_GPU_ENV}=1 to make this a failure"
            );
            println!("{msg}");
            eprintln!("{msg}");
            false
        }
        Err(e) => panic!("the GPU backend cannot run ({e}) and {REQUIRE_GPU_ENV}=1 requires it"),
    }
}

/// The library's options for a test render on `backend` at [`TOL`].
pub fn options(backend: Backend) -> strokex::Options {
    strokex::Options {
        tolerance: TOL,
        backend: match backend {
            Backend::Cpu => strokex::Backend::Cpu,
            Backend::Gpu => strokex::Backend::Gpu,
        },
        ..strokex::Options::default()
    }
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
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Backend {
    Cpu,
    Gpu,
}

/// Parse `svg` ([`parse_svg`]) and render it with both renderers at the
/// same size, strokex with its CPU twins.
pub fn render_pair(svg: &Path, sizing: Sizing) -> Result<Pair, String> {
    render_pair_with(svg, sizing, Backend::Cpu)
}

/// [`render_pair`] with strokex on `backend`.
pub fn render_pair_with(svg: &Path, sizing: Sizing, backend: Backend) -> Result<Pair, String> {
    render_pair_aa(svg, sizing, backend, strokex::AntiAlias::Exact)
}

/// [`render_pair_with`] with strokex's anti-aliasing `aa`.
pub fn render_pair_aa(
    svg: &Path,
    sizing: Sizing,
    backend: Backend,
    aa: strokex::AntiAlias,
) -> Result<Pair, String> {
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
        anti_aliased: aa.coverage(),
    };
    let enc = encode(&tree, &opts).map_err(|e| format!("strokex encode: {e}"))?;
    let img = renderer()
        .render_encoding(
            &enc,
            &strokex::Options {
                anti_alias: aa,
                ..options(backend)
            },
        )
        .map_err(|e| format!("strokex: {e}"))?;
    if (img.width(), img.height()) != (w, h) {
        return Err(format!(
            "strokex rendered {}x{}, expected {w}x{h}",
            img.width(),
            img.height()
        ));
    }
    let mut warnings: Vec<&'static str> = Vec::new();
    for warning in img.warnings() {
        if let strokex::Warning::NotDrawn(what) = warning {
            warnings.extend(what.iter().copied());
        }
    }
    Ok(Pair {
        expected,
        actual: Rgba {
            width: w,
            height: h,
            data: img.pixels().to_vec(),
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
