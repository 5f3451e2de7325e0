//! Where a scene is expanded and rasterized: the CPU twins or the GPU
//! kernels, as [`Backend`] asks (see `strokex_gpu::backend` for the rules:
//! `Gpu` takes any adapter, lavapipe included, and fails without one;
//! `Auto` takes a hardware GPU and otherwise the CPU twins).
//!
//! A [`Devices`] creates each device once, on first need, and is shared by
//! every render of a [`crate::Renderer`]: in a batch the files' CPU work
//! (parsing, encoding, rasterizing on the CPU) runs in parallel while their
//! GPU work takes turns on the one device.
//!
//! Rasterizing follows expansion: a scene expanded on the GPU is also
//! rasterized there ([`GpuRasterizer`], created on first use), except a
//! scene that does not fit the GPU rasterizer (`RasterError::DeviceLimit`:
//! a binding limit, more nested layers than it holds), which the CPU twin
//! draws, and [`crate::RenderStats::raster_backend`] says why.
//!
//! `Auto` is lazy: creating a device costs about 50 ms and 58 MiB even
//! where the only adapter is a software one (BENCHMARKS.md), while the CPU
//! twins expand and draw small scenes in less. So `Auto` runs a scene of
//! fewer than [`AUTO_GPU_MIN_SEGMENTS`] segments on the CPU twins without
//! looking for a device, and probes for a hardware GPU, once per
//! [`Devices`], only when a larger scene comes. Which backend draws a file
//! depends only on that file (and the machine), so a file renders to the
//! same bytes alone or in a batch.

use std::sync::{Mutex, OnceLock};

use strokex_encode::{Encoding, LineSoup};
use strokex_raster::gpu::GpuRasterizer;
use strokex_raster::{RasterError, Rendered};
use strokex_stroke::gpu::expand::GpuStroker;
use strokex_stroke::{ExpandOptions, StrokeError, MAX_LINES};

use crate::{Backend, Error};

/// Under [`Backend::Auto`], scenes with fewer segments than this stay on
/// the CPU twins: at the CPU twin's speed (about 4 µs a segment on the
/// development machine, BENCHMARKS.md) 10,000 segments expand in about the
/// time creating a device takes, so no single small file can gain from a
/// GPU.
pub const AUTO_GPU_MIN_SEGMENTS: usize = 10_000;

/// One device with the stroker and the rasterizer on it.
#[derive(Debug)]
pub(crate) struct GpuStack {
    stroker: GpuStroker,
    /// Created on first use. Renders take turns on it (the device's error
    /// scopes are not per thread).
    raster: Mutex<Option<GpuRasterizer>>,
}

impl GpuStack {
    fn new(gpu: strokex_gpu::Gpu) -> GpuStack {
        GpuStack {
            stroker: GpuStroker::new(gpu),
            raster: Mutex::new(None),
        }
    }

    /// The adapter, in words.
    pub fn summary(&self) -> String {
        self.stroker.gpu().summary().to_string()
    }
}

/// Why a device could not be had: whether there is no adapter at all, and
/// the message.
type NoDevice = (bool, String);

/// The devices of a renderer, each created on first need.
#[derive(Debug, Default)]
pub(crate) struct Devices {
    /// For [`Backend::Gpu`]: any adapter, or why there is none.
    any: OnceLock<Result<GpuStack, NoDevice>>,
    /// For [`Backend::Auto`]: a hardware adapter, or why not.
    hardware: OnceLock<Result<GpuStack, NoDevice>>,
}

/// Where one scene goes.
#[derive(Clone, Copy, Debug)]
pub(crate) enum Target<'a> {
    Cpu,
    Gpu(&'a GpuStack),
}

