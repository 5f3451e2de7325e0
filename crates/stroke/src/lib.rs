//! strokex-stroke: stroke expansion of encoded scenes into line soup, after
//! "GPU-friendly Stroke Expansion" (Levien & Uguray 2024).
//!
//! * [`cpu`]: the CPU twin of the GPU kernels: tag scan (§8.2), the
//!   per-segment flatten kernel with joins and caps (§8.1, Algorithm 1), and
//!   the CPU-only dash pass.
//! * [`soup`]: the output, [`Line`] (20 bytes, shared with WGSL) and
//!   [`LineSoup`].
//! * [`builder`]: hand-built encodings in the stream format.
//!
//! # Entry points
//!
//! ```text
//! pub fn expand_cpu(enc: &Encoding, tol: f32) -> Result<LineSoup, StrokeError>
//! pub fn expand_cpu_with(enc: &Encoding, opts: &ExpandOptions) -> Result<LineSoup, StrokeError>
//! pub fn stroke_single_cubic(pts: [[f32; 2]; 4], width: f32, join: Join, cap: Cap, tol: f32)
//!     -> Result<Vec<Line>, StrokeError>
//! ```
//!
//! `tol` is the flattening tolerance in device pixels (finite, > 0; values
//! below [`MIN_TOLERANCE`] are raised to it). Output lines are in device
//! pixels, grouped by path in draw order, deterministic. Bounded output: at
//! most [`MAX_LINES`] lines (or `ExpandOptions::max_lines`); a scene that
//! would need more fails with [`StrokeError::TooManyLines`] instead of
//! allocating without bound.

pub mod builder;
pub mod cpu;
pub mod euler;
pub mod gpu;
pub mod soup;
pub mod validate;

pub use soup::{Line, LineSoup};

use strokex_encode::{Cap, Encoding, Join, Style, Transform};

/// Default bound on the number of output lines (16.7 M lines, 320 MiB).
pub const MAX_LINES: usize = 1 << 24;

/// The tolerance strokex renders with unless told otherwise (device
/// pixels), the CLI's `--tolerance` default. At 0.25 px, the flattening
/// error of curved edges showed in the 16× ground truth comparison
/// (`crates/raster/tests/ground_truth.rs`): strokex's mean error on the
/// corpus' shape tests was above tiny-skia's (0.626 against 0.595); at
/// 0.1 px it is below (BENCHMARKS.md has the figures). The price is about
/// √2.5 ≈ 1.6 times the lines.
pub const DEFAULT_TOLERANCE: f32 = 0.1;

/// Tolerances below this (device pixels) are raised to it: f32 device
/// coordinates of a few thousand pixels resolve about 2·10⁻⁴ px, so a finer
/// tolerance only multiplies the output.
pub const MIN_TOLERANCE: f32 = 1e-4;

/// Why a scene could not be expanded.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum StrokeError {
    #[error("non-finite input: {0}")]
    NonFinite(String),
    #[error("tolerance {0} is not a finite positive number")]
    BadTolerance(f32),
    #[error("malformed encoding: {0}")]
    Malformed(String),
    #[error("scene needs more than {limit} output lines")]
    TooManyLines { limit: usize },
    #[error("path {path}: dash pattern would make more than {limit} dashes")]
    TooManyDashes { path: usize, limit: usize },
    #[error("path {path}: device-space output overflows f32")]
    Overflow { path: u32 },
    /// A wgpu failure of the GPU kernels (device, validation, memory,
    /// readback), with wgpu's message.
    #[error("GPU: {0}")]
    Gpu(String),
}

/// Options of [`expand_cpu_with`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ExpandOptions {
    /// Flattening tolerance, device pixels.
    pub tol: f32,
    /// Most output lines before failing with [`StrokeError::TooManyLines`].
    pub max_lines: usize,
}

/// Expand every path of `enc` (fills and strokes) to line soup at device
/// tolerance `tol`. See the crate docs.
pub fn expand_cpu(enc: &Encoding, tol: f32) -> Result<LineSoup, StrokeError> {
    expand_cpu_with(
        enc,
        &ExpandOptions {
            tol,
            max_lines: MAX_LINES,
        },
    )
}

/// [`expand_cpu`] with explicit options.
pub fn expand_cpu_with(enc: &Encoding, opts: &ExpandOptions) -> Result<LineSoup, StrokeError> {
    if !(opts.tol.is_finite() && opts.tol > 0.0) {
        return Err(StrokeError::BadTolerance(opts.tol));
    }
    let tol = opts.tol.max(MIN_TOLERANCE);
    let monoids = cpu::pathtag_scan::pathtag_scan(&enc.path_tags);
    validate::validate(enc, &monoids)?;
    // Dash pass (CPU only): dashed paths become open subpaths of dashes.
    let dashed = cpu::dash::dash_encoding(enc, tol)?;
    let (enc, monoids) = match &dashed {
        Some(d) => (d, cpu::pathtag_scan::pathtag_scan(&d.path_tags)),
        None => (enc, monoids),
    };
    let n_paths = enc.draws.len();
    let mut lines: Vec<Line> = Vec::new();
    let mut overflow: Option<StrokeError> = None;
    for ix in 0..enc.path_tags.len() {
        cpu::flatten::flatten_segment(enc, &monoids, ix, tol, &mut |l: Line| {
            if overflow.is_some() {
                return;
            }
            if !(l.p0.iter().chain(&l.p1).all(|v| v.is_finite())) {
                overflow = Some(StrokeError::Overflow { path: l.path_ix });
            } else if lines.len() >= opts.max_lines {
                overflow = Some(StrokeError::TooManyLines {
                    limit: opts.max_lines,
                });
            } else {
                lines.push(l);
            }
        })?;
        if let Some(e) = overflow {
            return Err(e);
        }
    }
    let mut path_counts = vec![0u32; n_paths];
    for l in &lines {
        if let Some(c) = path_counts.get_mut(l.path_ix as usize) {
            *c += 1;
        }
    }
    let mut path_start = Vec::with_capacity(n_paths);
    let mut acc = 0u32;
    for &c in &path_counts {
        path_start.push(acc);
        acc += c;
    }
    Ok(LineSoup {
        lines,
        path_counts,
        path_start,
    })
}

/// Stroke one open cubic (identity transform) with the given width, join
/// (irrelevant for one segment, kept for symmetry), equal start and end
/// caps, SVG's default miter limit 4, at tolerance `tol`.
pub fn stroke_single_cubic(
    pts: [[f32; 2]; 4],
    width: f32,
    join: Join,
    cap: Cap,
    tol: f32,
) -> Result<Vec<Line>, StrokeError> {
    let style = Style::Stroke(strokex_encode::Stroke {
        width,
        join,
        start_cap: cap,
        end_cap: cap,
        miter_limit: 4.0,
        dash_array: Vec::new(),
        dash_offset: 0.0,
    });
    let mut b = builder::EncodingBuilder::new(0, 0);
    b.path(
        Transform::IDENTITY,
        &style,
        builder::black_draw(""),
        &[builder::Subpath {
            start: pts[0],
            segs: vec![builder::Seg::Cubic(pts[1], pts[2], pts[3])],
            closed: false,
        }],
    );
    Ok(expand_cpu(&b.finish(), tol)?.lines)
}
