//! The flat scene both rasterizers run: every path of the encoding (clip
//! paths included: they are paths of the one stream) with its fill rule and
//! paint as a flat record ([`crate::paint`]), and the encoding's scene
//! stream as one linear command stream that a tile runs from start to end
//! on a stack of layers.
//!
//! # Command stream (`CMD_*`, the same in `shaders/fine.wgsl`)
//!
//! | tag | meaning |
//! | --- | --- |
//! | `DRAW path` | source-over the path's paint, by its coverage (exact area, or 0 / 1 by the winding at the pixel centre for an aliased path: [`crate::aliased`]), onto the top layer |
//! | `BEGIN skip flags bbox` | a group starts. With `NEVER` (mask or filter: not drawn) or outside `bbox` the tile jumps `skip` commands, to just past the group's `END`; else with `LAYER` it pushes a transparent layer |
//! | `END blend opacity flags bbox` | with `LAYER`: pop layer `l`, then composite `s = l·opacity` onto the top layer with blend mode `blend` ([`crate::blend`]; normal: `top ← s + top·(1 − s_a)`); `bbox` is its `BEGIN`'s |
//! | `BEGIN_CLIP bbox` | push a transparent layer for a clip's own drawing |
//! | `END_CLIP bbox` | pop layer `m`, then `top ← top · m_a` (every channel) |
//! | `BEGIN_MASK kind bbox` | push a transparent layer for a mask's own drawing |
//! | `END_MASK kind bbox` | pop layer `m`, then `top ← top · v` with `v` its alpha or its luminance `0.2126 m_r + 0.7152 m_g + 0.0722 m_b` (premultiplied, clamped to `[0, 1]`) |
//!
//! The commands are the encoding's scene items one for one
//! ([`strokex_encode::SceneItem`]): a group with a clip is `BEGIN(LAYER)
//! content BEGIN_CLIP clip-content END_CLIP END`, where the clip's content
//! may hold groups with clips of their own, and a clip that is itself
//! clipped (`clip-path` on a `clipPath`) nests one more `BEGIN_CLIP …
//! END_CLIP` inside it, so its alpha is multiplied by the inner mask:
//! resvg's intersection.
//!
//! `bbox` is the tile box of the group's own content (not of its clip):
//! outside it the group draws nothing, so skipping it there changes no
//! pixel; a `DRAW`'s is its path's box. Every command has a box, filled
//! after binning ([`group_bboxes`]), such that a tile outside it may drop
//! the command, and with an opening command its whole stream: the GPU twin
//! drops every command whose box misses its tile before any pixel runs the
//! stream, which gives the pixels of the CPU's jump.

use core::ops::Range;

use strokex_encode::{Coverage, Encoding, FillRule, ImagePixels, ImageSource, MaskKind, SceneItem};

use crate::paint::PaintRecord;
use crate::validate::{check, path_rules};
use crate::RasterError;

pub const CMD_DRAW: u32 = 0;
pub const CMD_BEGIN: u32 = 1;
pub const CMD_END: u32 = 2;
pub const CMD_BEGIN_CLIP: u32 = 3;
pub const CMD_END_CLIP: u32 = 4;
pub const CMD_BEGIN_MASK: u32 = 5;
pub const CMD_END_MASK: u32 = 6;

/// `BEGIN_MASK`/`END_MASK` argument: the mask's kind.
pub const MASK_LUMINANCE: u32 = 0;
pub const MASK_ALPHA: u32 = 1;

/// `BEGIN`/`END` flag: the group draws into its own layer.
pub const FLAG_LAYER: u32 = 1;
/// `BEGIN` flag: the group is never drawn (mask or filter).
pub const FLAG_NEVER: u32 = 2;

/// Longest command stream accepted.
pub const MAX_CMDS: usize = 1 << 24;

