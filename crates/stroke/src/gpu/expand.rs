//! The GPU stroke stage as a whole: [`GpuStroker::expand`], the counterpart
//! of [`crate::expand_cpu_with`], and the process-wide module counter.
//!
//! Per scene:
//! 1. the host checks what the CPU twin checks ([`crate::validate`]: finite
//!    input, well-formed streams) and that every stream read the kernel will
//!    make is in range (prefix sums are monotone, so checking the totals is
//!    enough), since a GPU thread cannot report an error;
//! 2. dashed strokes are cut into dashes on the CPU ([`crate::cpu::dash`]);
//! 3. path data, transforms and styles are uploaded once
//!    ([`super::streams`]);
//! 4. the tags are processed in chunks that keep every binding under the
//!    device's storage binding limit: each chunk's tags (plus one of
//!    lookahead, the next segment a join needs) are scanned
//!    ([`super::pathtag_scan`]) starting from the previous chunk's total,
//!    then flattened ([`super::flatten`]) into a line buffer that grows
//!    (and the chunk reruns) when the bump counter says it was too small;
//!    a chunk whose lines cannot fit one binding is split in two;
//! 5. the lines are sorted by (path, coordinates' bits): the bump counter
//!    hands out slots in whatever order threads arrive, and sorting makes
//!    the soup, and so the rendered PNG, identical on every run.

use std::sync::Mutex;

use strokex_encode::{Encoding, TagMonoid};
use strokex_gpu::Gpu;

use strokex_gpu::timer::PassTimer;

use super::flatten::{soup_from_lines, FlattenKernel, Variant};
use super::pathtag_scan::{max_chunk_tags, PathtagScan};
use super::streams::GpuStreams;
use crate::soup::{Line, LineSoup};
use crate::{ExpandOptions, StrokeError, MIN_TOLERANCE};

fn gpu_err(e: strokex_gpu::GpuError) -> StrokeError {
    StrokeError::Gpu(e.to_string())
}

/// The kernels of one device, created on first need.
#[derive(Debug, Default)]
struct Kernels {
    scan: Option<PathtagScan>,
    flatten: Option<FlattenKernel>,
    /// Shader modules compiled so far.
    modules: usize,
}

/// GPU timings of one [`GpuStroker::expand_timed`] call, from timestamp
/// queries where the device has them.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct GpuTimings {
    /// Seconds of GPU time in the tag scan passes.
    pub scan_s: f64,
    /// Seconds of host time in the flatten runs: dispatch, any rerun after
    /// a reallocation, and the read-back of the lines.
    pub flatten_s: f64,
    /// Seconds of GPU time in the flatten passes (every run, reruns after
    /// a reallocation included), from timestamp queries; 0 without them.
    pub flatten_gpu_s: f64,
    /// Chunks the tag stream was cut into.
    pub chunks: u32,
}

/// Stroke expansion on one wgpu device: the GPU counterpart of
/// [`crate::expand_cpu_with`]. Create one per process and reuse it: shader
/// modules are compiled once and pipelines once per variant. Calls from
/// several threads take turns on the device.
#[derive(Debug)]
pub struct GpuStroker {
    gpu: Gpu,
    kernels: Mutex<Kernels>,
    /// Tags per chunk; `None` for the largest the device's bindings allow.
    chunk_tags: Option<usize>,
}

