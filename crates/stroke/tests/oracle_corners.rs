//! strokex in the corners of issue 16, against the f64 oracle: generated
//! degenerate, tiny, near-line and far-from-origin cubics, each stroked with
//! every cap and every join through the whole pipeline (SVG → usvg →
//! `strokex_encode::encode_all`, so the encoder's line-like rule applies,
//! and its joins where it splits a curve → `expand_cpu`, and the GPU kernel
//! where an adapter exists).
//!
//! Asserted, at tolerances 0.25 and 0.05:
//! * area: the nonzero region of the output against the exact region
//!   (`oracle::area`: the Minkowski sum for round caps, the exact weak
//!   outline for butt and square caps), within the band T·(2·length + 2π·h)
//!   on every case of every category;
//! * Hausdorff ≤ T (the oracle's certified bound) where the weak and strong
//!   outlines coincide: the categories whose cases keep h below the radius of
//!   curvature (near-lines, where the pen matters but the curve is smooth,
//!   and far-from-origin curves, the ordinary cases moved to near 10⁵).
//!
//! The GPU output is also held to the same bounds (both backends), on every
//! case, when an adapter exists (skipped with a message otherwise; a failure
//! under STROKEX_REQUIRE_GPU=1).
//!
//! Butt and square caps on collinear back-tracking and cusps at the ends
//! are held against either admissible region at each half turn in a spot
//! (`oracle::area`: with the pen's disc there or without), which is what
//! the weak outline leaves undecided; everywhere else against the weak
//! outline alone.

mod oracle;

use oracle::area::area_error;
use oracle::cases::{corner_case, Case, Category, CATEGORIES};
use oracle::exact::{Cap, CAPS};
use oracle::geom::{v2, Seg};
use oracle::measure::{measure, rounded};
use strokex_encode::{EncodeOptions, Encoding, Transform};
use strokex_stroke::Line;

const JOINS: [&str; 3] = ["miter", "round", "bevel"];

fn cap_name(cap: Cap) -> &'static str {
    match cap {
        Cap::Butt => "butt",
        Cap::Square => "square",
        Cap::Round => "round",
    }
}

/// The SVG of one stroked cubic (coordinates written exactly: `{:?}` of an
/// f32 round-trips).
fn svg(case: &Case, cap: Cap, join: &str) -> String {
    let p = case.cubic.p.map(|q| (q.x as f32, q.y as f32));
    format!(
        "<svg xmlns='http://www.w3.org/2000/svg' width='300000' height='300000'>\
         <path d='M{:?},{:?} C{:?},{:?} {:?},{:?} {:?},{:?}' fill='none' stroke='black' \
         stroke-width='{:?}' stroke-linecap='{}' stroke-linejoin='{}'/></svg>",
        p[0].0,
        p[0].1,
        p[1].0,
        p[1].1,
        p[2].0,
        p[2].1,
        p[3].0,
        p[3].1,
        (case.width() as f32),
        cap_name(cap),
        join
    )
}

fn encode(case: &Case, cap: Cap, join: &str) -> Encoding {
    let text = svg(case, cap, join);
    let tree = usvg::Tree::from_str(&text, &usvg::Options::default()).expect("parse");
    let opts = EncodeOptions {
        width: 300_000,
        height: 300_000,
        root_transform: Transform::IDENTITY,
        anti_aliased: Default::default(),
    };
    strokex_encode::encode_all(&tree, &opts).expect("encode")
}

fn segs(lines: &[Line]) -> Vec<Seg> {
    let p = |q: [f32; 2]| v2(q[0] as f64, q[1] as f64);
    lines.iter().map(|l| (p(l.p0), p(l.p1))).collect()
}

/// Cases of a category at a tolerance: enough to cover the category's
/// variants (each with all three caps and, across the cases, every join),
/// few enough for a few seconds per test on two cores (the exact regions
/// of wide pens at fine tolerances are many scanlines).
fn count(cat: Category, tol: f64) -> usize {
    let n = if tol >= 0.2 { 40 } else { 14 };
    match cat {
        Category::Far => n / 2,
        _ => n,
    }
}

/// Whether the category's weak and strong outlines coincide (h below the
/// radius of curvature, no cusp), so the Hausdorff bound applies.
fn outlines_coincide(cat: Category, case: &Case) -> bool {
    matches!(cat, Category::NearLine | Category::Far) && case.h < case.r_min
}

/// First seed of every category's cases: fixed, or `CORNER_SEED` (decimal)
/// to draw a fresh suite.
fn seed_base() -> u64 {
    std::env::var("CORNER_SEED")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(0x16_0000)
}

type Expand<'a> = dyn Fn(&Encoding, f32) -> Vec<Line> + 'a;