/// One command, 32 bytes; WGSL `struct Cmd { tag: u32, arg: u32, opacity:
/// f32, flags: u32, bbox: vec4<u32> }`. `arg` is the path of a `DRAW`, the
/// skip of a `BEGIN`, the blend mode of an `END` and the kind of a mask
/// command; `bbox` is `[x0, y0, x1, y1)` in tiles.
#[derive(Clone, Copy, Debug, PartialEq, Default, bytemuck::Pod, bytemuck::Zeroable)]
#[repr(C)]
pub struct Cmd {
    pub tag: u32,
    pub arg: u32,
    pub opacity: f32,
    pub flags: u32,
    pub bbox: [u32; 4],
}

/// One path of the flat list.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ScenePath {
    pub rule: FillRule,
    /// Index into [`FlatScene::paints`].
    pub paint: u32,
    /// How its pixels are covered: exact area ([`crate::fine`]), 4 × 4
    /// samples as tiny-skia ([`crate::sampled`]), or the winding at pixel
    /// centres without anti-aliasing ([`crate::aliased`]); the encoding's
    /// `Draw::coverage`.
    pub coverage: Coverage,
}

/// An encoding flattened for the rasterizers (module docs).
#[derive(Clone, Debug, PartialEq, Default)]
pub struct FlatScene {
    /// One per path of the encoding, in path order.
    pub paths: Vec<ScenePath>,
    pub paints: Vec<PaintRecord>,
    /// Two entries per gradient stop (see [`crate::paint`]).
    pub stops: Vec<[f32; 4]>,
    /// The encoding's images; one the renderer did not turn into pixels
    /// (`ImageSource::Encoded`, `Missing`) is empty and paints nothing.
    pub images: Vec<ImagePixels>,
    pub cmds: Vec<Cmd>,
    /// Deepest layer stack a tile can need.
    pub max_depth: u32,
}

/// Flattens `enc` (validated here) into a [`FlatScene`].
pub fn flatten_scene(enc: &Encoding) -> Result<FlatScene, RasterError> {
    check(enc)?;
    if enc.scene.len() > MAX_CMDS {
        return Err(RasterError::Malformed(format!(
            "the command stream would exceed {MAX_CMDS} commands"
        )));
    }
    let rules = path_rules(enc)?;
    let mut scene = FlatScene::default();
    for (i, d) in enc.draws.iter().enumerate() {
        if let strokex_encode::Paint::Image(ip) = &d.paint {
            if ip.image as usize >= enc.images.len() {
                return Err(RasterError::Malformed(format!(
                    "draw {i}: image {} of {}",
                    ip.image,
                    enc.images.len()
                )));
            }
        }
    }
    scene.images = enc
        .images
        .iter()
        .map(|src| match src {
            ImageSource::Pixels(p) if pixels_ok(p) => p.clone(),
            _ => ImagePixels {
                width: 0,
                height: 0,
                data: Default::default(),
            },
        })
        .collect();
    for (d, rule) in enc.draws.iter().zip(rules) {
        let paint = scene.paints.len() as u32;
        let rec = PaintRecord::new(&d.paint, d.opacity, &mut scene.stops);
        scene.paints.push(rec);
        scene.paths.push(ScenePath {
            rule,
            paint,
            coverage: d.coverage,
        });
    }
    let mut cmds: Vec<Cmd> = Vec::with_capacity(enc.scene.len());
    // The BEGIN of each open group, and the group; the kind of each open
    // mask.
    let mut open: Vec<(usize, u32)> = Vec::new();
    let mut masks: Vec<u32> = Vec::new();
    for item in &enc.scene {
        let cmd = match *item {
            SceneItem::Draw(i) => Cmd {
                tag: CMD_DRAW,
                arg: i,
                ..Cmd::default()
            },
            SceneItem::Begin(g) => {
                let group = &enc.groups[g as usize];
                let mut flags = 0;
                if group.needs_layer() {
                    flags |= FLAG_LAYER;
                }
                if group.never_drawn() {
                    flags |= FLAG_NEVER;
                }
                open.push((cmds.len(), g));
                Cmd {
                    tag: CMD_BEGIN,
                    flags,
                    ..Cmd::default()
                }
            }
            SceneItem::End => {
                // `check` balanced the stream.
                let (at, g) = open.pop().expect("a BEGIN for every END");
                cmds[at].arg = (cmds.len() - at) as u32;
                let group = &enc.groups[g as usize];
                Cmd {
                    tag: CMD_END,
                    arg: group.blend as u32,
                    opacity: group.opacity,
                    flags: cmds[at].flags & FLAG_LAYER,
                    ..Cmd::default()
                }
            }
            SceneItem::BeginClip => Cmd {
                tag: CMD_BEGIN_CLIP,
                ..Cmd::default()
            },
            SceneItem::EndClip => Cmd {
                tag: CMD_END_CLIP,
                ..Cmd::default()
            },
            SceneItem::BeginMask(kind) => {
                masks.push(mask_arg(kind));
                Cmd {
                    tag: CMD_BEGIN_MASK,
                    arg: mask_arg(kind),
                    ..Cmd::default()
                }
            }
            SceneItem::EndMask => Cmd {
                tag: CMD_END_MASK,
                // `check` paired every EndMask with its BeginMask.
                arg: masks.pop().unwrap_or(MASK_LUMINANCE),
                ..Cmd::default()
            },
        };
        cmds.push(cmd);
    }
    scene.max_depth = max_depth(&cmds);
    scene.cmds = cmds;
    Ok(scene)
}

