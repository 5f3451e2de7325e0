//! Scale and chunking of the GPU stroke stage (`GpuStroker`), on lavapipe
//! in CI (skipped with a message where no adapter exists; a failure under
//! STROKEX_REQUIRE_GPU=1):
//!
//! * a scene of 1,000,000 segments expands, with the CPU twin's line count;
//! * cutting the tag stream into chunks (each scanned from the previous
//!   chunk's total, with one tag of lookahead for the joins) gives exactly
//!   the soup of one chunk, chunk boundaries inside subpaths included;
//! * the soup is in the same order on every run (sorted), and shader
//!   modules are compiled once per stroker, not once per scene.

use strokex_encode::{Cap, Encoding, Join, Stroke, Style, Transform};
use strokex_gpu::test_support::gpu_or_skip;
use strokex_stroke::builder::{black_draw, EncodingBuilder, Seg, Subpath};
use strokex_stroke::gpu::expand::GpuStroker;
use strokex_stroke::{expand_cpu, ExpandOptions, MAX_LINES};

const OPTS: ExpandOptions = ExpandOptions {
    tol: 0.25,
    max_lines: MAX_LINES,
};

fn stroke(join: Join, cap: Cap) -> Style {
    Style::Stroke(Stroke {
        width: 2.0,
        join,
        start_cap: cap,
        end_cap: cap,
        miter_limit: 4.0,
        dash_array: Vec::new(),
        dash_offset: 0.0,
    })
}

/// `paths` zig-zag polylines of `segs` segments each.
fn zigzags(paths: usize, segs: usize, closed: bool) -> Encoding {
    let mut b = EncodingBuilder::new(1000, 1000);
    for p in 0..paths {
        let y = (p % 1000) as f32;
        let pts: Vec<[f32; 2]> = (0..=segs)
            .map(|i| [(i % 1000) as f32 * 1.0, y + (i % 2) as f32 * 3.0])
            .collect();
        b.path(
            Transform::IDENTITY,
            &stroke(Join::Bevel, Cap::Butt),
            black_draw(""),
            &[Subpath::polyline(&pts, closed)],
        );
    }
    b.finish()
}

/// Curves, joins, caps, closed and open subpaths, fills: every kind of tag.
fn mixed(paths: usize) -> Encoding {
    let mut b = EncodingBuilder::new(400, 400);
    for p in 0..paths {
        let o = (p % 50) as f32 * 7.0;
        let style = match p % 4 {
            0 => stroke(Join::Round, Cap::Round),
            1 => stroke(Join::Miter, Cap::Square),
            2 => Style::Fill(strokex_encode::FillRule::NonZero),
            _ => stroke(Join::Bevel, Cap::Butt),
        };
        b.path(
            Transform([1.0, 0.2, 0.0, 1.0, 0.0, 0.0]),
            &style,
            black_draw(""),
            &[
                Subpath {
                    start: [o, o],
                    segs: vec![
                        Seg::Cubic([o + 30.0, o - 20.0], [o + 60.0, o + 40.0], [o + 90.0, o]),
                        Seg::Line([o + 90.0, o + 50.0]),
                        Seg::Quad([o + 40.0, o + 90.0], [o, o + 50.0]),
                    ],
                    closed: p % 3 == 0,
                },
                Subpath::polyline(
                    &[[o, o + 100.0], [o + 20.0, o + 120.0], [o + 40.0, o + 100.0]],
                    false,
                ),
            ],
        );
    }
    b.finish()
}

#[test]
fn a_million_segments_expand_on_the_gpu() {
    let Some(gpu) = gpu_or_skip() else { return };
    let stroker = GpuStroker::new(gpu);
    let enc = zigzags(1000, 1000, false);
    assert!(enc.path_tags.len() > 1_000_000);
    let g = stroker.expand(&enc, &OPTS).unwrap();
    let c = expand_cpu(&enc, OPTS.tol).unwrap();
    assert_eq!(g.path_counts.len(), 1000);
    for (p, (gc, cc)) in g.path_counts.iter().zip(&c.path_counts).enumerate() {
        assert!(
            f64::from(gc.abs_diff(*cc)) <= 0.01 * f64::from(*cc),
            "path {p}: {gc} GPU lines, {cc} CPU lines"
        );
    }
    assert!(g
        .lines
        .iter()
        .all(|l| l.p0.iter().chain(&l.p1).all(|v| v.is_finite())));
}

#[test]
fn chunked_expansion_equals_one_chunk() {
    let Some(gpu) = gpu_or_skip() else { return };
    let whole = GpuStroker::new(gpu);
    let enc = mixed(120);
    let want = whole.expand(&enc, &OPTS).unwrap();
    assert!(want.lines.len() > 1000);
    for chunk in [1, 2, 7, 256, 1000] {
        let Some(gpu) = gpu_or_skip() else { return };
        let chunked = GpuStroker::with_chunk_tags(gpu, chunk);
        let got = chunked.expand(&enc, &OPTS).unwrap();
        assert_eq!(got.path_counts, want.path_counts, "chunks of {chunk} tags");
        if let Some(i) = (0..want.lines.len()).find(|&i| got.lines[i] != want.lines[i]) {
            panic!(
                "chunks of {chunk} tags: line {i} is {:?}, one chunk gives {:?}",
                got.lines[i], want.lines[i]
            );
        }
    }
}

#[test]
fn soup_order_is_deterministic_and_modules_compile_once() {
    let Some(gpu) = gpu_or_skip() else { return };
    let stroker = GpuStroker::new(gpu);
    let enc = mixed(200);
    let first = stroker.expand(&enc, &OPTS).unwrap();
    let compiled = stroker.modules_compiled();
    assert_eq!(compiled, 2, "the scan and the flatten module");
    for _ in 0..3 {
        assert_eq!(stroker.expand(&enc, &OPTS).unwrap(), first);
    }
    let other = zigzags(3, 50, true);
    stroker.expand(&other, &OPTS).unwrap();
    assert_eq!(
        stroker.modules_compiled(),
        compiled,
        "a scene compiled a shader again"
    );
    let (scan_built, variants) = stroker.built();
    assert!(scan_built);
    assert_eq!(variants, vec![(true, false), (true, true)]);
}
