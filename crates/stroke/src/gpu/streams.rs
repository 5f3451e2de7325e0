//! An [`Encoding`]'s streams (paper §8.2) uploaded as wgpu storage buffers,
//! in the layouts `shaders/flatten.wgsl` (and `shaders/pathtag_scan.wgsl`)
//! read:
//!
//! | buffer | WGSL type | layout |
//! |--------|-----------|--------|
//! | [`GpuStreams::tags`] | `array<u32>` | one tag per u32: the u8 [`strokex_encode::PathTag`] zero-extended |
//! | [`GpuStreams::path_data`] | `array<vec2<f32>>` | the points, 8 bytes each |
//! | [`GpuStreams::transforms`] | `array<f32>` | 6 f32 per transform `[a b c d e f]`, 24 bytes |
//! | [`GpuStreams::styles`] | `array<Style>` | [`GpuStyle`] (via [`GpuStyleWords`]), 16 bytes |
//!
//! and, from [`upload_monoids`], `array<TagMonoid>`: five u32
//! `{trans_ix, pathseg_offset, style_ix, path_ix, subpath_ix}`, 20 bytes.
//!
//! A stream that is empty still gets a 16-byte buffer of zeros, since a
//! binding cannot be empty; the kernel bounds its reads by the tag count and
//! by `arrayLength`, so the padding is never read as data.
//!
//! The upload also records what the scene holds, for the kernel's
//! pipeline-overridable constants: [`GpuStreams::has_strokes`] (some style
//! is a stroke) and [`GpuStreams::has_curves`] (some tag is a quadratic or a
//! cubic; a stroke cap marker also has coordinate count 2, so the tags are
//! walked with their styles to tell the two apart).

use strokex_encode::{Encoding, GpuStyle, Style, TagMonoid};
use strokex_gpu::Gpu;
use wgpu::util::DeviceExt;

use crate::StrokeError;

/// Smallest buffer created for a stream (bindings cannot be empty).
pub const MIN_BUFFER_BYTES: usize = 16;

/// A bytemuck-compatible copy of [`GpuStyle`] (whose crate does not derive
/// `Pod`): the same four 32-bit words in the same order, 16 bytes, shared
/// with `Style` in `shaders/flatten.wgsl`:
///
/// | word | content |
/// |------|---------|
/// | 0 | flags: bit 0 stroke; bit 1 even-odd; bits 2-3 join; bits 4-5 start cap; bits 6-7 end cap |
/// | 1 | f32 line width (local units) |
/// | 2 | f32 miter limit |
/// | 3 | reserved, 0 |
#[derive(Clone, Copy, Debug, PartialEq, Default, bytemuck::Pod, bytemuck::Zeroable)]
#[repr(C)]
pub struct GpuStyleWords {
    pub flags: u32,
    pub line_width: f32,
    pub miter_limit: f32,
    pub reserved: u32,
}

impl From<GpuStyle> for GpuStyleWords {
    fn from(s: GpuStyle) -> GpuStyleWords {
        GpuStyleWords {
            flags: s.flags,
            line_width: s.line_width,
            miter_limit: s.miter_limit,
            reserved: s.reserved,
        }
    }
}

/// The encoding's streams on the device. See the module docs for layouts.
#[derive(Debug)]
pub struct GpuStreams {
    pub tags: wgpu::Buffer,
    pub path_data: wgpu::Buffer,
    pub transforms: wgpu::Buffer,
    pub styles: wgpu::Buffer,
    /// Number of path tags (one flatten thread each).
    pub n_tags: u32,
    /// Some style of the scene is a stroke.
    pub has_strokes: bool,
    /// Some tag is a quadratic or cubic segment (not a stroke cap marker).
    pub has_curves: bool,
    /// The first tag starts a subpath (the stream's start, or a chunk whose
    /// previous tag ends a subpath): the kernel's `Config::first_starts`.
    pub starts_subpath: bool,
}

fn gpu_err(e: strokex_gpu::GpuError) -> StrokeError {
    StrokeError::Gpu(e.to_string())
}

/// `bytes` padded with zeros to at least [`MIN_BUFFER_BYTES`].
fn padded(mut bytes: Vec<u8>) -> Vec<u8> {
    if bytes.len() < MIN_BUFFER_BYTES {
        bytes.resize(MIN_BUFFER_BYTES, 0);
    }
    bytes
}

/// Create a storage buffer holding `bytes` (padded, size-checked against
/// the device limits).
pub fn storage_buffer(gpu: &Gpu, label: &str, bytes: Vec<u8>) -> Result<wgpu::Buffer, StrokeError> {
    let bytes = padded(bytes);
    gpu.check_storage_size(label, bytes.len() as u64)
        .map_err(gpu_err)?;
    gpu.scoped(label, |device| {
        device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some(label),
            contents: &bytes,
            usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
        })
    })
    .map_err(gpu_err)
}

/// The tag monoids (e.g. the exclusive scan of
/// [`crate::cpu::pathtag_scan::pathtag_scan`]) as `array<TagMonoid>`, five
/// u32 per tag in field order.
pub fn upload_monoids(gpu: &Gpu, monoids: &[TagMonoid]) -> Result<wgpu::Buffer, StrokeError> {
    let words: Vec<u32> = monoids
        .iter()
        .flat_map(|m| {
            [
                m.trans_ix,
                m.pathseg_offset,
                m.style_ix,
                m.path_ix,
                m.subpath_ix,
            ]
        })
        .collect();
    storage_buffer(
        gpu,
        "strokex tag monoids",
        bytemuck::cast_slice(&words).to_vec(),
    )
}

