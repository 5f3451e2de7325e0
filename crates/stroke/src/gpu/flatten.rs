//! Host side of `shaders/flatten.wgsl` (with the shared modules it imports,
//! `shaders/shared/euler/` and `shaders/shared/stroke/`): the GPU twin of
//! [`crate::cpu::flatten::flatten_segment`], one thread per path tag (paper
//! §8.1, Algorithm 1), with the Euler spiral conversion (§7), the parallel
//! curve flattener (§2.1, §4), joins and caps ported line for line.
//!
//! # Bindings (group 0)
//!
//! | binding | WGSL | content |
//! |---------|------|---------|
//! | 0 | `var<uniform> config: Config` | `struct Config { n_tags: u32, line_capacity: u32, tol: f32, first_starts: u32 }`, 16 bytes ([`Config`]) |
//! | 1 | `var<storage, read> tags: array<u32>` | one tag per u32 (the u8 `PathTag` zero-extended) |
//! | 2 | `var<storage, read> monoids: array<TagMonoid>` | exclusive prefix, `struct TagMonoid { trans_ix, pathseg_offset, style_ix, path_ix, subpath_ix: u32 }`, 20 bytes |
//! | 3 | `var<storage, read> path_data: array<vec2<f32>>` | points |
//! | 4 | `var<storage, read> transforms: array<f32>` | 6 f32 per transform `[a b c d e f]` |
//! | 5 | `var<storage, read> styles: array<Style>` | `GpuStyle`, 16 bytes ([`super::streams::GpuStyleWords`]) |
//! | 6 | `var<storage, read_write> lines: array<Line>` | `struct Line { path_ix: u32, p0: array<f32, 2>, p1: array<f32, 2> }` (`shaders/shared/soup.wgsl`), 20 bytes = [`Line`] |
//! | 7 | `var<storage, read_write> bump: Bump` | `struct Bump { lines: atomic<u32> }` |
//!
//! Bindings 1-5 come from [`GpuStreams`] and the monoid buffer (e.g.
//! [`super::streams::upload_monoids`] of the CPU scan, or the GPU scan);
//! 0, 6 and 7 are made per run.
//!
//! # Output and reallocation
//!
//! Every thread appends its lines with `atomicAdd` on the bump counter and
//! writes a line only when its index is below `line_capacity`; the counter
//! keeps counting past capacity (it saturates at 2^31, never wraps). So
//! one run tells the host exactly how many lines the scene needs: when the
//! count exceeds the buffer, the buffer is reallocated to exactly that count
//! and the kernel runs again (the output is a deterministic multiset, so the
//! second count is the same). A count beyond `max_lines` or beyond what one
//! storage binding may hold is [`StrokeError::TooManyLines`], never a silent
//! loss. The order of the lines is the order in which threads won the
//! atomic: not deterministic, so callers that need order sort
//! ([`soup_from_lines`] groups them by path, deterministically).
//!
//! # Variants
//!
//! The shader has two pipeline-overridable constants, `STROKES` and
//! `CURVES`; [`FlattenKernel::variant_for`] picks them from the scene so a
//! fill-only scene never runs stroke code and a lines-only scene never runs
//! the Euler spiral conversion. The shader module is compiled once per
//! [`FlattenKernel`]; each of the four pipelines is created on first use
//! and cached.

use std::collections::HashMap;
use std::sync::Mutex;

use strokex_gpu::bind::{
    bind_in_order, layout_in_order, pipeline_layout, READ_ONLY, READ_WRITE, UNIFORM,
};
use strokex_gpu::timer::PassTimer;
use strokex_gpu::{Gpu, GpuError};
use wgpu::util::DeviceExt;

use super::streams::GpuStreams;
use crate::soup::{Line, LineSoup};
use crate::{StrokeError, MIN_TOLERANCE};

/// `@workgroup_size` of `shaders/flatten.wgsl`: tags per workgroup.
pub const WORKGROUP_SIZE: u32 = 256;

/// The bump counter saturates here (`BUMP_SATURATE` in the shader).
pub const BUMP_SATURATE: u32 = 1 << 31;

