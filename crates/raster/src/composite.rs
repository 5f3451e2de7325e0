//! Compositing, per tile: the draw list becomes one flat command list
//! (push group, draw path, pop group) that every tile runs in order, with a
//! per-tile stack of 16 × 16 layers (the shape of a GPU fine shader's blend
//! stack).
//!
//! * Pixels are premultiplied RGBA in f32. A draw with coverage `k` and
//!   premultiplied paint `s` does source-over: `d ← s k + d (1 − s_a k)`.
//! * A group allocates a layer only when its opacity is below 1 or it has a
//!   clip. At its pop the layer `l` is scaled by `opacity × mask` and
//!   composited source-over onto the layer below.
//! * A clip mask is the alpha of the clip's own encoding drawn over
//!   transparent (its paths are opaque, so overlapping clip children give
//!   the union `1 − Π(1 − k_i)`), multiplied by the mask of the clip's own
//!   clip, if any (intersection), as resvg does.
//! * Groups whose content needs an unsupported feature are treated by
//!   [`GroupMode`]: a mask or filter skips the group (drawing nothing
//!   rather than something wrong); a non-normal blend mode draws it
//!   source-over. The renderer warns about both.
//! * A group or path whose tile bounding box misses the tile costs one
//!   comparison: push carries the group's box and the index of its pop.

use crate::bin::PathTiles;
use crate::coverage::tile_of;
use crate::fine::TILE_PIXELS;
use crate::gradient::GradientPaint;
use crate::TILE;
use strokex_encode::FillRule;

/// Premultiplied RGBA pixels of one tile, row-major.
pub type TileRgba = [[f32; 4]; TILE_PIXELS];

/// What a path is painted with, ready to sample.
#[derive(Clone, Debug, PartialEq)]
pub enum PaintEval {
    /// Premultiplied, opacity applied.
    Solid([f32; 4]),
    Gradient(Box<GradientPaint>),
    /// Unsupported or degenerate: draws nothing.
    Nothing,
}

/// How a group is drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum GroupMode {
    Draw,
    /// Mask or filter: the group is not drawn.
    Skip,
}

#[derive(Clone, Debug, PartialEq)]
pub struct GroupInfo {
    pub opacity: f32,
    pub clip: Option<u32>,
    pub mode: GroupMode,
}

