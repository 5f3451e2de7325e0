//! The encoder: a depth-first walk of the usvg tree that writes the streams
//! of [`crate::streams`] (paper §8.2).
//!
//! * Every usvg group (the root included) that draws anything becomes a
//!   `Begin … End` span of the scene stream ([`crate::SceneItem`]) and an
//!   entry of `Encoding::groups`; a group that draws nothing (all its paint
//!   invisible or culled) is left out with its clip. Text nodes are walked
//!   through their flattened group (usvg lays text out as paths when fonts
//!   are loaded); a text node with nothing flattened counts as unsupported
//!   `"text"`.
//! * Transforms are composed while walking, as resvg renders: a group's
//!   transform is its parent's times its own `transform()`, starting from
//!   `root_transform`; a path or image takes its group's. (usvg 0.50 leaves
//!   `abs_transform()` unset on nodes it builds itself, such as the
//!   background rectangle of `background-color`, text decorations and
//!   colour-font glyphs.) The roots of clip paths are walked for their
//!   children only, as resvg does.
//! * A path with fill and stroke becomes two encoded paths, in usvg's paint
//!   order (fill first by default). Invisible paths are skipped.
//! * Clip paths: resvg draws a clip's children with the referencing group's
//!   transform times the clipPath's own transform, and a clip-path on the
//!   clipPath with the group's transform alone. The clip's children
//!   are encoded fill-only (group opacity 1, paint opaque black: only
//!   coverage matters; paths without fill are skipped as resvg does) into
//!   paths of the one path stream, drawn between `BeginClip` and `EndClip`
//!   after the clipped group's content. A clip is encoded when its group
//!   starts (so element numbers follow the walk) and written into the
//!   streams when the group ends.
//! * Non-finite coordinates, transforms (also after composition or after
//!   mapping a point to output pixels), gradient data or stroke parameters
//!   are an error naming the element: its id, or `path #N` where N counts
//!   path nodes from 0 in walk order (clip children included).

use std::collections::{BTreeMap, BTreeSet};
use std::sync::Arc;

use crate::affine::Affine;
use crate::builder::{EncodingBuilder, Subpath};
use crate::offscreen::{self, MAX_DEPTH, MAX_TOTAL_PIXELS};
use crate::subpath;
use crate::{
    BlendMode, Color, Coverage, Draw, EncodeError, EncodeOptions, EncodeWarning, Encoding, Extend,
    Group, ImagePaint, ImageQuality, ImageSource, MaskKind, Paint, Style, SubScene, Transform,
};

/// Shared across the main encoding and its clip, mask and offscreen
/// encodings.
struct Walk {
    paths_seen: usize,
    /// The size of the final image: bounds filter layers as in resvg.
    canvas: (u32, u32),
    /// Offscreen scenes open around the current node.
    depth: u32,
    /// Pixels of the offscreen images made so far.
    offscreen_pixels: u64,
    warnings: Vec<EncodeWarning>,
}

impl Walk {
    fn new(canvas: (u32, u32)) -> Walk {
        Walk {
            paths_seen: 0,
            canvas,
            depth: 0,
            offscreen_pixels: 0,
            warnings: Vec::new(),
        }
    }

    /// Takes `pixels` of the offscreen budget for `element`, or says why
    /// not (a warning) and leaves it out.
    fn reserve(&mut self, pixels: u64, element: &str) -> bool {
        if self.depth >= MAX_DEPTH {
            self.warn(
                element,
                format!("nested more than {MAX_DEPTH} offscreen levels deep; not drawn"),
            );
            return false;
        }
        if self.offscreen_pixels.saturating_add(pixels) > MAX_TOTAL_PIXELS {
            self.warn(
                element,
                format!(
                    "its {pixels} px image would take the scene's offscreen images past \
                     {MAX_TOTAL_PIXELS} px; not drawn"
                ),
            );
            return false;
        }
        self.offscreen_pixels += pixels;
        true
    }

    fn warn(&mut self, element: &str, problem: String) {
        let w = EncodeWarning::Offscreen {
            element: element.to_string(),
            problem,
        };
        if !self.warnings.contains(&w) {
            self.warnings.push(w);
        }
    }
}

