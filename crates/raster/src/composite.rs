//! Compositing, per tile: every tile runs the scene's linear command stream
//! ([`crate::scene`]) in order, with a per-tile stack of 16 × 16 layers,
//! exactly as `shaders/fine.wgsl` does per pixel.
//!
//! * Pixels are premultiplied RGBA in f32. A draw with coverage `k` and
//!   premultiplied paint `s` does source-over: `d ← s k + d (1 − s_a k)`.
//!   `k` is the exact covered area ([`crate::fine`]), or 0 or 1 for a path
//!   drawn without anti-aliasing ([`crate::aliased`]).
//! * A group allocates a layer only when it needs one
//!   ([`strokex_encode::Group::needs_layer`]). At its end the layer `l` has
//!   been multiplied by its clip mask (at `END_CLIP`) and by each of its
//!   masks (at `END_MASK`: the mask layer's alpha or luminance byte, the
//!   layer's channels as bytes, as resvg's tiny-skia applies a mask:
//!   [`crate::bytes::masked`]); it is then drawn onto the layer below with
//!   the group's opacity and blend mode ([`crate::blend`]), both held as
//!   bytes as resvg holds them ([`crate::bytes::store`]).
//! * A clip mask is the alpha of the clip's own encoding drawn over
//!   transparent (its paths are opaque, so overlapping clip children give
//!   the union `1 − Π(1 − k_i)`), multiplied by the mask of the clip's own
//!   clip, if any (intersection), as resvg does.
//! * A group whose content needs a filter is never drawn (`NEVER`: nothing
//!   rather than something wrong), and the renderer warns.
//! * A group or path whose tile bounding box misses the tile costs one
//!   comparison: `BEGIN` carries the group's box and the skip to its `END`.

use crate::bin::PathTiles;
use crate::bytes::{mask_value, masked, store};
use crate::coverage::tile_of_spans;
use crate::paint::{PaintRecord, PAINT_NOTHING, PAINT_SOLID};
use crate::scene::{
    Cmd, FlatScene, CMD_BEGIN, CMD_BEGIN_CLIP, CMD_BEGIN_MASK, CMD_DRAW, CMD_END, CMD_END_CLIP,
    CMD_END_MASK, FLAG_LAYER, FLAG_NEVER,
};
use crate::tile::{RowSpans, TILE, TILE_PIXELS};
use strokex_encode::Coverage;

/// Premultiplied RGBA pixels of one tile, row-major.
pub type TileRgba = [[f32; 4]; TILE_PIXELS];

fn contains(b: &[u32; 4], tx: u32, ty: u32) -> bool {
    tx >= b[0] && tx < b[2] && ty >= b[1] && ty < b[3]
}

/// Source-over of a covered paint onto `dst`: `d ← s k + d (1 − s_a k)`.
/// `(x0, y0)`: the tile's pixel origin, for paint sampling at pixel centres.
/// Only the pixels inside each row's span are visited (coverage is zero
/// outside it).
fn draw(
    dst: &mut TileRgba,
    cov: &[f32; TILE_PIXELS],
    spans: &RowSpans,
    paint: &PaintRecord,
    stops: &[[f32; 4]],
    images: &[strokex_encode::ImagePixels],
    (x0, y0): (u32, u32),
) {
    if paint.kind() == PAINT_SOLID {
        // Branch-free, so it vectorizes: where `k = 0` the formula leaves
        // `d` as it is (`s·0 + d·1`; at most the sign of a zero changes,
        // which no later step or output byte can see).
        let s = paint.color;
        for (r, &(c0, c1)) in spans.iter().enumerate() {
            let span = r * TILE as usize + c0 as usize..r * TILE as usize + c1 as usize;
            for (d, &k) in dst[span.clone()].iter_mut().zip(&cov[span]) {
                let inv = 1.0 - s[3] * k;
                for ch in 0..4 {
                    d[ch] = s[ch] * k + d[ch] * inv;
                }
            }
        }
        return;
    }
    for (r, &(c0, c1)) in spans.iter().enumerate() {
        for c in c0 as usize..c1 as usize {
            let i = r * TILE as usize + c;
            let k = cov[i];
            if k > 0.0 {
                let px = x0 + c as u32;
                let py = y0 + r as u32;
                let s = paint.color_at(stops, images, px as f32 + 0.5, py as f32 + 0.5);
                let d = &mut dst[i];
                let inv = 1.0 - s[3] * k;
                for ch in 0..4 {
                    d[ch] = s[ch] * k + d[ch] * inv;
                }
            }
        }
    }
}