/// What the kernel variants depend on: (has_strokes, has_curves) of `enc`.
/// A tag's style is found by counting style bits, as the tag scan does.
pub fn scene_features(enc: &Encoding) -> (bool, bool) {
    let has_strokes = enc.styles.iter().any(Style::is_stroke);
    let mut style_ix: Option<usize> = None;
    let mut has_curves = false;
    for t in &enc.path_tags {
        if t.has_style() {
            style_ix = Some(style_ix.map_or(0, |s| s + 1));
        }
        let stroke = style_ix
            .and_then(|s| enc.styles.get(s))
            .is_some_and(Style::is_stroke);
        let cap_marker = stroke && t.is_subpath_end();
        if t.count() >= 2 && !cap_marker {
            has_curves = true;
            break;
        }
    }
    (has_strokes, has_curves)
}

impl GpuStreams {
    /// Upload the streams of `enc`.
    pub fn new(gpu: &Gpu, enc: &Encoding) -> Result<GpuStreams, StrokeError> {
        Self::upload(gpu, enc, true)
    }

    /// Upload the streams every chunk of `enc` shares (path data,
    /// transforms, styles), with an empty tag buffer and `n_tags` 0: the
    /// chunked stroker (`super::expand`) uploads each chunk's tags itself,
    /// so no binding has to hold the whole tag stream.
    pub fn shared(gpu: &Gpu, enc: &Encoding) -> Result<GpuStreams, StrokeError> {
        Self::upload(gpu, enc, false)
    }

    fn upload(gpu: &Gpu, enc: &Encoding, with_tags: bool) -> Result<GpuStreams, StrokeError> {
        let n_tags = u32::try_from(enc.path_tags.len())
            .map_err(|_| StrokeError::Malformed("more than 2^32 path tags".into()))?;
        let (n_tags, tags): (u32, Vec<u32>) = if with_tags {
            (
                n_tags,
                enc.path_tags.iter().map(|t| u32::from(t.0)).collect(),
            )
        } else {
            (0, Vec::new())
        };
        let points: Vec<f32> = enc.path_data.iter().flatten().copied().collect();
        let transforms: Vec<f32> = enc.transforms.iter().flat_map(|t| t.0).collect();
        let styles: Vec<GpuStyleWords> = enc
            .styles
            .iter()
            .map(|s| GpuStyle::from_style(s).into())
            .collect();
        let (has_strokes, has_curves) = scene_features(enc);
        Ok(GpuStreams {
            tags: storage_buffer(
                gpu,
                "strokex path tags",
                bytemuck::cast_slice(&tags).to_vec(),
            )?,
            path_data: storage_buffer(
                gpu,
                "strokex path data",
                bytemuck::cast_slice(&points).to_vec(),
            )?,
            transforms: storage_buffer(
                gpu,
                "strokex transforms",
                bytemuck::cast_slice(&transforms).to_vec(),
            )?,
            styles: storage_buffer(
                gpu,
                "strokex styles",
                bytemuck::cast_slice(&styles).to_vec(),
            )?,
            n_tags,
            has_strokes,
            has_curves,
            starts_subpath: true,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::builder::{black_draw, EncodingBuilder, Seg, Subpath};
    use strokex_encode::{Cap, FillRule, Join, Stroke, Transform};

    #[test]
    fn style_words_match_gpu_style_layout() {
        assert_eq!(std::mem::size_of::<GpuStyleWords>(), 16);
        let s = GpuStyle::from_style(&Style::Stroke(Stroke {
            width: 3.0,
            join: Join::Round,
            start_cap: Cap::Square,
            end_cap: Cap::Round,
            miter_limit: 4.0,
            dash_array: Vec::new(),
            dash_offset: 0.0,
        }));
        let w: GpuStyleWords = s.into();
        let words: &[u32] = bytemuck::cast_slice(std::slice::from_ref(&w));
        assert_eq!(words[0], s.flags);
        assert_eq!(words[0], 1 | 3 << 2 | 1 << 4 | 2 << 6);
        assert_eq!(f32::from_bits(words[1]), 3.0);
        assert_eq!(f32::from_bits(words[2]), 4.0);
        assert_eq!(words[3], 0);
    }

    fn stroke() -> Style {
        Style::Stroke(Stroke {
            width: 2.0,
            join: Join::Miter,
            start_cap: Cap::Butt,
            end_cap: Cap::Butt,
            miter_limit: 4.0,
            dash_array: Vec::new(),
            dash_offset: 0.0,
        })
    }

    #[test]
    fn cap_markers_are_not_curves() {
        let poly = [Subpath::polyline(
            &[[0.0, 0.0], [10.0, 0.0], [10.0, 10.0]],
            false,
        )];
        let curve = [Subpath {
            start: [0.0, 0.0],
            segs: vec![Seg::Quad([5.0, 5.0], [10.0, 0.0])],
            closed: false,
        }];
        let fill = Style::Fill(FillRule::NonZero);
        let scene = |parts: &[(&Style, &[Subpath])]| {
            let mut b = EncodingBuilder::new(10, 10);
            for (s, sp) in parts {
                b.path(Transform::IDENTITY, s, black_draw(""), sp);
            }
            scene_features(&b.finish())
        };
        assert_eq!(scene(&[(&stroke(), &poly)]), (true, false));
        assert_eq!(scene(&[(&fill, &poly)]), (false, false));
        assert_eq!(scene(&[(&fill, &curve)]), (false, true));
        assert_eq!(scene(&[(&stroke(), &curve)]), (true, true));
        // A fill quad after a stroke path: the style switch is followed.
        assert_eq!(scene(&[(&stroke(), &poly), (&fill, &curve)]), (true, true));
        assert_eq!(scene(&[(&stroke(), &poly), (&fill, &poly)]), (true, false));
    }
}
