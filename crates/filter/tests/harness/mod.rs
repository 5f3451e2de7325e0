//! A test-side reference compositor: walks a usvg tree the way resvg 0.50's
//! `render.rs` does (groups, isolation into layers, opacity, clip paths,
//! masks, blend modes, all with tiny-skia) but runs filters with
//! strokex-filter, so the engine can be measured against the suite before
//! strokex's own renderer uses it. Leaves (paths, images, text) are drawn
//! by `resvg::render_node`.
//!
//! Also: the suite's comparison rule ([`compare`]) and its file walk.

#![allow(dead_code)]

use std::cell::RefCell;
use std::path::{Path, PathBuf};

use strokex_filter::{FilterLayer, GroupRenderer, Limits, Pixmap, Warning};
use tiny_skia::{IntRect, Transform};

/// What one render needs besides the tree.
pub struct Compositor {
    pub limits: Limits,
    /// The final image's size (bounds filter layers as in resvg).
    pub canvas: (u32, u32),
    pub warnings: RefCell<Vec<Warning>>,
}

impl Compositor {
    pub fn new(canvas: (u32, u32)) -> Compositor {
        Compositor {
            limits: Limits::default(),
            canvas,
            warnings: RefCell::new(Vec::new()),
        }
    }

    /// The bound on non-filter layers: -2 to +3 canvas sizes per axis.
    fn max_bbox(&self) -> IntRect {
        let (w, h) = (self.canvas.0 as i32, self.canvas.1 as i32);
        IntRect::from_xywh(
            w.saturating_mul(-2),
            h.saturating_mul(-2),
            self.canvas.0.saturating_mul(5),
            self.canvas.1.saturating_mul(5),
        )
        .unwrap()
    }

    /// Draws `tree` into `pixmap` with `ts`.
    pub fn render_tree(&self, tree: &usvg::Tree, ts: Transform, pixmap: &mut tiny_skia::Pixmap) {
        self.render_nodes(tree.root(), ts, pixmap);
    }

    pub fn render_nodes(
        &self,
        parent: &usvg::Group,
        ts: Transform,
        pixmap: &mut tiny_skia::Pixmap,
    ) {
        for node in parent.children() {
            self.render_node(node, ts, pixmap);
        }
    }

    fn render_node(&self, node: &usvg::Node, ts: Transform, pixmap: &mut tiny_skia::Pixmap) {
        match node {
            usvg::Node::Group(g) => self.render_group(g, ts, pixmap),
            _ => {
                // resvg::render_node shifts by the node's absolute layer
                // box; undo that so the node lands where `ts` puts it.
                if let Some(b) = node.abs_layer_bounding_box() {
                    let t = ts.pre_translate(b.x(), b.y());
                    resvg::render_node(node, t, &mut pixmap.as_mut());
                }
            }
        }
    }

    fn render_group(&self, g: &usvg::Group, ts: Transform, pixmap: &mut tiny_skia::Pixmap) {
        let ts = ts.pre_concat(g.transform());
        if !g.should_isolate() {
            self.render_nodes(g, ts, pixmap);
            return;
        }
        if g.filters().is_empty() {
            self.plain_layer(g, ts, pixmap);
        } else {
            self.filter_layer(g, ts, pixmap);
        }
    }

    /// An isolated group without filters: its box grown by 2 px for
    /// anti-aliasing, cut to the canvas bound.
    fn plain_layer(&self, g: &usvg::Group, ts: Transform, pixmap: &mut tiny_skia::Pixmap) {
        let Some(bbox) = g.layer_bounding_box().and_then(|b| b.transform(ts)) else {
            return;
        };
        let Some(ibox) = IntRect::from_xywh(
            bbox.x().floor() as i32 - 2,
            bbox.y().floor() as i32 - 2,
            bbox.width().ceil() as u32 + 4,
            bbox.height().ceil() as u32 + 4,
        )
        .and_then(|r| fit(r, self.max_bbox())) else {
            return;
        };
        let Some(mut layer) = tiny_skia::Pixmap::new(ibox.width(), ibox.height()) else {
            return;
        };
        let lts = ts.post_translate(-ibox.x() as f32, -ibox.y() as f32);
        self.render_nodes(g, lts, &mut layer);
        self.clip_and_mask(g, lts, &mut layer);
        draw_layer(g, &layer, ibox.x(), ibox.y(), Transform::identity(), pixmap);
    }