/// A pattern tile already made in this encoding: the pattern (by
/// identity), the tile size and the bits of the content scale.
type TileKey = (usize, u32, u32, u32, u32);

struct Builder {
    out: EncodingBuilder,
    unsupported: BTreeSet<&'static str>,
    clip_mode: bool,
    /// Leave out paint that cannot change a pixel ([`crate::Skipped`]).
    skip_unseen: bool,
    /// Tiles made for this encoding (the image, or `None` for a tile that
    /// draws nothing), so a pattern painted many times is drawn once.
    tiles: BTreeMap<TileKey, Option<u32>>,
    /// The coverage of paths drawn with anti-aliasing
    /// ([`EncodeOptions::anti_aliased`]).
    smooth: Coverage,
}

/// A clip path encoded on its own, waiting to be written after the content
/// of the group it clips; `inner` is the clip of the clip path.
struct ClipEncoding {
    enc: Encoding,
    inner: Option<Box<ClipEncoding>>,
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
    let mut walk = Walk::new((opts.width, opts.height));
    let mut b = Builder::new(opts.width, opts.height, false);
    b.skip_unseen = skip_unseen;
    b.smooth = opts.anti_aliased;
    b.group(tree.root(), root, &mut walk)?;
    let mut enc = b.finish();
    enc.warnings = walk.warnings;
    Ok(enc)
}

/// Encodes the children of `group` drawn with `transform` (the group's user
/// space to pixels; its own transform is not applied) into a `width ×
/// height` scene: what a filter's feImage draws (`strokex_filter::
/// GroupRenderer`). Paint that cannot change a pixel is left out.
pub fn encode_group(
    group: &usvg::Group,
    transform: Transform,
    width: u32,
    height: u32,
    anti_aliased: Coverage,
) -> Result<Encoding, EncodeError> {
    let ts = Affine::from_transform(transform);
    if ts.to_f32().is_none() {
        return Err(non_finite("feImage content".into(), "transform"));
    }
    let mut walk = Walk::new((width, height));
    let mut b = Builder::new(width, height, false);
    b.skip_unseen = true;
    b.smooth = anti_aliased;
    let root = b.out.begin_group(Group::plain());
    for child in group.children() {
        b.child(child, root, ts, &mut walk)?;
    }
    b.close_root();
    let mut enc = b.finish();
    enc.warnings = walk.warnings;
    Ok(enc)
}

/// Whether resvg draws a stroke `width` wide under `ts` as a hairline
/// (tiny-skia 0.12's `treat_as_hairline`: the pen's two axes mapped by the
/// linear part of `ts`, each at most 1 px by tiny-skia's `fast_len`, the
/// longer coordinate plus half the shorter). tiny-skia then draws a
/// one-pixel anti-aliased line faded by the width instead of filling the
/// outline by 4 × 4 samples.
fn resvg_hairline(width: f32, ts: &Transform) -> bool {
    let fast_len = |x: f32, y: f32| {
        let (x, y) = (x.abs(), y.abs());
        x.max(y) + 0.5 * x.min(y)
    };
    let [sx, ky, kx, sy, _, _] = ts.0;
    fast_len(sx * width, ky * width) <= 1.0 && fast_len(kx * width, sy * width) <= 1.0
}

fn non_finite(element: String, what: &'static str) -> EncodeError {
    EncodeError::NonFinite { element, what }
}

/// The draw of a path inside a clip: opaque black (only coverage counts),
/// aliased as the path's `shape-rendering` says (resvg fills clip children
/// with their own anti-aliasing setting).
fn clip_draw(id: &str, coverage: Coverage) -> Draw {
    Draw {
        paint: Paint::Solid(Color {
            r: 0.0,
            g: 0.0,
            b: 0.0,
            a: 1.0,
        }),
        opacity: 1.0,
        id: id.to_string(),
        coverage,
    }
}

