//! strokex's single-cubic strokes against the f64 oracle (issue 3):
//! * Hausdorff distance ≤ tol on 10,000 seeded random cubics at tol 0.25
//!   (plus smaller samples at 0.05 and 1.0), h below the radius of curvature
//!   everywhere, random caps. The bound asserted is the oracle's certified
//!   upper bound (measured distance + bracketing + sampling error, 1% of
//!   tol), i.e. the real bound, not a loosened one.
//! * Line count of the two parallel curves against the paper's near-optimal
//!   n_opt = √(1/(8·tol))·∫√|κ_h| ds_h over both sides (§2.1): median ratio
//!   ≤ 1.25 at tol 0.25 over cases with n_opt ≥ 4.

mod oracle;

use oracle::cases::{cases, Case};
use oracle::exact::Cap;
use oracle::geom::{v2, Seg, V2};
use oracle::measure::{measure, rounded};
use oracle::nopt::n_opt;
use oracle::stats::summarize;
use strokex_stroke::{stroke_single_cubic, Line};

/// Seeds shared with `oracle_peers.rs`.
const SEED_BASE: u64 = 0x5EED_0000;

fn sx_cap(cap: Cap) -> strokex_encode::Cap {
    match cap {
        Cap::Butt => strokex_encode::Cap::Butt,
        Cap::Square => strokex_encode::Cap::Square,
        Cap::Round => strokex_encode::Cap::Round,
    }
}

fn pts32(case: &Case) -> [[f32; 2]; 4] {
    case.cubic.p.map(|p| [p.x as f32, p.y as f32])
}

fn run(case: &Case, cap: Cap, tol: f64) -> Result<Vec<Line>, String> {
    stroke_single_cubic(
        pts32(case),
        case.width() as f32,
        strokex_encode::Join::Round,
        sx_cap(cap),
        tol as f32,
    )
    .map_err(|e| format!("stroke_single_cubic failed: {e}"))
}

fn segs(lines: &[Line]) -> Vec<Seg> {
    let p = |q: [f32; 2]| v2(q[0] as f64, q[1] as f64);
    lines.iter().map(|l| (p(l.p0), p(l.p1))).collect()
}

fn check_tolerance(tol: f64, n: usize) {
    let mut failures = Vec::new();
    let mut ratios = Vec::new();
    for case in cases(SEED_BASE, n) {
        let case = rounded(&case);
        let lines = match run(&case, case.cap, tol) {
            Ok(l) => l,
            Err(e) => {
                failures.push(format!("{e}: tol={tol} {}", case.describe()));
                continue;
            }
        };
        let soup = segs(&lines);
        match measure(&case, &soup, tol) {
            None => failures.push(format!("empty output: tol={tol} {}", case.describe())),
            Some(m) => {
                ratios.push(m.upper / tol);
                if m.upper > tol {
                    failures.push(format!(
                        "hausdorff in [{:.6}, {:.6}] (oracle eps {}·tol) > tol (soup→exact ≤ {:.5} at {:?}, \
                         exact→soup ≤ {:.5} at {:?}): tol={tol} {}",
                        m.lower,
                        m.upper,
                        m.eps_fraction,
                        m.hd.soup_to_exact.upper,
                        m.hd.soup_to_exact.witness,
                        m.hd.exact_to_soup.upper,
                        m.hd.exact_to_soup.witness,
                        case.describe()
                    ));
                }
            }
        }
    }
    if let Some(s) = summarize(&ratios) {
        println!("STROKEX tol={tol}: certified error/tol over {n} cases: {s}");
    }
    println!(
        "STROKEX tol={tol}: {} of {n} cases beyond tolerance",
        failures.len()
    );
    for f in failures.iter().take(20) {
        println!("  FAIL {f}");
    }
    assert!(
        failures.is_empty(),
        "{} of {n} cases beyond tol {tol}; first: {}",
        failures.len(),
        failures[0]
    );
}

#[test]
fn within_tolerance_0_25_on_10k_cubics() {
    check_tolerance(0.25, 10_000);
}

