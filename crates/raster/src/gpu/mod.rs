//! The GPU rasterizer: `shaders/bin.wgsl` (binning) and `shaders/fine.wgsl`
//! (coverage and compositing), the twins of [`crate::bin`],
//! [`crate::fine`], [`crate::composite`] and [`crate::paint`].
//!
//! # Passes
//!
//! 1. Upload the flat scene ([`crate::scene`]): every path's lines (clip
//!    paths included), path records, paints, stops.
//! 2. `bbox_main` (a thread per line) and `alloc_main` (one workgroup): each
//!    path's tile box and first tile, and the totals, which the host reads
//!    back with the boxes. The tile and piece buffers are then made to
//!    exactly the size needed, or the scene is refused with
//!    [`RasterError::DeviceLimit`] when they exceed one storage binding.
//! 3. `count_main`, the tile-start scan (`starts_reduce_main`,
//!    `starts_partials_main`, `starts_main`: blocks of [`SCAN_BLOCK`]
//!    tiles), `scatter_main`, `backdrop_main`: pieces into their tiles,
//!    backdrops summed along each box row.
//! 4. The group boxes of the command stream come from the path boxes read
//!    back in 2 ([`crate::scene::group_bboxes`], as on the CPU), and from
//!    them each tile's list of the commands whose box holds it
//!    ([`crate::scene::tile_command_lists`]); `fine.wgsl` runs one
//!    workgroup per tile over its list and writes RGBA8, which is read
//!    back.
//!
//! # lavapipe's loop budget
//!
//! lavapipe (Mesa 22.3.6 here and in CI) ends every loop of an invocation
//! once all its loops together have run 65,535 iterations (Mesa's
//! `LP_MAX_TGSI_LOOP_ITERATIONS`, counted per group of 8 invocations run
//! as one). Two things of the fine stage ran into it on dense scenes (a
//! stroke of 20,000 random lines in 200 × 200 px, tiles of 1,300 to 5,400
//! pieces), and the binning on scenes of many large paths:
//!
//! * The overlap fix re-read all the tile's pieces at each of a pixel's
//!   slabs for the winding left of it; past the budget the remaining slabs
//!   were lost. It now finds those windings for all slabs in one pass
//!   (`left_windings`, the same integers), as the CPU twin does.
//! * The stream was culled in each workgroup, 256 commands at a time, by a
//!   scan of keep flags in workgroup memory between barriers. lavapipe runs
//!   a workgroup as coroutines resumed at each barrier and stops resuming
//!   them when it finds one finished; a group of invocations whose budget
//!   ran out left the scan's loops early, skipped barriers, finished first,
//!   and the tile's other invocations never stored their pixels: whole
//!   tiles transparent, which ones depending on the pieces' order in the
//!   tile (thread timing), so the bytes changed from run to run. Each
//!   tile's list is now made on the host ([`crate::scene::tile_command_lists`])
//!   and the fine stage has no barrier; on the tiger it is also faster there
//!   (`BENCHMARKS.md`).
//!
//! * The tile-start scan (pass 3) ran in one workgroup stepping over all
//!   the band's tiles 256 at a time; past about 1.9 million tiles (600
//!   overlapping full-page rects at 1000 px: 2.3 million path tiles) its
//!   loops ran out and the later tiles' pieces were read from wrong places
//!   (29,851 pixels off the CPU twin's). It now runs in blocks of
//!   [`SCAN_BLOCK`] tiles: block sums, their scan in one workgroup (the
//!   largest tile buffer a binding can hold, 4 GiB, is 65,536 blocks: 256
//!   steps), then each block's tiles.
//!
//! A tile of still more pieces can exhaust the budget again on lavapipe
//! (a stroke of 80,000 random lines there: one pixel 26 off); hardware
//! GPUs have no such limit, and `auto` never picks a software adapter.
//!
//! # Bands
//!
//! Passes 2–4 run once per band of tile rows, planned as the CPU twin
//! plans them ([`crate::band::plan_bands`], at most about
//! [`GPU_PIECE_BUDGET`] pieces a band): `bin.wgsl` bins each line only into
//! the band's rows (`row0..row1`, [`crate::bin::bin_line_rows`]'s cut, so
//! every piece is the one a single pass makes), the tile and piece buffers
//! are the band's, and `fine.wgsl` draws the band's tiles (`row0`) into the
//! one output image. A scene within the budget is one band, as before; a
//! larger one no longer needs its whole piece buffer in one storage binding
//! (the 10⁶-line stroke needed 342 MB and fell back to the CPU twin).
//! The lines, paints, stops, images and the output stay for the whole
//! render.
//!
//! # Buffers shared with WGSL
//!
//! [`BinConfig`], [`FineConfig`], [`GpuLine`] and [`GpuPath`] mirror the
//! structs of the same role documented at the top of each shader;
//! [`crate::scene::Cmd`], [`crate::paint::PaintRecord`], [`crate::Piece`]
//! and the tile record (`TileEntry` plus a fill counter) are shared too.
//!
//! # Determinism
//!
//! The only atomics are integer counters and min/max; piece order within a
//! tile varies with timing, and the fine stage's fixed-point sums make
//! that order irrelevant. The same scene on the same device gives the same
//! bytes on every run.
//!
//! # Against the CPU twin
//!
//! The arithmetic is the same expressions in the same order; what differs
//! is the device's f32 division and square root (not correctly rounded on
//! every GPU), so a piece cut point or a gradient parameter can differ in
//! its last bit and a channel by one step of rounding. Tests
//! (`crates/raster/tests/gpu_raster.rs`) compare with the CPU twin.