/// Bytes per output line (`Line`, 5 × 32-bit words).
pub const LINE_BYTES: u64 = std::mem::size_of::<Line>() as u64;

/// The uniform `Config` of the kernel, 16 bytes, same field order.
#[derive(Clone, Copy, Debug, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
#[repr(C)]
pub struct Config {
    pub n_tags: u32,
    pub line_capacity: u32,
    /// Device tolerance, already clamped to [`MIN_TOLERANCE`].
    pub tol: f32,
    /// 1 when tag 0 of this dispatch starts a subpath (it has no previous
    /// tag in the buffer to tell; see `GpuStreams::starts_subpath`).
    pub first_starts: u32,
}

/// Which pipeline runs: the values of the shader's `STROKES` and `CURVES`.
pub type Variant = (bool, bool);

/// Knobs of [`FlattenKernel::run_with`], for tests: both default to what
/// [`FlattenKernel::run`] does.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct RunOptions {
    /// Initial line capacity (default [`FlattenKernel::initial_capacity`]).
    pub initial_capacity: Option<usize>,
    /// Workgroups per dispatch dimension, below the device's limit (forces
    /// the 2-D grid on small inputs).
    pub max_workgroups_per_dim: Option<u32>,
}

pub use strokex_gpu::dispatch::grid;

fn gpu_err(e: GpuError) -> StrokeError {
    StrokeError::Gpu(e.to_string())
}

/// The flatten kernel on one device: its shader module, bind group layout
/// and lazily created pipelines. Create it once per device and reuse it.
#[derive(Debug)]
pub struct FlattenKernel {
    module: wgpu::ShaderModule,
    bind_layout: wgpu::BindGroupLayout,
    pipeline_layout: wgpu::PipelineLayout,
    pipelines: Mutex<HashMap<Variant, wgpu::ComputePipeline>>,
    /// With timing on ([`FlattenKernel::set_timing`]): GPU seconds of the
    /// flatten passes since the last [`FlattenKernel::take_gpu_seconds`],
    /// from timestamp queries.
    timing: Mutex<Option<f64>>,
}

impl FlattenKernel {
    /// Compile `shaders/flatten.wgsl` on `gpu`'s device.
    pub fn new(gpu: &Gpu) -> Result<FlattenKernel, StrokeError> {
        gpu.scoped("compiling shaders/flatten.wgsl", |device| {
            let module =
                strokex_gpu::shaders::module(device, "flatten.wgsl", strokex_gpu::shaders::FLATTEN);
            let bind_layout = layout_in_order(
                device,
                "flatten bindings",
                &[
                    UNIFORM, READ_ONLY, READ_ONLY, READ_ONLY, READ_ONLY, READ_ONLY, READ_WRITE,
                    READ_WRITE,
                ],
            );
            let pipeline_layout = pipeline_layout(device, "flatten", &bind_layout);
            FlattenKernel {
                module,
                bind_layout,
                pipeline_layout,
                pipelines: Mutex::new(HashMap::new()),
                timing: Mutex::new(None),
            }
        })
        .map_err(gpu_err)
    }

    /// The variant (STROKES, CURVES) that [`FlattenKernel::run`] uses for
    /// `streams`.
    pub fn variant_for(streams: &GpuStreams) -> Variant {
        (streams.has_strokes, streams.has_curves)
    }

    /// The variants whose pipelines have been created so far.
    pub fn compiled_variants(&self) -> Vec<Variant> {
        let map = self.pipelines.lock().unwrap_or_else(|e| e.into_inner());
        let mut v: Vec<Variant> = map.keys().copied().collect();
        v.sort();
        v
    }

