//! Whole-scene rendering: validate, flatten clips, bin every path, then run
//! the per-tile compositor over all tiles (tile rows in parallel) and
//! convert to un-premultiplied RGBA8.
//!
//! Output rounding is deterministic: `a8 = ⌊255 a + ½⌋`; a pixel with
//! `a8 = 0` is `[0, 0, 0, 0]`; otherwise each colour channel is
//! `⌊255 min(c · (1 / a), 1) + ½⌋` (one reciprocal per pixel, as in
//! `fine.wgsl`).

use std::collections::BTreeSet;
use std::fmt::Display;

use rayon::prelude::*;
use strokex_encode::Encoding;

use crate::bin::{bin_path, Grid, PathTiles, TILE};
use crate::composite::{run_tile, TileRgba};
use crate::fine::TILE_PIXELS;
use crate::line::LineSource;
use crate::scene::{flatten_scene, group_bboxes, FlatScene, PathLines};
use crate::RasterError;

/// An un-premultiplied RGBA8 image, row-major, 4 bytes per pixel.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Image {
    pub width: u32,
    pub height: u32,
    pub rgba: Vec<u8>,
}

impl Image {
    pub fn pixel(&self, x: u32, y: u32) -> [u8; 4] {
        let i = ((y * self.width + x) * 4) as usize;
        [
            self.rgba[i],
            self.rgba[i + 1],
            self.rgba[i + 2],
            self.rgba[i + 3],
        ]
    }
}

/// A rendered scene and the unsupported features it held (sorted, each
/// named once), which were not drawn.
#[derive(Clone, Debug, PartialEq)]
pub struct Rendered {
    pub image: Image,
    pub warnings: Vec<&'static str>,
}

/// Largest image accepted, in pixels (1 GiB of RGBA8).
pub const MAX_PIXELS: u64 = 1 << 28;

/// Premultiplied f32 to un-premultiplied RGBA8 (module docs; `pack` in
/// `shaders/fine.wgsl` is the same expression). The colour is divided by
/// alpha through one reciprocal, which is exact for opaque pixels. Written
/// without early returns so a loop over a tile can be vectorized: for
/// `a8 = 0` the colour lanes are computed from an infinite reciprocal and
/// then discarded.
#[inline]
pub fn to_rgba8(p: [f32; 4]) -> [u8; 4] {
    let q = |v: f32| (v.clamp(0.0, 1.0) * 255.0 + 0.5) as u8;
    let a = q(p[3]);
    let inv = 1.0 / p[3];
    let un = |c: f32| q((c * inv).min(1.0));
    let rgba = [un(p[0]), un(p[1]), un(p[2]), a];
    if a == 0 {
        [0; 4]
    } else {
        rgba
    }
}

/// The unsupported features of an encoding and its clips, each once.
pub fn warnings(enc: &Encoding) -> Vec<&'static str> {
    fn collect(enc: &Encoding, out: &mut BTreeSet<&'static str>) {
        out.extend(enc.unsupported.iter().copied());
        for g in &enc.groups {
            out.extend(g.unsupported.iter().copied());
        }
        for d in &enc.draws {
            if let strokex_encode::Paint::Unsupported(what) = d.paint {
                out.insert(what);
            }
        }
        for c in &enc.clips {
            collect(&c.encoding, out);
        }
    }
    let mut set = BTreeSet::new();
    collect(enc, &mut set);
    set.into_iter().collect()
}

/// Straight RGBA8 background to premultiplied f32 (transparent for `None`).
pub fn background_premul(background: Option<[u8; 4]>) -> [f32; 4] {
    background.map_or([0.0; 4], |b| {
        let a = f32::from(b[3]) / 255.0;
        [
            f32::from(b[0]) / 255.0 * a,
            f32::from(b[1]) / 255.0 * a,
            f32::from(b[2]) / 255.0 * a,
            a,
        ]
    })
}

/// Checks the image size against [`MAX_PIXELS`].
pub fn check_size(w: u32, h: u32) -> Result<(), RasterError> {
    if u64::from(w) * u64::from(h) > MAX_PIXELS {
        return Err(RasterError::TooLarge {
            width: w,
            height: h,
        });
    }
    Ok(())
}