use strokex_encode::{Coverage, Encoding, FillRule};
use strokex_gpu::bind::{
    bind_in_order, layout_in_order, pipeline_layout, READ_ONLY, READ_WRITE, UNIFORM,
};
use strokex_gpu::{shaders, Gpu, GpuError};
use wgpu::util::DeviceExt;

use core::ops::Range;

use crate::band::plan_bands;
use crate::line::{AsLine, LineSource};
use crate::render::{background_premul, check_size, warnings};
use crate::scene::{
    flatten_scene, group_bboxes, tile_command_lists, tile_command_words, FlatScene,
};
use crate::{Image, RasterError, Rendered};

/// Layers one pixel can stack on the GPU (`MAX_LAYERS` in `fine.wgsl`).
/// A scene that needs more is [`RasterError::DeviceLimit`].
pub const MAX_LAYERS: u32 = 8;

/// Storage buffers `fine.wgsl` binds (WebGPU's default limit is 8; the
/// device is made with the adapter's own, and one with fewer is refused
/// with [`RasterError::DeviceLimit`], which the caller draws on the CPU).
const FINE_STORAGE_BUFFERS: u32 = 9;

/// Tiles per invocation and per workgroup of `bin.wgsl`'s tile-start scan
/// (`starts_reduce_main`, `starts_main`).
pub const SCAN_PER_THREAD: u32 = 16;
pub const SCAN_BLOCK: u32 = 256 * SCAN_PER_THREAD;

/// Pieces one band of the GPU rasterizer may hold (upper bound, as
/// planned by [`crate::band::plan_bands`]): 2²¹ pieces are 32 MiB of piece
/// buffer. Larger than the CPU's [`crate::band::PIECE_BUDGET`], since every
/// band costs a pass over all the scene's lines and two readbacks.
pub const GPU_PIECE_BUDGET: u64 = 1 << 21;

/// `Config` of `bin.wgsl`, 48 bytes.
#[derive(Clone, Copy, Debug, PartialEq, Default, bytemuck::Pod, bytemuck::Zeroable)]
#[repr(C)]
pub struct BinConfig {
    pub n_lines: u32,
    pub n_paths: u32,
    pub width: u32,
    pub height: u32,
    pub tiles_x: u32,
    pub tiles_y: u32,
    pub n_tiles: u32,
    /// Workgroups along x of the 2-D grid of the per-line and per-tile
    /// passes.
    pub groups_x: u32,
    /// The band of tile rows `[row0, row1)` binned in this run.
    pub row0: u32,
    pub row1: u32,
    /// Workgroups along x of the tile-start scan's grid of blocks.
    pub scan_groups_x: u32,
    /// Workgroups along x of `backdrop_main`'s grid of tiles.
    pub backdrop_groups_x: u32,
}

/// `Config` of `fine.wgsl`, 48 bytes.
#[derive(Clone, Copy, Debug, PartialEq, Default, bytemuck::Pod, bytemuck::Zeroable)]
#[repr(C)]
pub struct FineConfig {
    pub width: u32,
    pub height: u32,
    pub tiles_x: u32,
    pub tiles_y: u32,
    pub n_cmds: u32,
    pub groups_x: u32,
    /// 1: write premultiplied RGBA8 (an image the scene paints); 0:
    /// un-premultiplied (the output).
    pub premultiplied: u32,
    /// The band's first tile row; `tiles_y` is its row count.
    pub row0: u32,
    /// Premultiplied background.
    pub bg: [f32; 4],
}