    fn pipeline(&self, gpu: &Gpu, variant: Variant) -> Result<wgpu::ComputePipeline, StrokeError> {
        let mut map = self.pipelines.lock().unwrap_or_else(|e| e.into_inner());
        if let Some(p) = map.get(&variant) {
            return Ok(p.clone());
        }
        let (strokes, curves) = variant;
        let constants = [
            ("STROKES", if strokes { 1.0 } else { 0.0 }),
            ("CURVES", if curves { 1.0 } else { 0.0 }),
        ];
        let p = gpu
            .scoped("creating the flatten pipeline", |device| {
                device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
                    label: Some("flatten"),
                    layout: Some(&self.pipeline_layout),
                    module: &self.module,
                    entry_point: Some("main"),
                    compilation_options: wgpu::PipelineCompilationOptions {
                        constants: &constants,
                        // The kernel uses no workgroup memory.
                        zero_initialize_workgroup_memory: false,
                    },
                    cache: None,
                })
            })
            .map_err(gpu_err)?;
        map.insert(variant, p.clone());
        Ok(p)
    }

    /// Time every flatten pass with timestamp queries (benchmarks; a no-op
    /// on devices without them).
    pub fn set_timing(&self, on: bool) {
        *self.timing.lock().unwrap_or_else(|e| e.into_inner()) = on.then_some(0.0);
    }

    /// GPU seconds of the passes timed since the last call (0 when timing
    /// is off or the device has no timestamps), and restart the count.
    pub fn take_gpu_seconds(&self) -> f64 {
        let mut t = self.timing.lock().unwrap_or_else(|e| e.into_inner());
        match t.as_mut() {
            Some(s) => std::mem::take(s),
            None => 0.0,
        }
    }

    /// The initial line capacity [`FlattenKernel::run`] starts from:
    /// 16 lines per tag, at least 1024.
    pub fn initial_capacity(n_tags: u32) -> usize {
        (16 * n_tags as usize).max(1024)
    }

    /// Flatten every tag of `streams` with the exclusive tag monoids
    /// `monoids` at device tolerance `tol` (finite, > 0; raised to
    /// [`MIN_TOLERANCE`] as by [`crate::expand_cpu_with`]). At most
    /// `max_lines` lines, else [`StrokeError::TooManyLines`]; a non-finite
    /// output coordinate is [`StrokeError::Overflow`] of the lowest such
    /// path. Lines come in no particular order (see the module docs).
    pub fn run(
        &self,
        gpu: &Gpu,
        streams: &GpuStreams,
        monoids: &wgpu::Buffer,
        tol: f32,
        max_lines: usize,
    ) -> Result<Vec<Line>, StrokeError> {
        self.run_with(
            gpu,
            streams,
            monoids,
            tol,
            max_lines,
            &RunOptions::default(),
        )
    }

    /// [`FlattenKernel::run`] starting from a line buffer of
    /// `initial_capacity` lines (tests force the reallocation path with a
    /// tiny one).
    pub fn run_with_capacity(
        &self,
        gpu: &Gpu,
        streams: &GpuStreams,
        monoids: &wgpu::Buffer,
        tol: f32,
        max_lines: usize,
        initial_capacity: usize,
    ) -> Result<Vec<Line>, StrokeError> {
        let opts = RunOptions {
            initial_capacity: Some(initial_capacity),
            ..RunOptions::default()
        };
        self.run_with(gpu, streams, monoids, tol, max_lines, &opts)
    }

    /// [`FlattenKernel::run`] with [`RunOptions`].
    pub fn run_with(
        &self,
        gpu: &Gpu,
        streams: &GpuStreams,
        monoids: &wgpu::Buffer,
        tol: f32,
        max_lines: usize,
        opts: &RunOptions,
    ) -> Result<Vec<Line>, StrokeError> {
        let initial_capacity = opts
            .initial_capacity
            .unwrap_or_else(|| Self::initial_capacity(streams.n_tags));
        if !(tol.is_finite() && tol > 0.0) {
            return Err(StrokeError::BadTolerance(tol));
        }
        let tol = tol.max(MIN_TOLERANCE);
        if streams.n_tags == 0 {
            return Ok(Vec::new());
        }
        let limits = gpu.limits();
        let binding_limit =
            u64::from(limits.max_storage_buffer_binding_size).min(limits.max_buffer_size);
        // The most lines one run may hold: the caller's bound, the device's
        // largest binding, and below the counter's saturation.
        let device_lines = (binding_limit / LINE_BYTES).min(u64::from(BUMP_SATURATE - 1));
        let limit = (max_lines as u64).min(device_lines);
        let too_many = || StrokeError::TooManyLines {
            limit: limit as usize,
        };
        let mut max_dim = gpu.limits().max_compute_workgroups_per_dimension;
        if let Some(m) = opts.max_workgroups_per_dim {
            max_dim = max_dim.min(m);
        }
        let total = streams.n_tags.div_ceil(WORKGROUP_SIZE);
        let groups = grid(total, max_dim).ok_or_else(|| {
            gpu_err(GpuError::TooLarge {
                what: "flatten dispatch (workgroups)".into(),
                size: u64::from(total),
                limit: u64::from(max_dim) * u64::from(max_dim),
            })
        })?;
        let pipeline = self.pipeline(gpu, Self::variant_for(streams))?;
        let mut capacity = (initial_capacity as u64).clamp(1, limit.max(1));
        let mut last_count = None;
        loop {
            let (count, line_buf) =
                self.dispatch(gpu, &pipeline, streams, monoids, tol, capacity, groups)?;
            let count = u64::from(count);
            if count > limit {
                return Err(too_many());
            }
            if count <= capacity {
                return read_lines(gpu, &line_buf, count);
            }
            if last_count.is_some() {
                // The count is a property of the scene; a second overflow
                // means the device disagrees with itself.
                return Err(StrokeError::Gpu(format!(
                    "flatten line count changed between runs: {last_count:?} then {count}"
                )));
            }
            last_count = Some(count);
            capacity = count;
        }
    }

    /// One dispatch with a line buffer of `capacity` lines; returns the
    /// bump count and the line buffer.
    #[allow(clippy::too_many_arguments)]
    fn dispatch(
        &self,
        gpu: &Gpu,
        pipeline: &wgpu::ComputePipeline,
        streams: &GpuStreams,
        monoids: &wgpu::Buffer,
        tol: f32,
        capacity: u64,
        groups: (u32, u32),
    ) -> Result<(u32, wgpu::Buffer), StrokeError> {
        let line_bytes = capacity * LINE_BYTES;
        gpu.check_storage_size("flatten line buffer", line_bytes)
            .map_err(gpu_err)?;
        let config = Config {
            n_tags: streams.n_tags,
            line_capacity: u32::try_from(capacity).unwrap_or(u32::MAX),
            tol,
            first_starts: u32::from(streams.starts_subpath),
        };
        let timed = self
            .timing
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .is_some();
        let mut timer = if timed { PassTimer::new(gpu, 1) } else { None };
        let (line_buf, bump) = gpu
            .scoped("flatten kernel", |device| {
                let config_buf = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                    label: Some("flatten config"),
                    contents: bytemuck::bytes_of(&config),
                    usage: wgpu::BufferUsages::UNIFORM,
                });
                let line_buf = device.create_buffer(&wgpu::BufferDescriptor {
                    label: Some("flatten lines"),
                    size: line_bytes,
                    usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
                    mapped_at_creation: false,
                });
                // Created zeroed (wgpu zero-initializes buffers).
                let bump = device.create_buffer(&wgpu::BufferDescriptor {
                    label: Some("flatten bump"),
                    size: 4,
                    usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
                    mapped_at_creation: false,
                });
                let buffers: [&wgpu::Buffer; 8] = [
                    &config_buf,
                    &streams.tags,
                    monoids,
                    &streams.path_data,
                    &streams.transforms,
                    &streams.styles,
                    &line_buf,
                    &bump,
                ];
                let bind = bind_in_order(device, "flatten bindings", &self.bind_layout, &buffers);
                let mut enc = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
                    label: Some("flatten"),
                });
                {
                    let mut pass = enc.begin_compute_pass(&wgpu::ComputePassDescriptor {
                        label: Some("flatten"),
                        timestamp_writes: timer.as_mut().and_then(|t| t.writes()),
                    });
                    pass.set_pipeline(pipeline);
                    pass.set_bind_group(0, &bind, &[]);
                    pass.dispatch_workgroups(groups.0, groups.1, 1);
                }
                gpu.queue.submit([enc.finish()]);
                (line_buf, bump)
            })
            .map_err(gpu_err)?;
        let count = gpu
            .read_u32s(&bump, 1, "flatten bump counter")
            .map_err(gpu_err)?;
        if let Some(t) = &timer {
            let s: f64 = t.read_seconds(gpu).map_err(gpu_err)?.iter().sum();
            if let Some(acc) = self
                .timing
                .lock()
                .unwrap_or_else(|e| e.into_inner())
                .as_mut()
            {
                *acc += s;
            }
        }
        Ok((count[0], line_buf))
    }
}