fn blend_mode(m: usvg::BlendMode) -> BlendMode {
    use usvg::BlendMode as U;
    match m {
        U::Normal => BlendMode::Normal,
        U::Multiply => BlendMode::Multiply,
        U::Screen => BlendMode::Screen,
        U::Overlay => BlendMode::Overlay,
        U::Darken => BlendMode::Darken,
        U::Lighten => BlendMode::Lighten,
        U::ColorDodge => BlendMode::ColorDodge,
        U::ColorBurn => BlendMode::ColorBurn,
        U::HardLight => BlendMode::HardLight,
        U::SoftLight => BlendMode::SoftLight,
        U::Difference => BlendMode::Difference,
        U::Exclusion => BlendMode::Exclusion,
        U::Hue => BlendMode::Hue,
        U::Saturation => BlendMode::Saturation,
        U::Color => BlendMode::Color,
        U::Luminosity => BlendMode::Luminosity,
        U::PlusLighter => BlendMode::PlusLighter,
    }
}

impl Builder {
    fn new(width: u32, height: u32, clip_mode: bool) -> Builder {
        Builder {
            out: EncodingBuilder::bare(width, height),
            unsupported: BTreeSet::new(),
            clip_mode,
            skip_unseen: false,
            tiles: BTreeMap::new(),
            smooth: Coverage::Area,
        }
    }

    /// Closes the root group of an offscreen scene, or leaves the scene
    /// empty when it draws nothing.
    fn close_root(&mut self) {
        if self.out.enc.draws.is_empty() {
            self.out.enc.scene.clear();
            self.out.enc.groups.clear();
        } else {
            self.out.end_group();
        }
    }

    /// A builder for a scene drawn inside this one (an offscreen scene, a
    /// mask, a clip), covering anti-aliased paths as this one does.
    fn nested(&self, w: u32, h: u32, clip_mode: bool) -> Builder {
        let mut sub = Builder::new(w, h, clip_mode);
        sub.smooth = self.smooth;
        sub
    }

    /// A sub-builder for an offscreen scene of `w × h` pixels, with its
    /// root group open (index 0).
    fn offscreen(&self, w: u32, h: u32) -> (Builder, u32) {
        let mut sub = self.nested(w, h, false);
        sub.skip_unseen = self.skip_unseen;
        let root = sub.out.begin_group(Group::plain());
        (sub, root)
    }

    /// Appends an image source, returning its index.
    fn push_image(&mut self, src: ImageSource) -> u32 {
        let i = self.out.enc.images.len() as u32;
        self.out.enc.images.push(src);
        i
    }

    fn finish(self) -> Encoding {
        let mut enc = self.out.finish();
        enc.unsupported = self.unsupported.into_iter().collect();
        enc
    }

    fn mark_unsupported(&mut self, group: u32, what: &'static str) {
        self.unsupported.insert(what);
        let g = &mut self.out.enc.groups[group as usize];
        if !g.unsupported.contains(&what) {
            g.unsupported.push(what);
        }
    }

    /// A group: its transform composed onto `parent`'s.
    fn group(
        &mut self,
        g: &usvg::Group,
        parent: Affine,
        walk: &mut Walk,
    ) -> Result<(), EncodeError> {
        let ts = parent.then_apply(Affine::from_usvg(g.transform()));
        self.group_at(g, ts, walk)
    }