/// `Line` of `bin.wgsl`, 24 bytes: device pixels, and the flat path index.
#[derive(Clone, Copy, Debug, PartialEq, Default, bytemuck::Pod, bytemuck::Zeroable)]
#[repr(C)]
pub struct GpuLine {
    pub p0: [f32; 2],
    pub p1: [f32; 2],
    pub path: u32,
    pub _pad: u32,
}

/// `PathBin` of `bin.wgsl` / `Path` of `fine.wgsl`, 32 bytes. `bbox` is
/// `[x0, y0, x1, y1)` in tiles, uploaded as `[MAX, MAX, 0, 0]` (empty) for
/// the atomic min/max; `rule` 0 is nonzero, 1 even-odd; `flags` holds
/// [`PATH_ALIASED`] or [`PATH_SAMPLED`] (read by `fine.wgsl` only).
#[derive(Clone, Copy, Debug, PartialEq, Default, bytemuck::Pod, bytemuck::Zeroable)]
#[repr(C)]
pub struct GpuPath {
    pub bbox: [u32; 4],
    pub tile_offset: u32,
    pub rule: u32,
    pub paint: u32,
    pub flags: u32,
}

/// [`GpuPath::flags`] bit: the path is covered by the winding at pixel
/// centres, without anti-aliasing ([`crate::aliased`];
/// `PATH_ALIASED` in `fine.wgsl`).
pub const PATH_ALIASED: u32 = 1;

/// [`GpuPath::flags`] bit: the path is covered by 4 × 4 samples per pixel
/// as tiny-skia draws ([`crate::sampled`]; `PATH_SAMPLED` in `fine.wgsl`).
pub const PATH_SAMPLED: u32 = 2;

/// Bytes of one tile record (`TileBin` / `Tile`).
const TILE_BYTES: u64 = 16;

// bin.wgsl's and fine.wgsl's constants and structs equal these (build-checked).
strokex_gpu::wgsl_twins!(strokex_raster);
/// Bytes of one piece.
const PIECE_BYTES: u64 = 16;

/// What one GPU render measured, for `-v` and benchmarks.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct GpuRasterStats {
    pub lines: u64,
    pub tiles: u64,
    pub pieces: u64,
    /// Bands of tile rows the scene was drawn in (1 within the budget).
    pub bands: u64,
}

fn gpu_err(e: GpuError) -> RasterError {
    match e {
        GpuError::TooLarge { .. } => RasterError::DeviceLimit(e.to_string()),
        other => RasterError::Gpu(other.to_string()),
    }
}

fn pipeline(
    device: &wgpu::Device,
    layout: &wgpu::PipelineLayout,
    module: &wgpu::ShaderModule,
    entry: &str,
) -> wgpu::ComputePipeline {
    device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
        label: Some(entry),
        layout: Some(layout),
        module,
        entry_point: Some(entry),
        compilation_options: wgpu::PipelineCompilationOptions::default(),
        cache: None,
    })
}

/// The rasterizer's pipelines on one device. Create once per device.
#[derive(Debug)]
pub struct GpuRasterizer {
    bin_layout: wgpu::BindGroupLayout,
    fine_layout: wgpu::BindGroupLayout,
    bbox: wgpu::ComputePipeline,
    alloc: wgpu::ComputePipeline,
    count: wgpu::ComputePipeline,
    starts_reduce: wgpu::ComputePipeline,
    starts_partials: wgpu::ComputePipeline,
    starts: wgpu::ComputePipeline,
    scatter: wgpu::ComputePipeline,
    backdrop: wgpu::ComputePipeline,
    fine: wgpu::ComputePipeline,
}

/// A storage buffer holding `data`, at least 16 bytes (wgpu binds no empty
/// buffer).
fn upload(
    device: &wgpu::Device,
    label: &str,
    data: &[u8],
    usage: wgpu::BufferUsages,
) -> wgpu::Buffer {
    // Only a short buffer is copied (to pad it); the others go as they are.
    let padded;
    let contents = if data.len() < MIN_BUFFER as usize {
        padded = [data, &[0u8; MIN_BUFFER as usize][data.len()..]].concat();
        &padded[..]
    } else {
        data
    };
    device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some(label),
        contents,
        usage,
    })
}

/// The least size of a buffer: an empty array still binds one element of
/// the largest struct a shader reads (the 96-byte paint record), or the
/// device refuses the binding (an empty scene has no paths).
const MIN_BUFFER: u64 = 128;

fn zeroed(device: &wgpu::Device, label: &str, size: u64) -> wgpu::Buffer {
    device.create_buffer(&wgpu::BufferDescriptor {
        label: Some(label),
        size: size.max(MIN_BUFFER),
        usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
        mapped_at_creation: false,
    })
}

