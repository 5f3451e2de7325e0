//! Fuzzing the rendering pipeline (issue 6): SVG text → usvg → encode →
//! `expand_cpu` → CPU raster, stage by stage through the pipeline's crates
//! (not the binary, for speed; not `strokex::render_svg`, because each
//! stage's output is checked on its own).
//!
//! Every input must end in a clean `Err` from one stage or in an image;
//! [`pipeline`] asserts, for each input:
//!
//! * no panic in any stage;
//! * the errors are the clean ones a stage documents for bad input (usvg's
//!   parse errors, the encoder's `NonFinite`, the stroker's
//!   `TooManyLines` / `TooManyDashes` / `Overflow`); any raster error, a
//!   `Malformed` encoding from our own encoder, or a non-finite value
//!   passing the encoder, is a bug;
//! * every output line is finite, the soup holds at most
//!   [`strokex_stroke::MAX_LINES`] lines, and its per-path index is
//!   consistent with the draws;
//! * the raster returns an image of the requested size.
//!
//! Three tests:
//!
//! * [`generated_svgs_never_break_the_pipeline`]: a proptest generator of
//!   SVG documents (paths with every command, degenerate and extreme
//!   numbers, stroke styles, dashes, singular and skewed transforms, nested
//!   groups, gradients, clips), a fixed case count ([`CASES`]), failures
//!   persisted to `fuzz.proptest-regressions` next to this file.
//! * [`mutated_testdata_never_breaks_the_pipeline`]: byte mutations (bit
//!   flips, deletions, duplications, inserted bytes and numbers) of the
//!   SVGs in `testdata/`, from a seeded RNG.
//! * [`regression_table`]: minimal SVGs of what the fuzzers found, and of
//!   known hostile input, each with the outcome it must have.
//!
//! The generator also found a hang in usvg's path parser (an arc far from
//! the origin, not ours to fix): the CLI bounds parsing time instead, tested
//! in `hostile.rs` (`an_arc_that_hangs_usvg_fails_within_the_parse_limit`).
//!
//! Cases slower than 1 s are printed (`fuzz: slow case`), with their input.
//! `STROKEX_FUZZ_TRACE=FILE` writes each generated case to FILE before it
//! runs, to catch one that kills the process.
//!
//! Output is capped at [`MAX_SIDE`] pixels a side (by a root scale, as the
//! CLI's `--width` does), so that every case rasterizes quickly.

use std::path::Path;

use proptest::prelude::*;
use proptest::test_runner::{Config, FileFailurePersistence, TestRunner};
use strokex_encode::{encode, EncodeOptions, Encoding, Transform};
use strokex_stroke::{expand_cpu, StrokeError, MAX_LINES};

/// Generated cases per run: about 15–40 s in the test profile on the
/// project's 2-core machine (shared with the other tests).
const CASES: u32 = 1500;

/// The generator's seed. Fixed, so that CI runs the same cases every time;
/// `STROKEX_FUZZ_SEED=N` explores others (and `STROKEX_FUZZ_CASES=N` runs
/// more or fewer).
const SEED: u64 = 0x5712_0ce5_f022;

fn seed() -> u64 {
    std::env::var("STROKEX_FUZZ_SEED")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(SEED)
}

fn cases() -> u32 {
    std::env::var("STROKEX_FUZZ_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(CASES)
}

/// Mutants per testdata file (8,800 in all, about 20 s).
const MUTANTS_PER_FILE: usize = 200;
/// Largest output side, pixels.
const MAX_SIDE: f32 = 128.0;
const TOL: f32 = 0.25;

/// How an input ended.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) enum Outcome {
    /// usvg refused the document.
    Unparsed,
    /// The encoder refused it (non-finite values).
    EncodeError,
    /// The stroker refused it (too many lines or dashes, f32 overflow).
    StrokeError,
    /// An image, from this many soup lines.
    Rendered { lines: usize },
}

/// Tallies of outcomes, for the summary line and the sanity checks.
#[derive(Debug, Default)]
struct Tally {
    unparsed: usize,
    encode: usize,
    stroke: usize,
    rendered: usize,
    rendered_with_lines: usize,
    max_lines: usize,
}

impl Tally {
    fn add(&mut self, o: &Outcome) {
        match o {
            Outcome::Unparsed => self.unparsed += 1,
            Outcome::EncodeError => self.encode += 1,
            Outcome::StrokeError => self.stroke += 1,
            Outcome::Rendered { lines } => {
                self.rendered += 1;
                if *lines > 0 {
                    self.rendered_with_lines += 1;
                }
                self.max_lines = self.max_lines.max(*lines);
            }
        }
    }

