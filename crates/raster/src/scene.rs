//! The flat scene both rasterizers run: every path of the encoding and of
//! its clip encodings numbered in one list, paints as flat records
//! ([`crate::paint`]), and the draw list as one linear command stream that
//! a tile runs from start to end on a stack of layers.
//!
//! # Command stream (`CMD_*`, the same in `shaders/fine.wgsl`)
//!
//! | tag | meaning |
//! | --- | --- |
//! | `DRAW path` | source-over the path's paint, by its coverage, onto the top layer |
//! | `BEGIN skip flags bbox` | a group starts. With `NEVER` (mask or filter: not drawn) or outside `bbox` the tile jumps `skip` commands, to just past the group's `END`; else with `LAYER` it pushes a transparent layer |
//! | `END opacity flags bbox` | with `LAYER`: pop layer `l`, then `top ← l·opacity + top·(1 − l_a·opacity)`; `bbox` is its `BEGIN`'s |
//! | `BEGIN_CLIP bbox` | push a transparent layer for a clip's own drawing |
//! | `END_CLIP bbox` | pop layer `m`, then `top ← top · m_a` (every channel) |
//!
//! A group with a clip becomes `BEGIN(LAYER) content BEGIN_CLIP clip-content
//! END_CLIP END`. The clip's content is its own encoding's stream (whose
//! groups may have clips of their own); a clip that is itself clipped
//! (`clip-path` on a `clipPath`) nests one more `BEGIN_CLIP … END_CLIP`
//! inside it, so its alpha is multiplied by the inner mask: resvg's
//! intersection. A clip used by several groups is repeated in the stream
//! (its paths are not: they are binned once). Skips are relative, so clip
//! streams are copied without relocation.
//!
//! `bbox` is the tile box of the group's own content (not of its clip):
//! outside it the group draws nothing, so skipping it there changes no
//! pixel; a `DRAW`'s is its path's box. Every command has a box, filled
//! after binning ([`group_bboxes`]), such that a tile outside it may drop
//! the command, and with an opening command its whole stream: the GPU twin
//! drops every command whose box misses its tile before any pixel runs the
//! stream, which gives the pixels of the CPU's jump.

use std::fmt::Display;

use strokex_encode::{Encoding, FillRule};

use crate::line::{AsLine, LineSeg, LineSource};
use crate::paint::PaintRecord;
use crate::validate::{check, path_rules};
use crate::RasterError;

pub const CMD_DRAW: u32 = 0;
pub const CMD_BEGIN: u32 = 1;
pub const CMD_END: u32 = 2;
pub const CMD_BEGIN_CLIP: u32 = 3;
pub const CMD_END_CLIP: u32 = 4;

/// `BEGIN`/`END` flag: the group draws into its own layer.
pub const FLAG_LAYER: u32 = 1;
/// `BEGIN` flag: the group is never drawn (mask or filter).
pub const FLAG_NEVER: u32 = 2;

/// Clip encodings nest (clip paths inside clip paths); deeper than this is
/// treated as malformed.
pub const MAX_CLIP_DEPTH: usize = 64;

/// Longest command stream accepted (clips repeated per use count).
pub const MAX_CMDS: usize = 1 << 24;

/// One command, 32 bytes; WGSL `struct Cmd { tag: u32, arg: u32, opacity:
/// f32, flags: u32, bbox: vec4<u32> }`. `arg` is the path of a `DRAW` and
/// the skip of a `BEGIN`; `bbox` is `[x0, y0, x1, y1)` in tiles.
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
}

/// An encoding flattened for the rasterizers (module docs).
#[derive(Clone, Debug, PartialEq, Default)]
pub struct FlatScene {
    pub paths: Vec<ScenePath>,
    pub paints: Vec<PaintRecord>,
    /// Two entries per gradient stop (see [`crate::paint`]).
    pub stops: Vec<[f32; 4]>,
    pub cmds: Vec<Cmd>,
    /// Deepest layer stack a tile can need.
    pub max_depth: u32,
    /// Paths `0..n_main` are the encoding's draws (their lines stay with
    /// the caller's [`LineSource`]); the rest belong to clips.
    pub n_main: usize,
    /// Lines of path `n_main + i`.
    pub clip_lines: Vec<Vec<LineSeg>>,
}

