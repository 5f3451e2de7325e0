//! The GPU rasterizer (`shaders/bin.wgsl`, `shaders/fine.wgsl`) against its
//! CPU twin, from the same line soup, on every SVG of `testdata/` and on
//! the shared corpus (the Nehab files, the tiger and every third of
//! resvg's tests: lavapipe's cost; `corpus_gpu_against_resvg` renders all of
//! them on the GPU), clips and gradients included.
//!
//! What must hold, per file:
//!
//! * the two images have the same size and the same warnings;
//! * every channel of every pixel within 1 of the CPU's, except for at most
//!   0.1 % of the pixels (testdata: none at all). The two run the same
//!   expressions in the same order; the device's division and square root
//!   are not correctly rounded (WGSL allows 2.5 ulp), so a cut point or a
//!   gradient parameter may differ in its last bit, and where that value
//!   sits on a rounding boundary (an 8-bit step, a repeat seam, the edge
//!   of a radial cone) the pixel flips. The test prints the worst files.
//!
//! And: the GPU output is byte-identical from run to run (pieces reach
//! their tiles in atomic order; the fixed-point sums make that order
//! irrelevant), errors are the CPU's, and a scene deeper than the GPU's
//! layer stack is refused with `DeviceLimit` rather than drawn wrong.
//!
//! Runs on lavapipe in CI; without any wgpu adapter it says it skipped
//! (a failure under `STROKEX_REQUIRE_GPU=1`).

use std::path::{Path, PathBuf};

use crate::util::{parse_svg, svgs, workspace, TOL};
use strokex_encode::{encode, EncodeOptions, Encoding};
use strokex_gpu::test_support::gpu_or_skip;
use strokex_raster::gpu::GpuRasterizer;
use strokex_raster::{render, LineSeg, RasterError};
use strokex_stroke::expand_cpu;

#[derive(Debug, Default)]
struct Tally {
    files: usize,
    pixels: u64,
    /// Pixels with some channel more than 1 apart.
    over_1: u64,
    /// Pixels not bit-identical.
    differ: u64,
    worst: Vec<(f64, String)>,
    failures: Vec<String>,
}

fn compare_file(gpu: &strokex_gpu::Gpu, r: &GpuRasterizer, f: &Path, strict: bool, t: &mut Tally) {
    let Ok(tree) = parse_svg(f) else {
        return; // the corpus holds files usvg rejects on purpose
    };
    let Ok(enc) = encode(&tree, &EncodeOptions::for_tree(&tree)) else {
        return;
    };
    let Ok(soup) = expand_cpu(&enc, TOL) else {
        return;
    };
    let what = f.display().to_string();
    let cpu = render(&enc, &soup, Some([255, 255, 255, 255]));
    let gpu_r = r.render(gpu, &enc, &soup, Some([255, 255, 255, 255]));
    let (cpu, gpu_img) = match (cpu, gpu_r) {
        (Ok(c), Ok((g, _))) => (c, g),
        (Err(c), Err(g)) if c == g => return,
        (c, g) => {
            t.failures
                .push(format!("{what}: CPU {:?} but GPU {:?}", c.err(), g.err()));
            return;
        }
    };
    t.files += 1;
    if cpu.warnings != gpu_img.warnings
        || (cpu.image.width, cpu.image.height) != (gpu_img.image.width, gpu_img.image.height)
    {
        t.failures.push(format!("{what}: size or warnings differ"));
        return;
    }
    let n = u64::from(cpu.image.width) * u64::from(cpu.image.height);
    let mut over = 0u64;
    let mut max = 0u8;
    for (a, b) in cpu.image.rgba.chunks(4).zip(gpu_img.image.rgba.chunks(4)) {
        let d = a
            .iter()
            .zip(b)
            .map(|(x, y)| x.abs_diff(*y))
            .max()
            .unwrap_or(0);
        max = max.max(d);
        if d > 0 {
            t.differ += 1;
        }
        if d > 1 {
            over += 1;
        }
    }
    t.pixels += n;
    t.over_1 += over;
    let share = if n == 0 { 0.0 } else { over as f64 / n as f64 };
    if over > 0 {
        t.worst.push((
            share,
            format!("{what}: {over} of {n} pixels > 1 (max {max})"),
        ));
    }
    let allowed = if strict { 0 } else { n / 1000 };
    if over > allowed {
        t.failures.push(format!(
            "{what}: {over} of {n} pixels differ by more than 1 (max {max}), allowed {allowed}"
        ));
    }
}