/// Whether `p` holds `width × height` pixels.
fn pixels_ok(p: &ImagePixels) -> bool {
    p.width as usize * p.height as usize * 4 == p.data.len()
}

fn mask_arg(kind: MaskKind) -> u32 {
    match kind {
        MaskKind::Luminance => MASK_LUMINANCE,
        MaskKind::Alpha => MASK_ALPHA,
    }
}

/// Deepest layer stack the stream needs.
pub fn max_depth(cmds: &[Cmd]) -> u32 {
    let (mut d, mut m) = (0u32, 0u32);
    for c in cmds {
        match c.tag {
            CMD_BEGIN if c.flags & FLAG_LAYER != 0 => d += 1,
            CMD_BEGIN_CLIP | CMD_BEGIN_MASK => d += 1,
            CMD_END if c.flags & FLAG_LAYER != 0 => d = d.saturating_sub(1),
            CMD_END_CLIP | CMD_END_MASK => d = d.saturating_sub(1),
            _ => {}
        }
        m = m.max(d);
    }
    m
}

/// The part of box `a` inside box `b` (boxes are `[x0, y0, x1, y1)`; the
/// result may be empty, `x1 <= x0` or `y1 <= y0`).
fn meet(a: [u32; 4], b: [u32; 4]) -> [u32; 4] {
    [
        a[0].max(b[0]),
        a[1].max(b[1]),
        a[2].min(b[2]),
        a[3].min(b[3]),
    ]
}