/// The lines of one path of a flat scene.
#[derive(Debug)]
pub enum PathLines<'a, L> {
    Main(&'a [L]),
    Clip(&'a [LineSeg]),
}

impl FlatScene {
    pub fn path_lines<'a, S: LineSource + ?Sized>(
        &'a self,
        main: &'a S,
        g: usize,
    ) -> PathLines<'a, S::Line> {
        if g < self.n_main {
            PathLines::Main(main.path_lines(g))
        } else {
            PathLines::Clip(&self.clip_lines[g - self.n_main])
        }
    }
}

/// A clip of one scene level: its stream and its own clip.
struct ClipStream {
    cmds: Vec<Cmd>,
    inner: Option<u32>,
}

struct Builder<'f, F> {
    scene: FlatScene,
    flatten: &'f F,
}

fn chain(parents: &[u32], mut g: u32) -> Vec<u32> {
    let mut c = vec![g];
    while g != 0 {
        g = parents[g as usize];
        c.push(g);
    }
    c.reverse();
    c
}

fn too_long() -> RasterError {
    RasterError::Malformed(format!(
        "the command stream would exceed {MAX_CMDS} commands"
    ))
}

/// Appends the stream of clip `ci` (and of the clips it is clipped by).
fn push_clip(out: &mut Vec<Cmd>, clips: &[ClipStream], ci: u32) -> Result<(), RasterError> {
    let mut depth = 0;
    let mut next = Some(ci);
    let mut opened = 0;
    while let Some(c) = next {
        depth += 1;
        if depth > MAX_CLIP_DEPTH {
            return Err(RasterError::Malformed(format!(
                "clip paths nested deeper than {MAX_CLIP_DEPTH}"
            )));
        }
        let clip = clips.get(c as usize).ok_or_else(|| {
            RasterError::Malformed(format!("clip {c} of {} referenced", clips.len()))
        })?;
        if out.len() + clip.cmds.len() + 2 * depth > MAX_CMDS {
            return Err(too_long());
        }
        out.push(Cmd {
            tag: CMD_BEGIN_CLIP,
            ..Cmd::default()
        });
        out.extend_from_slice(&clip.cmds);
        opened += 1;
        next = clip.inner;
    }
    for _ in 0..opened {
        out.push(Cmd {
            tag: CMD_END_CLIP,
            ..Cmd::default()
        });
    }
    Ok(())
}

impl<F, C, E> Builder<'_, F>
where
    F: Fn(&Encoding) -> Result<C, E>,
    C: LineSource,
    E: Display,
{
    /// Numbers `enc`'s paths (after those already listed), builds its clips
    /// and returns its command stream.
    fn scene(
        &mut self,
        enc: &Encoding,
        lines: Option<&C>,
        depth: usize,
    ) -> Result<Vec<Cmd>, RasterError> {
        if depth > MAX_CLIP_DEPTH {
            return Err(RasterError::Malformed(format!(
                "clip paths nested deeper than {MAX_CLIP_DEPTH}"
            )));
        }
        check(enc)?;
        let rules = path_rules(enc)?;
        let base = self.scene.paths.len() as u32;
        for (i, (d, rule)) in enc.draws.iter().zip(rules).enumerate() {
            let paint = self.scene.paints.len() as u32;
            let rec = PaintRecord::new(&d.paint, d.opacity, &mut self.scene.stops);
            self.scene.paints.push(rec);
            self.scene.paths.push(ScenePath { rule, paint });
            if let Some(src) = lines {
                let segs: Vec<LineSeg> = src
                    .path_lines(i)
                    .iter()
                    .map(|l| LineSeg::new(l.p0(), l.p1()))
                    .collect();
                if let Some(bad) = segs.iter().position(|l| !l.is_finite()) {
                    return Err(RasterError::Path {
                        path_ix: i,
                        source: Box::new(RasterError::NonFinite { line: bad }),
                    });
                }
                self.scene.clip_lines.push(segs);
            }
        }
        let mut clips = Vec::with_capacity(enc.clips.len());
        for (ci, c) in enc.clips.iter().enumerate() {
            let ci = ci as u32;
            let clines = (self.flatten)(&c.encoding).map_err(|e| RasterError::ClipFlatten {
                clip: ci,
                message: e.to_string(),
            })?;
            let cmds = self
                .scene(&c.encoding, Some(&clines), depth + 1)
                .map_err(|e| RasterError::Clip {
                    clip: ci,
                    source: Box::new(e),
                })?;
            clips.push(ClipStream {
                cmds,
                inner: c.clip,
            });
        }

        let parents: Vec<u32> = enc.groups.iter().map(|g| g.parent).collect();
        let mut out: Vec<Cmd> = Vec::new();
        // (group, index of its BEGIN)
        let mut stack: Vec<(u32, usize)> = Vec::new();
        let close = |out: &mut Vec<Cmd>, stack: &mut Vec<(u32, usize)>| {
            let (g, at) = stack.pop().expect("close on a non-empty stack");
            let info = &enc.groups[g as usize];
            if let Some(c) = info.clip {
                push_clip(out, &clips, c)?;
            }
            let flags = out[at].flags & FLAG_LAYER;
            out[at].arg = (out.len() - at) as u32;
            out.push(Cmd {
                tag: CMD_END,
                opacity: info.opacity,
                flags,
                ..Cmd::default()
            });
            Ok::<(), RasterError>(())
        };
        for (i, d) in enc.draws.iter().enumerate() {
            let want = chain(&parents, d.group);
            let common = stack
                .iter()
                .zip(&want)
                .take_while(|((s, _), w)| s == *w)
                .count();
            while stack.len() > common {
                close(&mut out, &mut stack)?;
            }
            for &w in &want[common..] {
                let g = &enc.groups[w as usize];
                let mut flags = 0;
                if g.opacity < 1.0 || g.clip.is_some() {
                    flags |= FLAG_LAYER;
                }
                if g.unsupported.iter().any(|u| *u == "mask" || *u == "filter") {
                    flags |= FLAG_NEVER;
                }
                stack.push((w, out.len()));
                out.push(Cmd {
                    tag: CMD_BEGIN,
                    flags,
                    ..Cmd::default()
                });
            }
            out.push(Cmd {
                tag: CMD_DRAW,
                arg: base + i as u32,
                ..Cmd::default()
            });
            if out.len() > MAX_CMDS {
                return Err(too_long());
            }
        }
        while !stack.is_empty() {
            close(&mut out, &mut stack)?;
        }
        Ok(out)
    }
}

