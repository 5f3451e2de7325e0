//! f64 accuracy oracle for stroke expansion (issue 3, "Tests and measurements").
//!
//! Shared by the `oracle_*` test binaries and by `benches/expand.rs` (via
//! `#[path]`), so not every binary uses every item: dead-code warnings are
//! silenced for this module only.
//!
//! * [`geom`]: 2-D vectors and point–segment distance.
//! * [`exact`]: the exact stroke outline of one cubic Bézier — parallel curves
//!   p(t) ± h·n(t) and caps — sampled to a polyline with a known sampling error.
//! * [`hausdorff`]: certified two-sided Hausdorff distance between line soups,
//!   with a uniform-grid nearest-segment index.
//! * [`nopt`]: the paper's near-optimal line count n = ∫√|κ| ds · √(1/(8d))
//!   (§2.1) evaluated numerically on the two parallel curves.
//! * [`area`]: the nonzero region of a soup against the exact stroked region
//!   (Minkowski sum for round caps, weak outline otherwise), as an area error
//!   against the tolerance band T·(2·length + 2π·h) (issue 16).
//! * [`cases`]: seeded random single-cubic stroke cases (h below the radius of
//!   curvature everywhere).
//! * [`flatten`]: Wang's-formula flattener with a known bound (for peers whose
//!   output contains curves).
//! * [`peers`]: tiny-skia and kurbo strokers flattened at the same overall
//!   tolerance.
#![allow(dead_code)]

pub mod area;
pub mod cases;
pub mod exact;
pub mod flatten;
pub mod geom;
pub mod hausdorff;
pub mod measure;
pub mod nopt;
pub mod peers;
pub mod stats;