/// Fills every command's `bbox`, so a tile that lies outside a command's
/// box can drop it, and with a `BEGIN` or `BEGIN_CLIP` everything up to its
/// `END` or `END_CLIP`, without changing a pixel:
///
/// * a `DRAW`: its path's box (`path_bbox[p]`, `[x0, y0, x1, y1)`, empty
///   when `x1 <= x0`);
/// * a `BEGIN` and its `END`: the union of the boxes of the paths drawn
///   inside the group, not counting those of its clip streams (module docs);
/// * a `BEGIN_CLIP` or `BEGIN_MASK` and its closing command: the box of the
///   group the clip or mask belongs to (outside it the group draws nothing,
///   so its clip or mask is never used).
///
/// Every box is then cut down to the boxes of the clipped and masked groups
/// around it, so the content of a clip or mask stream lies in its opener's
/// box, as the content of a group lies in its `BEGIN`'s: dropping the
/// opening command where it misses the tile drops the whole stream there.
pub fn group_bboxes(cmds: &mut [Cmd], path_bbox: &[[u32; 4]]) {
    // Open BEGINs, with `None` marking a clip stream: a draw widens the
    // BEGINs above the nearest clip marker only.
    let mut open: Vec<Option<usize>> = Vec::new();
    for i in 0..cmds.len() {
        match cmds[i].tag {
            CMD_BEGIN => {
                cmds[i].bbox = [u32::MAX, u32::MAX, 0, 0];
                open.push(Some(i));
            }
            CMD_BEGIN_CLIP | CMD_BEGIN_MASK => open.push(None),
            CMD_END | CMD_END_CLIP | CMD_END_MASK => {
                open.pop();
            }
            CMD_DRAW => {
                let Some(b) = path_bbox.get(cmds[i].arg as usize).copied() else {
                    continue;
                };
                if b[2] <= b[0] || b[3] <= b[1] {
                    cmds[i].bbox = [0; 4];
                    continue;
                }
                cmds[i].bbox = b;
                for &at in open.iter().rev() {
                    let Some(at) = at else { break };
                    let g = &mut cmds[at].bbox;
                    *g = [
                        g[0].min(b[0]),
                        g[1].min(b[1]),
                        g[2].max(b[2]),
                        g[3].max(b[3]),
                    ];
                }
            }
            _ => {}
        }
    }
    // Second pass: the group boxes are complete; cut every box to the
    // clipped groups around it, and give each closing command its opener's.
    const ALL: [u32; 4] = [0, 0, u32::MAX, u32::MAX];
    let mut limit = ALL;
    let mut openers: Vec<usize> = Vec::new();
    let mut limits: Vec<[u32; 4]> = Vec::new();
    for i in 0..cmds.len() {
        match cmds[i].tag {
            CMD_BEGIN => {
                cmds[i].bbox = meet(cmds[i].bbox, limit);
                openers.push(i);
            }
            CMD_BEGIN_CLIP | CMD_BEGIN_MASK => {
                limits.push(limit);
                if let Some(&g) = openers.last() {
                    limit = meet(limit, cmds[g].bbox);
                }
                cmds[i].bbox = limit;
                openers.push(i);
            }
            CMD_END | CMD_END_CLIP | CMD_END_MASK => {
                if let Some(at) = openers.pop() {
                    cmds[i].bbox = cmds[at].bbox;
                    if matches!(cmds[at].tag, CMD_BEGIN_CLIP | CMD_BEGIN_MASK) {
                        limit = limits.pop().unwrap_or(ALL);
                    }
                }
            }
            _ => cmds[i].bbox = meet(cmds[i].bbox, limit),
        }
    }
}

/// The commands of `cmds` (boxes filled by [`group_bboxes`]) whose box
/// meets tile rows `y0..y1`, with each kept `BEGIN`'s skip recomputed for
/// the shorter stream. Since a closing command has its opener's box and a
/// stream's content lies in its opener's box, the result is balanced, and
/// every tile of those rows runs it to the same pixels as the whole stream
/// (the per-tile form of this is the cull in `fine.wgsl`).
pub fn cull_to_rows(cmds: &[Cmd], y0: u32, y1: u32) -> Vec<Cmd> {
    let mut out: Vec<Cmd> = Vec::new();
    let mut open: Vec<usize> = Vec::new();
    for c in cmds {
        let b = c.bbox;
        if !(b[0] < b[2] && b[1] < y1 && b[3] > y0 && b[1] < b[3]) {
            continue;
        }
        match c.tag {
            CMD_BEGIN => open.push(out.len()),
            CMD_END => {
                if let Some(at) = open.pop() {
                    out[at].arg = (out.len() - at) as u32;
                }
            }
            _ => {}
        }
        out.push(*c);
    }
    out
}

