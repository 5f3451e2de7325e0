//! Host side of `shaders/pathtag_scan.wgsl`, the GPU twin of
//! [`crate::cpu::pathtag_scan`]: the exclusive prefix scan of the tag monoid
//! (paper §8.2) that gives every path tag its stream offsets.
//!
//! The scan is a reduce-then-scan tree over blocks of [`WG`] elements:
//! level 0 reduces the tags to one monoid per block, each further level
//! reduces the previous one, until a level fits in one block. Then each level
//! is scanned from the top down, every block starting from its prefix in the
//! level above; the top level starts from the identity. Levels are added as
//! the input needs them (⌈log₂₅₆ n⌉ of them), so only memory bounds the input.
//!
//! Dispatches are 2-D: a level of `b` blocks runs as `x × y` workgroups with
//! `x ≤ max_compute_workgroups_per_dimension` and `y = ⌈b / x⌉`; the shader
//! numbers its block `wid.x + wid.y · nwg.x` and blocks past `b` write
//! nothing. The 65,535-per-dimension limit therefore caps a level at
//! 65,535² blocks, about 1.1·10¹² tags, past any buffer a device allows.
//!
//! Buffer layouts (binding table in the WGSL file): tags are one `u32` per
//! tag (the `u8` zero-extended); [`TagMonoid`] is five `u32`, 20 bytes, in
//! the field order of [`strokex_encode::TagMonoid`].

use strokex_encode::{PathTag, TagMonoid};
use strokex_gpu::timer::PassTimer;
use strokex_gpu::{Gpu, GpuError};
use wgpu::util::DeviceExt;

/// Workgroup size and block length of the scan (`WG` in the shader).
pub const WG: u32 = 256;

/// Bytes of one [`TagMonoid`] on the GPU (its `#[repr(C)]` size, which the
/// build checks against the shader's struct).
pub const MONOID_BYTES: u64 = std::mem::size_of::<TagMonoid>() as u64;

/// The uniform `Params` of each level: its element count, padded to the
/// 16 bytes a uniform binding needs.
#[derive(Clone, Copy, Debug, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
#[repr(C)]
pub struct Params {
    pub n: u32,
    pub _pad: [u32; 3],
}

/// One scanned chunk of a tag stream ([`PathtagScan::scan_chunk`]).
#[derive(Debug)]
pub struct ScannedChunk {
    /// The chunk's tags and its lookahead tag, one `u32` each.
    pub tags: wgpu::Buffer,
    /// Their exclusive monoids.
    pub monoids: wgpu::Buffer,
    /// Tags in the chunk, the lookahead not counted.
    pub n_tags: u32,
    /// Whether a lookahead tag follows (the chunk is not the stream's last).
    pub has_next: bool,
}

impl ScannedChunk {
    /// The next chunk's base: the lookahead tag's exclusive monoid (20
    /// bytes read back), or `None` after the last chunk.
    pub fn next_base(&self, gpu: &Gpu) -> Result<Option<TagMonoid>, GpuError> {
        if !self.has_next {
            return Ok(None);
        }
        read_monoid_at(gpu, &self.monoids, self.n_tags as usize).map(Some)
    }
}

/// The four pipelines of the scan, created once per device.
#[derive(Debug)]
pub struct PathtagScan {
    reduce_tags: wgpu::ComputePipeline,
    reduce_monoids: wgpu::ComputePipeline,
    scan_tags: wgpu::ComputePipeline,
    scan_monoids: wgpu::ComputePipeline,
}

/// Workgroup grid for `blocks` blocks with at most `max_dim` per dimension.
pub fn grid(blocks: u32, max_dim: u32) -> (u32, u32) {
    if blocks == 0 {
        return (0, 0);
    }
    let x = blocks.min(max_dim.max(1));
    (x, blocks.div_ceil(x))
}

/// Element counts of the levels: `[n, ⌈n/256⌉, …]`, ending at the first
/// level of at most one block.
pub fn level_sizes(n: u32) -> Vec<u32> {
    let mut sizes = vec![n];
    while let Some(&last) = sizes.last() {
        if last <= WG {
            break;
        }
        sizes.push(last.div_ceil(WG));
    }
    sizes
}

