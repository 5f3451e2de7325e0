//! Which implementation expands strokes: the CPU twin or the GPU kernels.
//!
//! One [`Expander`] is made per process from `--backend` (see
//! `strokex_gpu::backend` for the rules: `gpu` takes any adapter, lavapipe
//! included, and fails without one; `auto` takes a hardware GPU and
//! otherwise the CPU twin). Its GPU side compiles each shader module once
//! and is shared by every file of a batch: the files' CPU work (parsing,
//! encoding, rasterizing) runs in parallel while their stroke expansion
//! takes turns on the one device.
//!
//! Rasterizing follows expansion: a scene expanded on the GPU is also
//! rasterized there ([`strokex_raster::gpu::GpuRasterizer`], created on first
//! use and shared like the stroker), except a scene that does not fit the
//! GPU rasterizer (`RasterError::DeviceLimit`: a binding limit, more nested
//! layers than it holds), which the CPU twin draws, and `-v` says so.
//!
//! `auto` is lazy: creating a device costs about 50 ms and 58 MiB even where
//! the only adapter is a software one (measured on the development machine:
//! `strokex render` of a 200 px file took 0.09 s under `auto` against under
//! 0.01 s on the CPU twin, because of the adapter probe), while the CPU twin
//! expands the whole Nehab set in about 75 ms (BENCHMARKS.md). So `auto`
//! runs a scene of fewer than [`AUTO_GPU_MIN_SEGMENTS`] segments on the CPU
//! twin without looking for a device, and probes for a hardware GPU, once
//! per process, only when a larger scene comes. Which backend expands a file
//! depends only on that file (and the machine), so a file renders to the
//! same bytes alone or in a batch.

use std::sync::Mutex;

use anyhow::{anyhow, Result};
use strokex_encode::Encoding;
use strokex_raster::gpu::GpuRasterizer;
use strokex_raster::{RasterError, Rendered};
use strokex_stroke::gpu::expand::GpuStroker;
use strokex_stroke::{ExpandOptions, LineSoup, StrokeError, MAX_LINES};

use crate::args::Backend;
use crate::context::Context;

/// Under `--backend auto`, scenes with fewer segments than this stay on the
/// CPU twin: at about 4 µs per segment (the Nehab set on the development
/// machine), 10,000 segments expand in about 40 ms, less than creating a
/// device costs, so no single small file can gain from a GPU.
pub const AUTO_GPU_MIN_SEGMENTS: usize = 10_000;

/// The stroke expansion backend of this process.
#[derive(Debug)]
pub enum Expander {
    Cpu,
    Gpu(Box<GpuStroker>, GpuRaster),
    /// `--backend auto`: the hardware GPU, probed on first need (`None`
    /// when there is none, with the reason already noted).
    Auto {
        gpu: std::sync::OnceLock<Option<Box<GpuStroker>>>,
        raster: GpuRaster,
        ctx: Context,
    },
}

/// The GPU rasterizer of this process, created on first use. Renders take
/// turns on it (the device's error scopes are not per thread).
#[derive(Debug, Default)]
pub struct GpuRaster(Mutex<Option<GpuRasterizer>>);

/// Which rasterizer drew a scene, for `-v`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum RasterBackend {
    Cpu,
    Gpu,
    /// The GPU was asked for, but the scene did not fit it.
    CpuFallback(String),
}

impl std::fmt::Display for RasterBackend {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            RasterBackend::Cpu => write!(f, "cpu"),
            RasterBackend::Gpu => write!(f, "gpu"),
            RasterBackend::CpuFallback(why) => write!(f, "cpu: {why}"),
        }
    }
}

impl Expander {
    /// Choose (and for the GPU, create the device) as `--backend` asks;
    /// `-v` prints the choice and the adapter.
    pub fn select(backend: Backend, ctx: &Context) -> Result<Expander> {
        if backend == Backend::Auto {
            ctx.note(format_args!(
                "backend: auto: the CPU twin for scenes under {AUTO_GPU_MIN_SEGMENTS} segments, \
                 a hardware GPU (probed when first needed) for larger ones, \
                 which also rasterizes them"
            ));
            return Ok(Expander::Auto {
                gpu: std::sync::OnceLock::new(),
                raster: GpuRaster::default(),
                ctx: *ctx,
            });
        }
        match strokex_gpu::select_backend(backend.into()) {
            Ok(strokex_gpu::Selection::Gpu(gpu)) => {
                ctx.note(format_args!(
                    "backend: GPU stroke expansion and rasterizing on {}",
                    gpu.summary()
                ));
                Ok(Expander::Gpu(
                    Box::new(GpuStroker::new(*gpu)),
                    GpuRaster::default(),
                ))
            }
            Ok(strokex_gpu::Selection::Cpu { reason }) => {
                ctx.note(format_args!("backend: CPU twin ({reason})"));
                Ok(Expander::Cpu)
            }
            Err(e) => Err(anyhow!("--backend gpu: {e}")),
        }
    }