/// The kernel's lines as a [`LineSoup`] of `n_paths` paths, in a
/// deterministic order: by path, then by the bits of the end points (the
/// kernel's own order depends on which thread won each atomic, while the
/// multiset of lines does not). Lines of paths beyond `n_paths` are
/// dropped (a well-formed stream has none).
pub fn soup_from_lines(mut lines: Vec<Line>, n_paths: usize) -> LineSoup {
    let key = |l: &Line| {
        (
            l.path_ix,
            l.p0[0].to_bits(),
            l.p0[1].to_bits(),
            l.p1[0].to_bits(),
            l.p1[1].to_bits(),
        )
    };
    lines.retain(|l| (l.path_ix as usize) < n_paths);
    lines.sort_unstable_by_key(key);
    let mut path_counts = vec![0u32; n_paths];
    for l in &lines {
        path_counts[l.path_ix as usize] += 1;
    }
    let mut path_start = Vec::with_capacity(n_paths);
    let mut acc = 0u32;
    for &c in &path_counts {
        path_start.push(acc);
        acc += c;
    }
    LineSoup {
        lines,
        path_counts,
        path_start,
    }
}

/// Read `count` lines back and reject non-finite ones as the CPU does.
fn read_lines(gpu: &Gpu, buf: &wgpu::Buffer, count: u64) -> Result<Vec<Line>, StrokeError> {
    let bytes = gpu
        .read_bytes(buf, count * LINE_BYTES, "flatten lines")
        .map_err(gpu_err)?;
    let lines: Vec<Line> = bytemuck::pod_collect_to_vec(&bytes);
    let bad = lines
        .iter()
        .filter(|l| !l.p0.iter().chain(&l.p1).all(|v| v.is_finite()))
        .map(|l| l.path_ix)
        .min();
    if let Some(path) = bad {
        return Err(StrokeError::Overflow { path });
    }
    Ok(lines)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn soup_is_grouped_by_path_in_a_fixed_order() {
        let l = |p: u32, x: f32| Line {
            path_ix: p,
            p0: [x, 0.0],
            p1: [x + 1.0, 0.0],
        };
        let a = vec![l(1, 3.0), l(0, 2.0), l(2, 1.0), l(1, 1.0), l(7, 0.0)];
        let mut b = a.clone();
        b.reverse();
        let sa = soup_from_lines(a, 3);
        assert_eq!(sa, soup_from_lines(b, 3));
        assert_eq!(sa.path_counts, vec![1, 2, 1]);
        assert_eq!(sa.path_start, vec![0, 1, 3]);
        assert_eq!(sa.path_lines(1), &[l(1, 1.0), l(1, 3.0)]);
    }

    #[test]
    fn config_is_16_bytes() {
        assert_eq!(std::mem::size_of::<Config>(), 16);
        assert_eq!(LINE_BYTES, 20);
    }

    /// The shader declares the overrides the host sets, and its entry point
    /// runs workgroups of `WORKGROUP_SIZE` (whose value, like every shared
    /// constant's, the build checks: `strokex_gpu::twins`).
    #[test]
    fn shader_has_the_host_overrides() {
        let src = strokex_gpu::shaders::FLATTEN;
        assert!(src.contains("@workgroup_size(WORKGROUP_SIZE)"));
        assert!(src.contains("override STROKES: bool = true;"));
        assert!(src.contains("override CURVES: bool = true;"));
    }
}
