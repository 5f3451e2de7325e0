//! The parallel flattening of `expand_cpu_with` against the serial
//! reference `expand_cpu_serial`: the same `LineSoup`, bit for bit (lines,
//! their order, the per-path counts and starts), and the same error, on
//!
//! 1. every SVG of `../shared/corpus/nehab` and `../shared/corpus/tiger.svg`
//!    (skipped with a message when the corpus is absent), at several
//!    tolerances and rayon pool sizes;
//! 2. a builder scene of many paths (fills, strokes with every join and cap,
//!    dashes, transforms), large enough to be split into chunks;
//! 3. the error paths: `TooManyLines` with a small `max_lines` on a large
//!    scene, and a sweep of `max_lines` over a scene that also holds a path
//!    overflowing f32 in its middle and a malformed path at its end, so
//!    that which error comes first in tag order changes with the limit.

mod stroke_util;

use std::path::{Path, PathBuf};

use stroke_util::{dashed, fill, stroke, CAPS, JOINS};
use strokex_encode::{Encoding, Transform};
use strokex_stroke::builder::{black_draw, EncodingBuilder, Seg, Subpath};
use strokex_stroke::{
    expand_cpu_serial, expand_cpu_with, ExpandOptions, LineSoup, StrokeError, DEFAULT_TOLERANCE,
    MAX_LINES, PARALLEL_MIN_TAGS,
};

/// Pool sizes the parallel expansion runs under (the chunk count follows
/// the thread count).
const POOLS: [usize; 3] = [2, 3, 8];

fn in_pool<R: Send>(threads: usize, f: impl FnOnce() -> R + Send) -> R {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
        .install(f)
}

fn opts(tol: f32, max_lines: usize) -> ExpandOptions {
    ExpandOptions { tol, max_lines }
}

/// The soup as raw 32-bit words, so -0.0 and 0.0 (or two NaNs) differ.
fn words(s: &LineSoup) -> (&[u32], &[u32], &[u32]) {
    (
        bytemuck::cast_slice(&s.lines),
        &s.path_counts,
        &s.path_start,
    )
}

/// Parallel (under every pool of [`POOLS`]) against serial; returns the
/// serial result.
fn assert_parallel_is_serial(
    enc: &Encoding,
    o: &ExpandOptions,
    what: &str,
) -> Result<LineSoup, StrokeError> {
    let serial = expand_cpu_serial(enc, o);
    for threads in POOLS {
        let par = in_pool(threads, || expand_cpu_with(enc, o));
        match (&serial, &par) {
            (Ok(s), Ok(p)) => {
                assert_eq!(s.lines.len(), p.lines.len(), "{what}, {threads} threads");
                assert!(
                    words(s) == words(p),
                    "{what}, {threads} threads: the soups differ"
                );
            }
            (s, p) => assert_eq!(
                s.as_ref().err(),
                p.as_ref().err(),
                "{what}, {threads} threads"
            ),
        }
    }
    serial
}

fn corpus_dir() -> PathBuf {
    PathBuf::from(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../../shared/corpus"
    ))
}

fn load_svg(file: &Path) -> Encoding {
    let text = std::fs::read_to_string(file).unwrap();
    let tree = usvg::Tree::from_str(&text, &usvg::Options::default()).unwrap();
    strokex_encode::encode(&tree, &strokex_encode::EncodeOptions::for_tree(&tree)).unwrap()
}