    /// The GPU stroker that expands `enc`, or `None` for the CPU twin.
    fn stroker_for(&self, enc: &Encoding) -> Option<&GpuStroker> {
        match self {
            Expander::Cpu => None,
            Expander::Gpu(g, _) => Some(g),
            Expander::Auto { gpu, ctx, .. } => {
                if enc.path_tags.len() < AUTO_GPU_MIN_SEGMENTS {
                    return None;
                }
                gpu.get_or_init(|| match strokex_gpu::select_backend(Backend::Auto.into()) {
                    Ok(strokex_gpu::Selection::Gpu(g)) => {
                        ctx.note(format_args!(
                            "backend: auto: GPU stroke expansion and rasterizing on {} for scenes of \
                             {AUTO_GPU_MIN_SEGMENTS} segments or more",
                            g.summary()
                        ));
                        Some(Box::new(GpuStroker::new(*g)))
                    }
                    Ok(strokex_gpu::Selection::Cpu { reason }) => {
                        ctx.note(format_args!(
                            "backend: auto: CPU twin for every scene ({reason})"
                        ));
                        None
                    }
                    // `auto` falls back rather than failing (see
                    // `strokex_gpu::backend::decide`); kept for completeness.
                    Err(e) => {
                        ctx.note(format_args!(
                            "backend: auto: CPU twin for every scene ({e})"
                        ));
                        None
                    }
                })
                .as_deref()
            }
        }
    }

    /// Expand every path of `enc` at tolerance `tol` (device pixels).
    pub fn expand(&self, enc: &Encoding, tol: f32) -> Result<LineSoup, StrokeError> {
        match self.stroker_for(enc) {
            None => strokex_stroke::expand_cpu(enc, tol),
            Some(g) => g.expand(
                enc,
                &ExpandOptions {
                    tol,
                    max_lines: MAX_LINES,
                },
            ),
        }
    }

    /// Rasterize `enc` from its soup: on the GPU where `enc` was expanded
    /// there, unless the scene does not fit the GPU rasterizer; clips are
    /// expanded by [`Expander::expand`].
    pub fn rasterize(
        &self,
        enc: &Encoding,
        soup: &LineSoup,
        tol: f32,
        background: Option<[u8; 4]>,
    ) -> Result<(Rendered, RasterBackend), RasterError> {
        let clip = |e: &Encoding| self.expand(e, tol);
        let (Some(stroker), Some(raster)) = (self.stroker_for(enc), self.raster()) else {
            return strokex_raster::render(enc, soup, clip, background)
                .map(|r| (r, RasterBackend::Cpu));
        };
        let mut slot = raster.0.lock().unwrap_or_else(|e| e.into_inner());
        let r = match &mut *slot {
            Some(r) => r,
            empty => empty.insert(GpuRasterizer::new(stroker.gpu())?),
        };
        match r.render(stroker.gpu(), enc, soup, clip, background) {
            Ok((rendered, _)) => Ok((rendered, RasterBackend::Gpu)),
            Err(RasterError::DeviceLimit(why)) => {
                drop(slot);
                strokex_raster::render(enc, soup, clip, background)
                    .map(|r| (r, RasterBackend::CpuFallback(why)))
            }
            Err(e) => Err(e),
        }
    }

    fn raster(&self) -> Option<&GpuRaster> {
        match self {
            Expander::Cpu => None,
            Expander::Gpu(_, r) => Some(r),
            Expander::Auto { raster, .. } => Some(raster),
        }
    }

    /// `"cpu"` or `"gpu"`: what expands `enc`, for notes.
    pub fn name_for(&self, enc: &Encoding) -> &'static str {
        match self.stroker_for(enc) {
            None => "cpu",
            Some(_) => "gpu",
        }
    }
}