/// Flattens `enc` (validated here) into a [`FlatScene`]. `flatten_clip`
/// turns a clip's encoding into its lines.
pub fn flatten_scene<F, C, E>(enc: &Encoding, flatten_clip: &F) -> Result<FlatScene, RasterError>
where
    F: Fn(&Encoding) -> Result<C, E>,
    C: LineSource,
    E: Display,
{
    let mut b = Builder {
        scene: FlatScene {
            n_main: enc.draws.len(),
            ..FlatScene::default()
        },
        flatten: flatten_clip,
    };
    let cmds = b.scene(enc, None, 0)?;
    b.scene.max_depth = max_depth(&cmds);
    b.scene.cmds = cmds;
    Ok(b.scene)
}

/// Deepest layer stack the stream needs.
pub fn max_depth(cmds: &[Cmd]) -> u32 {
    let (mut d, mut m) = (0u32, 0u32);
    for c in cmds {
        match c.tag {
            CMD_BEGIN if c.flags & FLAG_LAYER != 0 => d += 1,
            CMD_BEGIN_CLIP => d += 1,
            CMD_END if c.flags & FLAG_LAYER != 0 => d = d.saturating_sub(1),
            CMD_END_CLIP => d = d.saturating_sub(1),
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
/// * a `BEGIN_CLIP` and its `END_CLIP`: the box of the group the clip
///   belongs to (outside it the group draws nothing, so its mask is never
///   used).
///
/// Every box is then cut down to the boxes of the clipped groups around it,
/// so the content of a clip stream lies in its `BEGIN_CLIP`'s box, as the
/// content of a group lies in its `BEGIN`'s: dropping the opening command
/// where it misses the tile drops the whole stream there.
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
            CMD_BEGIN_CLIP => open.push(None),
            CMD_END | CMD_END_CLIP => {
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
            CMD_BEGIN_CLIP => {
                limits.push(limit);
                if let Some(&g) = openers.last() {
                    limit = meet(limit, cmds[g].bbox);
                }
                cmds[i].bbox = limit;
                openers.push(i);
            }
            CMD_END | CMD_END_CLIP => {
                if let Some(at) = openers.pop() {
                    cmds[i].bbox = cmds[at].bbox;
                    if cmds[at].tag == CMD_BEGIN_CLIP {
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
        let inside = |b: [u32; 4], x: u32, y: u32| x >= b[0] && x < b[2] && y >= b[1] && y < b[3];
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