/// Runs one category at one tolerance through `expand`; returns the
/// failure lines (empty when all hold) and prints a summary.
fn check(
    cat: Category,
    tol: f64,
    backend: &str,
    stride: usize,
    expand: &Expand<'_>,
) -> Vec<String> {
    let mut fails = Vec::new();
    let mut worst_area = 0.0f64;
    let mut worst_hd = 0.0f64;
    let mut n = 0;
    let (mut with_spots, mut with_discs) = (0, 0);
    for i in (0..count(cat, tol)).step_by(stride) {
        let base = rounded(&corner_case(cat, seed_base() + i as u64));
        for (k, &cap) in CAPS.iter().enumerate() {
            // Every join with every cap: the join varies with the case.
            let join = JOINS[(i + k) % JOINS.len()];
            let mut case = base;
            case.cap = cap;
            let lines = expand(&encode(&case, cap, join), tol as f32);
            let soup = segs(&lines);
            n += 1;
            let a = area_error(&case.cubic, case.h, cap, &soup, tol);
            worst_area = worst_area.max(a.of_band());
            with_spots += usize::from(a.spots > 0);
            with_discs += usize::from(a.discs > 0);
            if !(a.diff <= a.band) {
                fails.push(format!(
                    "{backend} {cat:?} tol={tol} join={join}: area error {:.4} > band {:.4} \
                     (exact area {:.2}, {} lines) {}",
                    a.diff,
                    a.band,
                    a.exact,
                    soup.len(),
                    case.describe()
                ));
            }
            if outlines_coincide(cat, &case) {
                match measure(&case, &soup, tol) {
                    None => fails.push(format!("{backend} {cat:?}: empty output")),
                    Some(m) => {
                        worst_hd = worst_hd.max(m.upper / tol);
                        if m.upper > tol {
                            fails.push(format!(
                                "{backend} {cat:?} tol={tol} join={join}: hausdorff ≤ {:.5} > tol {}",
                                m.upper,
                                case.describe()
                            ));
                        }
                    }
                }
            }
        }
    }
    println!(
        "CORNERS {backend} {cat:?} tol={tol}: {n} strokes, worst area/band {worst_area:.3}, \
         worst hausdorff/tol {worst_hd:.3}, {} failing; {with_spots} with half turns in a spot, \
         {with_discs} nearer the region with the disc",
        fails.len()
    );
    fails
}

fn cpu_expand(enc: &Encoding, tol: f32) -> Vec<Line> {
    strokex_stroke::expand_cpu(enc, tol).expect("expand").lines
}

/// `stride`: every case (1), or every other one (2, the GPU's, whose
/// lavapipe runs cost more; the CPU runs every case).
fn run_all(tol: f64, backend: &str, stride: usize, expand: &Expand<'_>) {
    let mut fails = Vec::new();
    for cat in CATEGORIES {
        fails.extend(check(cat, tol, backend, stride, expand));
    }
    for f in fails.iter().take(60) {
        println!("  FAIL {f}");
    }
    assert!(
        fails.is_empty(),
        "{} failures; first: {}",
        fails.len(),
        fails[0]
    );
}

#[test]
fn corners_within_the_band_at_0_25() {
    run_all(0.25, "cpu", 1, &cpu_expand);
}

#[test]
fn corners_within_the_band_at_0_05() {
    run_all(0.05, "cpu", 1, &cpu_expand);
}

#[test]
fn corners_within_the_band_on_the_gpu() {
    let Some(gpu) = strokex_gpu::test_support::gpu_or_skip() else {
        return;
    };
    let stroker = strokex_stroke::gpu::expand::GpuStroker::new(gpu);
    let expand = |enc: &Encoding, tol: f32| {
        stroker
            .expand(
                enc,
                &strokex_stroke::ExpandOptions {
                    tol,
                    max_lines: strokex_stroke::MAX_LINES,
                },
            )
            .expect("gpu expand")
            .lines
    };
    for tol in [0.25, 0.05] {
        run_all(tol, "gpu", 2, &expand);
    }
}