fn storage(device: &wgpu::Device, label: &str, size: u64) -> wgpu::Buffer {
    device.create_buffer(&wgpu::BufferDescriptor {
        label: Some(label),
        // wgpu rejects zero-sized bindings; 20 bytes hold one monoid.
        size: size.max(MONOID_BYTES),
        usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
        mapped_at_creation: false,
    })
}

impl PathtagScan {
    /// Compile `shaders/pathtag_scan.wgsl` and create its pipelines.
    pub fn new(gpu: &Gpu) -> Result<PathtagScan, GpuError> {
        gpu.scoped("creating the pathtag scan pipelines", |device| {
            let module = strokex_gpu::shaders::module(
                device,
                "pathtag_scan.wgsl",
                strokex_gpu::shaders::PATHTAG_SCAN,
            );
            let pipeline = |entry: &str| {
                device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
                    label: Some(entry),
                    layout: None,
                    module: &module,
                    entry_point: Some(entry),
                    compilation_options: Default::default(),
                    cache: None,
                })
            };
            PathtagScan {
                reduce_tags: pipeline("reduce_tags"),
                reduce_monoids: pipeline("reduce_monoids"),
                scan_tags: pipeline("scan_tags"),
                scan_monoids: pipeline("scan_monoids"),
            }
        })
    }

    /// Upload and scan the chunk `tags[start..end]` of a tag stream, plus
    /// one tag of lookahead (the tag after `end`, if any: the next segment,
    /// whose start the chunk's last join needs, and whose exclusive prefix
    /// is the next chunk's base), starting from `base`, the combined value
    /// of `tags[..start]` ([`TagMonoid::IDENTITY`] for the first chunk).
    /// Workgroup grids keep each dimension at most `max_dim`; `timer`, if
    /// given, times the scan's one compute pass.
    #[allow(clippy::too_many_arguments)]
    pub fn scan_chunk(
        &self,
        gpu: &Gpu,
        tags: &[PathTag],
        start: usize,
        end: usize,
        base: TagMonoid,
        max_dim: u32,
        timer: Option<&mut PassTimer>,
    ) -> Result<ScannedChunk, GpuError> {
        let with_next = &tags[start..(end + 1).min(tags.len())];
        let too_large = |what: &str, size: usize| GpuError::TooLarge {
            what: what.into(),
            size: size as u64,
            limit: u32::MAX.into(),
        };
        let n_scan = u32::try_from(with_next.len())
            .map_err(|_| too_large("path tag chunk", with_next.len()))?;
        gpu.check_storage_size("path tags", u64::from(n_scan) * 4)?;
        let tag_buf = upload_tags(&gpu.device, with_next);
        let monoids = self.run_inner(gpu, &tag_buf, n_scan, base, max_dim, timer)?;
        Ok(ScannedChunk {
            tags: tag_buf,
            monoids,
            n_tags: (end - start) as u32,
            has_next: end < tags.len(),
        })
    }

    fn run_inner(
        &self,
        gpu: &Gpu,
        tags: &wgpu::Buffer,
        n_tags: u32,
        base: TagMonoid,
        max_dim: u32,
        timer: Option<&mut PassTimer>,
    ) -> Result<wgpu::Buffer, GpuError> {
        let sizes = level_sizes(n_tags);
        let out_bytes = u64::from(n_tags) * MONOID_BYTES;
        gpu.check_storage_size("tag monoids", out_bytes)?;
        gpu.scoped("pathtag scan", |device| {
            let params: Vec<wgpu::Buffer> = sizes
                .iter()
                .map(|&n| {
                    device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                        label: Some("pathtag scan params"),
                        contents: bytemuck::bytes_of(&Params { n, _pad: [0; 3] }),
                        usage: wgpu::BufferUsages::UNIFORM,
                    })
                })
                .collect();
            // partials[k] holds level k + 1: the totals of level k's blocks.
            let partials: Vec<wgpu::Buffer> = sizes[1..]
                .iter()
                .map(|&n| storage(device, "pathtag scan partials", u64::from(n) * MONOID_BYTES))
                .collect();
            // prefixes[k]: the exclusive scan of level k + 1.
            let prefixes: Vec<wgpu::Buffer> = sizes[1..]
                .iter()
                .map(|&n| storage(device, "pathtag scan prefixes", u64::from(n) * MONOID_BYTES))
                .collect();
            // The top level's single prefix: where this chunk starts.
            let identity = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("pathtag scan base"),
                contents: bytemuck::cast_slice(&monoid_words(base)),
                usage: wgpu::BufferUsages::STORAGE,
            });
            let out = storage(device, "tag monoids", out_bytes);

            let mut enc = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("pathtag scan"),
            });
            let mut pass = enc.begin_compute_pass(&wgpu::ComputePassDescriptor {
                label: Some("pathtag scan"),
                timestamp_writes: timer.and_then(|t| t.writes()),
            });
            let mut dispatch =
                |pipeline: &wgpu::ComputePipeline, n: u32, bindings: &[(u32, &wgpu::Buffer)]| {
                    let entries: Vec<wgpu::BindGroupEntry> = bindings
                        .iter()
                        .map(|&(binding, buf)| wgpu::BindGroupEntry {
                            binding,
                            resource: buf.as_entire_binding(),
                        })
                        .collect();
                    let bind = device.create_bind_group(&wgpu::BindGroupDescriptor {
                        label: Some("pathtag scan bindings"),
                        layout: &pipeline.get_bind_group_layout(0),
                        entries: &entries,
                    });
                    let (x, y) = grid(n.div_ceil(WG), max_dim);
                    pass.set_pipeline(pipeline);
                    pass.set_bind_group(0, &bind, &[]);
                    pass.dispatch_workgroups(x, y, 1);
                };
            if n_tags > 0 {
                // Upsweep: level 0 from the tags, then level by level.
                if sizes.len() > 1 {
                    dispatch(
                        &self.reduce_tags,
                        sizes[0],
                        &[(0, &params[0]), (1, tags), (4, &partials[0])],
                    );
                }
                for k in 1..sizes.len() - 1 {
                    dispatch(
                        &self.reduce_monoids,
                        sizes[k],
                        &[(0, &params[k]), (2, &partials[k - 1]), (4, &partials[k])],
                    );
                }
                // Downsweep: the top level from the identity, then each
                // level from the prefixes of the one above.
                for k in (1..sizes.len()).rev() {
                    let above = prefixes.get(k).unwrap_or(&identity);
                    dispatch(
                        &self.scan_monoids,
                        sizes[k],
                        &[
                            (0, &params[k]),
                            (2, &partials[k - 1]),
                            (3, above),
                            (4, &prefixes[k - 1]),
                        ],
                    );
                }
                let above = prefixes.first().unwrap_or(&identity);
                dispatch(
                    &self.scan_tags,
                    sizes[0],
                    &[(0, &params[0]), (1, tags), (3, above), (4, &out)],
                );
            }
            drop(pass);
            gpu.queue.submit([enc.finish()]);
            out
        })
    }
}

