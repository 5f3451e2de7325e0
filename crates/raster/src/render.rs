//! Whole-scene rendering: validate, flatten clips, bin every path, then run
//! the per-tile compositor over all tiles (tile rows in parallel) and
//! convert to un-premultiplied RGBA8.
//!
//! Output rounding is deterministic: `a8 = ⌊255 a + ½⌋`; a pixel with
//! `a8 = 0` is `[0, 0, 0, 0]`; otherwise each colour channel is
//! `⌊255 min(c / a, 1) + ½⌋`.

use std::collections::BTreeSet;
use std::fmt::Display;

use rayon::prelude::*;
use strokex_encode::{Encoding, Paint};

use crate::bin::{bin_path, Grid, TILE};
use crate::composite::{
    build_cmds, run_tile, GroupInfo, GroupMode, PaintEval, PreparedClip, PreparedPath,
    PreparedScene, TileRgba,
};
use crate::fine::TILE_PIXELS;
use crate::gradient::{solid, GradientPaint};
use crate::line::LineSource;
use crate::validate::{check, path_rules};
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
const MAX_PIXELS: u64 = 1 << 28;

/// Clip encodings nest (clip paths inside clip paths); deeper than this is
/// treated as malformed.
const MAX_CLIP_DEPTH: usize = 64;

/// Premultiplied f32 to un-premultiplied RGBA8 (module docs).
pub fn to_rgba8(p: [f32; 4]) -> [u8; 4] {
    let q = |v: f32| (v.clamp(0.0, 1.0) * 255.0 + 0.5).floor() as u8;
    let a = q(p[3]);
    if a == 0 {
        return [0; 4];
    }
    let un = |c: f32| q((c / p[3]).min(1.0));
    [un(p[0]), un(p[1]), un(p[2]), a]
}

fn paint_eval(p: &Paint, opacity: f32) -> PaintEval {
    match p {
        Paint::Solid(c) => PaintEval::Solid(solid(*c, opacity)),
        Paint::Gradient(g) => match GradientPaint::new(g, opacity) {
            Some(gp) => PaintEval::Gradient(Box::new(gp)),
            None => PaintEval::Nothing,
        },
        Paint::Unsupported(_) => PaintEval::Nothing,
    }
}

fn collect_warnings(enc: &Encoding, out: &mut BTreeSet<&'static str>) {
    out.extend(enc.unsupported.iter().copied());
    for g in &enc.groups {
        out.extend(g.unsupported.iter().copied());
    }
    for d in &enc.draws {
        if let Paint::Unsupported(what) = d.paint {
            out.insert(what);
        }
    }
    for c in &enc.clips {
        collect_warnings(&c.encoding, out);
    }
}

fn prepare<S, F, C, E>(
    enc: &Encoding,
    lines: &S,
    flatten: &F,
    grid: Grid,
    depth: usize,
) -> Result<PreparedScene, RasterError>
where
    S: LineSource + ?Sized,
    F: Fn(&Encoding) -> Result<C, E>,
    C: LineSource,
    E: Display,
{
    if depth > MAX_CLIP_DEPTH {
        return Err(RasterError::Malformed(format!(
            "clip paths nested deeper than {MAX_CLIP_DEPTH}"
        )));
    }
    check(enc)?;
    let rules = path_rules(enc)?;
    let mut paths = Vec::with_capacity(enc.draws.len());
    for (i, (d, rule)) in enc.draws.iter().zip(rules).enumerate() {
        let tiles = bin_path(lines.path_lines(i), grid).map_err(|e| RasterError::Path {
            path_ix: i,
            source: Box::new(e),
        })?;
        paths.push(PreparedPath {
            tiles,
            rule,
            paint: paint_eval(&d.paint, d.opacity),
        });
    }
    let groups = enc
        .groups
        .iter()
        .map(|g| GroupInfo {
            opacity: g.opacity,
            clip: g.clip,
            mode: if g.unsupported.iter().any(|u| *u == "mask" || *u == "filter") {
                GroupMode::Skip
            } else {
                GroupMode::Draw
            },
        })
        .collect();
    let parents: Vec<u32> = enc.groups.iter().map(|g| g.parent).collect();
    let draw_groups: Vec<u32> = enc.draws.iter().map(|d| d.group).collect();
    let bboxes: Vec<[u32; 4]> = paths.iter().map(|p| p.tiles.bbox).collect();
    let cmds = build_cmds(&parents, &draw_groups, &bboxes);
    let mut clips = Vec::with_capacity(enc.clips.len());
    for (ci, c) in enc.clips.iter().enumerate() {
        let ci = ci as u32;
        let clines = flatten(&c.encoding).map_err(|e| RasterError::ClipFlatten {
            clip: ci,
            message: e.to_string(),
        })?;
        let scene = prepare(&c.encoding, &clines, flatten, grid, depth + 1).map_err(|e| {
            RasterError::Clip {
                clip: ci,
                source: Box::new(e),
            }
        })?;
        clips.push(PreparedClip {
            scene,
            clip: c.clip,
        });
    }
    Ok(PreparedScene {
        paths,
        groups,
        cmds,
        clips,
    })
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
    S: LineSource + ?Sized,
    F: Fn(&Encoding) -> Result<C, E>,
    C: LineSource,
    E: Display,
{
    let (w, h) = (enc.width, enc.height);
    if u64::from(w) * u64::from(h) > MAX_PIXELS {
        return Err(RasterError::TooLarge {
            width: w,
            height: h,
        });
    }
    let grid = Grid::new(w, h);
    let scene = prepare(enc, lines, &flatten_clip, grid, 0)?;
    let mut warnings = BTreeSet::new();
    collect_warnings(enc, &mut warnings);

    let bg = background.map_or([0.0; 4], |b| {
        let a = f32::from(b[3]) / 255.0;
        [
            f32::from(b[0]) / 255.0 * a,
            f32::from(b[1]) / 255.0 * a,
            f32::from(b[2]) / 255.0 * a,
            a,
        ]
    });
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
                let mut tile: TileRgba = [bg; TILE_PIXELS];
                for tx in 0..grid.tiles_x {
                    tile.fill(bg);
                    run_tile(&scene, tx, ty, &mut tile);
                    for r in 0..rows {
                        for c in 0..TILE {
                            let x = tx * TILE + c;
                            if x >= w {
                                break;
                            }
                            let o = ((r * w + x) * 4) as usize;
                            chunk[o..o + 4]
                                .copy_from_slice(&to_rgba8(tile[(r * TILE + c) as usize]));
                        }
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
        warnings: warnings.into_iter().collect(),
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
    S: LineSource + ?Sized,
    F: Fn(&Encoding) -> Result<C, E>,
    C: LineSource,
    E: Display,
{
    render(enc, lines, flatten_clip, background).map(|r| r.image)
}