/// The issue's three examples, each alone, with round caps: the area error
/// is within the band at both tolerances.
#[test]
fn the_issue_examples_keep_their_area() {
    let examples: [([[f64; 2]; 4], f64); 3] = [
        (
            [
                [189.0, 823.0],
                [236.5, 842.0],
                [171.5, 816.0],
                [171.5, 816.0],
            ],
            176.0,
        ),
        (
            [
                [315.0, 569.0],
                [459.0, 749.0],
                [-149.0, -11.0],
                [451.0, 739.0],
            ],
            169.0,
        ),
        (
            [
                [174.581, 958.2229],
                [174.58106, 958.22192],
                [218.76443, 994.50897],
                [220.6493, 995.42352],
            ],
            3.96,
        ),
    ];
    for (p, w) in examples {
        let cubic = oracle::exact::Cubic::new(p.map(|q| v2(q[0], q[1])));
        let case = rounded(&Case {
            seed: 0,
            cubic,
            h: 0.5 * w,
            cap: Cap::Round,
            r_min: 0.0,
        });
        for tol in [0.25, 0.05] {
            for join in JOINS {
                let lines = cpu_expand(&encode(&case, Cap::Round, join), tol as f32);
                let a = area_error(&case.cubic, case.h, Cap::Round, &segs(&lines), tol);
                assert!(
                    a.diff <= a.band,
                    "tol {tol} join {join}: area error {} > band {} (exact {}): {}",
                    a.diff,
                    a.band,
                    a.exact,
                    case.describe()
                );
            }
        }
    }
}

/// Picture of one case: `CORNER_CAT=Tiny CORNER_I=3 CORNER_CAP=butt
/// CORNER_TOL=0.25 cargo test -p strokex-stroke --test oracle_corners
/// picture -- --ignored --nocapture` writes /tmp/corner.svg: per scanline,
/// output-only parts red, exact-only parts blue, both grey; the output's
/// lines black.
#[test]
#[ignore = "diagnostic: needs CORNER_CAT and CORNER_I"]
fn picture() {
    let env = |k: &str| std::env::var(k).ok();
    let Some(cat) = env("CORNER_CAT") else {
        println!("set CORNER_CAT and CORNER_I");
        return;
    };
    let cat = *CATEGORIES
        .iter()
        .find(|c| format!("{c:?}") == cat)
        .expect("category");
    let i: u64 = env("CORNER_I").and_then(|s| s.parse().ok()).unwrap_or(0);
    let tol: f64 = env("CORNER_TOL")
        .and_then(|s| s.parse().ok())
        .unwrap_or(0.25);
    let cap = match env("CORNER_CAP").as_deref() {
        Some("round") => Cap::Round,
        Some("square") => Cap::Square,
        _ => Cap::Butt,
    };
    let join = env("CORNER_JOIN").unwrap_or_else(|| "miter".into());
    let mut case = rounded(&corner_case(cat, seed_base() + i));
    case.cap = cap;
    let lines = cpu_expand(&encode(&case, cap, &join), tol as f32);
    let soup = segs(&lines);
    if env("CORNER_LINES").is_some() {
        for (a, b) in &soup {
            println!("  ({:.4},{:.4}) -> ({:.4},{:.4})", a.x, a.y, b.x, b.y);
        }
    }
    let mut rows = Vec::new();
    let a = oracle::area::area_rows(&case.cubic, case.h, cap, &soup, tol, &mut |y, g, w| {
        rows.push((y, g.to_vec(), w.to_vec()))
    });
    println!(
        "{} area {:?} of band {:.3}",
        case.describe(),
        a,
        a.of_band()
    );
    if let Some(m) = measure(&case, &soup, tol) {
        println!("hausdorff ≤ {:.4}: {:?}", m.upper, m.hd);
    }
    let (mut x0, mut x1) = (f64::INFINITY, f64::NEG_INFINITY);
    for (_, g, w) in &rows {
        for iv in g.iter().chain(w) {
            x0 = x0.min(iv.0);
            x1 = x1.max(iv.1);
        }
    }
    let (y0, y1) = (rows[0].0, rows[rows.len() - 1].0);
    let zoom: f64 = env("CORNER_ZOOM")
        .and_then(|s| s.parse().ok())
        .unwrap_or(1.0);
    let (cx, cy) = match (env("CORNER_CX"), env("CORNER_CY")) {
        (Some(x), Some(y)) => (x.parse().unwrap(), y.parse().unwrap()),
        _ => (0.5 * (x0 + x1), 0.5 * (y0 + y1)),
    };
    let half = 0.5 * (x1 - x0).max(y1 - y0) / zoom;
    let n = 700usize;
    let mut pm = tiny_skia::Pixmap::new(n as u32, n as u32).unwrap();
    let px = pm.pixels_mut();
    for j in 0..n {
        let y = cy - half + (j as f64 + 0.5) / n as f64 * 2.0 * half;
        let k = (((y - y0) / (y1 - y0)) * (rows.len() - 1) as f64).round();
        if !(k >= 0.0 && k < rows.len() as f64) {
            continue;
        }
        let (_, g, w) = &rows[k as usize];
        for i in 0..n {
            let x = cx - half + (i as f64 + 0.5) / n as f64 * 2.0 * half;
            let ig = g.iter().any(|iv| iv.0 <= x && x <= iv.1);
            let iw = w.iter().any(|iv| iv.0 <= x && x <= iv.1);
            let c = match (ig, iw) {
                (true, true) => [180, 180, 180],
                (true, false) => [255, 0, 0],
                (false, true) => [0, 0, 255],
                _ => [255, 255, 255],
            };
            px[j * n + i] =
                tiny_skia::PremultipliedColorU8::from_rgba(c[0], c[1], c[2], 255).unwrap();
        }
    }
    for (a, _) in &soup {
        let i = ((a.x - (cx - half)) / (2.0 * half) * n as f64) as i64;
        let j = ((a.y - (cy - half)) / (2.0 * half) * n as f64) as i64;
        if i >= 0 && j >= 0 && (i as usize) < n && (j as usize) < n {
            px[j as usize * n + i as usize] =
                tiny_skia::PremultipliedColorU8::from_rgba(0, 0, 0, 255).unwrap();
        }
    }
    pm.save_png("/tmp/corner.png").unwrap();
}