/// Upload `tags` as one `u32` each (the layout of binding 1), usable as
/// the scan's and the flatten kernel's tag buffer.
pub fn upload_tags(device: &wgpu::Device, tags: &[PathTag]) -> wgpu::Buffer {
    let words: Vec<u32> = tags.iter().map(|t| u32::from(t.0)).collect();
    let mut bytes: Vec<u8> = bytemuck::cast_slice(&words).to_vec();
    bytes.resize(bytes.len().max(16), 0);
    device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some("path tags"),
        contents: &bytes,
        usage: wgpu::BufferUsages::STORAGE,
    })
}

/// The monoid at index `ix` of a monoid buffer (20 bytes read back).
pub fn read_monoid_at(gpu: &Gpu, buf: &wgpu::Buffer, ix: usize) -> Result<TagMonoid, GpuError> {
    let bytes = gpu.read_bytes_at(buf, ix as u64 * MONOID_BYTES, MONOID_BYTES, "tag monoid")?;
    let w: Vec<u32> = bytemuck::pod_collect_to_vec(&bytes);
    Ok(TagMonoid {
        trans_ix: w[0],
        pathseg_offset: w[1],
        style_ix: w[2],
        path_ix: w[3],
        subpath_ix: w[4],
    })
}

fn monoid_words(m: TagMonoid) -> [u32; 5] {
    [
        m.trans_ix,
        m.pathseg_offset,
        m.style_ix,
        m.path_ix,
        m.subpath_ix,
    ]
}