    /// A group whose transform to output pixels is `ts` (its own already
    /// composed, or, for the root of a clip path, not applied).
    fn group_at(
        &mut self,
        g: &usvg::Group,
        ts: Affine,
        walk: &mut Walk,
    ) -> Result<(), EncodeError> {
        let scene_at = self.out.enc.scene.len();
        let draws_at = self.out.enc.draws.len();
        let opacity = if self.clip_mode {
            1.0
        } else {
            g.opacity().get()
        };
        // Clips take coverage only: no opacity, blending or masks inside.
        let (blend, isolate) = if self.clip_mode {
            (BlendMode::Normal, false)
        } else {
            (blend_mode(g.blend_mode()), g.isolate())
        };
        let idx = self.out.begin_group(Group {
            opacity,
            blend,
            isolate,
            ..Group::plain()
        });
        // A transform that overflows f32 is an error where it is used (a
        // path, a clip), which names that element.
        let mut clip = None;
        if let Some(c) = g.clip_path() {
            if ts.to_f32().is_none() {
                let name = if g.id().is_empty() {
                    format!("group #{idx}")
                } else {
                    g.id().to_string()
                };
                return Err(non_finite(name, "transform"));
            }
            clip = Some(self.clip(c, ts, walk)?);
        }
        let masks = match g.mask() {
            Some(m) if !self.clip_mode => self.masks(m, ts, walk)?,
            _ => Vec::new(),
        };
        if !self.clip_mode && !g.filters().is_empty() {
            self.filtered(g, ts, walk)?;
        } else {
            for child in g.children() {
                self.child(child, idx, ts, walk)?;
            }
        }
        if self.out.enc.draws.len() == draws_at {
            // The group draws nothing, so neither it nor its clip can change
            // a pixel: leave both out (what it held is gone already).
            self.out.enc.scene.truncate(scene_at);
            self.out.enc.groups.truncate(idx as usize);
            return Ok(());
        }
        if let Some(c) = clip {
            self.out.enc.groups[idx as usize].clipped = true;
            self.write_clip(c);
        }
        if !masks.is_empty() {
            self.out.enc.groups[idx as usize].masked = true;
            // resvg applies a mask's own mask first (`mask::apply` recurses
            // before it applies the mask), and the order shows: each step
            // rounds the layer to bytes (`strokex_raster::bytes::masked`).
            for (kind, enc) in masks.into_iter().rev() {
                self.out.begin_mask(kind);
                self.out.append(enc);
                self.out.end_mask();
            }
        }
        self.out.end_group();
        Ok(())
    }

    /// Encodes a mask and the masks of that mask, each on its own (the
    /// first mask first), to be written after the masked group's content
    /// (and clip) as sequential mask spans, the last one first. As resvg: a mask's content is its root's children drawn
    /// with the masked group's transform `ts`, clipped to the mask's region
    /// (`mask.rect()`, in the same user space); a mask with no content masks
    /// everything out; a mask's own mask multiplies the group's layer too.
    fn masks(
        &mut self,
        first: &usvg::Mask,
        ts: Affine,
        walk: &mut Walk,
    ) -> Result<Vec<(MaskKind, Encoding)>, EncodeError> {
        let mut out = Vec::new();
        let mut next = Some(first);
        while let Some(m) = next {
            let name = || format!("mask {}", m.id());
            let region = ts.to_f32().ok_or_else(|| non_finite(name(), "transform"))?;
            let mut sub = self.nested(self.out.enc.width, self.out.enc.height, false);
            let root = sub.out.begin_group(Group::plain());
            let draws_at = sub.out.enc.draws.len();
            for child in m.root().children() {
                sub.child(child, root, ts, walk)?;
            }
            if sub.out.enc.draws.len() == draws_at {
                // Nothing drawn: the mask hides the whole group.
                sub.out.enc.scene.clear();
                sub.out.enc.groups.clear();
            } else {
                sub.out.enc.groups[root as usize].clipped = true;
                let r = m.rect();
                let rect = crate::builder::Subpath::polyline(
                    &[
                        [r.left(), r.top()],
                        [r.right(), r.top()],
                        [r.right(), r.bottom()],
                        [r.left(), r.bottom()],
                    ],
                    true,
                );
                sub.out.begin_clip();
                sub.out
                    .try_path(
                        region,
                        &crate::style::fill_style(usvg::FillRule::NonZero),
                        clip_draw(m.id(), self.smooth),
                        &[rect],
                    )
                    .map_err(|w| non_finite(name(), w))?;
                sub.out.end_clip();
                sub.out.end_group();
            }
            let enc = sub.finish();
            self.unsupported.extend(enc.unsupported.iter().copied());
            let kind = match m.kind() {
                usvg::MaskType::Luminance => MaskKind::Luminance,
                usvg::MaskType::Alpha => MaskKind::Alpha,
            };
            out.push((kind, enc));
            next = m.mask();
        }
        Ok(out)
    }