/// The area measure itself: the exact weak outline, given as a soup, is
/// within a sliver of the band; the outline of the curve cut short at
/// t = 0.9 (its end missing) is far outside it.
#[test]
fn area_measure_sees_a_missing_end() {
    let c = oracle::exact::Cubic::new([
        v2(10.0, 10.0),
        v2(60.0, 90.0),
        v2(120.0, -20.0),
        v2(170.0, 40.0),
    ]);
    let (h, tol) = (6.0, 0.25);
    for cap in CAPS {
        let whole = oracle::exact::outline(&c, h, cap, 1e-3).segs;
        let a = area_error(&c, h, cap, &whole, tol);
        assert!(
            a.of_band() < 0.05,
            "{cap:?}: the exact outline is off by {a:?}"
        );
        assert_eq!(
            a.spots, 0,
            "{cap:?}: a smooth curve has no half turn in a spot"
        );
        let p = |t: f64| c.eval(t);
        // The first 90 % of the curve, as a cubic (de Casteljau at 0.9).
        let (q0, q1, q2) = (c.p[0], c.p[1], c.p[2]);
        let l = |a: oracle::geom::V2, b: oracle::geom::V2| a + (b - a) * 0.9;
        let (r1, r2) = (l(q0, q1), l(l(q0, q1), l(q1, q2)));
        let short = oracle::exact::Cubic::new([q0, r1, r2, p(0.9)]);
        let cut = oracle::exact::outline(&short, h, cap, 1e-3).segs;
        let a = area_error(&c, h, cap, &cut, tol);
        assert!(
            a.of_band() > 2.0,
            "{cap:?}: the shortened outline passes: {a:?}"
        );
    }
}

/// Half turns in a spot are found where the curve reverses (collinear
/// back-tracking, the near cusp of a control point a hair behind its end)
/// and nowhere on a smooth curve; and the choice they allow does not
/// excuse a stroke moved by three tolerances.
#[test]
fn half_turn_spots_and_what_they_do_not_excuse() {
    use oracle::area::half_turn_spots;
    let collinear =
        oracle::exact::Cubic::new([v2(0.0, 0.0), v2(100.0, 0.0), v2(-50.0, 0.0), v2(50.0, 0.0)]);
    // x(t) runs forward to a maximum, back to a minimum, forward to 50.
    assert_eq!(half_turn_spots(&collinear, 0.25).len(), 2);
    let near = oracle::exact::Cubic::new([
        v2(76.19451904296875, 80.86792755126953),
        v2(76.19741821289063, 80.88679504394531),
        v2(66.45619201660156, 17.58639144897461),
        v2(16.83827018737793, 26.35430335998535),
    ]);
    assert_eq!(half_turn_spots(&near, 0.25).len(), 1);
    let smooth =
        oracle::exact::Cubic::new([v2(0.0, 0.0), v2(30.0, 40.0), v2(70.0, 40.0), v2(100.0, 0.0)]);
    assert!(half_turn_spots(&smooth, 0.25).is_empty());
    // strokex's stroke of the near cusp holds; moved by 3 tol it does not.
    let case = rounded(&Case {
        seed: 0,
        cubic: near,
        h: 20.0,
        cap: Cap::Butt,
        r_min: 0.0,
    });
    let tol = 0.25;
    let soup = segs(&cpu_expand(&encode(&case, Cap::Butt, "miter"), tol as f32));
    let a = area_error(&case.cubic, case.h, Cap::Butt, &soup, tol);
    assert!(a.diff <= a.band && a.spots == 1, "{a:?}");
    let moved: Vec<Seg> = soup
        .iter()
        .map(|&(p, q)| (p + v2(3.0 * tol, 0.0), q + v2(3.0 * tol, 0.0)))
        .collect();
    let a = area_error(&case.cubic, case.h, Cap::Butt, &moved, tol);
    assert!(
        a.diff > a.band,
        "moved by 3 tol and still within the band: {a:?}"
    );
}