fn run(files: &[PathBuf], strict: bool, name: &str) {
    let Some(gpu) = gpu_or_skip() else {
        return;
    };
    let r = GpuRasterizer::new(&gpu).expect("GPU rasterizer pipelines");
    let mut t = Tally::default();
    for f in files {
        compare_file(&gpu, &r, f, strict, &mut t);
    }
    t.worst.sort_by(|a, b| b.0.total_cmp(&a.0));
    eprintln!(
        "{name}: {} files, {} pixels, {} differ at all, {} by more than 1",
        t.files, t.pixels, t.differ, t.over_1
    );
    for (_, w) in t.worst.iter().take(10) {
        eprintln!("  {w}");
    }
    assert!(t.files > 0, "{name}: no file rendered");
    assert!(t.failures.is_empty(), "{name}:\n{}", t.failures.join("\n"));
}

#[test]
fn gpu_raster_matches_cpu_on_testdata() {
    let mut files = Vec::new();
    svgs(&workspace().join("testdata"), &mut files);
    assert!(files.len() > 20, "testdata has {} SVGs", files.len());
    run(&files, true, "testdata");
}

#[test]
fn gpu_raster_matches_cpu_on_the_shared_corpus() {
    let corpus = workspace().join("../shared/corpus");
    if !corpus.is_dir() {
        eprintln!(
            "SKIPPED: {} is absent; the corpus comparison did not run",
            corpus.display()
        );
        return;
    }
    let mut files = Vec::new();
    svgs(&corpus, &mut files);
    // lavapipe draws a corpus file in about half a second, and
    // `corpus_gpu_against_resvg` already renders every one of them on the
    // GPU backend: here the Nehab files and the tiger, and every third of
    // the rest, keep the byte comparison within CI's time.
    let files: Vec<PathBuf> = files
        .into_iter()
        .enumerate()
        .filter(|(i, f)| {
            i % 3 == 0 || f.to_string_lossy().contains("nehab") || f.ends_with("tiger.svg")
        })
        .map(|(_, f)| f)
        .collect();
    run(&files, false, "corpus");
}

fn square(x0: f32, y0: f32, x1: f32, y1: f32) -> Vec<LineSeg> {
    strokex_raster::polygon(&[[x0, y0], [x1, y0], [x1, y1], [x0, y1]])
}

fn scene(svg: &str) -> Encoding {
    let tree = usvg::Tree::from_str(svg, &usvg::Options::default()).unwrap();
    encode(&tree, &EncodeOptions::for_tree(&tree)).unwrap()
}

#[test]
fn gpu_output_is_byte_identical_run_to_run() {
    let Some(gpu) = gpu_or_skip() else {
        return;
    };
    let r = GpuRasterizer::new(&gpu).unwrap();
    // The tiger (many paths and pieces per tile: where atomic order varies
    // most) twice, each small file four times: on lavapipe the tiger's
    // renders were most of this test's 122 s in CI with four of each.
    let mut files = vec![(workspace().join("../shared/corpus/tiger.svg"), 1)];
    files.retain(|(f, _)| f.is_file());
    let mut dir = Vec::new();
    svgs(&workspace().join("testdata/stroke"), &mut dir);
    files.extend(dir.into_iter().take(6).map(|f| (f, 3)));
    for (f, repeats) in files {
        let tree = parse_svg(&f).unwrap();
        let enc = encode(&tree, &EncodeOptions::for_tree(&tree)).unwrap();
        let soup = expand_cpu(&enc, TOL).unwrap();
        let first = r.render(&gpu, &enc, &soup, None).unwrap().0.image;
        for _ in 0..repeats {
            let again = r.render(&gpu, &enc, &soup, None).unwrap().0.image;
            assert!(
                again == first,
                "{}: GPU output changed between runs",
                f.display()
            );
        }
    }
}

