//! strokex-raster: the CPU twin of the binning rasterizer and the
//! compositor.
//!
//! Line soup (paper §8.1: unordered directed lines in device pixels, closed
//! loops per path) is binned into 16 × 16 tiles ([`bin`]), rasterized per
//! tile by exact signed-area accumulation ([`fine`]) and composited in draw
//! order, source-over on premultiplied RGBA, with group layers and clip
//! masks ([`composite`]). Every stage works on flat buffers in a fixed
//! order, so a compute-shader port can follow it stage by stage, and the
//! output is byte-identical from run to run (tile rows run in parallel, but
//! each pixel's arithmetic is done by one job in one order).
//!
//! Entry points: [`render`] / [`render_cpu`] for a whole encoding,
//! [`coverage`] for one path's coverage mask.

pub mod bin;
pub mod composite;
pub mod coverage;
pub mod fine;
pub mod gradient;
pub mod line;
mod render;
mod validate;

pub use bin::{BinStats, Grid, PathTiles, Piece, TileEntry, TILE};
pub use coverage::{coverage, PathCoverage};
pub use line::{group_by_path, polygon, AsLine, LineSeg, LineSource};
pub use render::{render, render_cpu, to_rgba8, Image, Rendered};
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
    #[error("clip {clip}: {source}")]
    Clip {
        clip: u32,
        #[source]
        source: Box<RasterError>,
    },
    #[error("clip {clip}: flattening its encoding failed: {message}")]
    ClipFlatten { clip: u32, message: String },
    #[error("malformed encoding: {0}")]
    Malformed(String),
    #[error("image of {width} x {height} pixels is too large")]
    TooLarge { width: u32, height: u32 },
}