/// For every tile of rows `rows` of a grid `tiles_x` wide, the commands of
/// `cmds` (boxes filled by [`group_bboxes`]) whose box holds the tile, in
/// stream order: the per-tile form of [`cull_to_rows`] that `fine.wgsl`
/// runs (a stream culled by box alone stays balanced; the test
/// `culling_by_box_keeps_streams_balanced`).
///
/// One `u32` array: entry `t` and `t + 1` of the first `n + 1` (`n` the
/// rows' tiles, `t = (y − rows.start) · tiles_x + x`) are the range of
/// tile `t`'s command indices, which follow them. Its length is `n + 1`
/// plus the sum of the boxes' areas within the rows, at most a quarter of
/// the words of the band's tile buffer plus the groups' boxes.
///
/// Made on the host so that the fine stage needs no barrier
/// ([`crate::gpu`], "lavapipe's loop budget"). Its length is
/// [`tile_command_words`], which the caller checks against the device (and
/// `u32` indices) first.
pub fn tile_command_lists(cmds: &[Cmd], tiles_x: u32, rows: Range<u32>) -> Vec<u32> {
    let n = tiles_x as usize * rows.len();
    // Every (command, tile of the rows in its box), in stream order.
    let each = |f: &mut dyn FnMut(u32, usize)| {
        for (i, c) in cmds.iter().enumerate() {
            if let Some((xs, ys)) = box_in_rows(c.bbox, tiles_x, &rows) {
                for y in ys {
                    let row = (y - rows.start) as usize * tiles_x as usize;
                    for x in xs.clone() {
                        f(i as u32, row + x as usize);
                    }
                }
            }
        }
    };
    let mut out = vec![0u32; n + 1];
    each(&mut |_, t| out[t] += 1);
    // Counts to absolute starts (the lists begin after the ranges).
    let mut at = (n + 1) as u32;
    for v in out.iter_mut() {
        let count = *v;
        *v = at;
        at += count;
    }
    out.resize(at as usize, 0);
    let mut fill: Vec<u32> = out[..n].to_vec();
    each(&mut |i, t| {
        out[fill[t] as usize] = i;
        fill[t] += 1;
    });
    out
}

/// The length in words of [`tile_command_lists`] for the same arguments,
/// without making it.
pub fn tile_command_words(cmds: &[Cmd], tiles_x: u32, rows: Range<u32>) -> u64 {
    let n = u64::from(tiles_x) * rows.len() as u64;
    let area = |(xs, ys): (Range<u32>, Range<u32>)| xs.len() as u64 * ys.len() as u64;
    n + 1
        + cmds
            .iter()
            .filter_map(|c| box_in_rows(c.bbox, tiles_x, &rows))
            .map(area)
            .sum::<u64>()
}

