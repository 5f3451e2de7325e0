//! The encoder: a depth-first walk of the usvg tree that writes the streams
//! of [`crate::streams`] (paper §8.2).
//!
//! * Every usvg group (the root included) becomes one entry of
//!   `Encoding::groups`, parent before child; a path's draw entry names the
//!   innermost group that holds it. Text nodes are walked through their
//!   flattened group (usvg lays text out as paths when fonts are loaded); a
//!   text node with nothing flattened counts as unsupported `"text"`.
//! * Transforms: the stream entry of a path is `root_transform *
//!   path.abs_transform`, local coordinates to output pixels.
//! * A path with fill and stroke becomes two encoded paths, in usvg's paint
//!   order (fill first by default). Invisible paths are skipped.
//! * Clip paths: resvg draws a clip's children with the referencing group's
//!   absolute transform times the clipPath's own transform, and a clip-path
//!   on the clipPath with the group's transform alone. The clip's children
//!   are encoded fill-only into the clip's own `Encoding` (group opacity 1,
//!   paint opaque black: only coverage matters; paths without fill are
//!   skipped as resvg does). Clip indices (`Group::clip`, `Clip::clip`)
//!   refer to the `clips` list of the encoding that holds the group or clip.
//! * Non-finite coordinates, transforms (also after composition or after
//!   mapping a point to output pixels), gradient data or stroke parameters
//!   are an error naming the element: its id, or `path #N` where N counts
//!   path nodes from 0 in walk order (clip children included).

use std::collections::BTreeSet;

use crate::affine::Affine;
use crate::subpath::{self, Prepared};
use crate::tag::{bits, PathTag};
use crate::{
    Clip, Color, Draw, EncodeError, EncodeOptions, Encoding, Group, Paint, Style, Transform,
};

/// Shared across the main encoding and its clip encodings.
struct Walk {
    paths_seen: usize,
}

struct Builder {
    enc: Encoding,
    unsupported: BTreeSet<&'static str>,
    clip_mode: bool,
    /// Leave out paint that cannot change a pixel ([`crate::Skipped`]).
    skip_unseen: bool,
    last_transform: Option<Transform>,
    last_style: Option<Style>,
}

/// Encodes a usvg tree into streams. See the module docs of
/// [`crate::streams`] for the layout and of this module for the walk.
///
/// Paint that cannot change a pixel is left out and counted in
/// [`Encoding::skipped`]: fills and strokes wholly outside the output, and
/// those with opacity 0 or zero width.
pub fn encode(tree: &usvg::Tree, opts: &EncodeOptions) -> Result<Encoding, EncodeError> {
    encode_inner(tree, opts, true)
}

/// [`encode`], keeping every visible element's paint even where it cannot
/// change a pixel: for tests that compare the streams with the source tree
/// one to one.
pub fn encode_all(tree: &usvg::Tree, opts: &EncodeOptions) -> Result<Encoding, EncodeError> {
    encode_inner(tree, opts, false)
}

fn encode_inner(
    tree: &usvg::Tree,
    opts: &EncodeOptions,
    skip_unseen: bool,
) -> Result<Encoding, EncodeError> {
    let root = Affine::from_transform(opts.root_transform);
    if root.to_f32().is_none() {
        return Err(EncodeError::NonFinite {
            element: "EncodeOptions::root_transform".into(),
            what: "transform",
        });
    }
    let mut walk = Walk { paths_seen: 0 };
    let mut b = Builder::new(opts.width, opts.height, false);
    b.skip_unseen = skip_unseen;
    b.group(tree.root(), 0, root, &mut walk)?;
    Ok(b.finish())
}

fn non_finite(element: String, what: &'static str) -> EncodeError {
    EncodeError::NonFinite { element, what }
}

impl Builder {
    fn new(width: u32, height: u32, clip_mode: bool) -> Builder {
        Builder {
            enc: Encoding {
                width,
                height,
                ..Encoding::default()
            },
            unsupported: BTreeSet::new(),
            clip_mode,
            skip_unseen: false,
            last_transform: None,
            last_style: None,
        }
    }

