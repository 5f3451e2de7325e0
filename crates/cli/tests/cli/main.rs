//! Integration tests of the `strokex` binary: one test binary (ripgrep
//! style), one module per area. Each test writes its inputs to a fresh temp
//! directory and runs the built binary on them.

mod args;
mod batch;
mod compare;
mod culling;
mod errors;
mod expand;
mod export;
mod flags;
mod fonts;
mod fuzz;
mod golden;
mod hostile;
mod info;
mod layering;
mod readme;
mod render;
mod snapshots;
mod suite_text;
mod util;
mod warnings;