    fn total(&self) -> usize {
        self.unparsed + self.encode + self.stroke + self.rendered
    }
}

/// Output size and root transform: the tree's own size, scaled down so the
/// longer side is at most [`MAX_SIDE`].
fn fit(tree: &usvg::Tree) -> EncodeOptions {
    let size = tree.size();
    let (w, h) = (size.width(), size.height());
    let scale = (MAX_SIDE / w.max(h)).min(1.0);
    let px = |v: f32| ((v * scale).ceil() as u32).clamp(1, MAX_SIDE as u32);
    EncodeOptions {
        width: px(w),
        height: px(h),
        root_transform: Transform([scale, 0.0, 0.0, scale, 0.0, 0.0]),
        anti_aliased: Default::default(),
    }
}

/// The soup's invariants (module docs).
fn check_soup(enc: &Encoding, soup: &strokex_stroke::LineSoup, what: &str) {
    assert!(
        soup.lines.len() <= MAX_LINES,
        "{what}: {} lines, more than MAX_LINES",
        soup.lines.len()
    );
    for (i, l) in soup.lines.iter().enumerate() {
        assert!(
            l.p0.iter().chain(&l.p1).all(|v| v.is_finite()),
            "{what}: line {i} is not finite: {l:?}"
        );
        assert!(
            (l.path_ix as usize) < enc.draws.len(),
            "{what}: line {i} names path {} of {}",
            l.path_ix,
            enc.draws.len()
        );
    }
    assert_eq!(
        soup.path_counts.len(),
        enc.draws.len(),
        "{what}: path_counts"
    );
    let sum: u64 = soup.path_counts.iter().map(|&c| u64::from(c)).sum();
    assert_eq!(sum, soup.lines.len() as u64, "{what}: path_counts sum");
}

/// A stroker error that bad input may cause; anything else is a bug.
fn clean_stroke_error(e: &StrokeError) -> bool {
    matches!(
        e,
        StrokeError::TooManyLines { .. }
            | StrokeError::TooManyDashes { .. }
            | StrokeError::Overflow { .. }
    )
}

/// Runs the whole pipeline on `bytes`, asserting the invariants of the
/// module docs (panics with `what` and the reason otherwise).
pub(crate) fn pipeline(bytes: &[u8], what: &str) -> Outcome {
    let start = std::time::Instant::now();
    let o = pipeline_inner(bytes, what);
    let t = start.elapsed();
    if t > std::time::Duration::from_secs(1) {
        let text = String::from_utf8_lossy(bytes);
        let cut: String = text.chars().take(3000).collect();
        eprintln!("fuzz: slow case ({t:.1?}, {o:?}): {what}: {cut}");
    }
    o
}

fn pipeline_inner(bytes: &[u8], what: &str) -> Outcome {
    // usvg itself may panic on hostile input (the library turns that into
    // a parse error: `strokex::parse_svg`); what is asserted here is
    // strokex's own code.
    let parsed =
        std::panic::catch_unwind(|| usvg::Tree::from_data(bytes, &usvg::Options::default()));
    let Ok(Ok(tree)) = parsed else {
        return Outcome::Unparsed;
    };
    let opts = fit(&tree);
    let enc = match encode(&tree, &opts) {
        Ok(enc) => enc,
        Err(strokex_encode::EncodeError::NonFinite { .. }) => return Outcome::EncodeError,
    };
    let soup = match expand_cpu(&enc, TOL) {
        Ok(s) => s,
        Err(e) => {
            assert!(clean_stroke_error(&e), "{what}: stroker: {e}");
            return Outcome::StrokeError;
        }
    };
    check_soup(&enc, &soup, what);
    // Clip paths are paths of the one stream, expanded above with the
    // rest; every structural raster error on an encoding our encoder wrote
    // is a bug.
    match strokex_raster::render(&enc, &soup, None) {
        Ok(r) => {
            let img = r.image;
            assert_eq!((img.width, img.height), (opts.width, opts.height), "{what}");
            assert_eq!(
                img.rgba.len(),
                opts.width as usize * opts.height as usize * 4,
                "{what}"
            );
            Outcome::Rendered {
                lines: soup.lines.len(),
            }
        }
        Err(e) => panic!("{what}: raster: {e}"),
    }
}