/// A polyline of `n` segments through seeded random points of a `w` × `w`
/// canvas (three decimals), stroked `width` wide: tiles of a thousand and
/// more pieces that cross each other in nearly every pixel.
fn dense_polyline(n: usize, seed: u64, w: u64, width: f32) -> String {
    let mut x = seed;
    let mut coord = || {
        x = x
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        let v = (x >> 33) % (w * 1000 + 1);
        format!("{}.{:03}", v / 1000, v % 1000)
    };
    let mut d = format!("M{} {}", coord(), coord());
    for _ in 0..n {
        d += &format!(" L{} {}", coord(), coord());
    }
    format!(
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{w}"><path d="{d}" fill="none" stroke="black" stroke-width="{width}"/></svg>"#
    )
}

/// Dense self-crossing strokes come out as the CPU twin's bytes, on every
/// run. On lavapipe they did not: its loops stop once an invocation has run
/// 65,535 iterations of all of them together, a pixel whose overlap fix
/// re-read the tile's 1,300 pieces at each of its slabs ran past that and
/// lost the rest of its slabs, and the workgroup's cull, whose loops held
/// barriers, then left the other invocations of the tile unresumed: whole
/// tiles transparent, which ones depending on the pieces' order (1,658
/// pixels off on the first scene before; 22, and different bytes from run
/// to run, with the cull moved to the host alone).
#[test]
fn dense_strokes_are_the_cpus_bytes_on_the_gpu() {
    let Some(gpu) = gpu_or_skip() else {
        return;
    };
    let r = GpuRasterizer::new(&gpu).unwrap();
    for (seed, width) in [(1, 0.5), (2, 1.5)] {
        let enc = scene(&dense_polyline(20_000, seed, 200, width));
        let soup = expand_cpu(&enc, TOL).unwrap();
        let cpu = render(&enc, &soup, None).unwrap();
        let (first, stats) = r.render(&gpu, &enc, &soup, None).unwrap();
        assert!(
            stats.pieces > 150_000,
            "seed {seed}: only {} pieces; the scene no longer tests dense tiles",
            stats.pieces
        );
        let off = cpu
            .image
            .rgba
            .chunks(4)
            .zip(first.image.rgba.chunks(4))
            .filter(|(a, b)| a != b)
            .count();
        assert_eq!(
            off, 0,
            "seed {seed}: {off} pixels differ from the CPU twin's"
        );
        let again = r.render(&gpu, &enc, &soup, None).unwrap().0;
        assert!(
            again.image == first.image,
            "seed {seed}: GPU output changed between runs"
        );
    }
}

/// The binning's tile-start scan against the exclusive prefix sum, past
/// the 1.9 million tiles at which one workgroup walking them all ran out of
/// lavapipe's loop budget (600 overlapping full-page rects in 1000 px, 2.3
/// million path tiles: 29,851 pixels off the CPU twin's; that scene takes
/// 400 s on lavapipe, so the scan is tested alone), and at sizes around a
/// block.
#[test]
fn tile_starts_are_the_prefix_sums_of_the_counts() {
    let Some(gpu) = gpu_or_skip() else {
        return;
    };
    let r = GpuRasterizer::new(&gpu).unwrap();
    let mut x = 7u64;
    for n in [1usize, 4095, 4096, 4097, 3_000_000] {
        let counts: Vec<u32> = (0..n)
            .map(|_| {
                x = x
                    .wrapping_mul(6_364_136_223_846_793_005)
                    .wrapping_add(1_442_695_040_888_963_407);
                ((x >> 59) as u32).saturating_sub(20)
            })
            .collect();
        let got = r.tile_starts(&gpu, &counts).unwrap();
        let mut at = 0u32;
        let want: Vec<u32> = counts
            .iter()
            .map(|&c| {
                let s = at;
                at += c;
                s
            })
            .collect();
        assert!(at > 0 || n < 4096, "{n} tiles: every count 0");
        let bad = got.iter().zip(&want).filter(|(g, w)| g != w).count();
        assert_eq!(got.len(), n);
        assert_eq!(bad, 0, "{n} tiles: {bad} starts wrong");
    }
}

