//! strokex-raster: the binning rasterizer and the compositor, on the GPU
//! ([`gpu`]: `shaders/bin.wgsl`, `shaders/fine.wgsl`) and as their CPU twin.
//!
//! Line soup (paper §8.1: unordered directed lines in device pixels, closed
//! loops per path) is binned into 16 × 16 tiles ([`bin`]), rasterized per
//! tile by exact signed-area accumulation in fixed point ([`fine`]), or by
//! the winding at pixel centres for paths drawn without anti-aliasing
//! ([`aliased`]), or by tiny-skia's 4 × 4 samples to match resvg
//! ([`sampled`]), and
//! composited in draw order, source-over on premultiplied RGBA, with group
//! layers and clip masks ([`composite`]), all driven by one flat scene
//! ([`scene`]: every path numbered once, paints as flat records
//! ([`paint`]), the draw list as a linear command stream). Every stage
//! works on flat buffers in a fixed order, so the compute shaders follow
//! the CPU code expression for expression, and the output is byte-identical
//! from run to run on either (tile rows run in parallel on the CPU, pieces
//! reach their tiles in atomic order on the GPU, and the fixed-point sums
//! make neither matter).
//!
//! Entry points: [`render`] / [`render_cpu`] for a whole encoding on the
//! CPU, [`gpu::GpuRasterizer::render`] on the GPU, [`coverage`] for one
//! path's coverage mask.

pub mod aliased;
pub mod band;
pub mod bin;
pub mod blend;
pub mod bytes;
pub mod composite;
pub mod coverage;
pub mod fine;
mod fixed;
pub mod gpu;
pub mod gradient;
pub mod image;
pub mod line;
pub mod overlap;
mod piece;

pub mod paint;
mod render;
pub mod sampled;
pub mod scene;
pub mod tile;
mod validate;

pub use bin::{BinStats, Grid, PathTiles, TileEntry};
pub use coverage::{coverage, coverage_accumulated, PathCoverage};
pub use line::{group_by_path, polygon, AsLine, LineSeg, LineSource};
pub use render::{
    background_premul, check_size, render, render_cpu, render_premultiplied, render_with_budget,
    to_premultiplied_rgba8, to_rgba8, warnings, Image, Rendered, MAX_PIXELS,
};
pub use scene::{flatten_scene, FlatScene};
pub use tile::{Piece, TILE, TILE_PIXELS};
pub use validate::path_rules;

/// Why a scene could not be rasterized.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum RasterError {
    #[error("line {line}: non-finite coordinate")]
    NonFinite { line: usize },
    #[error("path {path_ix}: {source}")]
    Path {
        path_ix: usize,
        #[source]
        source: Box<RasterError>,
    },
    #[error("line names path {path_ix}, but the encoding has {n_paths} paths")]
    PathIndex { path_ix: u32, n_paths: usize },
    #[error("malformed encoding: {0}")]
    Malformed(String),
    #[error("image of {width} x {height} pixels is too large")]
    TooLarge { width: u32, height: u32 },
    /// The scene does not fit the GPU rasterizer (a binding limit, the
    /// layer stack); the CPU twin can draw it.
    #[error("too large for the GPU rasterizer: {0}")]
    DeviceLimit(String),
    #[error("GPU rasterizer: {0}")]
    Gpu(String),
}