impl Devices {
    /// The device `backend` uses for scenes of any size: created now if it
    /// was not. `Ok(None)` for the CPU twins (also where `Auto` finds no
    /// hardware GPU); an error only for `Gpu` without an adapter.
    pub fn device(&self, backend: Backend) -> Result<Option<&GpuStack>, Error> {
        let slot = match backend {
            Backend::Cpu => return Ok(None),
            Backend::Gpu => &self.any,
            Backend::Auto => &self.hardware,
        };
        let made = slot.get_or_init(|| match strokex_gpu::select_backend(backend.into()) {
            Ok(strokex_gpu::Selection::Gpu(g)) => Ok(GpuStack::new(*g)),
            Ok(strokex_gpu::Selection::Cpu { reason }) => Err((false, reason)),
            Err(e) => Err((
                matches!(e, strokex_gpu::GpuError::NoAdapter { .. }),
                e.to_string(),
            )),
        });
        match (made, backend) {
            (Ok(s), _) => Ok(Some(s)),
            (Err((true, why)), Backend::Gpu) => Err(Error::NoAdapter(why.clone())),
            (Err((false, why)), Backend::Gpu) => Err(Error::Gpu(why.clone())),
            (Err(_), _) => Ok(None),
        }
    }

    /// Why `backend` runs on the CPU twins, once [`Devices::device`] has
    /// been asked (for notes); `None` while a device is in use or unasked.
    pub fn cpu_reason(&self, backend: Backend) -> Option<String> {
        let slot = match backend {
            Backend::Cpu => return Some("--backend cpu".into()),
            Backend::Gpu => &self.any,
            Backend::Auto => &self.hardware,
        };
        slot.get()
            .and_then(|r| r.as_ref().err().map(|(_, why)| why.clone()))
    }

    /// Where `enc` goes under `backend` (see the module docs).
    pub fn target(&self, backend: Backend, enc: &Encoding) -> Result<Target<'_>, Error> {
        if backend == Backend::Auto && enc.path_tags.len() < AUTO_GPU_MIN_SEGMENTS {
            return Ok(Target::Cpu);
        }
        Ok(match self.device(backend)? {
            Some(s) => Target::Gpu(s),
            None => Target::Cpu,
        })
    }
}

impl Target<'_> {
    /// `"cpu"` or `"gpu"`.
    pub fn name(&self) -> &'static str {
        match self {
            Target::Cpu => "cpu",
            Target::Gpu(_) => "gpu",
        }
    }

    pub fn adapter(&self) -> Option<String> {
        match self {
            Target::Cpu => None,
            Target::Gpu(s) => Some(s.summary()),
        }
    }

    /// Expands every path of `enc` at tolerance `tol` (device pixels).
    pub fn expand(&self, enc: &Encoding, tol: f32) -> Result<LineSoup, StrokeError> {
        match self {
            Target::Cpu => strokex_stroke::expand_cpu(enc, tol),
            Target::Gpu(s) => s.stroker.expand(
                enc,
                &ExpandOptions {
                    tol,
                    max_lines: MAX_LINES,
                },
            ),
        }
    }

    /// Rasterizes `enc` from its soup, and says where: `"cpu"`, `"gpu"`, or
    /// `"cpu: WHY"` when the scene did not fit the GPU rasterizer.
    pub fn rasterize(
        &self,
        enc: &Encoding,
        soup: &LineSoup,
        background: Option<[u8; 4]>,
    ) -> Result<(Rendered, String), RasterError> {
        let Target::Gpu(stack) = self else {
            return strokex_raster::render(enc, soup, background).map(|r| (r, "cpu".into()));
        };
        let gpu = stack.stroker.gpu();
        let mut slot = stack.raster.lock().unwrap_or_else(|e| e.into_inner());
        let drawn = match &mut *slot {
            Some(r) => r.render(gpu, enc, soup, background),
            empty => GpuRasterizer::new(gpu)
                .and_then(|r| empty.insert(r).render(gpu, enc, soup, background)),
        };
        match drawn {
            Ok((rendered, _)) => Ok((rendered, "gpu".into())),
            // A scene too large for the device, or a device too small for
            // the rasterizer's bindings: the CPU twin draws.
            Err(RasterError::DeviceLimit(why)) => {
                drop(slot);
                strokex_raster::render(enc, soup, background).map(|r| (r, format!("cpu: {why}")))
            }
            Err(e) => Err(e),
        }
    }
}
