//! The tile grid's shared pieces: the tile size, the per-tile line piece
//! ([`Piece`]) that binning writes and the fine stage reads, and the
//! per-row spans of a tile's coverage. A leaf module: binning, coverage and
//! compositing all build on it.

/// Tile edge length in pixels.
pub const TILE: u32 = 16;

/// A piece of a line inside one tile, tile-local coordinates in `0..=16`.
/// GPU layout: 4 × f32, 16 bytes.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
#[repr(C)]
pub struct Piece {
    pub p0: [f32; 2],
    pub p1: [f32; 2],
}

/// Pixels per tile.
pub const TILE_PIXELS: usize = (TILE * TILE) as usize;

/// Per pixel row, the columns `[start, end)` outside which a tile's
/// coverage is zero, so compositing can skip them.
pub type RowSpans = [(u8, u8); TILE as usize];

/// The span `[start, end)` of `first..last` as a [`RowSpans`] entry, `(0, 0)`
/// when empty (`first >= last`).
pub fn row_span(first: usize, last: usize) -> (u8, u8) {
    if first < last {
        (first as u8, last as u8)
    } else {
        (0, 0)
    }
}