// ---------------------------------------------------------------------------
// The SVG generator.

/// A number as SVG text: mostly ordinary coordinates, often values from a
/// coarse grid (so points coincide), sometimes extreme.
fn num() -> impl Strategy<Value = String> {
    prop_oneof![
        5 => (-20.0f64..84.0).prop_map(|v| format!("{v:.3}")),
        3 => prop::sample::select(vec![0, 16, 32, 48]).prop_map(|v: i32| v.to_string()),
        2 => prop::sample::select(vec![
            "0", "-0", "1e38", "-1e38", "3.4e38", "1e39", "1e20", "-1e9", "1e9", "1e6",
            "1e-30", "1e-7", "-1e-7", "0.0001", "65536.5",
        ])
        .prop_map(String::from),
    ]
}

/// [`num`] without the values of 10⁹ and beyond, for paths with arcs: usvg
/// (svgtypes 0.16) turns an arc into cubics in a buffer that it drains from
/// the front, which is quadratic in their count, and an arc from a point
/// 10³⁰ away needs millions (see `hostile.rs`, `an_arc_that_hangs_usvg_fails_within_the_parse_limit`).
fn num_moderate() -> impl Strategy<Value = String> {
    prop_oneof![
        5 => (-20.0f64..84.0).prop_map(|v| format!("{v:.3}")),
        3 => prop::sample::select(vec![0, 16, 32, 48]).prop_map(|v: i32| v.to_string()),
        2 => prop::sample::select(vec!["0", "-0", "1e6", "-1e6", "1e-30", "1e-7", "-1e-7", "0.0001", "65536.5"])
            .prop_map(String::from),
    ]
}

/// Radii (arcs, circles, ellipses, rounded corners): up to 10²⁰. usvg
/// approximates an arc of radius r by about (11 r)^(1/6) cubics per turn, so
/// a radius of 10³⁸ is 3 million cubics: a 14 s case (see
/// `REGRESSIONS`), which the generator leaves to that table.
fn radius() -> impl Strategy<Value = String> {
    prop_oneof![
        4 => (0.0f64..30.0).prop_map(|v| format!("{v:.2}")),
        2 => prop::sample::select(vec!["0", "-1", "-5", "1e-9", "1e-30", "0.001", "1e6", "1e9", "1e20"])
            .prop_map(String::from),
    ]
}

/// Non-negative-ish lengths (widths, dashes).
fn length() -> impl Strategy<Value = String> {
    prop_oneof![
        4 => (0.0f64..30.0).prop_map(|v| format!("{v:.2}")),
        2 => prop::sample::select(vec![
            "0", "-1", "-5", "1e-9", "1e-30", "0.001", "1e9", "1e20", "1e38", "3e38", "1e39",
        ])
        .prop_map(String::from),
    ]
}

fn flag() -> impl Strategy<Value = &'static str> {
    prop::sample::select(vec!["0", "1"])
}

/// One path command (absolute or relative) with numbers from `num`; arcs
/// only when `arcs` (then `num` must be [`num_moderate`]).
fn cmd<N, S>(num: N, arcs: bool) -> BoxedStrategy<String>
where
    N: Fn() -> S,
    S: Strategy<Value = String> + 'static,
{
    let c = |abs: &'static str, rel: &'static str| {
        any::<bool>().prop_map(move |r| if r { rel } else { abs })
    };
    let arc_weight = if arcs { 3 } else { 0 };
    prop_oneof![
        1 => (c("M", "m"), num(), num()).prop_map(|(k, x, y)| format!("{k}{x} {y}")),
        3 => (c("L", "l"), num(), num()).prop_map(|(k, x, y)| format!("{k}{x} {y}")),
        1 => (c("H", "h"), num()).prop_map(|(k, x)| format!("{k}{x}")),
        1 => (c("V", "v"), num()).prop_map(|(k, y)| format!("{k}{y}")),
        3 => (c("C", "c"), num(), num(), num(), num(), num(), num())
            .prop_map(|(k, a, b, c, d, e, f)| format!("{k}{a} {b} {c} {d} {e} {f}")),
        1 => (c("S", "s"), num(), num(), num(), num())
            .prop_map(|(k, a, b, c, d)| format!("{k}{a} {b} {c} {d}")),
        2 => (c("Q", "q"), num(), num(), num(), num())
            .prop_map(|(k, a, b, c, d)| format!("{k}{a} {b} {c} {d}")),
        1 => (c("T", "t"), num(), num()).prop_map(|(k, x, y)| format!("{k}{x} {y}")),
        arc_weight => (c("A", "a"), radius(), radius(), num(), flag(), flag(), num(), num())
            .prop_map(|(k, rx, ry, rot, la, sw, x, y)| format!(
                "{k}{rx} {ry} {rot} {la} {sw} {x} {y}"
            )),
        2 => Just("Z".to_string()),
    ]
    .boxed()
}