fn dispatch(
    enc: &mut wgpu::CommandEncoder,
    p: &wgpu::ComputePipeline,
    bg: &wgpu::BindGroup,
    groups: (u32, u32),
) {
    if groups.0 == 0 || groups.1 == 0 {
        return;
    }
    let mut pass = enc.begin_compute_pass(&wgpu::ComputePassDescriptor {
        label: None,
        timestamp_writes: None,
    });
    pass.set_pipeline(p);
    pass.set_bind_group(0, bg, &[]);
    pass.dispatch_workgroups(groups.0, groups.1, 1);
}

/// Workgroups (x, y) for `items` threads in groups of 256 (or `items`
/// workgroups when `per_group` is 1), at most `max_dim` per dimension.
fn groups_for(items: u64, per_group: u64, max_dim: u32) -> Result<(u32, u32), RasterError> {
    let total = items.div_ceil(per_group);
    if total == 0 {
        return Ok((0, 0));
    }
    let too_many = || RasterError::DeviceLimit(format!("{total} workgroups in one dispatch"));
    let total = u32::try_from(total).map_err(|_| too_many())?;
    strokex_gpu::dispatch::grid(total, max_dim).ok_or_else(too_many)
}

impl GpuRasterizer {
    /// Compile both shaders and create the pipelines on `gpu`'s device.
    pub fn new(gpu: &Gpu) -> Result<GpuRasterizer, RasterError> {
        let have = gpu.limits().max_storage_buffers_per_shader_stage;
        if have < FINE_STORAGE_BUFFERS {
            return Err(RasterError::DeviceLimit(format!(
                "the fine stage binds {FINE_STORAGE_BUFFERS} storage buffers, the device allows {have}"
            )));
        }
        gpu.scoped(
            "compiling shaders/bin.wgsl and shaders/fine.wgsl",
            |device| {
                let bin_module = shaders::module(device, "bin.wgsl", shaders::BIN);
                let fine_module = shaders::module(device, "fine.wgsl", shaders::FINE);
                let bin_layout = layout_in_order(
                    device,
                    "bin bindings",
                    &[
                        UNIFORM, READ_ONLY, READ_WRITE, READ_WRITE, READ_WRITE, READ_WRITE,
                    ],
                );
                let fine_layout = layout_in_order(
                    device,
                    "fine bindings",
                    &[
                        UNIFORM, READ_ONLY, READ_ONLY, READ_ONLY, READ_ONLY, READ_ONLY, READ_ONLY,
                        READ_WRITE, READ_ONLY, READ_ONLY,
                    ],
                );
                let bin_pl = pipeline_layout(device, "bin", &bin_layout);
                let fine_pl = pipeline_layout(device, "fine", &fine_layout);
                GpuRasterizer {
                    bbox: pipeline(device, &bin_pl, &bin_module, "bbox_main"),
                    alloc: pipeline(device, &bin_pl, &bin_module, "alloc_main"),
                    count: pipeline(device, &bin_pl, &bin_module, "count_main"),
                    starts_reduce: pipeline(device, &bin_pl, &bin_module, "starts_reduce_main"),
                    starts_partials: pipeline(device, &bin_pl, &bin_module, "starts_partials_main"),
                    starts: pipeline(device, &bin_pl, &bin_module, "starts_main"),
                    scatter: pipeline(device, &bin_pl, &bin_module, "scatter_main"),
                    backdrop: pipeline(device, &bin_pl, &bin_module, "backdrop_main"),
                    fine: pipeline(device, &fine_pl, &fine_module, "main"),
                    bin_layout,
                    fine_layout,
                }
            },
        )
        .map_err(gpu_err)
    }

    /// Renders an encoding on the GPU: the same contract as
    /// [`crate::render`] (same validation and errors, same warnings), plus
    /// [`RasterError::DeviceLimit`] where the scene does not fit the device
    /// (the caller may then use the CPU twin) and [`RasterError::Gpu`] when
    /// the device fails.
    pub fn render<S>(
        &self,
        gpu: &Gpu,
        enc: &Encoding,
        lines: &S,
        background: Option<[u8; 4]>,
    ) -> Result<(Rendered, GpuRasterStats), RasterError>
    where
        S: LineSource + ?Sized,
    {
        self.render_as(gpu, enc, lines, background, false, GPU_PIECE_BUDGET)
    }