/// Decode `n` monoids read back from a monoid buffer.
pub fn read_monoids(gpu: &Gpu, buf: &wgpu::Buffer, n: usize) -> Result<Vec<TagMonoid>, GpuError> {
    let words = gpu.read_u32s(buf, n * 5, "tag monoids")?;
    Ok(words
        .chunks_exact(5)
        .map(|w| TagMonoid {
            trans_ix: w[0],
            pathseg_offset: w[1],
            style_ix: w[2],
            path_ix: w[3],
            subpath_ix: w[4],
        })
        .collect())
}

/// Tags per chunk that keep a chunk's monoids (plus one of lookahead)
/// within the device's storage binding limit, rounded down to whole blocks.
pub fn max_chunk_tags(gpu: &Gpu) -> usize {
    let l = gpu.limits();
    let limit = u64::from(l.max_storage_buffer_binding_size).min(l.max_buffer_size);
    let tags = (limit / MONOID_BYTES).saturating_sub(1) / u64::from(WG) * u64::from(WG);
    usize::try_from(tags.max(u64::from(WG))).unwrap_or(usize::MAX)
}

/// Scan `tags` on the GPU in chunks of at most `chunk` tags and read the
/// monoids back (for tests and tools; the stroke pipeline keeps each
/// chunk's monoids on the device). Each chunk is scanned with one tag of
/// lookahead, whose exclusive value is the next chunk's base, so no scan
/// work happens on the CPU and no binding has to hold the whole stream.
pub fn scan_on_gpu(
    gpu: &Gpu,
    scan: &PathtagScan,
    tags: &[PathTag],
    chunk: usize,
    max_dim: u32,
) -> Result<Vec<TagMonoid>, GpuError> {
    let chunk = chunk.max(1);
    let mut out = Vec::with_capacity(tags.len());
    let mut base = TagMonoid::IDENTITY;
    let mut start = 0;
    while start < tags.len() {
        let end = (start + chunk).min(tags.len());
        let c = scan.scan_chunk(gpu, tags, start, end, base, max_dim, None)?;
        out.extend(read_monoids(gpu, &c.monoids, end - start)?);
        match c.next_base(gpu)? {
            Some(next) => base = next,
            None => break,
        }
        start = end;
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn levels_end_at_one_block() {
        assert_eq!(level_sizes(0), vec![0]);
        assert_eq!(level_sizes(256), vec![256]);
        assert_eq!(level_sizes(257), vec![257, 2]);
        assert_eq!(level_sizes(65_536), vec![65_536, 256]);
        assert_eq!(level_sizes(65_537), vec![65_537, 257, 2]);
        // 2³² − 1 tags: 16,777,216 blocks, then 65,536, then 256.
        assert_eq!(level_sizes(u32::MAX).len(), 4);
    }

    #[test]
    fn grid_covers_every_block_within_the_limit() {
        for (blocks, max_dim) in [(1, 65_535), (65_535, 65_535), (65_536, 65_535), (10, 3)] {
            let (x, y) = grid(blocks, max_dim);
            assert!(x <= max_dim && u64::from(x) * u64::from(y) >= u64::from(blocks));
            assert!(
                u64::from(x) * u64::from(y - 1) < u64::from(blocks),
                "one row too many"
            );
        }
        assert_eq!(grid(0, 7), (0, 0));
    }

    /// Every entry point runs blocks of the host's `WG` (whose value the
    /// build checks against the shader's).
    #[test]
    fn every_entry_point_uses_the_block_size() {
        let src = strokex_gpu::shaders::PATHTAG_SCAN;
        assert_eq!(src.matches("@workgroup_size(WG)").count(), 4);
        assert_eq!(src.matches("@workgroup_size").count(), 4);
    }
}