    /// A group with filters: the engine's layer, children, filters, clip,
    /// mask, then the layer drawn back through the rest transform.
    fn filter_layer(&self, g: &usvg::Group, ts: Transform, pixmap: &mut tiny_skia::Pixmap) {
        let Some(FilterLayer {
            rect,
            layer_transform,
            rest,
        }) = strokex_filter::filter_layer(g, ts, self.canvas, &self.limits)
        else {
            return;
        };
        let Some(mut layer) = tiny_skia::Pixmap::new(rect.width, rect.height) else {
            return;
        };
        self.render_nodes(g, layer_transform, &mut layer);
        let mut px = to_filter_pixmap(layer);
        let w = strokex_filter::apply(g.filters(), layer_transform, &mut px, self, &self.limits);
        self.warnings.borrow_mut().extend(w);
        let mut layer = to_skia_pixmap(px);
        self.clip_and_mask(g, layer_transform, &mut layer);
        draw_layer(g, &layer, rect.x, rect.y, rest, pixmap);
    }

    fn clip_and_mask(&self, g: &usvg::Group, ts: Transform, layer: &mut tiny_skia::Pixmap) {
        if let Some(c) = g.clip_path() {
            apply_clip(c, ts, layer);
        }
        if let Some(m) = g.mask() {
            self.apply_mask(m, ts, layer);
        }
    }

    fn apply_mask(&self, mask: &usvg::Mask, ts: Transform, layer: &mut tiny_skia::Pixmap) {
        if mask.root().children().is_empty() {
            layer.fill(tiny_skia::Color::TRANSPARENT);
            return;
        }
        let (w, h) = (layer.width(), layer.height());
        let mut content = tiny_skia::Pixmap::new(w, h).unwrap();
        let mut region = tiny_skia::Mask::new(w, h).unwrap();
        region.fill_path(
            &tiny_skia::PathBuilder::from_rect(mask.rect().to_rect()),
            tiny_skia::FillRule::Winding,
            true,
            ts,
        );
        self.render_nodes(mask.root(), ts, &mut content);
        content.apply_mask(&region);
        if let Some(inner) = mask.mask() {
            self.apply_mask(inner, ts, layer);
        }
        let kind = match mask.kind() {
            usvg::MaskType::Luminance => tiny_skia::MaskType::Luminance,
            usvg::MaskType::Alpha => tiny_skia::MaskType::Alpha,
        };
        layer.apply_mask(&tiny_skia::Mask::from_pixmap(content.as_ref(), kind));
    }
}

impl GroupRenderer for Compositor {
    fn render(&self, group: &usvg::Group, transform: usvg::Transform, target: &mut Pixmap) {
        let (w, h) = (target.width(), target.height());
        let size = tiny_skia::IntSize::from_wh(w, h).unwrap();
        let mut sk = tiny_skia::Pixmap::from_vec(target.data().to_vec(), size).unwrap();
        self.render_nodes(group, transform, &mut sk);
        target.data_mut().copy_from_slice(sk.data());
    }
}

fn fit(r: IntRect, b: IntRect) -> Option<IntRect> {
    IntRect::from_ltrb(
        r.left().max(b.left()),
        r.top().max(b.top()),
        r.right().min(b.right()),
        r.bottom().min(b.bottom()),
    )
}

pub fn to_filter_pixmap(p: tiny_skia::Pixmap) -> Pixmap {
    let (w, h) = (p.width(), p.height());
    Pixmap::from_vec(w, h, p.take()).unwrap()
}

pub fn to_skia_pixmap(p: Pixmap) -> tiny_skia::Pixmap {
    let size = tiny_skia::IntSize::from_wh(p.width(), p.height()).unwrap();
    tiny_skia::Pixmap::from_vec(p.into_vec(), size).unwrap()
}

fn blend_mode(m: usvg::BlendMode) -> tiny_skia::BlendMode {
    use tiny_skia::BlendMode as T;
    use usvg::BlendMode as U;
    match m {
        U::Normal => T::SourceOver,
        U::Multiply => T::Multiply,
        U::Screen => T::Screen,
        U::Overlay => T::Overlay,
        U::Darken => T::Darken,
        U::Lighten => T::Lighten,
        U::ColorDodge => T::ColorDodge,
        U::ColorBurn => T::ColorBurn,
        U::HardLight => T::HardLight,
        U::SoftLight => T::SoftLight,
        U::Difference => T::Difference,
        U::Exclusion => T::Exclusion,
        U::Hue => T::Hue,
        U::Saturation => T::Saturation,
        U::Color => T::Color,
        U::Luminosity => T::Luminosity,
        U::PlusLighter => T::Plus,
    }
}

