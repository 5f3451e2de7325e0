//! Peers' maximum error on the oracle's random cubics (measurements, not
//! pass/fail): tiny-skia 0.12 and kurbo 0.13 at the same overall tolerance
//! (budget in `oracle/peers.rs`). Run with `--nocapture` to see the table;
//! BENCHMARKS.md quotes it. Asserts only that the measurements are finite.

mod oracle;

use oracle::cases::cases;
use oracle::measure::{measure, rounded};
use oracle::peers::{kurbo_cubic, tiny_skia_cubic};
use oracle::stats::summarize;

/// Seeds shared with `oracle_strokex.rs` so all strokers see the same cases.
const SEED_BASE: u64 = 0x5EED_0000;

fn report(
    name: &str,
    tol: f64,
    n: usize,
    f: impl Fn(&oracle::cases::Case) -> Option<Vec<oracle::geom::Seg>>,
) {
    let mut errs = Vec::new();
    let mut lines = Vec::new();
    let mut over = 0usize;
    let mut none = 0usize;
    let mut worst = (0.0, String::new());
    for case in cases(SEED_BASE, n) {
        let case = rounded(&case);
        let Some(soup) = f(&case) else {
            none += 1;
            continue;
        };
        let Some(m) = measure(&case, &soup, tol) else {
            none += 1;
            continue;
        };
        assert!(
            m.upper.is_finite() && m.lower.is_finite(),
            "{}",
            case.describe()
        );
        if m.lower > tol {
            over += 1;
        }
        if m.lower > worst.0 {
            worst = (m.lower, case.describe());
        }
        errs.push(m.upper / tol);
        lines.push(m.lines as f64);
    }
    let e = summarize(&errs).expect("no measurements");
    let l = summarize(&lines).expect("no measurements");
    let total: f64 = lines.iter().sum();
    println!(
        "PEER {name} tol={tol}: cases={n} no_output={none} beyond_tol(certain)={over} \
         max_err={:.4}px ({:.3}×tol) total_lines={total} \n  err/tol: {e}\n  lines: {l}\n  worst: {}",
        e.max * tol,
        e.max,
        worst.1
    );
}

#[test]
fn peers_error_at_0_25() {
    report("tiny-skia", 0.25, 2000, |c| {
        tiny_skia_cubic(&c.cubic, c.width(), c.cap, 0.25)
    });
    report("kurbo", 0.25, 2000, |c| {
        Some(kurbo_cubic(&c.cubic, c.width(), c.cap, 0.25))
    });
}

#[test]
fn peers_error_at_0_05() {
    report("tiny-skia", 0.05, 500, |c| {
        tiny_skia_cubic(&c.cubic, c.width(), c.cap, 0.05)
    });
    report("kurbo", 0.05, 500, |c| {
        Some(kurbo_cubic(&c.cubic, c.width(), c.cap, 0.05))
    });
}

#[test]
fn peers_error_at_1() {
    report("tiny-skia", 1.0, 1000, |c| {
        tiny_skia_cubic(&c.cubic, c.width(), c.cap, 1.0)
    });
    report("kurbo", 1.0, 1000, |c| {
        Some(kurbo_cubic(&c.cubic, c.width(), c.cap, 1.0))
    });
}

#[test]
fn peers_error_at_0_01() {
    report("tiny-skia", 0.01, 300, |c| {
        tiny_skia_cubic(&c.cubic, c.width(), c.cap, 0.01)
    });
    report("kurbo", 0.01, 300, |c| {
        Some(kurbo_cubic(&c.cubic, c.width(), c.cap, 0.01))
    });
}