#[test]
fn gpu_errors_are_the_cpus_and_deep_scenes_are_refused() {
    let Some(gpu) = gpu_or_skip() else {
        return;
    };
    let r = GpuRasterizer::new(&gpu).unwrap();
    let enc = scene(
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="40" height="40">
           <rect x="5" y="5" width="20" height="20" fill="red"/></svg>"#,
    );
    let mut bad = vec![square(5.0, 5.0, 25.0, 25.0)];
    bad[0][2].p1[0] = f32::NAN;
    let c = render(&enc, &bad, None).unwrap_err();
    let g = r.render(&gpu, &enc, &bad, None).unwrap_err();
    assert_eq!(c, g);

    // Nine nested half-transparent groups: nine layers.
    let mut svg =
        String::from(r#"<svg xmlns="http://www.w3.org/2000/svg" width="40" height="40">"#);
    for _ in 0..9 {
        svg.push_str(r#"<g opacity="0.9">"#);
    }
    svg.push_str(r#"<rect x="5" y="5" width="20" height="20" fill="red"/>"#);
    for _ in 0..9 {
        svg.push_str("</g>");
    }
    svg.push_str("</svg>");
    let enc = scene(&svg);
    let soup = expand_cpu(&enc, TOL).unwrap();
    match r.render(&gpu, &enc, &soup, None) {
        Err(RasterError::DeviceLimit(msg)) => assert!(msg.contains("layers"), "{msg}"),
        other => panic!("expected DeviceLimit, got {:?}", other.map(|_| ())),
    }
    let cpu = render(&enc, &soup, None).unwrap();
    assert!(cpu.image.pixel(15, 15)[3] > 0, "the CPU twin draws it");
}

/// A scene that draws nothing (a path with neither fill nor stroke) still
/// binds its empty buffers: the GPU renders it transparent, as the CPU
/// does, instead of failing validation.
#[test]
fn an_empty_scene_renders_on_the_gpu() {
    if !crate::util::gpu_or_skip() {
        return;
    }
    let svg = br#"<svg xmlns="http://www.w3.org/2000/svg" width="20" height="10"><path d="M1 1 L9 9 Z" fill="none"/></svg>"#;
    for backend in [strokex::Backend::Cpu, strokex::Backend::Gpu] {
        let opts = strokex::Options {
            backend,
            ..strokex::Options::default()
        };
        let img = crate::util::renderer()
            .render_svg(svg, &opts)
            .unwrap_or_else(|e| panic!("{backend:?}: {e}"));
        assert_eq!((img.width(), img.height()), (20, 10));
        assert!(
            img.pixels().iter().all(|&b| b == 0),
            "{backend:?} drew something"
        );
    }
}

/// Paths drawn without anti-aliasing (`testdata/shape-rendering`:
/// crispEdges and optimizeSpeed fills, strokes, clips and mask content):
/// the GPU's per-pixel winding at pixel centres (`shaders/shared/aliased.wgsl`)
/// gives the CPU twin's bytes exactly, from the same soup, and every pixel
/// of an aliased path is wholly painted or untouched.
#[test]
fn aliased_paths_are_the_cpus_bytes_on_the_gpu() {
    let Some(gpu) = gpu_or_skip() else {
        return;
    };
    let r = GpuRasterizer::new(&gpu).unwrap();
    let mut files = Vec::new();
    svgs(&workspace().join("testdata/shape-rendering"), &mut files);
    assert!(files.len() >= 4, "{files:?}");
    for f in &files {
        let tree = parse_svg(f).unwrap();
        let enc = encode(&tree, &EncodeOptions::for_tree(&tree)).unwrap();
        assert!(
            enc.draws
                .iter()
                .any(|d| d.coverage == strokex_encode::Coverage::Aliased),
            "{}: no aliased path",
            f.display()
        );
        let soup = expand_cpu(&enc, TOL).unwrap();
        let cpu = render(&enc, &soup, None).unwrap();
        let gpu_img = r.render(&gpu, &enc, &soup, None).unwrap().0;
        assert!(
            cpu.image == gpu_img.image,
            "{}: GPU bytes differ from the CPU twin's",
            f.display()
        );
    }
    // One aliased path alone: alpha 0 or 255 at every pixel on both.
    let enc = scene(
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="50" height="40">
           <path d="M3 4 C 40 -10, 60 30, 10 37 Z" fill-rule="evenodd"
                 stroke="black" stroke-width="3.3" shape-rendering="crispEdges"/></svg>"#,
    );
    let soup = expand_cpu(&enc, TOL).unwrap();
    let g = r.render(&gpu, &enc, &soup, None).unwrap().0.image;
    assert!(g.rgba.chunks(4).all(|p| p[3] == 0 || p[3] == 255));
    assert!(g.rgba.chunks(4).any(|p| p[3] == 255));
    assert_eq!(render(&enc, &soup, None).unwrap().image, g);
}

/// Paths covered by tiny-skia's 4 x 4 samples (`strokex_raster::sampled`,
/// `sampled_coverage` in `fine.wgsl`) on the files of `testdata/` whose
/// edges and paints that mode changes (fills, strokes, overlaps, clips,
/// masks and blended groups, crispEdges beside it): the GPU gives the CPU
/// twin's bytes exactly, and
/// the mode does change the bytes from exact area.
#[test]
fn sampled_paths_are_the_cpus_bytes_on_the_gpu() {
    let Some(gpu) = gpu_or_skip() else {
        return;
    };
    let r = GpuRasterizer::new(&gpu).unwrap();
    let mut files = Vec::new();
    for dir in [
        "anti-alias",
        "fill",
        "stroke",
        "overlap",
        "clip",
        "mask",
        "blend",
        "shape-rendering",
    ] {
        svgs(&workspace().join("testdata").join(dir), &mut files);
    }
    assert!(files.len() >= 20, "{files:?}");
    let (mut changed, mut sampled) = (0, 0);
    for f in &files {
        let tree = parse_svg(f).unwrap();
        let opts = EncodeOptions {
            anti_aliased: strokex_encode::Coverage::Sampled,
            ..EncodeOptions::for_tree(&tree)
        };
        let enc = encode(&tree, &opts).unwrap();
        // A file of strokes at most a pixel wide alone has none: resvg
        // draws those as hairlines, and strokex by exact area.
        if enc
            .draws
            .iter()
            .any(|d| d.coverage == strokex_encode::Coverage::Sampled)
        {
            sampled += 1;
        } else {
            assert!(
                no_sampled_paths_wanted(tree.root()),
                "{}: no sampled path",
                f.display()
            );
        }
        let soup = expand_cpu(&enc, TOL).unwrap();
        let cpu = render(&enc, &soup, None).unwrap();
        let gpu_img = r.render(&gpu, &enc, &soup, None).unwrap().0;
        assert!(
            cpu.image == gpu_img.image,
            "{}: GPU bytes differ from the CPU twin's",
            f.display()
        );
        let exact = encode(&tree, &EncodeOptions::for_tree(&tree)).unwrap();
        if render(&exact, &expand_cpu(&exact, TOL).unwrap(), None)
            .unwrap()
            .image
            != cpu.image
        {
            changed += 1;
        }
    }
    println!(
        "{} files: {sampled} with sampled paths, {changed} changed by them",
        files.len()
    );
    assert!(
        changed * 2 >= files.len(),
        "of {} files, {sampled} have sampled paths and {changed} changed",
        files.len()
    );
}

/// Whether every path under `g` is drawn without anti-aliasing or is a
/// stroke at most 1 px wide (by its transform's larger axis) without a
/// fill.
fn no_sampled_paths_wanted(g: &usvg::Group) -> bool {
    g.children().iter().all(|n| match n {
        usvg::Node::Group(g) => no_sampled_paths_wanted(g),
        usvg::Node::Path(p) => {
            let t = p.abs_transform();
            let scale = t.sx.hypot(t.ky).max(t.kx.hypot(t.sy));
            !p.rendering_mode().use_shape_antialiasing()
                || p.fill().is_none() && p.stroke().is_some_and(|s| s.width().get() * scale <= 1.0)
        }
        _ => false,
    })
}