#[test]
fn corpus_parallel_equals_serial() {
    let dir = corpus_dir();
    let nehab = dir.join("nehab");
    let tiger = dir.join("tiger.svg");
    if !nehab.is_dir() || !tiger.is_file() {
        eprintln!(
            "SKIPPING corpus_parallel_equals_serial: no corpus at {} (see /work/shared/corpus/README.md)",
            dir.display()
        );
        return;
    }
    let mut files: Vec<PathBuf> = std::fs::read_dir(&nehab)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "svg"))
        .collect();
    files.sort();
    assert!(!files.is_empty(), "no SVG in {}", nehab.display());
    files.push(tiger);
    let mut split = 0;
    for f in &files {
        let enc = load_svg(f);
        let name = f.file_name().unwrap().to_string_lossy();
        if enc.path_tags.len() >= PARALLEL_MIN_TAGS {
            split += 1;
        }
        for tol in [DEFAULT_TOLERANCE, 1.0, 0.01] {
            let r = assert_parallel_is_serial(
                &enc,
                &opts(tol, MAX_LINES),
                &format!("{name} tol {tol}"),
            );
            let n = r.map(|s| s.lines.len());
            println!(
                "{name}: {} tags, tol {tol}: {n:?} lines",
                enc.path_tags.len()
            );
        }
    }
    // The parallel path ran (the others went serial by design).
    assert!(
        split >= 3,
        "only {split} corpus files reach {PARALLEL_MIN_TAGS} tags"
    );
}

fn rng(seed: &mut u64) -> f32 {
    *seed ^= *seed << 13;
    *seed ^= *seed >> 7;
    *seed ^= *seed << 17;
    (*seed >> 40) as f32 / (1u64 << 24) as f32
}

fn random_subpath(s: &mut u64, n_segs: usize, closed: bool) -> Subpath {
    let p = |s: &mut u64| [rng(s) * 400.0, rng(s) * 300.0];
    let start = p(s);
    let segs = (0..n_segs)
        .map(|i| match i % 3 {
            0 => Seg::Cubic(p(s), p(s), p(s)),
            1 => Seg::Line(p(s)),
            _ => Seg::Quad(p(s), p(s)),
        })
        .collect();
    Subpath {
        start,
        segs,
        closed,
    }
}

/// Many paths of every kind: fills, strokes of every join and cap, dashed
/// strokes (with `dashes`), under several transforms (a skew included).
fn big_scene(seed: u64, n_paths: usize, dashes: bool) -> EncodingBuilder {
    let transforms = [
        Transform::IDENTITY,
        Transform([2.0, 0.0, 0.0, 2.0, 10.0, -5.0]),
        Transform([1.0, 0.3, -0.4, 0.8, 3.0, 7.0]),
    ];
    let mut s = seed;
    let mut b = EncodingBuilder::new(800, 600);
    for i in 0..n_paths {
        let style = match i % 5 {
            0 => fill(),
            4 if dashes => dashed(
                1.0 + (i % 7) as f32,
                JOINS[i % 4],
                CAPS[i % 3],
                &[12.0, 5.0, 3.0, 5.0],
                i as f32,
            ),
            _ => stroke(0.5 + (i % 11) as f32 * 2.0, JOINS[i % 4], CAPS[(i / 4) % 3]),
        };
        let subpaths: Vec<Subpath> = (0..1 + i % 3)
            .map(|k| random_subpath(&mut s, 2 + (i + k) % 9, (i + k) % 2 == 0))
            .collect();
        b.path(
            transforms[i % transforms.len()],
            &style,
            black_draw(&format!("p{i}")),
            &subpaths,
        );
    }
    b
}

#[test]
fn builder_scene_parallel_equals_serial() {
    let enc = big_scene(11, 600, true).finish();
    assert!(
        enc.path_tags.len() >= 2 * PARALLEL_MIN_TAGS,
        "{} tags: too few to be split",
        enc.path_tags.len()
    );
    for tol in [0.25, 0.01, 2.0] {
        let r = assert_parallel_is_serial(&enc, &opts(tol, MAX_LINES), &format!("tol {tol}"));
        let soup = r.unwrap();
        assert!(soup.lines.len() > 10_000, "{}", soup.lines.len());
    }
}

#[test]
fn too_many_lines_on_a_large_scene() {
    let enc = big_scene(12, 600, true).finish();
    assert!(enc.path_tags.len() >= 2 * PARALLEL_MIN_TAGS);
    for limit in [0, 1, 100, 5000] {
        let r = assert_parallel_is_serial(&enc, &opts(0.1, limit), &format!("limit {limit}"));
        assert_eq!(r.err(), Some(StrokeError::TooManyLines { limit }));
    }
}