/// Draws `layer`, whose pixel (0, 0) is at (x, y) of the space `rest` maps
/// to `pixmap`, with the group's opacity and blend mode.
fn draw_layer(
    g: &usvg::Group,
    layer: &tiny_skia::Pixmap,
    x: i32,
    y: i32,
    rest: Transform,
    pixmap: &mut tiny_skia::Pixmap,
) {
    let paint = tiny_skia::Paint {
        shader: tiny_skia::Pattern::new(
            layer.as_ref(),
            tiny_skia::SpreadMode::Pad,
            tiny_skia::FilterQuality::Bilinear,
            g.opacity().get(),
            Transform::from_translate(x as f32, y as f32),
        ),
        blend_mode: blend_mode(g.blend_mode()),
        anti_alias: true,
        ..tiny_skia::Paint::default()
    };
    let Some(r) = tiny_skia::Rect::from_xywh(
        x as f32,
        y as f32,
        layer.width() as f32,
        layer.height() as f32,
    ) else {
        return;
    };
    pixmap.fill_path(
        &tiny_skia::PathBuilder::from_rect(r),
        &paint,
        tiny_skia::FillRule::Winding,
        rest,
        None,
    );
}

/// Clips `pixmap` to the clip path: the clip's shapes cleared out of an
/// opaque image, which inverted is the coverage mask.
fn apply_clip(clip: &usvg::ClipPath, ts: Transform, pixmap: &mut tiny_skia::Pixmap) {
    let mut cover = tiny_skia::Pixmap::new(pixmap.width(), pixmap.height()).unwrap();
    cover.fill(tiny_skia::Color::BLACK);
    clip_children(
        clip.root(),
        tiny_skia::BlendMode::Clear,
        ts.pre_concat(clip.transform()),
        &mut cover,
    );
    if let Some(inner) = clip.clip_path() {
        apply_clip(inner, ts, pixmap);
    }
    let mut mask = tiny_skia::Mask::from_pixmap(cover.as_ref(), tiny_skia::MaskType::Alpha);
    mask.invert();
    pixmap.apply_mask(&mask);
}

fn clip_children(
    parent: &usvg::Group,
    mode: tiny_skia::BlendMode,
    ts: Transform,
    pixmap: &mut tiny_skia::Pixmap,
) {
    for child in parent.children() {
        match child {
            usvg::Node::Path(p) => {
                if !p.is_visible() {
                    continue;
                }
                let Some(fill) = p.fill() else { continue };
                let rule = match fill.rule() {
                    usvg::FillRule::NonZero => tiny_skia::FillRule::Winding,
                    usvg::FillRule::EvenOdd => tiny_skia::FillRule::EvenOdd,
                };
                let mut paint = tiny_skia::Paint::default();
                paint.set_color_rgba8(0, 0, 0, 255);
                paint.blend_mode = mode;
                paint.anti_alias = p.rendering_mode().use_shape_antialiasing();
                pixmap.fill_path(p.data(), &paint, rule, ts, None);
            }
            usvg::Node::Text(t) => clip_children(t.flattened(), mode, ts, pixmap),
            usvg::Node::Group(g) => {
                let ts = ts.pre_concat(g.transform());
                if let Some(c) = g.clip_path() {
                    // A clip child with its own clip: drawn apart, clipped,
                    // then cut out of the cover.
                    let mut tmp = tiny_skia::Pixmap::new(pixmap.width(), pixmap.height()).unwrap();
                    clip_children(g, tiny_skia::BlendMode::SourceOver, ts, &mut tmp);
                    apply_clip(c, ts, &mut tmp);
                    let paint = tiny_skia::PixmapPaint {
                        blend_mode: tiny_skia::BlendMode::Xor,
                        ..Default::default()
                    };
                    pixmap.draw_pixmap(0, 0, tmp.as_ref(), &paint, Transform::identity(), None);
                } else {
                    clip_children(g, mode, ts, pixmap);
                }
            }
            usvg::Node::Image(_) => {}
        }
    }
}

/// Un-premultiplied RGBA8.
pub struct Rgba {
    pub width: u32,
    pub height: u32,
    pub data: Vec<u8>,
}

pub fn demultiply(p: &tiny_skia::Pixmap) -> Rgba {
    Rgba {
        width: p.width(),
        height: p.height(),
        data: p.clone().take_demultiplied(),
    }
}