/// Path data: either with extreme numbers and no arcs, or with arcs and
/// moderate numbers (see [`num_moderate`]).
fn path_data() -> impl Strategy<Value = String> {
    prop_oneof![
        (num(), num(), prop::collection::vec(cmd(num, false), 0..10)),
        (
            num_moderate(),
            num_moderate(),
            prop::collection::vec(cmd(num_moderate, true), 0..10)
        ),
    ]
    .prop_map(|(x, y, cmds)| format!("M{x} {y} {}", cmds.join(" ")))
}

fn transform() -> impl Strategy<Value = String> {
    let small = || (-3.0f64..3.0).prop_map(|v| format!("{v:.3}"));
    prop_oneof![
        4 => Just(String::new()),
        1 => (small(), small(), small(), small(), num(), num())
            .prop_map(|(a, b, c, d, e, f)| format!("matrix({a} {b} {c} {d} {e} {f})")),
        1 => prop::sample::select(vec![
            "matrix(0 0 0 0 0 0)",
            "matrix(1 2 2 4 0 0)",
            "matrix(1 0 0 0 5 5)",
            "scale(0)",
            "scale(0 1)",
            "scale(1e20)",
            "scale(1e-20)",
            "scale(1e38)",
            "scale(-1 1)",
            "skewX(89.999)",
            "skewX(90)",
            "skewY(-60)",
            "skewX(45) skewY(45)",
            "rotate(33 32 24)",
            "translate(1e38 0)",
            "translate(-1e9 -1e9) scale(1e9)",
            "matrix(1e-30 0 0 1e30 0 0)",
        ])
        .prop_map(String::from),
    ]
}

fn paint() -> impl Strategy<Value = String> {
    prop_oneof![
        1 => Just("none".to_string()),
        3 => (0u8..=255, 0u8..=255, 0u8..=255).prop_map(|(r, g, b)| format!("#{r:02x}{g:02x}{b:02x}")),
        2 => prop::sample::select(vec!["url(#lin)", "url(#rad)", "url(#missing) red", "currentColor"])
            .prop_map(String::from),
    ]
}

fn opacity() -> impl Strategy<Value = String> {
    prop_oneof![
        3 => Just("1".to_string()),
        1 => (0.0f64..1.0).prop_map(|v| format!("{v:.3}")),
        1 => prop::sample::select(vec!["0", "-1", "2", "1e-9", "NaN"]).prop_map(String::from),
    ]
}

fn dash_array() -> impl Strategy<Value = String> {
    prop_oneof![
        4 => Just(String::new()),
        1 => prop::collection::vec(length(), 1..5).prop_map(|v| v.join(" ")),
        1 => prop::sample::select(vec![
            "0", "0 0", "0 5", "5 0", "-1 2", "1e-6", "1e-3 1e-3", "0.01", "1e38", "none",
        ])
        .prop_map(String::from),
    ]
}