/// The part of box `b` inside the grid's columns and the rows `rows`, as
/// column and row ranges; `None` where empty.
fn box_in_rows(b: [u32; 4], tiles_x: u32, rows: &Range<u32>) -> Option<(Range<u32>, Range<u32>)> {
    let (x0, x1) = (b[0], b[2].min(tiles_x));
    let (y0, y1) = (b[1].max(rows.start), b[3].min(rows.end));
    (x0 < x1 && y0 < y1).then_some((x0..x1, y0..y1))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cmd(tag: u32, arg: u32, flags: u32) -> Cmd {
        Cmd {
            tag,
            arg,
            flags,
            ..Cmd::default()
        }
    }

    #[test]
    fn group_boxes_skip_clip_content() {
        // BEGIN(layer) DRAW 0, BEGIN_CLIP DRAW 1 END_CLIP, END
        let mut cmds = vec![
            cmd(CMD_BEGIN, 5, FLAG_LAYER),
            cmd(CMD_DRAW, 0, 0),
            cmd(CMD_BEGIN_CLIP, 0, 0),
            cmd(CMD_DRAW, 1, 0),
            cmd(CMD_END_CLIP, 0, 0),
            cmd(CMD_END, 0, FLAG_LAYER),
        ];
        group_bboxes(&mut cmds, &[[2, 2, 4, 5], [0, 0, 9, 9]]);
        assert_eq!(cmds[0].bbox, [2, 2, 4, 5]);
        assert_eq!(max_depth(&cmds), 2);
        // Closers carry their opener's box; the clip stream is cut to the
        // clipped group's box, so a tile outside it drops the clip whole.
        assert_eq!(cmds[5].bbox, [2, 2, 4, 5]);
        for (at, c) in cmds.iter().enumerate().take(5).skip(2) {
            assert_eq!(c.bbox, [2, 2, 4, 5], "command {at}");
        }
    }

    #[test]
    fn row_culling_recomputes_skips() {
        // BEGIN DRAW 0 END, BEGIN DRAW 1 BEGIN DRAW 2 END END
        let mut cmds = vec![
            cmd(CMD_BEGIN, 2, 0),
            cmd(CMD_DRAW, 0, 0),
            cmd(CMD_END, 0, 0),
            cmd(CMD_BEGIN, 5, 0),
            cmd(CMD_DRAW, 1, 0),
            cmd(CMD_BEGIN, 2, 0),
            cmd(CMD_DRAW, 2, 0),
            cmd(CMD_END, 0, 0),
            cmd(CMD_END, 0, 0),
        ];
        group_bboxes(&mut cmds, &[[0, 0, 4, 2], [0, 3, 4, 6], [0, 0, 4, 1]]);
        // Rows 0..2: the first group whole, the second without DRAW 1 and
        // with its inner group: skips 2 and 3.
        let top = cull_to_rows(&cmds, 0, 2);
        let tags: Vec<(u32, u32)> = top.iter().map(|c| (c.tag, c.arg)).collect();
        assert_eq!(
            tags,
            [
                (CMD_BEGIN, 2),
                (CMD_DRAW, 0),
                (CMD_END, 0),
                (CMD_BEGIN, 4),
                (CMD_BEGIN, 2),
                (CMD_DRAW, 2),
                (CMD_END, 0),
                (CMD_END, 0),
            ]
        );
        // Rows 3..6: only the second group and DRAW 1.
        let low = cull_to_rows(&cmds, 3, 6);
        let tags: Vec<(u32, u32)> = low.iter().map(|c| (c.tag, c.arg)).collect();
        assert_eq!(tags, [(CMD_BEGIN, 2), (CMD_DRAW, 1), (CMD_END, 0)]);
        assert!(cull_to_rows(&cmds, 6, 9).is_empty());
    }

    /// Whether tile `(x, y)` lies in box `b` (`[x0, y0, x1, y1)`): the
    /// test `fine.wgsl` made per tile when it culled the stream itself.
    fn tile_in(b: [u32; 4], x: u32, y: u32) -> bool {
        x >= b[0] && x < b[2] && y >= b[1] && y < b[3]
    }

    /// Every tile's list is the stream filtered by [`tile_in`], in stream
    /// order, for boxes that reach past the grid, empty boxes and a band
    /// of rows inside the grid.
    #[test]
    fn tile_lists_are_the_stream_culled_per_tile() {
        let boxes = [
            [0, 0, 3, 2],
            [2, 1, 9, 9],
            [u32::MAX, u32::MAX, 0, 0],
            [1, 0, 2, 4],
            [0, 3, 5, 4],
            [4, 0, 4, 5],
        ];
        let cmds: Vec<Cmd> = (0..12)
            .map(|i| Cmd {
                tag: CMD_DRAW,
                arg: i,
                bbox: boxes[i as usize % boxes.len()],
                ..Cmd::default()
            })
            .collect();
        let tiles_x = 5;
        for rows in [0..4, 1..3, 3..4] {
            let lists = tile_command_lists(&cmds, tiles_x, rows.clone());
            assert_eq!(
                lists.len() as u64,
                tile_command_words(&cmds, tiles_x, rows.clone())
            );
            let n = tiles_x as usize * rows.len();
            assert_eq!(lists[0] as usize, n + 1);
            assert_eq!(lists[n] as usize, lists.len());
            for y in rows.clone() {
                for x in 0..tiles_x {
                    let t = (y - rows.start) as usize * tiles_x as usize + x as usize;
                    let got = &lists[lists[t] as usize..lists[t + 1] as usize];
                    let want: Vec<u32> = (0..cmds.len() as u32)
                        .filter(|&i| tile_in(cmds[i as usize].bbox, x, y))
                        .collect();
                    assert_eq!(got, want, "tile {x},{y} of rows {rows:?}");
                }
            }
        }
        // Some tiles hold several commands, some none.
        let lists = tile_command_lists(&cmds, tiles_x, 0..4);
        let sizes: Vec<u32> = lists.windows(2).take(20).map(|w| w[1] - w[0]).collect();
        assert!(
            sizes.contains(&0) && sizes.iter().any(|&k| k >= 4),
            "{sizes:?}"
        );
    }

    /// Culling by box alone (what `fine.wgsl` does) leaves, at every tile,
    /// a balanced stream that keeps a group's clip exactly where it keeps
    /// the group, and each draw exactly where both its own box and the
    /// box of any group it clips contain the tile.
    #[test]
    fn culling_by_box_keeps_streams_balanced() {
        // BEGIN(layer) DRAW 0 BEGIN DRAW 1 END BEGIN_CLIP DRAW 2 BEGIN_CLIP
        // DRAW 3 END_CLIP END_CLIP END, DRAW 4
        let mut cmds = vec![
            cmd(CMD_BEGIN, 0, FLAG_LAYER),
            cmd(CMD_DRAW, 0, 0),
            cmd(CMD_BEGIN, 0, 0),
            cmd(CMD_DRAW, 1, 0),
            cmd(CMD_END, 0, 0),
            cmd(CMD_BEGIN_CLIP, 0, 0),
            cmd(CMD_DRAW, 2, 0),
            cmd(CMD_BEGIN_CLIP, 0, 0),
            cmd(CMD_DRAW, 3, 0),
            cmd(CMD_END_CLIP, 0, 0),
            cmd(CMD_END_CLIP, 0, 0),
            cmd(CMD_END, 0, FLAG_LAYER),
            cmd(CMD_DRAW, 4, 0),
        ];
        let boxes = [
            [0, 0, 2, 2],
            [3, 3, 4, 4],
            [0, 0, 8, 8],
            [1, 1, 6, 6],
            [5, 0, 8, 2],
        ];
        group_bboxes(&mut cmds, &boxes);
        let inside = tile_in;
        for y in 0..8 {
            for x in 0..8 {
                let kept: Vec<&Cmd> = cmds.iter().filter(|c| inside(c.bbox, x, y)).collect();
                let (mut depth, mut clip) = (0i32, 0i32);
                for c in &kept {
                    match c.tag {
                        CMD_BEGIN => depth += 1,
                        CMD_END => depth -= 1,
                        CMD_BEGIN_CLIP => clip += 1,
                        CMD_END_CLIP => clip -= 1,
                        _ => {}
                    }
                    assert!(depth >= 0 && clip >= 0, "tile {x},{y}: unbalanced");
                }
                assert_eq!((depth, clip), (0, 0), "tile {x},{y}: unbalanced");
                let group_in = inside([0, 0, 4, 4], x, y);
                // The group's clip is kept exactly where the group is.
                let clip_kept = kept.iter().any(|c| c.tag == CMD_BEGIN_CLIP);
                assert_eq!(clip_kept, group_in, "tile {x},{y}");
                // A clip path is drawn only inside the clipped group's box
                // and its own.
                let draws: Vec<u32> = kept
                    .iter()
                    .filter(|c| c.tag == CMD_DRAW)
                    .map(|c| c.arg)
                    .collect();
                for p in 0..5u32 {
                    let want = inside(boxes[p as usize], x, y) && (p == 4 || group_in);
                    assert_eq!(draws.contains(&p), want, "tile {x},{y}, path {p}");
                }
            }
        }
    }
}