    fn finish(mut self) -> Encoding {
        self.enc.unsupported = self.unsupported.into_iter().collect();
        self.enc
    }

    fn mark_unsupported(&mut self, group: u32, what: &'static str) {
        self.unsupported.insert(what);
        let g = &mut self.enc.groups[group as usize];
        if !g.unsupported.contains(&what) {
            g.unsupported.push(what);
        }
    }

    fn group(
        &mut self,
        g: &usvg::Group,
        parent: u32,
        base: Affine,
        walk: &mut Walk,
    ) -> Result<(), EncodeError> {
        let idx = self.enc.groups.len() as u32;
        let opacity = if self.clip_mode {
            1.0
        } else {
            g.opacity().get()
        };
        self.enc.groups.push(Group {
            parent: if idx == 0 { 0 } else { parent },
            opacity,
            clip: None,
            unsupported: Vec::new(),
        });
        if !self.clip_mode {
            if g.mask().is_some() {
                self.mark_unsupported(idx, "mask");
            }
            if !g.filters().is_empty() {
                self.mark_unsupported(idx, "filter");
            }
            if g.blend_mode() != usvg::BlendMode::Normal {
                self.mark_unsupported(idx, "blend-mode");
            }
        }
        if let Some(clip) = g.clip_path() {
            let group_base = base.then_apply(Affine::from_usvg(g.abs_transform()));
            let name = if g.id().is_empty() {
                format!("group #{idx}")
            } else {
                g.id().to_string()
            };
            if group_base.to_f32().is_none() {
                return Err(non_finite(name, "transform"));
            }
            let c = self.clip(clip, group_base, walk)?;
            self.enc.groups[idx as usize].clip = Some(c);
        }
        for child in g.children() {
            match child {
                usvg::Node::Group(cg) => self.group(cg, idx, base, walk)?,
                usvg::Node::Path(p) => self.path(p, idx, base, walk)?,
                usvg::Node::Image(_) => {
                    // Clips ignore images (resvg draws only paths and text).
                    if !self.clip_mode {
                        self.mark_unsupported(idx, "image");
                    }
                }
                usvg::Node::Text(t) => {
                    if t.flattened().children().is_empty() {
                        self.mark_unsupported(idx, "text");
                    } else {
                        self.group(t.flattened(), idx, base, walk)?;
                    }
                }
            }
        }
        Ok(())
    }

    /// Encodes a clip path into `self.enc.clips`; returns its index.
    fn clip(
        &mut self,
        clip: &usvg::ClipPath,
        group_base: Affine,
        walk: &mut Walk,
    ) -> Result<u32, EncodeError> {
        let base = group_base.then_apply(Affine::from_usvg(clip.transform()));
        if base.to_f32().is_none() {
            return Err(non_finite(format!("clipPath {}", clip.id()), "transform"));
        }
        let mut sub = Builder::new(self.enc.width, self.enc.height, true);
        sub.group(clip.root(), 0, base, walk)?;
        let inner = match clip.clip_path() {
            Some(c2) => Some(self.clip(c2, group_base, walk)?),
            None => None,
        };
        let encoding = sub.finish();
        self.unsupported
            .extend(encoding.unsupported.iter().copied());
        self.enc.clips.push(Clip {
            encoding,
            clip: inner,
        });
        Ok(self.enc.clips.len() as u32 - 1)
    }

