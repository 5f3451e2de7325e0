//! Whole-pipeline tests of the strokex library: its images against resvg
//! and a 16x ground truth, culling, and each GPU stage against its CPU twin
//! on real SVGs. One test binary (the CLI's own process tests are the
//! `cli` binary).

mod anti_alias;
mod banded;
mod culling;
mod gpu_raster;
mod gpu_soup;
mod ground_truth;
mod hostile_offscreen;
mod resvg_compare;
mod suite;
mod suite_floors;
mod truth;
mod util;
