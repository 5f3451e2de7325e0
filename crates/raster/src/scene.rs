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
//! | `END opacity flags` | with `LAYER`: pop layer `l`, then `top ← l·opacity + top·(1 − l_a·opacity)` |
//! | `BEGIN_CLIP` | push a transparent layer for a clip's own drawing |
//! | `END_CLIP` | pop layer `m`, then `top ← top · m_a` (every channel) |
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
//! pixel; a `DRAW`'s is its path's box. Both are filled after binning
//! ([`group_bboxes`]).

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

/// Fills each `BEGIN`'s `bbox` with the union of the tile boxes of the
/// paths drawn inside it, not counting those of its clip streams (module
/// docs), and each `DRAW`'s with its path's box, so a tile skips a draw
/// that misses it on the command alone. `path_bbox[p]` is `[x0, y0, x1,
/// y1)`, empty when `x1 <= x0`.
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
    }
}