    fn path(
        &mut self,
        p: &usvg::Path,
        group: u32,
        base: Affine,
        walk: &mut Walk,
    ) -> Result<(), EncodeError> {
        let n = walk.paths_seen;
        walk.paths_seen += 1;
        if !p.is_visible() {
            return Ok(());
        }
        let element = || {
            if p.id().is_empty() {
                format!("path #{n}")
            } else {
                p.id().to_string()
            }
        };
        let full = base.then_apply(Affine::from_usvg(p.abs_transform()));
        let transform = full
            .to_f32()
            .ok_or_else(|| non_finite(element(), "transform"))?;
        let subs = subpath::split(p.data());
        // Device-space bounds of the control points (they bound the curves).
        let mut bounds = [
            f32::INFINITY,
            f32::INFINITY,
            f32::NEG_INFINITY,
            f32::NEG_INFINITY,
        ];
        for s in &subs {
            let pts =
                std::iter::once(s.start).chain(s.segs.iter().flat_map(|g| g.points().to_vec()));
            for q in pts {
                if !(q[0].is_finite() && q[1].is_finite()) {
                    return Err(non_finite(element(), "coordinate"));
                }
                let o = transform.apply(q);
                if !(o[0].is_finite() && o[1].is_finite()) {
                    return Err(non_finite(element(), "coordinate in output pixels"));
                }
                bounds = [
                    bounds[0].min(o[0]),
                    bounds[1].min(o[1]),
                    bounds[2].max(o[0]),
                    bounds[3].max(o[1]),
                ];
            }
        }

        if self.clip_mode {
            if let Some(f) = p.fill() {
                let draw = Draw {
                    paint: Paint::Solid(Color {
                        r: 0.0,
                        g: 0.0,
                        b: 0.0,
                        a: 1.0,
                    }),
                    opacity: 1.0,
                    group,
                    id: p.id().to_string(),
                };
                let prepared: Vec<_> = subs.iter().filter_map(subpath::prepare_fill).collect();
                self.push(
                    &prepared,
                    transform,
                    crate::style::fill_style(f.rule()),
                    draw,
                )
                .map_err(|w| non_finite(element(), w))?;
            }
            return Ok(());
        }

        let fill_first = p.paint_order() == usvg::PaintOrder::FillAndStroke;
        for is_fill in [fill_first, !fill_first] {
            let (style, paint, opacity, prepared) = if is_fill {
                let Some(f) = p.fill() else { continue };
                let prepared: Vec<_> = subs.iter().filter_map(subpath::prepare_fill).collect();
                (
                    crate::style::fill_style(f.rule()),
                    f.paint(),
                    f.opacity().get(),
                    prepared,
                )
            } else {
                let Some(s) = p.stroke() else { continue };
                let style = crate::style::stroke_style(s).map_err(|w| non_finite(element(), w))?;
                if let Style::Stroke(st) = &style {
                    if !(st.width * transform.max_scale()).is_finite() {
                        return Err(non_finite(element(), "stroke width in output pixels"));
                    }
                }
                let prepared: Vec<_> = subs.iter().map(subpath::prepare_stroke).collect();
                (style, s.paint(), s.opacity().get(), prepared)
            };
            if self.skip_unseen && !prepared.is_empty() {
                if !(opacity > 0.0) || style.stroke().is_some_and(|st| !(st.width > 0.0)) {
                    self.enc.skipped.invisible += 1;
                    continue;
                }
                let reach = match &style {
                    Style::Fill(_) => 0.0,
                    Style::Stroke(st) => 0.5 * st.width * transform.max_scale() * stroke_extent(st),
                };
                if !self.may_touch_output(bounds, reach) {
                    self.enc.skipped.culled += 1;
                    continue;
                }
            }
            let paint = crate::paint::convert(paint, full).map_err(|w| non_finite(element(), w))?;
            if let Paint::Unsupported(what) = paint {
                self.unsupported.insert(what);
            }
            let draw = Draw {
                paint,
                opacity,
                group,
                id: p.id().to_string(),
            };
            self.push(&prepared, transform, style, draw)
                .map_err(|w| non_finite(element(), w))?;
        }
        Ok(())
    }

    /// Whether geometry with device bounds `b`, grown by `reach` (the
    /// stroke's extent) and one pixel of anti-aliasing, can touch the output.
    fn may_touch_output(&self, b: [f32; 4], reach: f32) -> bool {
        let m = reach + 1.0;
        !(b[2] + m < 0.0
            || b[3] + m < 0.0
            || b[0] - m > self.enc.width as f32
            || b[1] - m > self.enc.height as f32)
    }