    /// [`Self::render`] with the bands planned for at most about `budget`
    /// pieces each; the bytes do not depend on it. For tests.
    #[doc(hidden)]
    pub fn render_with_budget<S>(
        &self,
        gpu: &Gpu,
        enc: &Encoding,
        lines: &S,
        background: Option<[u8; 4]>,
        budget: u64,
    ) -> Result<(Rendered, GpuRasterStats), RasterError>
    where
        S: LineSource + ?Sized,
    {
        self.render_as(gpu, enc, lines, background, false, budget)
    }

    /// Each tile's first piece from the tiles' piece counts: the binning's
    /// tile-start scan alone (pass 3), on a tile buffer made from `counts`.
    /// For tests.
    #[doc(hidden)]
    pub fn tile_starts(&self, gpu: &Gpu, counts: &[u32]) -> Result<Vec<u32>, RasterError> {
        let n = counts.len() as u64;
        gpu.check_storage_size("tile buffer", n * TILE_BYTES)
            .map_err(gpu_err)?;
        let max_dim = gpu.limits().max_compute_workgroups_per_dimension;
        let scan = TileScan::new(n, max_dim)?;
        let config = BinConfig {
            n_tiles: n as u32,
            scan_groups_x: scan.groups.0,
            ..BinConfig::default()
        };
        // TileBin: start, count, backdrop, fill.
        let tiles: Vec<u32> = counts.iter().flat_map(|&c| [0, c, 0, 0]).collect();
        let storage = wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC;
        let uniform = wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST;
        let tile_buf = gpu
            .scoped("tile-start scan", |device| {
                let config_buf = upload(device, "bin config", bytemuck::bytes_of(&config), uniform);
                let tile_buf = upload(device, "tiles", bytemuck::cast_slice(&tiles), storage);
                let unused = [0; 3].map(|_| zeroed(device, "unused", 32));
                let scan_buf = scan.buffer(device);
                let bg = bind_in_order(
                    device,
                    "bin bindings",
                    &self.bin_layout,
                    &[
                        &config_buf,
                        &unused[0],
                        &unused[1],
                        &tile_buf,
                        &unused[2],
                        &scan_buf,
                    ],
                );
                let mut ce = device.create_command_encoder(&Default::default());
                self.tile_start_scan(&mut ce, &bg, scan);
                gpu.queue.submit([ce.finish()]);
                tile_buf
            })
            .map_err(gpu_err)?;
        let words = gpu
            .read_u32s(&tile_buf, tiles.len(), "tiles")
            .map_err(gpu_err)?;
        Ok(words.chunks(4).map(|t| t[0]).collect())
    }

    /// [`Self::render`] writing premultiplied RGBA8, the bytes an image
    /// paint samples: the twin of [`crate::render_premultiplied`].
    pub fn render_premultiplied<S>(
        &self,
        gpu: &Gpu,
        enc: &Encoding,
        lines: &S,
    ) -> Result<(Rendered, GpuRasterStats), RasterError>
    where
        S: LineSource + ?Sized,
    {
        self.render_as(gpu, enc, lines, None, true, GPU_PIECE_BUDGET)
    }

    fn render_as<S>(
        &self,
        gpu: &Gpu,
        enc: &Encoding,
        lines: &S,
        background: Option<[u8; 4]>,
        premultiplied: bool,
        budget: u64,
    ) -> Result<(Rendered, GpuRasterStats), RasterError>
    where
        S: LineSource + ?Sized,
    {
        let (w, h) = (enc.width, enc.height);
        check_size(w, h)?;
        let scene = flatten_scene(enc)?;
        if scene.max_depth > MAX_LAYERS {
            return Err(RasterError::DeviceLimit(format!(
                "groups and clips nest {} layers deep; the GPU rasterizer holds {MAX_LAYERS}",
                scene.max_depth
            )));
        }
        // The CPU twin's band plan (`crate::band`), with a larger budget:
        // each band costs the GPU a pass over every line and two readbacks.
        let plan = plan_bands(scene.paths.len(), lines, crate::Grid::new(w, h), budget)?;
        let flat = flat_lines(&scene, lines)?;
        let bg = background_premul(background);
        let (image, stats) =
            self.run(gpu, &scene, &flat, &plan.bands, (w, h), bg, premultiplied)?;
        Ok((
            Rendered {
                image,
                warnings: warnings(enc),
            },
            stats,
        ))
    }