    /// The content of a group with filters, whose transform to pixels is
    /// `ts`, as resvg 0.50 draws it (`render_group` / `render_layer`): the
    /// children are drawn offscreen into the layer `strokex_filter::
    /// try_filter_layer` places (a scale-only space, so filters stay sharp
    /// under zoom), the filters run over it, and the group's content here
    /// is that one image, painted over the layer's rectangle through
    /// `layer_to_device` with bilinear sampling. The group keeps its clip,
    /// masks, opacity and blend mode, which then apply to the filtered
    /// layer (filter first, then clip, mask and opacity, as resvg).
    ///
    /// A layer that cannot be placed (an empty or non-finite region, a
    /// degenerate transform) draws nothing, as in resvg; one that would
    /// pass `strokex_filter::Limits` draws nothing and is a warning.
    fn filtered(
        &mut self,
        g: &usvg::Group,
        ts: Affine,
        walk: &mut Walk,
    ) -> Result<(), EncodeError> {
        let name = || {
            if g.id().is_empty() {
                "filtered group".to_string()
            } else {
                g.id().to_string()
            }
        };
        let dev = ts.to_f32().ok_or_else(|| non_finite(name(), "transform"))?;
        let limits = strokex_filter::Limits::default();
        let layer = match strokex_filter::try_filter_layer(
            g,
            offscreen::to_usvg(dev),
            walk.canvas,
            &limits,
        ) {
            Ok(l) => l,
            Err(problem @ strokex_filter::Problem::ImageTooLarge { .. }) => {
                let w = EncodeWarning::Filter(strokex_filter::Warning {
                    filter_id: g
                        .filters()
                        .first()
                        .map(|f| f.id().to_string())
                        .unwrap_or_default(),
                    problem,
                });
                if !walk.warnings.contains(&w) {
                    walk.warnings.push(w);
                }
                return Ok(());
            }
            Err(_) => return Ok(()),
        };
        let (w, h) = (layer.rect.width, layer.rect.height);
        let to_device = Affine::from_usvg(layer.layer_to_device())
            .to_f32()
            .ok_or_else(|| non_finite(name(), "transform"))?;
        let corners = [
            [0.0, 0.0],
            [w as f32, 0.0],
            [w as f32, h as f32],
            [0.0, h as f32],
        ];
        if self.skip_unseen && !self.may_touch_output(device_bounds(to_device, &corners), 0.0) {
            self.out.enc.skipped.culled += 1;
            return Ok(());
        }
        if !walk.reserve(u64::from(w) * u64::from(h), &name()) {
            return Ok(());
        }
        let (mut sub, root) = self.offscreen(w, h);
        walk.depth += 1;
        let lts = Affine::from_usvg(layer.layer_transform);
        for child in g.children() {
            sub.child(child, root, lts, walk)?;
        }
        walk.depth -= 1;
        sub.close_root();
        let enc = sub.finish();
        self.unsupported.extend(enc.unsupported.iter().copied());
        let image = self.push_image(ImageSource::Scene(Box::new(SubScene {
            encoding: enc,
            filters: g.filters().to_vec(),
            filter_transform: layer.layer_transform,
        })));
        let draw = Draw {
            paint: Paint::Image(ImagePaint {
                image,
                transform: to_device,
                quality: ImageQuality::Bilinear,
                extend: Extend::Pad,
            }),
            opacity: 1.0,
            id: g.id().to_string(),
            coverage: self.smooth,
        };
        let rect = Subpath::polyline(&corners, true);
        self.push(
            &[rect],
            to_device,
            crate::style::fill_style(usvg::FillRule::NonZero),
            draw,
        )
        .map_err(|w| non_finite(name(), w))
    }