/// Where drawing goes: the top layer, or `base` when no layer is open, in
/// which case the rows `rows` of `base` are about to be written and widen
/// `dirty`.
fn target<'a>(
    layers: &'a mut [Box<TileRgba>],
    base: &'a mut TileRgba,
    dirty: &mut RowSpans,
    rows: &RowSpans,
) -> &'a mut TileRgba {
    match layers.last_mut() {
        Some(l) => l,
        None => {
            for (d, s) in dirty.iter_mut().zip(rows) {
                if s.0 < s.1 {
                    *d = (d.0.min(s.0), d.1.max(s.1));
                }
            }
            base
        }
    }
}

/// Runs the command stream `cmds` (the scene's, or the part of it
/// [`crate::scene::cull_to_rows`] keeps for the tile's row) over tile
/// `(tx, ty)`, drawing onto `base` (premultiplied; holds the background on
/// entry). `tiles[p]` is path `p` binned. The CPU twin of `main` in
/// `shaders/fine.wgsl`. Returns, per pixel row, the columns `[start, end)`
/// outside which `base` was not written (`(0, 0)`: the row is untouched).
pub fn run_tile(
    scene: &FlatScene,
    cmds: &[Cmd],
    tiles: &[PathTiles],
    tx: u32,
    ty: u32,
    base: &mut TileRgba,
) -> RowSpans {
    let mut dirty: RowSpans = [(TILE as u8, 0); TILE as usize];
    const FULL: RowSpans = [(0, TILE as u8); TILE as usize];
    let (x0, y0) = (tx * TILE, ty * TILE);
    let mut layers: Vec<Box<TileRgba>> = Vec::new();
    let mut cov = [0.0f32; TILE_PIXELS];
    let mut spans: RowSpans = [(0, 0); TILE as usize];
    let mut i = 0;
    while i < cmds.len() {
        let cmd = cmds[i];
        match cmd.tag {
            CMD_DRAW if contains(&cmd.bbox, tx, ty) => {
                let path = &scene.paths[cmd.arg as usize];
                let paint = &scene.paints[path.paint as usize];
                // An aliased path's coverage is 0 or 1 by the winding at
                // pixel centres, a sampled one's tiny-skia's 4 × 4 samples,
                // any other's its exact area.
                let coverage = match path.coverage {
                    Coverage::Area => tile_of_spans,
                    Coverage::Sampled => crate::sampled::tile_of_spans,
                    Coverage::Aliased => crate::aliased::tile_of_spans,
                };
                if paint.kind() != PAINT_NOTHING
                    && coverage(
                        &tiles[cmd.arg as usize],
                        tx,
                        ty,
                        path.rule,
                        &mut cov,
                        &mut spans,
                    )
                {
                    let dst = target(&mut layers, base, &mut dirty, &spans);
                    draw(
                        dst,
                        &cov,
                        &spans,
                        paint,
                        &scene.stops,
                        &scene.images,
                        (x0, y0),
                    );
                }
            }
            CMD_BEGIN => {
                if cmd.flags & FLAG_NEVER != 0 || !contains(&cmd.bbox, tx, ty) {
                    i += cmd.arg as usize;
                } else if cmd.flags & FLAG_LAYER != 0 {
                    layers.push(Box::new([[0.0; 4]; TILE_PIXELS]));
                }
            }
            CMD_BEGIN_CLIP | CMD_BEGIN_MASK => layers.push(Box::new([[0.0; 4]; TILE_PIXELS])),
            CMD_END if cmd.flags & FLAG_LAYER != 0 => {
                let layer = layers.pop().expect("a layer per layered group");
                let dst = target(&mut layers, base, &mut dirty, &FULL);
                for (d, l) in dst.iter_mut().zip(layer.iter()) {
                    *d = store(cmd.arg, *l, cmd.opacity, *d);
                }
            }
            CMD_END_MASK => {
                let mask = layers.pop().expect("a layer per mask");
                let dst = target(&mut layers, base, &mut dirty, &FULL);
                for (d, m) in dst.iter_mut().zip(mask.iter()) {
                    let v = mask_value(cmd.arg, *m);
                    for c in d.iter_mut() {
                        *c = masked(*c, v);
                    }
                }
            }
            CMD_END_CLIP => {
                let mask = layers.pop().expect("a layer per clip");
                let dst = target(&mut layers, base, &mut dirty, &FULL);
                for (d, m) in dst.iter_mut().zip(mask.iter()) {
                    for c in d.iter_mut() {
                        *c *= m[3];
                    }
                }
            }
            _ => {}
        }
        i += 1;
    }
    for d in dirty.iter_mut() {
        if d.0 >= d.1 {
            *d = (0, 0);
        }
    }
    dirty
}