    /// Appends one encoded path. Writes nothing when `subpaths` is empty.
    /// Fails (before writing anything) with the name of a non-finite value.
    fn push(
        &mut self,
        subpaths: &[Prepared],
        transform: Transform,
        style: Style,
        draw: Draw,
    ) -> Result<(), &'static str> {
        if subpaths.is_empty() {
            return Ok(());
        }
        let stroke = style.is_stroke();
        // Start tangents first, so that an error leaves the streams as they were.
        let tangents = subpaths
            .iter()
            .map(|sp| {
                let mut p = vec![sp.start];
                if let Some(s0) = sp.segs.first() {
                    p.extend_from_slice(s0.points());
                }
                let t = crate::first_tangent(&p);
                if t[0].is_finite() && t[1].is_finite() {
                    Ok(t)
                } else {
                    Err("start tangent")
                }
            })
            .collect::<Result<Vec<_>, _>>()?;

        let enc = &mut self.enc;
        let first_tag = enc.path_tags.len();
        let mut first_bits = 0;
        if self.last_transform != Some(transform) {
            enc.transforms.push(transform);
            self.last_transform = Some(transform);
            first_bits |= bits::TRANSFORM;
        }
        if self.last_style.as_ref() != Some(&style) {
            enc.styles.push(style.clone());
            self.last_style = Some(style);
            first_bits |= bits::STYLE;
        }
        for (sp, tangent) in subpaths.iter().zip(tangents) {
            enc.path_data.push(sp.start);
            let last = sp.segs.len() - 1;
            for (i, seg) in sp.segs.iter().enumerate() {
                enc.path_data.extend_from_slice(seg.points());
                let mut tag = bits::F32 | seg.count;
                if !stroke && i == last {
                    tag |= bits::SUBPATH_END;
                }
                enc.path_tags.push(PathTag(tag));
            }
            if stroke {
                enc.path_data.push(sp.start);
                enc.path_data.push(tangent);
                let mut tag = bits::F32 | 2 | bits::SUBPATH_END;
                if sp.closed {
                    tag |= bits::CLOSED;
                }
                enc.path_tags.push(PathTag(tag));
            }
        }
        enc.path_tags[first_tag].0 |= first_bits;
        if let Some(t) = enc.path_tags.last_mut() {
            t.0 |= bits::PATH_END;
        }
        enc.draws.push(draw);
        Ok(())
    }
}

/// How far a stroke reaches beyond its path, in half-widths: a miter join up
/// to the miter limit (SVG's limit is on miter length / stroke width, so the
/// tip is at most `miter_limit` half-widths out), a square cap √2 (its
/// corners), and 1 otherwise.
fn stroke_extent(st: &crate::Stroke) -> f32 {
    let mut e: f32 = 1.0;
    if matches!(st.join, crate::Join::Miter | crate::Join::MiterClip) {
        e = e.max(st.miter_limit);
    }
    if st.start_cap == crate::Cap::Square || st.end_cap == crate::Cap::Square {
        e = e.max(std::f32::consts::SQRT_2);
    }
    e
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::subpath::Seg;

    #[test]
    fn overflowing_start_tangent_writes_nothing() {
        let mut b = Builder::new(10, 10, false);
        b.enc.groups.push(Group {
            parent: 0,
            opacity: 1.0,
            clip: None,
            unsupported: Vec::new(),
        });
        let sp = Prepared {
            start: [-3e38, 0.0],
            segs: vec![Seg::line([3e38, 0.0])],
            closed: false,
        };
        let style = Style::Stroke(crate::Stroke {
            width: 1.0,
            join: crate::Join::Miter,
            start_cap: crate::Cap::Butt,
            end_cap: crate::Cap::Butt,
            miter_limit: 4.0,
            dash_array: Vec::new(),
            dash_offset: 0.0,
        });
        let draw = Draw {
            paint: Paint::Unsupported("test"),
            opacity: 1.0,
            group: 0,
            id: String::new(),
        };
        let r = b.push(&[sp], Transform::IDENTITY, style, draw);
        assert_eq!(r, Err("start tangent"));
        assert!(b.enc.path_tags.is_empty() && b.enc.path_data.is_empty());
        assert!(b.enc.transforms.is_empty() && b.enc.draws.is_empty());
    }
}