/// Paint and stroke attributes, each present or not.
fn style_attrs() -> impl Strategy<Value = String> {
    let caps = prop::sample::select(vec!["butt", "round", "square"]);
    let joins = prop::sample::select(vec!["miter", "miter-clip", "round", "bevel", "arcs"]);
    let miter = prop_oneof![
        (1.0f64..10.0).prop_map(|v| format!("{v:.2}")),
        prop::sample::select(vec!["1", "0.5", "0", "-4", "1e9"]).prop_map(String::from),
    ];
    let rule = prop::sample::select(vec!["nonzero", "evenodd"]);
    (
        (paint(), paint(), length(), caps, joins, miter),
        (
            dash_array(),
            num(),
            rule,
            opacity(),
            opacity(),
            opacity(),
        ),
    )
        .prop_map(|((fill, stroke, w, cap, join, ml), (dash, off, rule, o, fo, so))| {
            let mut s = format!(
                r#" fill="{fill}" stroke="{stroke}" stroke-width="{w}" stroke-linecap="{cap}" stroke-linejoin="{join}" stroke-miterlimit="{ml}" fill-rule="{rule}" opacity="{o}" fill-opacity="{fo}" stroke-opacity="{so}""#
            );
            if !dash.is_empty() {
                s.push_str(&format!(r#" stroke-dasharray="{dash}" stroke-dashoffset="{off}""#));
            }
            s
        })
}

fn leaf() -> impl Strategy<Value = String> {
    prop_oneof![
        4 => (path_data(), style_attrs(), transform()).prop_map(|(d, s, t)| {
            format!(r#"<path d="{d}"{s} transform="{t}"/>"#)
        }),
        1 => (num(), num(), length(), length(), radius(), radius(), style_attrs()).prop_map(
            |(x, y, w, h, rx, ry, s)| {
                format!(r#"<rect x="{x}" y="{y}" width="{w}" height="{h}" rx="{rx}" ry="{ry}"{s}/>"#)
            }
        ),
        1 => (num(), num(), radius(), style_attrs())
            .prop_map(|(x, y, r, s)| format!(r#"<circle cx="{x}" cy="{y}" r="{r}"{s}/>"#)),
        1 => (num(), num(), radius(), radius(), style_attrs()).prop_map(|(x, y, rx, ry, s)| {
            format!(r#"<ellipse cx="{x}" cy="{y}" rx="{rx}" ry="{ry}"{s}/>"#)
        }),
        1 => (num(), num(), num(), num(), style_attrs()).prop_map(|(a, b, c, d, s)| {
            format!(r#"<line x1="{a}" y1="{b}" x2="{c}" y2="{d}"{s}/>"#)
        }),
        1 => (prop::collection::vec((num(), num()), 1..8), style_attrs()).prop_map(|(pts, s)| {
            let p: Vec<String> = pts.iter().map(|(x, y)| format!("{x},{y}")).collect();
            format!(r#"<polyline points="{}"{s}/>"#, p.join(" "))
        }),
    ]
}

/// Elements, with groups nested up to 4 deep.
fn element() -> impl Strategy<Value = String> {
    leaf().prop_recursive(4, 24, 4, |inner| {
        (
            prop::collection::vec(inner, 0..4),
            transform(),
            opacity(),
            prop::sample::select(vec!["", r#" clip-path="url(#clip)""#]),
        )
            .prop_map(|(kids, t, o, c)| {
                format!(
                    r#"<g transform="{t}" opacity="{o}"{c}>{}</g>"#,
                    kids.concat()
                )
            })
    })
}

fn stops() -> impl Strategy<Value = String> {
    prop::collection::vec(
        (
            prop::sample::select(vec!["0", "0.5", "1", "-1", "2", "0.5", "NaN"]),
            paint(),
            opacity(),
        ),
        0..4,
    )
    .prop_map(|v| {
        v.iter()
            .map(|(o, c, a)| format!(r#"<stop offset="{o}" stop-color="{c}" stop-opacity="{a}"/>"#))
            .collect::<String>()
    })
}

fn defs() -> impl Strategy<Value = String> {
    let units = prop::sample::select(vec!["objectBoundingBox", "userSpaceOnUse"]);
    let spread = prop::sample::select(vec!["pad", "reflect", "repeat"]);
    (
        (num(), num(), num(), num(), units.clone(), spread.clone(), transform(), stops()),
        (num(), num(), length(), num(), num(), length(), units, spread, transform(), stops()),
        (path_data(), transform()),
    )
        .prop_map(
            |((x1, y1, x2, y2, u, s, t, st), (cx, cy, r, fx, fy, fr, u2, s2, t2, st2), (cd, ct))| {
                format!(
                    r#"<defs><linearGradient id="lin" x1="{x1}" y1="{y1}" x2="{x2}" y2="{y2}" gradientUnits="{u}" spreadMethod="{s}" gradientTransform="{t}">{st}</linearGradient><radialGradient id="rad" cx="{cx}" cy="{cy}" r="{r}" fx="{fx}" fy="{fy}" fr="{fr}" gradientUnits="{u2}" spreadMethod="{s2}" gradientTransform="{t2}">{st2}</radialGradient><clipPath id="clip"><path d="{cd}" transform="{ct}"/></clipPath></defs>"#
                )
            },
        )
}

/// A whole document.
fn document() -> impl Strategy<Value = String> {
    let size = prop::sample::select(vec![
        r#"width="64" height="48""#,
        r#"width="64" height="48""#,
        r#"width="64" height="48" viewBox="0 0 64 48""#,
        r#"width="17" height="1""#,
        r#"width="100" height="100" viewBox="-1e6 -1e6 2e6 2e6""#,
        r#"width="64" height="64" viewBox="0 0 1e-3 1e-3""#,
        r#"width="64" height="64" viewBox="0 0 0 0""#,
        r#"width="1e9" height="64""#,
        r#"width="1e-9" height="64""#,
    ]);
    (size, defs(), prop::collection::vec(element(), 1..6)).prop_map(|(size, defs, els)| {
        format!(
            r#"<svg xmlns="http://www.w3.org/2000/svg" {size}>{defs}{}</svg>"#,
            els.concat()
        )
    })
}

#[test]
fn generated_svgs_never_break_the_pipeline() {
    let start = std::time::Instant::now();
    let config = Config {
        cases: cases(),
        rng_seed: proptest::test_runner::RngSeed::Fixed(seed()),
        source_file: Some(file!()),
        failure_persistence: Some(Box::new(FileFailurePersistence::WithSource(
            "proptest-regressions",
        ))),
        ..Config::default()
    };
    let mut runner = TestRunner::new(config);
    let tally = std::cell::RefCell::new(Tally::default());
    // STROKEX_FUZZ_TRACE=FILE writes each case to FILE before running it,
    // to find a case that kills the process (out of memory, stack).
    let trace = std::env::var_os("STROKEX_FUZZ_TRACE");
    let result = runner.run(&document(), |svg| {
        if let Some(t) = &trace {
            std::fs::write(t, &svg).unwrap();
        }
        let o = pipeline(svg.as_bytes(), "generated SVG");
        tally.borrow_mut().add(&o);
        Ok(())
    });
    if let Err(e) = result {
        panic!("{e}");
    }
    let t = tally.into_inner();
    println!(
        "fuzz: {} generated SVGs (seed {}) in {:.1?}: {t:?}",
        t.total(),
        seed(),
        start.elapsed()
    );
    // The generator must reach the stroker and the raster, not only the
    // parser's and encoder's refusals.
    assert!(
        t.rendered_with_lines * 3 >= t.total(),
        "only {} of {} cases rendered any line: {t:?}",
        t.rendered_with_lines,
        t.total()
    );
    assert!(t.encode > 0, "no case hit the encoder's NonFinite: {t:?}");
}

// ---------------------------------------------------------------------------
// The byte-mutation fuzzer.

use crate::culling::Rng;

// The map generator's SplitMix64 (`culling.rs`), with what the mutator needs.
impl Rng {
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
}

/// Bytes worth inserting into SVG text.
const INTERESTING: &[&[u8]] = &[
    b"-", b".", b"e", b"9", b"0", b" ", b"<", b">", b"\"", b"/", b"#", b"(", b")", b"\0", b"\xff",
    b"1e38", b"-1e38", b"NaN", b"inf", b"1e-30", b"<g>", b"</g>", b"&amp;",
];

/// One random edit of `b` (never empties it completely). Two edits in
/// three change a number (most mutants then still parse and reach the
/// renderer); the others change any byte or span.
fn mutate_once(b: &mut Vec<u8>, rng: &mut Rng) {
    if b.is_empty() {
        b.push(b'<');
        return;
    }
    let i = rng.below(b.len());
    // The digit run at or after `i`, if any.
    let digits = b[i..].iter().position(u8::is_ascii_digit).map(|s| {
        let s = i + s;
        (
            s,
            s + b[s..].iter().take_while(|c| c.is_ascii_digit()).count(),
        )
    });
    match (rng.below(12), digits) {
        (0..=1, Some((s, e))) => {
            let v: &[u8] =
                [&b"1e38"[..], b"3e38", b"1e-30", b"0", b"99999999", b"1e9"][rng.below(6)];
            b.splice(s..e, v.iter().copied());
        }
        (2..=3, Some((s, _))) => {
            let v: &[u8] = [&b"-"[..], b".", b"e", b"e-", b"0", b"9", b"-0", b"NaN"][rng.below(8)];
            b.splice(s..s, v.iter().copied());
        }
        (4..=5, Some((s, e))) => {
            b.drain(s..s + 1 + rng.below(e - s));
        }
        (6..=7, Some((s, e))) => {
            // Repeat the number (an extra coordinate shifts the others).
            let span: Vec<u8> = b[s..e].to_vec();
            b.splice(e..e, std::iter::once(b' ').chain(span));
        }
        (8, _) => b[i] ^= 1 << rng.below(8),
        (9, _) => {
            let s = INTERESTING[rng.below(INTERESTING.len())];
            b.splice(i..i, s.iter().copied());
        }
        (10, _) => {
            // Duplicate a span (repeats elements, attributes, numbers).
            let n = 1 + rng.below(64.min(b.len() - i));
            let span: Vec<u8> = b[i..i + n].to_vec();
            b.splice(i..i, span);
        }
        _ => {
            let n = 1 + rng.below(16.min(b.len() - i));
            b.drain(i..i + n);
        }
    }
}

#[test]
fn mutated_testdata_never_breaks_the_pipeline() {
    let start = std::time::Instant::now();
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../testdata");
    let mut files = Vec::new();
    crate::util::svgs(&root, &mut files);
    assert!(files.len() >= 20, "only {} testdata SVGs", files.len());
    let mut tally = Tally::default();
    let mut rng = Rng(0x5712_0ce5);
    for f in &files {
        let original = std::fs::read(f).unwrap();
        // The unmutated file must render: the mutants start from a scene
        // that reaches every stage.
        let o = pipeline(&original, &f.display().to_string());
        assert!(
            matches!(o, Outcome::Rendered { .. }),
            "{}: {o:?}",
            f.display()
        );
        for m in 0..MUTANTS_PER_FILE {
            let mut b = original.clone();
            let edits = 1 + rng.below(4);
            for _ in 0..edits {
                mutate_once(&mut b, &mut rng);
            }
            let what = format!("{} mutant {m} ({edits} edits)", f.display());
            let o = pipeline(&b, &what);
            tally.add(&o);
        }
    }
    println!(
        "fuzz: {} mutants of {} testdata files in {:.1?}: {tally:?}",
        tally.total(),
        files.len(),
        start.elapsed()
    );
    // Many mutants must still parse and render, or the fuzzer tests only
    // the parser.
    assert!(
        tally.rendered * 5 >= tally.total() * 2,
        "only {} of {} mutants rendered: {tally:?}",
        tally.rendered,
        tally.total()
    );
}

// ---------------------------------------------------------------------------
// Regressions: minimal inputs of what the fuzzers found, and the outcome
// each must have.

/// What a regression case must end in.
#[derive(Debug, Clone, Copy)]
enum Expect {
    Rendered,
    /// A clean refusal by the encoder (non-finite values).
    EncodeError,
    /// A clean refusal by the stroker.
    StrokeError,
    /// An image, or a clean refusal by the stroker.
    RenderedOrStrokeError,
}

fn doc(body: &str) -> String {
    format!(r#"<svg xmlns="http://www.w3.org/2000/svg" width="64" height="48">{body}</svg>"#)
}

const REGRESSIONS: &[(&str, &str, Expect)] = &[
    // Arcs: a large radius between close points is dropped by usvg (as
    // resvg does); an arc from a point 10^28 away is 90,000 lines, 1 s.
    (
        "huge-arc-radius",
        r#"<path d="M0 0 A1e20 1e20 0 1 1 10 10" fill="red" stroke="blue"/>"#,
        Expect::Rendered,
    ),
    (
        "arc-from-1e24",
        r#"<path d="M0 0 L1e24 0 A5 5 0 0 1 10 10" fill="red" stroke="blue"/>"#,
        Expect::Rendered,
    ),
    // A circle of radius 10^30: usvg makes 150,000 cubics of it (0.6 s).
    // Radius 10^38 is 3 million cubics and 9.7 million lines: 14 s in the
    // test profile, bounded but slow; not run here.
    (
        "circle-1e30",
        r#"<circle cx="10" cy="10" r="1e30" fill="red" stroke="blue"/>"#,
        Expect::Rendered,
    ),
    (
        "coordinates-1e38",
        r#"<path d="M0 0 L1e38 1e38 L5 5" fill="red" stroke="black" stroke-width="3"/>"#,
        Expect::Rendered,
    ),
    (
        "coordinates-1e39",
        r#"<path d="M0 0 L1e39 1e39 L5 5" fill="red" stroke="black" stroke-width="3"/>"#,
        Expect::Rendered,
    ),
    (
        "transform-overflow",
        r#"<path d="M0 0 L1e30 1e30 L5 5" fill="red" transform="scale(1e10)"/>"#,
        Expect::EncodeError,
    ),
    // Found by the generator: an infinite spiral arc length in the dash
    // pass (control points near f32::MAX, dash entries of 1e38 that pass the
    // dash-count bound) looped for ever, growing one dash until the process
    // ran out of memory. Fixed in crates/stroke/src/cpu/dash.rs: an
    // Overflow error.
    (
        "dash-infinite-arc-length",
        r#"<path d="M-16.99 0 L0 1e38 S3.4e38 0 48 54.545" fill="none" stroke="black" stroke-dasharray="1e38 15.24 26.62"/>"#,
        Expect::StrokeError,
    ),
    // Found by the generator: a dash piece of this arc got a NaN control
    // point (the §7.1 arm length 2 / (3 (1 + cos θ)) × chord is not finite
    // at θ = ±π) and the stroker failed with "malformed encoding: euler
    // spiral core: segment point 1 is not finite". Fixed in
    // crates/stroke/src/cpu/dash.rs (`push_piece` keeps such a piece as its
    // chord).
    (
        "dash-piece-nan-arm",
        r#"<path d="M0 1000015.449 A10.62 1 0 0 0 18.709 36.785" fill="none" stroke="black" stroke-width="28.11" stroke-miterlimit="1" stroke-dasharray="16.35 10.24 24.20" stroke-dashoffset="57.187"/>"#,
        Expect::Rendered,
    ),
    (
        "dash-piece-nan-arm-shrunk",
        r#"<path d="M0 0 S0 0 56.558 9.737 v24.583 C0 0 0 0 0 1e6 m0 15.449 A10.62 -1 0 0 0 18.709 36.785" fill="none" stroke="black" stroke-width="28.11" stroke-miterlimit="1" stroke-dasharray="16.35 10.24 24.20" stroke-dashoffset="57.187"/>"#,
        Expect::Rendered,
    ),
    (
        "too-many-dashes",
        r#"<path d="M0 10 L4e6 10" stroke="black" stroke-dasharray="0.5 0.5"/>"#,
        Expect::StrokeError,
    ),
    (
        "stroke-width-1e38",
        r#"<path d="M10 10 C50 90 90 10 50 50" fill="none" stroke="black" stroke-width="1e38"/>"#,
        Expect::RenderedOrStrokeError,
    ),
    (
        "tiny-dashes",
        r#"<path d="M0 0 L1e9 0" stroke="black" stroke-dasharray="1e-3 1e-3" transform="scale(1e-6)"/>"#,
        Expect::RenderedOrStrokeError,
    ),
    (
        "singular-transform",
        r#"<path d="M0 0 L50 0 L50 40 Z" fill="red" stroke="black" stroke-width="4" transform="matrix(1 2 2 4 0 0)"/>"#,
        Expect::Rendered,
    ),
    (
        "coincident-points",
        r#"<path d="M16 16 L16 16 C16 16 16 16 16 16 Q16 16 16 16 Z" fill="red" stroke="black" stroke-width="4" stroke-linecap="square" stroke-linejoin="miter"/>"#,
        Expect::Rendered,
    ),
];

/// [`pipeline`] on another thread, `None` if it has not finished after
/// `secs` (the thread is left running; the test process ends it).
fn pipeline_within(svg: String, what: &'static str, secs: u64) -> Option<Outcome> {
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        let _ = tx.send(pipeline(svg.as_bytes(), what));
    });
    rx.recv_timeout(std::time::Duration::from_secs(secs)).ok()
}

#[test]
fn regression_table() {
    for &(name, body, expect) in REGRESSIONS {
        let svg = doc(body);
        let t = std::time::Instant::now();
        let Some(o) = pipeline_within(svg.clone(), name, 30) else {
            panic!("{name}: not finished after 30 s\n{svg}");
        };
        println!("{name}: {o:?} in {:.2?}", t.elapsed());
        let ok = match expect {
            Expect::Rendered => matches!(o, Outcome::Rendered { .. }),
            Expect::EncodeError => o == Outcome::EncodeError,
            Expect::StrokeError => o == Outcome::StrokeError,
            Expect::RenderedOrStrokeError => {
                matches!(o, Outcome::Rendered { .. } | Outcome::StrokeError)
            }
        };
        assert!(ok, "{name}: expected {expect:?}, got {o:?}\n{svg}");
    }
}