    #[allow(clippy::too_many_arguments)]
    fn run(
        &self,
        gpu: &Gpu,
        scene: &FlatScene,
        lines: &[GpuLine],
        bands: &[Range<u32>],
        (w, h): (u32, u32),
        bg: [f32; 4],
        premultiplied: bool,
    ) -> Result<(Image, GpuRasterStats), RasterError> {
        let max_dim = gpu.limits().max_compute_workgroups_per_dimension;
        let grid = crate::Grid::new(w, h);
        let n_paths = scene.paths.len() as u32;
        let line_groups = groups_for(lines.len() as u64, 256, max_dim)?;
        let out_bytes = u64::from(w) * u64::from(h) * 4;
        let image_words = image_buffer_words(scene);
        for (what, size) in [
            ("scene images", image_words * 4),
            ("line buffer", lines.len() as u64 * 24),
            ("path buffer", u64::from(n_paths) * 32),
            ("command buffer", scene.cmds.len() as u64 * 32),
            ("paint buffer", scene.paints.len() as u64 * 96),
            ("stop buffer", scene.stops.len() as u64 * 16),
            ("image buffer", out_bytes),
        ] {
            gpu.check_storage_size(what, size).map_err(gpu_err)?;
        }
        let paths: Vec<GpuPath> = scene
            .paths
            .iter()
            .map(|p| GpuPath {
                bbox: [u32::MAX, u32::MAX, 0, 0],
                tile_offset: 0,
                rule: u32::from(p.rule == FillRule::EvenOdd),
                paint: p.paint,
                flags: match p.coverage {
                    Coverage::Area => 0,
                    Coverage::Sampled => PATH_SAMPLED,
                    Coverage::Aliased => PATH_ALIASED,
                },
            })
            .collect();
        let storage = wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC;
        // Held for the whole render: the lines, the scene's paints, stops
        // and images, and the output image. Per band: the path boxes, its
        // tiles and pieces.
        let (line_buf, paint_buf, stop_buf, image_buf, out_buf) = gpu
            .scoped("raster: scene buffers", |device| {
                (
                    upload(device, "lines", bytemuck::cast_slice(lines), storage),
                    upload(
                        device,
                        "paints",
                        bytemuck::cast_slice(&scene.paints),
                        storage,
                    ),
                    upload(device, "stops", bytemuck::cast_slice(&scene.stops), storage),
                    upload(
                        device,
                        "scene images",
                        bytemuck::cast_slice(&image_buffer(scene)),
                        storage,
                    ),
                    zeroed(device, "image", out_bytes),
                )
            })
            .map_err(gpu_err)?;
        let mut stats = GpuRasterStats {
            lines: lines.len() as u64,
            ..GpuRasterStats::default()
        };
        for band in bands {
            let (tiles, pieces) = self.run_band(
                gpu,
                scene,
                &paths,
                band.clone(),
                BandBuffers {
                    lines: &line_buf,
                    n_lines: lines.len() as u32,
                    paints: &paint_buf,
                    stops: &stop_buf,
                    images: &image_buf,
                    out: &out_buf,
                },
                (grid, line_groups, max_dim),
                bg,
                premultiplied,
            )?;
            stats.tiles += tiles;
            stats.pieces += pieces;
            stats.bands += 1;
        }
        let bytes = gpu
            .read_bytes(&out_buf, out_bytes, "image")
            .map_err(gpu_err)?;
        Ok((
            Image {
                width: w,
                height: h,
                rgba: bytes,
            },
            stats,
        ))
    }

