//! Per-path coverage masks: the binning and fine stages run over one path's
//! tile bounding box. Tests use it to check exact areas, and
//! `tests/gpu_soup.rs` compares the GPU stroker's soups with the CPU's
//! through it (within 1/255 per pixel).

use crate::bin::{bin_path, BinStats, Grid, PathTiles};
use crate::fine::tile_coverage_with;
use crate::line::AsLine;
use crate::tile::{RowSpans, TILE, TILE_PIXELS};
use crate::RasterError;
use strokex_encode::FillRule;

/// Coverage of one path within its pixel bounding box (the tile bounding box
/// clipped to the image).
#[derive(Clone, Debug, PartialEq, Default)]
pub struct PathCoverage {
    pub x0: u32,
    pub y0: u32,
    pub width: u32,
    pub height: u32,
    /// Row-major, `width * height` values in `0..=1`.
    pub data: Vec<f32>,
    pub stats: BinStats,
}

impl PathCoverage {
    /// Coverage of image pixel `(x, y)`; 0 outside the box.
    pub fn get(&self, x: u32, y: u32) -> f32 {
        if x < self.x0 || y < self.y0 || x >= self.x0 + self.width || y >= self.y0 + self.height {
            return 0.0;
        }
        self.data[((y - self.y0) * self.width + (x - self.x0)) as usize]
    }

    /// Sum of all coverage values (pixel area covered), in f64.
    pub fn total(&self) -> f64 {
        self.data.iter().map(|&v| f64::from(v)).sum()
    }
}

/// Coverage of tile `(tx, ty)` of a binned path into `out`; returns false
/// (leaving `out` untouched) when the path has nothing in that tile.
pub fn tile_of(
    tiles: &PathTiles,
    tx: u32,
    ty: u32,
    rule: FillRule,
    out: &mut [f32; TILE_PIXELS],
) -> bool {
    let mut spans = [(0, 0); TILE as usize];
    tile_of_spans(tiles, tx, ty, rule, out, &mut spans)
}

/// [`tile_of`], also giving the span of each pixel row outside which the
/// coverage is zero.
pub fn tile_of_spans(
    tiles: &PathTiles,
    tx: u32,
    ty: u32,
    rule: FillRule,
    out: &mut [f32; TILE_PIXELS],
    spans: &mut RowSpans,
) -> bool {
    tile_of_with(tiles, tx, ty, rule, out, spans, true)
}

/// [`tile_of_spans`] with or without the overlap fix
/// ([`crate::fine::tile_coverage_with`]).
fn tile_of_with(
    tiles: &PathTiles,
    tx: u32,
    ty: u32,
    rule: FillRule,
    out: &mut [f32; TILE_PIXELS],
    spans: &mut RowSpans,
    exact_overlaps: bool,
) -> bool {
    let Some(t) = tiles.tile(tx, ty) else {
        return false;
    };
    if t.count == 0 && crate::fine::fold(t.backdrop as f32, rule) == 0.0 {
        return false;
    }
    tile_coverage_with(
        tiles.tile_pieces(t),
        t.backdrop,
        rule,
        out,
        spans,
        exact_overlaps,
    );
    true
}

/// Rasterizes one path of an image of `width × height` pixels.
pub fn coverage<L: AsLine>(
    lines: &[L],
    rule: FillRule,
    width: u32,
    height: u32,
) -> Result<PathCoverage, RasterError> {
    coverage_with(lines, rule, width, height, true)
}

/// [`coverage`] without the overlap fix: the folded accumulated area
/// alone, which moves continuously with the geometry (the fix switches on
/// and off with how many pieces reach a pixel). Tests that compare two
/// soups of one outline through their coverage use it.
pub fn coverage_accumulated<L: AsLine>(
    lines: &[L],
    rule: FillRule,
    width: u32,
    height: u32,
) -> Result<PathCoverage, RasterError> {
    coverage_with(lines, rule, width, height, false)
}

fn coverage_with<L: AsLine>(
    lines: &[L],
    rule: FillRule,
    width: u32,
    height: u32,
    exact_overlaps: bool,
) -> Result<PathCoverage, RasterError> {
    let grid = Grid::new(width, height);
    let tiles = bin_path(lines, grid)?;
    let stats = tiles.stats();
    if tiles.is_empty() {
        return Ok(PathCoverage {
            stats,
            ..PathCoverage::default()
        });
    }
    let [bx0, by0, bx1, by1] = tiles.bbox;
    let x0 = bx0 * TILE;
    let y0 = by0 * TILE;
    let x1 = (bx1 * TILE).min(width);
    let y1 = (by1 * TILE).min(height);
    let (w, h) = (x1 - x0, y1 - y0);
    let mut data = vec![0.0f32; (w * h) as usize];
    let mut buf = [0.0f32; TILE_PIXELS];
    for ty in by0..by1 {
        for tx in bx0..bx1 {
            let mut spans = [(0, 0); TILE as usize];
            if !tile_of_with(&tiles, tx, ty, rule, &mut buf, &mut spans, exact_overlaps) {
                continue;
            }
            for r in 0..TILE {
                let y = ty * TILE + r;
                if y >= y1 {
                    break;
                }
                for c in 0..TILE {
                    let x = tx * TILE + c;
                    if x >= x1 {
                        break;
                    }
                    data[((y - y0) * w + (x - x0)) as usize] = buf[(r * TILE + c) as usize];
                }
            }
        }
    }
    Ok(PathCoverage {
        x0,
        y0,
        width: w,
        height: h,
        data,
        stats,
    })
}