    /// A pattern paint for a path drawn with `full`: its tile drawn
    /// offscreen at device resolution and painted repeated, bicubic, as
    /// resvg 0.50 paints patterns (geometry in [`crate::offscreen`]).
    /// `None` when the tile paints nothing (it rounds to zero pixels, its
    /// content draws nothing, or it is left out for the offscreen bounds).
    fn pattern_paint(
        &mut self,
        pat: &Arc<usvg::Pattern>,
        full: Affine,
        walk: &mut Walk,
    ) -> Result<Option<Paint>, EncodeError> {
        let name = || format!("pattern {}", pat.id());
        let m = full.then_apply(Affine::from_usvg(pat.transform()));
        let [a, b, c, d, _, _] = m.0.map(|v| v as f32);
        let (sx, sy) = (a.hypot(b), c.hypot(d));
        let r = pat.rect();
        let Some(((tw, th), reduced)) = offscreen::tile_size(r.width(), r.height(), sx, sy) else {
            return Ok(None);
        };
        let (csx, csy) = (tw as f32 / r.width(), th as f32 / r.height());
        let key = (
            Arc::as_ptr(pat) as usize,
            tw,
            th,
            csx.to_bits(),
            csy.to_bits(),
        );
        let image = match self.tiles.get(&key) {
            Some(&known) => known,
            None => {
                if reduced {
                    walk.warn(
                        &name(),
                        format!(
                            "its tile is drawn at {tw} x {th} px, below device resolution \
                             (at most {} px a tile)",
                            offscreen::MAX_TILE_PIXELS
                        ),
                    );
                }
                let made = if walk.reserve(u64::from(tw) * u64::from(th), &name()) {
                    let (mut sub, root) = self.offscreen(tw, th);
                    walk.depth += 1;
                    let content = Affine([f64::from(csx), 0.0, 0.0, f64::from(csy), 0.0, 0.0]);
                    for child in pat.root().children() {
                        sub.child(child, root, content, walk)?;
                    }
                    walk.depth -= 1;
                    sub.close_root();
                    let enc = sub.finish();
                    self.unsupported.extend(enc.unsupported.iter().copied());
                    (!enc.draws.is_empty()).then(|| {
                        self.push_image(ImageSource::Scene(Box::new(SubScene {
                            encoding: enc,
                            filters: Vec::new(),
                            filter_transform: usvg::Transform::identity(),
                        })))
                    })
                } else {
                    None
                };
                self.tiles.insert(key, made);
                made
            }
        };
        let Some(image) = image else {
            return Ok(None);
        };
        // Composed in f32 in tiny-skia's order (the shader's transform,
        // then the path's), not in f64 as the geometry is: whether the
        // result is a pure translation decides nearest or bicubic sampling
        // (`strokex_raster::paint`), and resvg decides it on these f32
        // products.
        let path_ts = full
            .to_f32()
            .ok_or_else(|| non_finite(name(), "transform"))?;
        let shader = pat
            .transform()
            .pre_translate(r.x(), r.y())
            .pre_scale(1.0 / csx, 1.0 / csy)
            .post_concat(offscreen::to_usvg(path_ts));
        let transform = Affine::from_usvg(shader)
            .to_f32()
            .ok_or_else(|| non_finite(name(), "transform"))?;
        Ok(Some(Paint::Image(ImagePaint {
            image,
            transform,
            quality: ImageQuality::Bicubic,
            extend: Extend::Repeat,
        })))
    }

    /// One child of group `idx`, whose transform is `ts`.
    fn child(
        &mut self,
        child: &usvg::Node,
        idx: u32,
        ts: Affine,
        walk: &mut Walk,
    ) -> Result<(), EncodeError> {
        match child {
            usvg::Node::Group(cg) => self.group(cg, ts, walk),
            usvg::Node::Path(p) => self.path(p, ts, walk),
            // Clips ignore images (resvg draws only paths and text).
            usvg::Node::Image(_) if self.clip_mode => Ok(()),
            usvg::Node::Image(img) => self.image(img, ts, walk),
            usvg::Node::Text(t) => {
                if t.flattened().children().is_empty() {
                    self.mark_unsupported(idx, "text");
                    Ok(())
                } else {
                    self.group(t.flattened(), ts, walk)
                }
            }
        }
    }