    /// Bins the tile rows `band` of the scene and draws them into the
    /// output image (`bin.wgsl`'s `row0..row1`, `fine.wgsl`'s `row0`);
    /// returns the band's tiles and pieces.
    #[allow(clippy::too_many_arguments)]
    fn run_band(
        &self,
        gpu: &Gpu,
        scene: &FlatScene,
        paths: &[GpuPath],
        band: Range<u32>,
        bufs: BandBuffers<'_>,
        (grid, line_groups, max_dim): (crate::Grid, (u32, u32), u32),
        bg: [f32; 4],
        premultiplied: bool,
    ) -> Result<(u64, u64), RasterError> {
        let n_paths = paths.len() as u32;
        let band_rows = band.end - band.start;
        let tile_groups = groups_for(u64::from(grid.tiles_x) * u64::from(band_rows), 1, max_dim)?;
        let mut config = BinConfig {
            n_lines: bufs.n_lines,
            n_paths,
            width: grid.width,
            height: grid.height,
            tiles_x: grid.tiles_x,
            tiles_y: grid.tiles_y,
            n_tiles: 0,
            groups_x: line_groups.0,
            row0: band.start,
            row1: band.end,
            scan_groups_x: 0,
            backdrop_groups_x: 0,
        };
        let storage = wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC;
        let uniform = wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST;

        // Pass 2: boxes and tile allocation, within the band.
        let (path_buf, totals_buf, config_buf) = gpu
            .scoped("binning: boxes", |device| {
                let path_buf = upload(device, "paths", bytemuck::cast_slice(paths), storage);
                // Room for one scan partial: `Totals` ends in an array.
                let totals_buf = zeroed(device, "totals", 32);
                let config_buf = upload(device, "bin config", bytemuck::bytes_of(&config), uniform);
                let dummy = zeroed(device, "no tiles yet", 16);
                let bg1 = bind_in_order(
                    device,
                    "bin bindings",
                    &self.bin_layout,
                    &[
                        &config_buf,
                        bufs.lines,
                        &path_buf,
                        &dummy,
                        &dummy,
                        &totals_buf,
                    ],
                );
                let mut ce = device.create_command_encoder(&Default::default());
                dispatch(&mut ce, &self.bbox, &bg1, line_groups);
                dispatch(&mut ce, &self.alloc, &bg1, (1, 1));
                gpu.queue.submit([ce.finish()]);
                (path_buf, totals_buf, config_buf)
            })
            .map_err(gpu_err)?;
        let totals = gpu
            .read_bytes(&totals_buf, 16, "binning totals")
            .map_err(gpu_err)?;
        let totals: Vec<u32> = bytemuck::pod_collect_to_vec(&totals);
        let (n_pieces, n_tiles) = (u64::from(totals[0]), u64::from(totals[1]));
        let path_bytes = gpu
            .read_bytes(&path_buf, u64::from(n_paths) * 32, "path boxes")
            .map_err(gpu_err)?;
        // pod_collect copies: the bytes need not be aligned (an empty read
        // has a dangling pointer that `cast_slice` refuses).
        let gpu_paths: Vec<GpuPath> = bytemuck::pod_collect_to_vec(&path_bytes);
        if n_tiles >= u64::from(u32::MAX) || n_pieces >= u64::from(u32::MAX) {
            return Err(RasterError::DeviceLimit(format!(
                "the scene needs {n_tiles} tiles and {n_pieces} pieces, more than 32-bit indices address"
            )));
        }
        gpu.check_storage_size("tile buffer", n_tiles * TILE_BYTES)
            .map_err(gpu_err)?;
        gpu.check_storage_size("piece buffer", n_pieces * PIECE_BYTES)
            .map_err(gpu_err)?;
        let backdrop_groups = groups_for(n_tiles, 256, max_dim)?;
        let scan = TileScan::new(n_tiles, max_dim)?;

        // Pass 3: pieces and backdrops. Pass 4: fine, the band's tiles.
        let mut cmds = scene.cmds.clone();
        let path_boxes: Vec<[u32; 4]> = gpu_paths.iter().map(|p| p.bbox).collect();
        group_bboxes(&mut cmds, &path_boxes);
        // Checked before it is made: the binding limit also keeps its
        // indices within u32.
        let words = tile_command_words(&cmds, grid.tiles_x, band.clone());
        gpu.check_storage_size("tile command lists", words * 4)
            .map_err(gpu_err)?;
        let lists = tile_command_lists(&cmds, grid.tiles_x, band.clone());
        let fine_config = FineConfig {
            width: grid.width,
            height: grid.height,
            tiles_x: grid.tiles_x,
            tiles_y: band_rows,
            n_cmds: cmds.len() as u32,
            groups_x: tile_groups.0,
            premultiplied: u32::from(premultiplied),
            row0: band.start,
            bg,
        };
        gpu.scoped("binning: pieces, and fine", |device| {
            let tile_buf = zeroed(device, "tiles", n_tiles * TILE_BYTES);
            let piece_buf = zeroed(device, "pieces", n_pieces * PIECE_BYTES);
            config.n_tiles = n_tiles as u32;
            config.groups_x = line_groups.0;
            config.scan_groups_x = scan.groups.0;
            config.backdrop_groups_x = backdrop_groups.0;
            let scan_buf = scan.buffer(device);
            gpu.queue
                .write_buffer(&config_buf, 0, bytemuck::bytes_of(&config));
            let bg2 = bind_in_order(
                device,
                "bin bindings",
                &self.bin_layout,
                &[
                    &config_buf,
                    bufs.lines,
                    &path_buf,
                    &tile_buf,
                    &piece_buf,
                    &scan_buf,
                ],
            );
            let cmd_buf = upload(device, "cmds", bytemuck::cast_slice(&cmds), storage);
            let list_buf = upload(
                device,
                "tile command lists",
                bytemuck::cast_slice(&lists),
                storage,
            );
            let fine_config_buf = upload(
                device,
                "fine config",
                bytemuck::bytes_of(&fine_config),
                uniform,
            );
            let bg4 = bind_in_order(
                device,
                "fine bindings",
                &self.fine_layout,
                &[
                    &fine_config_buf,
                    &cmd_buf,
                    &path_buf,
                    &tile_buf,
                    &piece_buf,
                    bufs.paints,
                    bufs.stops,
                    bufs.out,
                    bufs.images,
                    &list_buf,
                ],
            );
            let mut ce = device.create_command_encoder(&Default::default());
            dispatch(&mut ce, &self.count, &bg2, line_groups);
            self.tile_start_scan(&mut ce, &bg2, scan);
            dispatch(&mut ce, &self.scatter, &bg2, line_groups);
            dispatch(&mut ce, &self.backdrop, &bg2, backdrop_groups);
            dispatch(&mut ce, &self.fine, &bg4, tile_groups);
            gpu.queue.submit([ce.finish()]);
        })
        .map_err(gpu_err)?;
        Ok((n_tiles, n_pieces))
    }
}