/// What a host check must rule out before the kernels run, since a GPU
/// thread cannot report an error: the CPU twin's checks
/// ([`crate::validate::validate`]), plus every stream index the kernel will
/// compute in range. Exclusive prefixes only grow, so the totals bound them
/// all: a segment reads points up to its successor's offset, and the last
/// tag (a subpath end) up to `total.pathseg_offset - 1`.
fn check(enc: &Encoding) -> Result<(), StrokeError> {
    let last_exclusive = enc.path_tags.split_last().map(|(_, rest)| {
        rest.iter().fold(TagMonoid::IDENTITY, |acc, &t| {
            acc.combine(TagMonoid::new(t))
        })
    });
    crate::validate::validate_last(enc, last_exclusive.as_ref())?;
    let (Some(first), Some(last), Some(m)) =
        (enc.path_tags.first(), enc.path_tags.last(), last_exclusive)
    else {
        return Ok(());
    };
    let bad = |what: String| Err(StrokeError::Malformed(what));
    if !(first.has_transform() && first.has_style()) {
        return bad("tag 0: no transform or style bit".into());
    }
    let total = m.combine(TagMonoid::new(*last));
    if !last.is_subpath_end() {
        return bad("last tag ends no subpath".into());
    }
    if total.pathseg_offset as usize > enc.path_data.len() {
        return bad(format!(
            "path data too short: tags need {} points, {} present",
            total.pathseg_offset,
            enc.path_data.len()
        ));
    }
    if total.trans_ix as usize > enc.transforms.len() {
        return bad(format!(
            "transform index out of range: {} needed, {} present",
            total.trans_ix,
            enc.transforms.len()
        ));
    }
    if total.style_ix as usize > enc.styles.len() {
        return bad(format!(
            "style index out of range: {} needed, {} present",
            total.style_ix,
            enc.styles.len()
        ));
    }
    Ok(())
}

impl GpuStroker {
    /// A stroker on `gpu`. No shader is compiled until a scene needs it.
    pub fn new(gpu: Gpu) -> GpuStroker {
        GpuStroker {
            gpu,
            kernels: Mutex::new(Kernels::default()),
            chunk_tags: None,
        }
    }

    /// A stroker that cuts the tag stream into chunks of at most `tags`
    /// tags (tests exercise the chunking with small inputs).
    pub fn with_chunk_tags(gpu: Gpu, tags: usize) -> GpuStroker {
        GpuStroker {
            chunk_tags: Some(tags.max(1)),
            ..GpuStroker::new(gpu)
        }
    }

    pub fn gpu(&self) -> &Gpu {
        &self.gpu
    }

    /// Shader modules this stroker has compiled: at most one per kernel,
    /// however many scenes it expanded (tests check that).
    pub fn modules_compiled(&self) -> usize {
        self.kernels
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .modules
    }

    /// The flatten variants (STROKES, CURVES) whose pipelines exist, and
    /// whether the scan pipelines exist: what the scenes so far needed.
    pub fn built(&self) -> (bool, Vec<Variant>) {
        let k = self.kernels.lock().unwrap_or_else(|e| e.into_inner());
        (
            k.scan.is_some(),
            k.flatten
                .as_ref()
                .map_or_else(Vec::new, FlattenKernel::compiled_variants),
        )
    }

    /// Expand every path of `enc`: the same soup as
    /// [`crate::expand_cpu_with`] up to f32 rounding in the kernels, in a
    /// deterministic order (by path, then coordinates), with the same
    /// errors for bad input.
    pub fn expand(&self, enc: &Encoding, opts: &ExpandOptions) -> Result<LineSoup, StrokeError> {
        self.expand_timed(enc, opts, false).map(|(soup, _)| soup)
    }