/// Bins every path of a flat scene (paths in parallel; the first failing
/// path in order is reported, so the error does not depend on timing).
fn bin_all<S>(scene: &FlatScene, lines: &S, grid: Grid) -> Result<Vec<PathTiles>, RasterError>
where
    S: LineSource + Sync + ?Sized,
    S::Line: Sync,
{
    let results: Vec<Result<PathTiles, RasterError>> = (0..scene.paths.len())
        .into_par_iter()
        .with_min_len(16)
        .map(|g| match scene.path_lines(lines, g) {
            PathLines::Main(l) => bin_path(l, grid).map_err(|e| RasterError::Path {
                path_ix: g,
                source: Box::new(e),
            }),
            PathLines::Clip(l) => bin_path(l, grid),
        })
        .collect();
    results.into_iter().collect()
}

/// Renders an encoding. `lines` holds the line soup of every drawn path
/// (device pixels); `flatten_clip` turns a clip's fill-only encoding into
/// its line soup (the CLI passes the stroker's CPU expansion). The image is
/// `enc.width × enc.height`; `background` (straight RGBA8) lies under the
/// scene, transparent when `None`.
pub fn render<S, F, C, E>(
    enc: &Encoding,
    lines: &S,
    flatten_clip: F,
    background: Option<[u8; 4]>,
) -> Result<Rendered, RasterError>
where
    S: LineSource + Sync + ?Sized,
    S::Line: Sync,
    F: Fn(&Encoding) -> Result<C, E>,
    C: LineSource,
    E: Display,
{
    let (w, h) = (enc.width, enc.height);
    check_size(w, h)?;
    let grid = Grid::new(w, h);
    let mut scene = flatten_scene(enc, &flatten_clip)?;
    let tiles = bin_all(&scene, lines, grid)?;
    let bboxes: Vec<[u32; 4]> = tiles.iter().map(|t| t.bbox).collect();
    group_bboxes(&mut scene.cmds, &bboxes);
    let bg = background_premul(background);
    let mut rgba = vec![0u8; (w as usize) * (h as usize) * 4];
    let row_bytes = (w as usize) * 4 * TILE as usize;
    if row_bytes > 0 {
        // Each tile row is one job writing its own bytes: no shared
        // accumulation, so the result does not depend on scheduling.
        rgba.par_chunks_mut(row_bytes)
            .enumerate()
            .for_each(|(ty, chunk)| {
                let ty = ty as u32;
                let rows = (chunk.len() / (w as usize * 4)) as u32;
                // `tile` holds the background between tiles: only the spans
                // a tile wrote are converted, and then reset.
                let mut tile: TileRgba = [bg; TILE_PIXELS];
                let mut bytes = [[0u8; 4]; TILE_PIXELS];
                let bg8 = to_rgba8(bg);
                let t = TILE as usize;
                for tx in 0..grid.tiles_x {
                    let dirty = run_tile(&scene, &tiles, tx, ty, &mut tile);
                    bytes.fill(bg8);
                    for (r, &(c0, c1)) in dirty.iter().enumerate() {
                        let span = r * t + c0 as usize..r * t + c1 as usize;
                        for (b, p) in bytes[span.clone()].iter_mut().zip(&tile[span.clone()]) {
                            *b = to_rgba8(*p);
                        }
                        tile[span].fill(bg);
                    }
                    let x0 = (tx * TILE) as usize;
                    let cols = (TILE as usize).min(w as usize - x0);
                    for r in 0..rows as usize {
                        let o = (r * w as usize + x0) * 4;
                        let src = &bytes[r * TILE as usize..r * TILE as usize + cols];
                        chunk[o..o + 4 * cols].copy_from_slice(src.as_flattened());
                    }
                }
            });
    }
    Ok(Rendered {
        image: Image {
            width: w,
            height: h,
            rgba,
        },
        warnings: warnings(enc),
    })
}

/// [`render`] without the warnings.
pub fn render_cpu<S, F, C, E>(
    enc: &Encoding,
    lines: &S,
    flatten_clip: F,
    background: Option<[u8; 4]>,
) -> Result<Image, RasterError>
where
    S: LineSource + Sync + ?Sized,
    S::Line: Sync,
    F: Fn(&Encoding) -> Result<C, E>,
    C: LineSource,
    E: Display,
{
    render(enc, lines, flatten_clip, background).map(|r| r.image)
}