#[test]
fn within_tolerance_0_05() {
    check_tolerance(0.05, 1_000);
}

#[test]
fn within_tolerance_1() {
    check_tolerance(1.0, 2_000);
}

/// Lines of the two parallel curves: the butt-capped stroke minus its two
/// butt cap lines (identified by their end points, and required to be
/// exactly two so that the count is not guessed).
fn side_lines(case: &Case, tol: f64) -> Result<usize, String> {
    let lines = run(case, Cap::Butt, tol)?;
    let c = &case.cubic;
    let near = |a: V2, b: V2| (a - b).len() <= 1e-3 * (1.0 + case.h);
    let mut caps = 0;
    for (a, b) in segs(&lines) {
        for t in [0.0, 1.0] {
            let l = c.offset_point(t, case.h);
            let r = c.offset_point(t, -case.h);
            if (near(a, l) && near(b, r)) || (near(a, r) && near(b, l)) {
                caps += 1;
            }
        }
    }
    if caps != 2 {
        return Err(format!(
            "found {caps} butt cap lines, expected 2: {}",
            case.describe()
        ));
    }
    Ok(lines.len() - 2)
}

#[test]
fn line_count_near_optimal_at_0_25() {
    let tol = 0.25;
    const MIN_N_OPT: f64 = 4.0;
    let mut ratios = Vec::new();
    let mut all = Vec::new();
    let mut errors = Vec::new();
    let n = 10_000;
    for case in cases(SEED_BASE, n) {
        let case = rounded(&case);
        let nopt = n_opt(&case.cubic, case.h, tol);
        match side_lines(&case, tol) {
            Ok(k) => {
                let r = k as f64 / nopt;
                all.push(r);
                if nopt >= MIN_N_OPT {
                    ratios.push(r);
                }
            }
            Err(e) => errors.push(e),
        }
    }
    assert!(
        errors.is_empty(),
        "{} errors; first: {}",
        errors.len(),
        errors[0]
    );
    let s = summarize(&ratios).expect("no case with n_opt >= 4");
    println!("STROKEX tol={tol}: side lines / n_opt, n_opt >= {MIN_N_OPT}: {s}");
    if let Some(a) = summarize(&all) {
        println!("STROKEX tol={tol}: side lines / n_opt, all cases: {a}");
    }
    assert!(s.median <= 1.25, "median ratio {} > 1.25 ({s})", s.median);
    // Fewer lines than the asymptotic optimum by a wide margin would mean the
    // tolerance cannot hold; the tolerance tests check that directly.
    assert!(s.min > 0.0);
}

#[test]
fn within_tolerance_0_01() {
    check_tolerance(0.01, 300);
}

/// Reproduce one case: `ORACLE_SEED=<seed> ORACLE_TOL=<tol> cargo test -p
/// strokex-stroke --test oracle_strokex repro -- --ignored --nocapture`
/// prints the case, strokex's lines and the bracket.
#[test]
#[ignore = "diagnostic: needs ORACLE_SEED"]
fn repro() {
    let Some(seed) = std::env::var("ORACLE_SEED")
        .ok()
        .and_then(|s| s.parse::<u64>().ok())
    else {
        println!("set ORACLE_SEED to a seed printed by a failure");
        return;
    };
    let tol = std::env::var("ORACLE_TOL")
        .ok()
        .and_then(|s| s.parse::<f64>().ok())
        .unwrap_or(0.25);
    let case = rounded(&oracle::cases::case_from_seed(seed));
    println!("{} tol={tol}", case.describe());
    let lines = run(&case, case.cap, tol).expect("stroke_single_cubic");
    for l in &lines {
        println!("  line {:?} -> {:?}", l.p0, l.p1);
    }
    let m = measure(&case, &segs(&lines), tol).expect("empty output");
    println!(
        "{} lines, hausdorff in [{}, {}]: {:?}",
        m.lines, m.lower, m.upper, m.hd
    );
    assert!(m.upper.is_finite());
}