    /// [`GpuStroker::expand`], and with `timed` the GPU time of its passes.
    pub fn expand_timed(
        &self,
        enc: &Encoding,
        opts: &ExpandOptions,
        timed: bool,
    ) -> Result<(LineSoup, GpuTimings), StrokeError> {
        if !(opts.tol.is_finite() && opts.tol > 0.0) {
            return Err(StrokeError::BadTolerance(opts.tol));
        }
        let tol = opts.tol.max(MIN_TOLERANCE);
        check(enc)?;
        let dashed = crate::cpu::dash::dash_encoding(enc, tol)?;
        let enc = dashed.as_ref().unwrap_or(enc);
        let n_paths = enc.draws.len();
        let mut timings = GpuTimings::default();
        if enc.path_tags.is_empty() {
            return Ok((soup_from_lines(Vec::new(), n_paths), timings));
        }
        let gpu = &self.gpu;
        let mut guard = self.kernels.lock().unwrap_or_else(|e| e.into_inner());
        let kernels = &mut *guard;
        // Each kernel compiles its one shader module when created: once
        // per stroker, however many scenes follow.
        if kernels.scan.is_none() {
            kernels.scan = Some(PathtagScan::new(gpu).map_err(gpu_err)?);
            kernels.modules += 1;
        }
        if kernels.flatten.is_none() {
            kernels.flatten = Some(FlattenKernel::new(gpu)?);
            kernels.modules += 1;
        }
        let (Some(scan), Some(flatten)) = (&kernels.scan, &kernels.flatten) else {
            unreachable!("both kernels were just created")
        };
        // Set on every call, so an error part-way leaves no stale state.
        flatten.set_timing(timed);
        let streams = GpuStreams::shared(gpu, enc)?;
        let tags = &enc.path_tags;
        let binding_chunk = max_chunk_tags(gpu);
        let max_chunk = self
            .chunk_tags
            .map_or(binding_chunk, |c| c.min(binding_chunk));
        let max_dim = gpu.limits().max_compute_workgroups_per_dimension;
        let mut lines: Vec<Line> = Vec::new();
        let mut base = TagMonoid::IDENTITY;
        let mut start = 0;
        let mut chunk = max_chunk;
        while start < tags.len() {
            let end = (start + chunk).min(tags.len());
            let mut timer = timed.then(|| PassTimer::new(gpu, 1)).flatten();
            let c = scan
                .scan_chunk(gpu, tags, start, end, base, max_dim, timer.as_mut())
                .map_err(gpu_err)?;
            let budget = opts.max_lines.saturating_sub(lines.len());
            // The chunk's view of the streams: its own tags, the shared
            // path data, transforms and styles (buffers are shared handles).
            let view = GpuStreams {
                tags: c.tags.clone(),
                n_tags: c.n_tags,
                path_data: streams.path_data.clone(),
                transforms: streams.transforms.clone(),
                styles: streams.styles.clone(),
                has_strokes: streams.has_strokes,
                has_curves: streams.has_curves,
                starts_subpath: start == 0 || tags[start - 1].is_subpath_end(),
            };
            let t0 = std::time::Instant::now();
            let out = flatten.run(gpu, &view, &c.monoids, tol, budget);
            timings.flatten_s += t0.elapsed().as_secs_f64();
            if let Some(t) = &timer {
                let s = t.read_seconds(gpu).map_err(gpu_err)?;
                timings.scan_s += s.iter().sum::<f64>();
            }
            match out {
                Ok(l) => {
                    timings.chunks += 1;
                    lines.extend_from_slice(&l);
                    if let Some(next) = c.next_base(gpu).map_err(gpu_err)? {
                        base = next;
                    }
                    start = end;
                    chunk = max_chunk;
                }
                // A limit below the budget is the device's: one binding
                // cannot hold the chunk's lines. Halve the chunk and try
                // again from the same start.
                Err(StrokeError::TooManyLines { limit }) if limit < budget && end - start > 1 => {
                    chunk = (end - start).div_ceil(2);
                }
                Err(e) => return Err(e),
            }
        }
        timings.flatten_gpu_s = flatten.take_gpu_seconds();
        drop(guard);
        if let Some(l) = lines.iter().find(|l| l.path_ix as usize >= n_paths) {
            return Err(StrokeError::Gpu(format!(
                "the kernel wrote a line of path {} but the scene has {n_paths} paths",
                l.path_ix
            )));
        }
        // The bump counter hands out slots in whatever order threads
        // arrive: sorting makes the soup, and the PNG, the same every run.
        Ok((soup_from_lines(lines, n_paths), timings))
    }
}