/// The paths of `a` then those of `b` (`b`'s first tag carries the
/// transform and style bits, so each keeps its own). With `drop_b_styles`,
/// `b`'s styles are left out of the style stream: its tags point past it,
/// a malformed stream that only the flatten kernel notices.
fn concat(mut a: Encoding, b: Encoding, drop_b_styles: bool) -> Encoding {
    let first = a.path_tags.len();
    a.path_tags.extend(&b.path_tags);
    a.path_data.extend(&b.path_data);
    a.transforms.extend(&b.transforms);
    if !drop_b_styles {
        a.styles.extend(b.styles.iter().cloned());
    }
    a.draws.extend(b.draws.iter().cloned());
    assert!(a.path_tags[first].has_style() && a.path_tags[first].has_transform());
    a
}

/// One path: a random open stroke, moved right by 10 and put under
/// `transform`.
fn one_stroke(seed: u64, transform: Transform) -> Encoding {
    let mut s = seed;
    let mut sp = random_subpath(&mut s, 5, false);
    let right = |p: [f32; 2]| [p[0] + 10.0, p[1]];
    sp.start = right(sp.start);
    for seg in &mut sp.segs {
        *seg = match *seg {
            Seg::Line(a) => Seg::Line(right(a)),
            Seg::Quad(a, b) => Seg::Quad(right(a), right(b)),
            Seg::Cubic(a, b, c) => Seg::Cubic(right(a), right(b), right(c)),
        };
    }
    let mut b = EncodingBuilder::new(800, 600);
    b.path(
        transform,
        &stroke(3.0, JOINS[1], CAPS[1]),
        black_draw("one"),
        &[sp],
    );
    b.finish()
}

/// Parallel against serial over limits around `n` (lines before the
/// failing path); below `n` the limit is what fails, from `n` on `want`.
fn sweep(enc: &Encoding, tol: f32, n: usize, what: &str, want: impl Fn(&StrokeError) -> bool) {
    for limit in [0, 1, n / 3, n / 2, n - 1, n, n + 1, n + 2, n + 1000, 10 * n] {
        let r =
            assert_parallel_is_serial(enc, &opts(tol, limit), &format!("{what}, limit {limit}"));
        let e = r.err().unwrap();
        if limit < n {
            assert_eq!(e, StrokeError::TooManyLines { limit }, "{what}");
        } else {
            assert!(want(&e), "{what}, limit {limit}: {e:?}");
        }
    }
}

#[test]
fn errors_come_in_tag_order_whatever_the_limit() {
    let tol = 0.25;
    let head = big_scene(13, 400, false).finish();
    let tail = big_scene(14, 300, false).finish();
    let n_head = expand_cpu_serial(&head, &opts(tol, MAX_LINES))
        .unwrap()
        .lines
        .len();
    // Every line of path 400 has x = ±inf (x scaled by 1e38, x ≥ 8.5).
    let huge = Transform([1e38, 0.0, 0.0, 1.0, 0.0, 0.0]);
    let overflow = concat(
        concat(head.clone(), one_stroke(1, huge), false),
        tail.clone(),
        false,
    );
    assert!(overflow.path_tags.len() >= 2 * PARALLEL_MIN_TAGS);
    sweep(&overflow, tol, n_head, "overflow", |e| {
        *e == StrokeError::Overflow { path: 400 }
    });
    // A malformed path after the head and the tail; the last one.
    let good = concat(head, tail, false);
    let n_good = expand_cpu_serial(&good, &opts(tol, MAX_LINES))
        .unwrap()
        .lines
        .len();
    let malformed = concat(good, one_stroke(2, Transform::IDENTITY), true);
    sweep(
        &malformed,
        tol,
        n_good,
        "malformed",
        |e| matches!(e, StrokeError::Malformed(m) if m.contains("style index")),
    );
    // Both: the overflow comes first.
    let both = concat(overflow, one_stroke(3, Transform::IDENTITY), true);
    sweep(&both, tol, n_head, "both", |e| {
        *e == StrokeError::Overflow { path: 400 }
    });
}
