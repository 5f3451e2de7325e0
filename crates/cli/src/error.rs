//! Why a render failed: [`Error`]. Messages say what went wrong without the
//! file name; the caller knows which file it gave (the CLI prints
//! `strokex: FILE: MESSAGE`).

/// Why a render, expansion or parse failed.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// The bytes are not an SVG usvg can read (its message), the file is
    /// empty, or parsing took longer than allowed.
    #[error("{0}")]
    Parse(String),
    /// Options that contradict each other or are out of range.
    #[error("{0}")]
    Options(String),
    /// The output size is not a positive finite size, or above a limit.
    #[error("{0}")]
    Size(String),
    #[error("encoding: {0}")]
    Encode(#[from] strokex_encode::EncodeError),
    #[error("stroke expansion: {0}")]
    Expand(#[from] strokex_stroke::StrokeError),
    #[error("rasterizing: {0}")]
    Raster(#[from] strokex_raster::RasterError),
    /// `Backend::Gpu` was asked for and there is no wgpu adapter at all.
    #[error("--backend gpu: {0}")]
    NoAdapter(String),
    /// `Backend::Gpu` was asked for and its device could not be created.
    #[error("--backend gpu: {0}")]
    Gpu(String),
    /// The outlines hold a value no file format can carry (a non-finite
    /// coordinate).
    #[error("stroke expansion: {0}")]
    Outline(String),
}