    /// An image, drawn with its group's transform `ts` as resvg draws it: a
    /// nested SVG document as a layer of its own holding the document's
    /// content; a raster image as its `width × height` rectangle in image
    /// pixels, filled with the image (its pixels are the renderer's to
    /// decode), sampled as its `image-rendering` says.
    fn image(&mut self, img: &usvg::Image, ts: Affine, walk: &mut Walk) -> Result<(), EncodeError> {
        if !img.is_visible() {
            return Ok(());
        }
        let name = || {
            if img.id().is_empty() {
                "image".to_string()
            } else {
                img.id().to_string()
            }
        };
        if let usvg::ImageKind::SVG(tree) = img.kind() {
            let scene_at = self.out.enc.scene.len();
            let draws_at = self.out.enc.draws.len();
            let idx = self.out.begin_group(Group {
                isolate: true,
                ..Group::plain()
            });
            let root = ts.then_apply(Affine::from_usvg(tree.root().transform()));
            for child in tree.root().children() {
                self.child(child, idx, root, walk)?;
            }
            if self.out.enc.draws.len() == draws_at {
                self.out.enc.scene.truncate(scene_at);
                self.out.enc.groups.truncate(idx as usize);
            } else {
                self.out.end_group();
            }
            return Ok(());
        }
        let size = img.size();
        let (w, h) = (size.width(), size.height());
        if !(w.is_finite() && h.is_finite() && w > 0.0 && h > 0.0) {
            return Ok(());
        }
        let transform = ts.to_f32().ok_or_else(|| non_finite(name(), "transform"))?;
        let corners = [[0.0, 0.0], [w, 0.0], [w, h], [0.0, h]];
        if self.skip_unseen {
            let mut b = [
                f32::INFINITY,
                f32::INFINITY,
                f32::NEG_INFINITY,
                f32::NEG_INFINITY,
            ];
            for c in corners {
                let o = transform.apply(c);
                b = [
                    b[0].min(o[0]),
                    b[1].min(o[1]),
                    b[2].max(o[0]),
                    b[3].max(o[1]),
                ];
            }
            if !self.may_touch_output(b, 0.0) {
                self.out.enc.skipped.culled += 1;
                return Ok(());
            }
        }
        let image = self.out.enc.images.len() as u32;
        self.out.enc.images.push(ImageSource::Encoded {
            kind: Box::new(img.kind().clone()),
            width: w.round().max(1.0) as u32,
            height: h.round().max(1.0) as u32,
        });
        let quality = match img.rendering_mode() {
            usvg::ImageRendering::OptimizeQuality | usvg::ImageRendering::HighQuality => {
                ImageQuality::Bicubic
            }
            usvg::ImageRendering::Smooth => ImageQuality::Bilinear,
            usvg::ImageRendering::OptimizeSpeed
            | usvg::ImageRendering::CrispEdges
            | usvg::ImageRendering::Pixelated => ImageQuality::Nearest,
        };
        let draw = Draw {
            paint: Paint::Image(ImagePaint {
                image,
                transform,
                quality,
                extend: Extend::Pad,
            }),
            opacity: 1.0,
            id: img.id().to_string(),
            coverage: self.smooth,
        };
        let rect = crate::builder::Subpath::polyline(&corners, true);
        self.push(
            &[rect],
            transform,
            crate::style::fill_style(usvg::FillRule::NonZero),
            draw,
        )
        .map_err(|w| non_finite(name(), w))
    }

    /// Encodes a clip path on its own, for [`Builder::write_clip`].
    fn clip(
        &mut self,
        clip: &usvg::ClipPath,
        group_base: Affine,
        walk: &mut Walk,
    ) -> Result<ClipEncoding, EncodeError> {
        let base = group_base.then_apply(Affine::from_usvg(clip.transform()));
        if base.to_f32().is_none() {
            return Err(non_finite(format!("clipPath {}", clip.id()), "transform"));
        }
        let mut sub = self.nested(self.out.enc.width, self.out.enc.height, true);
        sub.group_at(clip.root(), base, walk)?;
        let inner = match clip.clip_path() {
            Some(c2) => Some(Box::new(self.clip(c2, group_base, walk)?)),
            None => None,
        };
        let enc = sub.finish();
        self.unsupported.extend(enc.unsupported.iter().copied());
        Ok(ClipEncoding { enc, inner })
    }

    /// Writes a clip into the streams: `BeginClip`, its content, its own
    /// clip (nested), `EndClip`.
    fn write_clip(&mut self, clip: ClipEncoding) {
        self.out.begin_clip();
        self.out.append(clip.enc);
        if let Some(inner) = clip.inner {
            self.write_clip(*inner);
        }
        self.out.end_clip();
    }