impl GroupInfo {
    fn needs_layer(&self) -> bool {
        self.opacity < 1.0 || self.clip.is_some()
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Cmd {
    /// `end`: index of the matching `Pop`; `bbox`: tiles of the group's
    /// paths, `[x0, y0, x1, y1)`.
    Push {
        group: u32,
        end: u32,
        bbox: [u32; 4],
    },
    Pop {
        group: u32,
    },
    Draw {
        path: u32,
    },
}

#[derive(Clone, Debug, PartialEq)]
pub struct PreparedPath {
    pub tiles: PathTiles,
    pub rule: FillRule,
    pub paint: PaintEval,
}

#[derive(Clone, Debug, PartialEq)]
pub struct PreparedClip {
    pub scene: PreparedScene,
    /// Index into the clips of the scene that holds this clip.
    pub clip: Option<u32>,
}

/// An encoding binned and ready for the per-tile compositor.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct PreparedScene {
    pub paths: Vec<PreparedPath>,
    pub groups: Vec<GroupInfo>,
    pub cmds: Vec<Cmd>,
    pub clips: Vec<PreparedClip>,
}

/// Builds the command list from each draw's innermost group: the groups
/// from the root down to it are kept on a stack; groups no longer on the
/// chain are popped, new ones pushed. `parents[g]` is the parent of group
/// `g` (the root is its own parent); the input is validated.
pub fn build_cmds(parents: &[u32], draw_groups: &[u32], path_bbox: &[[u32; 4]]) -> Vec<Cmd> {
    let chain = |mut g: u32| {
        let mut c = vec![g];
        while g != 0 {
            g = parents[g as usize];
            c.push(g);
        }
        c.reverse();
        c
    };
    let mut cmds = Vec::new();
    // (group, index of its push)
    let mut stack: Vec<(u32, usize)> = Vec::new();
    let close = |cmds: &mut Vec<Cmd>, stack: &mut Vec<(u32, usize)>| {
        let (g, at) = stack.pop().expect("close on a non-empty stack");
        let end = cmds.len() as u32;
        cmds.push(Cmd::Pop { group: g });
        if let Cmd::Push { end: e, .. } = &mut cmds[at] {
            *e = end;
        }
    };
    for (path, &g) in draw_groups.iter().enumerate() {
        let want = chain(g);
        let common = stack
            .iter()
            .zip(&want)
            .take_while(|((s, _), w)| s == *w)
            .count();
        while stack.len() > common {
            close(&mut cmds, &mut stack);
        }
        for &w in &want[common..] {
            stack.push((w, cmds.len()));
            cmds.push(Cmd::Push {
                group: w,
                end: 0,
                bbox: [u32::MAX, u32::MAX, 0, 0],
            });
        }
        let b = path_bbox[path];
        if b[2] > b[0] && b[3] > b[1] {
            for &(_, at) in &stack {
                if let Cmd::Push { bbox, .. } = &mut cmds[at] {
                    *bbox = [
                        bbox[0].min(b[0]),
                        bbox[1].min(b[1]),
                        bbox[2].max(b[2]),
                        bbox[3].max(b[3]),
                    ];
                }
            }
        }
        cmds.push(Cmd::Draw { path: path as u32 });
    }
    while !stack.is_empty() {
        close(&mut cmds, &mut stack);
    }
    cmds
}

fn contains(b: &[u32; 4], tx: u32, ty: u32) -> bool {
    tx >= b[0] && tx < b[2] && ty >= b[1] && ty < b[3]
}

/// Source-over of a covered paint onto `dst`. `x0, y0`: the tile's pixel
/// origin, for gradient sampling at pixel centres.
fn draw(dst: &mut TileRgba, cov: &[f32; TILE_PIXELS], paint: &PaintEval, x0: u32, y0: u32) {
    match paint {
        PaintEval::Nothing => {}
        PaintEval::Solid(s) => {
            for (d, &k) in dst.iter_mut().zip(cov) {
                if k > 0.0 {
                    let inv = 1.0 - s[3] * k;
                    for c in 0..4 {
                        d[c] = s[c] * k + d[c] * inv;
                    }
                }
            }
        }
        PaintEval::Gradient(g) => {
            for (i, (d, &k)) in dst.iter_mut().zip(cov).enumerate() {
                if k > 0.0 {
                    let px = x0 + (i as u32 % TILE);
                    let py = y0 + (i as u32 / TILE);
                    let s = g.color_at(px as f32 + 0.5, py as f32 + 0.5);
                    let inv = 1.0 - s[3] * k;
                    for c in 0..4 {
                        d[c] = s[c] * k + d[c] * inv;
                    }
                }
            }
        }
    }
}

/// Mask of clip `clip_ix` of `scene` over tile `(tx, ty)`.
fn clip_mask(scene: &PreparedScene, clip_ix: u32, tx: u32, ty: u32, out: &mut [f32; TILE_PIXELS]) {
    let c = &scene.clips[clip_ix as usize];
    let mut buf = [[0.0f32; 4]; TILE_PIXELS];
    run_tile(&c.scene, tx, ty, &mut buf);
    for (o, p) in out.iter_mut().zip(&buf) {
        *o = p[3];
    }
    if let Some(inner) = c.clip {
        let mut m2 = [0.0f32; TILE_PIXELS];
        clip_mask(scene, inner, tx, ty, &mut m2);
        for (o, m) in out.iter_mut().zip(&m2) {
            *o *= m;
        }
    }
}

/// Runs the whole command list of `scene` over tile `(tx, ty)`, drawing onto
/// `base` (premultiplied; holds the background on entry).
pub fn run_tile(scene: &PreparedScene, tx: u32, ty: u32, base: &mut TileRgba) {
    let (x0, y0) = (tx * TILE, ty * TILE);
    let mut layers: Vec<Box<TileRgba>> = Vec::new();
    let mut frames: Vec<bool> = Vec::new();
    let mut cov = [0.0f32; TILE_PIXELS];
    let mut i = 0;
    while i < scene.cmds.len() {
        match scene.cmds[i] {
            Cmd::Push { group, end, bbox } => {
                let g = &scene.groups[group as usize];
                if g.mode == GroupMode::Skip || !contains(&bbox, tx, ty) {
                    i = end as usize + 1;
                    continue;
                }
                let layer = g.needs_layer();
                if layer {
                    layers.push(Box::new([[0.0; 4]; TILE_PIXELS]));
                }
                frames.push(layer);
            }
            Cmd::Pop { group } => {
                if frames.pop() == Some(true) {
                    let g = &scene.groups[group as usize];
                    let mut layer = layers.pop().expect("a layer per layered frame");
                    let mut mask = [g.opacity; TILE_PIXELS];
                    if let Some(c) = g.clip {
                        let mut m = [0.0f32; TILE_PIXELS];
                        clip_mask(scene, c, tx, ty, &mut m);
                        for (k, mv) in mask.iter_mut().zip(&m) {
                            *k *= mv;
                        }
                    }
                    let dst: &mut TileRgba = match layers.last_mut() {
                        Some(l) => l,
                        None => base,
                    };
                    for ((d, l), &k) in dst.iter_mut().zip(layer.iter_mut()).zip(&mask) {
                        for c in l.iter_mut() {
                            *c *= k;
                        }
                        let inv = 1.0 - l[3];
                        for c in 0..4 {
                            d[c] = l[c] + d[c] * inv;
                        }
                    }
                }
            }
            Cmd::Draw { path } => {
                let p = &scene.paths[path as usize];
                if !matches!(p.paint, PaintEval::Nothing)
                    && tile_of(&p.tiles, tx, ty, p.rule, &mut cov)
                {
                    let dst: &mut TileRgba = match layers.last_mut() {
                        Some(l) => l,
                        None => base,
                    };
                    draw(dst, &cov, &p.paint, x0, y0);
                }
            }
        }
        i += 1;
    }
}