/// The tile-start scan's grid for `n_tiles` tiles: one workgroup per block
/// of [`SCAN_BLOCK`] tiles.
#[derive(Clone, Copy)]
struct TileScan {
    blocks: u64,
    groups: (u32, u32),
}

impl TileScan {
    fn new(n_tiles: u64, max_dim: u32) -> Result<TileScan, RasterError> {
        let blocks = n_tiles.div_ceil(u64::from(SCAN_BLOCK));
        Ok(TileScan {
            blocks,
            groups: groups_for(blocks, 1, max_dim)?,
        })
    }

    /// `bin.wgsl`'s `Totals` with room for the block sums.
    fn buffer(&self, device: &wgpu::Device) -> wgpu::Buffer {
        zeroed(device, "tile-start scan", 16 + 4 * self.blocks.max(1))
    }
}

impl GpuRasterizer {
    /// Records the tile-start scan (each tile's first piece from the
    /// counts) into `ce`, over the tiles and totals bound in `bg`.
    fn tile_start_scan(&self, ce: &mut wgpu::CommandEncoder, bg: &wgpu::BindGroup, scan: TileScan) {
        dispatch(ce, &self.starts_reduce, bg, scan.groups);
        dispatch(ce, &self.starts_partials, bg, (1, 1));
        dispatch(ce, &self.starts, bg, scan.groups);
    }
}

/// The buffers every band of one render reads or writes.
#[derive(Clone, Copy)]
struct BandBuffers<'a> {
    lines: &'a wgpu::Buffer,
    n_lines: u32,
    paints: &'a wgpu::Buffer,
    stops: &'a wgpu::Buffer,
    images: &'a wgpu::Buffer,
    out: &'a wgpu::Buffer,
}

/// Words of the scene's image buffer: a 4-word table entry per image, then
/// one word per pixel.
fn image_buffer_words(scene: &FlatScene) -> u64 {
    let pixels: u64 = scene
        .images
        .iter()
        .map(|i| u64::from(i.width) * u64::from(i.height))
        .sum();
    4 * scene.images.len() as u64 + pixels
}

/// The image buffer of `fine.wgsl` (binding 8): the table, then every
/// image's premultiplied RGBA8 pixels as little-endian words.
fn image_buffer(scene: &FlatScene) -> Vec<u32> {
    let mut out = vec![0u32; 4 * scene.images.len()];
    for (k, img) in scene.images.iter().enumerate() {
        out[4 * k] = out.len() as u32;
        out[4 * k + 1] = img.width;
        out[4 * k + 2] = img.height;
        out.extend(
            img.data
                .chunks_exact(4)
                .map(|p| u32::from_le_bytes([p[0], p[1], p[2], p[3]])),
        );
    }
    out
}

/// Every path's lines in one buffer, tagged with the flat path index; a
/// non-finite coordinate is the CPU twin's error for that path.
fn flat_lines<S>(scene: &FlatScene, lines: &S) -> Result<Vec<GpuLine>, RasterError>
where
    S: LineSource + ?Sized,
{
    let mut out = Vec::new();
    for g in 0..scene.paths.len() {
        for (i, l) in lines.path_lines(g).iter().enumerate() {
            let (p0, p1) = (l.p0(), l.p1());
            if !(p0.iter().chain(&p1).all(|v| v.is_finite())) {
                return Err(RasterError::Path {
                    path_ix: g,
                    source: Box::new(RasterError::NonFinite { line: i }),
                });
            }
            out.push(GpuLine {
                p0,
                p1,
                path: g as u32,
                _pad: 0,
            });
        }
    }
    Ok(out)
}