    /// A path drawn with its group's transform `full` (usvg paths have no
    /// transform of their own).
    fn path(&mut self, p: &usvg::Path, full: Affine, walk: &mut Walk) -> Result<(), EncodeError> {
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
            let pts = std::iter::once(s.start).chain(s.segs.iter().flat_map(|g| {
                let (p, n) = g.points();
                p.into_iter().take(n)
            }));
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

        // resvg turns anti-aliasing off for optimizeSpeed and crispEdges
        // (usvg gives glyphs of text-rendering="optimizeSpeed" crispEdges),
        // for fills, strokes and clip children alike.
        let coverage = if p.rendering_mode().use_shape_antialiasing() {
            self.smooth
        } else {
            Coverage::Aliased
        };
        if self.clip_mode {
            if let Some(f) = p.fill() {
                let draw = clip_draw(p.id(), coverage);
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
                let (h, scale) = match &style {
                    Style::Stroke(st) => (0.5 * st.width, transform.max_scale()),
                    Style::Fill(_) => (0.0, 1.0),
                };
                let prepared: Vec<_> = subs
                    .iter()
                    .map(|s| subpath::prepare_stroke(s, h, scale))
                    .collect();
                (style, s.paint(), s.opacity().get(), prepared)
            };
            if self.skip_unseen && !prepared.is_empty() {
                if !(opacity > 0.0) || style.stroke().is_some_and(|st| !(st.width > 0.0)) {
                    self.out.enc.skipped.invisible += 1;
                    continue;
                }
                let reach = match &style {
                    Style::Fill(_) => 0.0,
                    Style::Stroke(st) => 0.5 * st.width * transform.max_scale() * stroke_extent(st),
                };
                if !self.may_touch_output(bounds, reach) {
                    self.out.enc.skipped.culled += 1;
                    continue;
                }
            }
            let paint = match paint {
                usvg::Paint::Pattern(pat) => match self.pattern_paint(pat, full, walk)? {
                    Some(p) => p,
                    None => continue,
                },
                other => {
                    crate::paint::convert(other, full).map_err(|w| non_finite(element(), w))?
                }
            };
            if let Paint::Unsupported(what) = paint {
                self.unsupported.insert(what);
            }
            // resvg strokes a path at most a pixel wide as a hairline,
            // not by 4 x 4 samples: exact area is the nearer of strokex's
            // rules to tiny-skia's hairlines.
            let coverage = match &style {
                Style::Stroke(st)
                    if coverage == Coverage::Sampled && resvg_hairline(st.width, &transform) =>
                {
                    Coverage::Area
                }
                _ => coverage,
            };
            let draw = Draw {
                paint,
                opacity,
                id: p.id().to_string(),
                coverage,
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
            || b[0] - m > self.out.enc.width as f32
            || b[1] - m > self.out.enc.height as f32)
    }

    /// Appends one encoded path. Writes nothing when `subpaths` is empty.
    /// Fails (before writing anything) with the name of a non-finite value.
    fn push(
        &mut self,
        subpaths: &[Subpath],
        transform: Transform,
        style: Style,
        draw: Draw,
    ) -> Result<(), &'static str> {
        self.out
            .try_path(transform, &style, draw, subpaths)
            .map(|_| ())
    }
}

/// Device-space bounds `[x0, y0, x1, y1]` of `pts` mapped by `t`.
fn device_bounds(t: Transform, pts: &[[f32; 2]]) -> [f32; 4] {
    let mut b = [
        f32::INFINITY,
        f32::INFINITY,
        f32::NEG_INFINITY,
        f32::NEG_INFINITY,
    ];
    for &p in pts {
        let o = t.apply(p);
        b = [
            b[0].min(o[0]),
            b[1].min(o[1]),
            b[2].max(o[0]),
            b[3].max(o[1]),
        ];
    }
    b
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
    use crate::builder::Seg;

    #[test]
    fn overflowing_start_tangent_writes_nothing() {
        let mut b = Builder::new(10, 10, false);
        let sp = Subpath {
            start: [-3e38, 0.0],
            segs: vec![Seg::Line([3e38, 0.0])],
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
            id: String::new(),
            coverage: Coverage::Area,
        };
        let r = b.push(&[sp], Transform::IDENTITY, style, draw);
        assert_eq!(r, Err("start tangent"));
        let enc = b.finish();
        assert!(enc.path_tags.is_empty() && enc.path_data.is_empty());
        assert!(enc.transforms.is_empty() && enc.draws.is_empty());
        assert!(enc.scene.is_empty());
    }
}