/// The suite's rule: over un-premultiplied RGBA8, ignoring pixels
/// transparent in both, (pixels differing by more than 16 in some channel,
/// pixels compared).
pub fn compare(a: &Rgba, b: &Rgba) -> Option<(u64, u64)> {
    if (a.width, a.height) != (b.width, b.height) {
        return None;
    }
    let mut over = 0;
    let mut compared = 0;
    for (p, q) in a.data.chunks_exact(4).zip(b.data.chunks_exact(4)) {
        if p[3] == 0 && q[3] == 0 {
            continue;
        }
        compared += 1;
        if p.iter().zip(q).any(|(x, y)| x.abs_diff(*y) > 16) {
            over += 1;
        }
    }
    Some((over, compared))
}

/// A file passes when at most 1 % of its compared pixels are off by > 16.
pub fn passes(over: u64, compared: u64) -> bool {
    over * 100 <= compared
}

/// The suite folder, when `../shared` is next to the workspace.
pub fn suite_root() -> Option<PathBuf> {
    let ws = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let root = ws.join("../shared/resvg-suite");
    root.join("tests/filters").is_dir().then_some(root)
}

/// Every `*.svg` under `dir`, sorted.
pub fn svgs(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        let Ok(rd) = std::fs::read_dir(&d) else {
            continue;
        };
        for e in rd.flatten() {
            let p = e.path();
            if p.is_dir() {
                stack.push(p);
            } else if p.extension().is_some_and(|x| x == "svg") {
                out.push(p);
            }
        }
    }
    out.sort();
    out
}

/// Parses `path` as resvg's harness does: relative references against the
/// file's folder; the suite's fonts with its generic-family mapping when
/// the file has text.
pub fn parse(path: &Path, fonts: &Path) -> Result<usvg::Tree, String> {
    let data = std::fs::read(path).map_err(|e| e.to_string())?;
    let mut opt = usvg::Options {
        resources_dir: path.parent().map(Path::to_path_buf),
        ..usvg::Options::default()
    };
    if data.windows(5).any(|w| w == b"<text") {
        let db = opt.fontdb_mut();
        db.load_fonts_dir(fonts);
        db.set_serif_family("Noto Serif");
        db.set_sans_serif_family("Noto Sans");
        db.set_monospace_family("Noto Mono");
        db.set_cursive_family("Yellowtail");
        db.set_fantasy_family("Sedgwick Ave Display");
    }
    usvg::Tree::from_data(&data, &opt).map_err(|e| e.to_string())
}

/// The size and transform for rendering at `width` px (height by aspect).
pub fn sizing(tree: &usvg::Tree, width: u32) -> Option<(u32, u32, Transform)> {
    let s = tree.size().to_int_size().scale_to_width(width)?;
    let ts = Transform::from_scale(
        s.width() as f32 / tree.size().width(),
        s.height() as f32 / tree.size().height(),
    );
    Some((s.width(), s.height(), ts))
}

/// Renders `tree` with the engine at (w, h, ts); returns the image and the
/// engine's warnings.
pub fn render_engine(
    tree: &usvg::Tree,
    w: u32,
    h: u32,
    ts: Transform,
) -> (tiny_skia::Pixmap, Vec<Warning>) {
    let mut p = tiny_skia::Pixmap::new(w, h).unwrap();
    let c = Compositor::new((w, h));
    c.render_tree(tree, ts, &mut p);
    (p, c.warnings.into_inner())
}

/// Renders `tree` with resvg itself.
pub fn render_resvg(tree: &usvg::Tree, w: u32, h: u32, ts: Transform) -> tiny_skia::Pixmap {
    let mut p = tiny_skia::Pixmap::new(w, h).unwrap();
    resvg::render(tree, ts, &mut p.as_mut());
    p
}

/// Loads a reference PNG as un-premultiplied RGBA8.
pub fn load_png(path: &Path) -> Option<Rgba> {
    let img = image::open(path).ok()?.to_rgba8();
    Some(Rgba {
        width: img.width(),
        height: img.height(),
        data: img.into_raw(),
    })
}

/// Writes `a | b` side by side as a PNG (for looking at failures).
pub fn save_pair(a: &Rgba, b: &Rgba, path: &Path) {
    let w = a.width + b.width;
    let h = a.height.max(b.height);
    let mut img = image::RgbaImage::new(w, h);
    for (img_x0, src) in [(0, a), (a.width, b)] {
        for y in 0..src.height {
            for x in 0..src.width {
                let i = ((y * src.width + x) * 4) as usize;
                let p = &src.data[i..i + 4];
                img.put_pixel(img_x0 + x, y, image::Rgba([p[0], p[1], p[2], p[3]]));
            }
        }
    }
    let _ = img.save(path);
}
