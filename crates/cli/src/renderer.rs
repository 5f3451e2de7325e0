//! The render pipeline: SVG bytes → usvg tree ([`crate::parse`]) → scene
//! encoding at the output size (`strokex_encode`) → line soup (the stroke
//! kernels or their CPU twin) → pixels (the rasterizer or its CPU twin),
//! with the devices of [`crate::backend`] kept for every render of one
//! [`Renderer`].

use std::collections::BTreeSet;
use std::sync::OnceLock;
use std::time::{Duration, Instant};

use strokex_encode::Encoding;

use crate::backend::Devices;
use crate::image::{Image, RenderStats, Warning};
use crate::outlines::Outlines;
use crate::size::OutputSize;
use crate::{Backend, Error, Options};

/// A parsed and encoded scene: what the pipeline draws.
#[derive(Debug, Clone)]
pub struct Scene {
    /// The SVG's own size (usvg's `Tree::size`).
    pub svg_size: (f32, f32),
    /// The output size and the scale to it.
    pub size: OutputSize,
    pub encoding: Encoding,
    /// How long parsing and encoding took.
    pub parse: Duration,
    pub encode: Duration,
    /// System font faces loaded to parse it (0 when none were needed or
    /// they were ready), and how long that took.
    pub fonts_loaded: usize,
    pub font_load: Duration,
    /// What the parser warned about (text without a font, images not
    /// loaded, unknown elements); renders add theirs.
    pub warnings: Vec<Warning>,
}

/// Renders SVGs, keeping the GPU devices and compiled pipelines for every
/// render it does (a batch shares one). Cheap to create: devices are made
/// when a render first needs them.
#[derive(Debug, Default)]
pub struct Renderer {
    devices: Devices,
}

impl Renderer {
    pub fn new() -> Renderer {
        Renderer::default()
    }

    /// Makes the device `backend` uses ready now (a render would make it
    /// on first need) and names its adapter; `None` when the CPU twins run
    /// ([`Renderer::cpu_reason`] says why). `Backend::Gpu` without an
    /// adapter is an error, so a caller can fail before any work.
    pub fn prepare(&self, backend: Backend) -> Result<Option<String>, Error> {
        Ok(self.devices.device(backend)?.map(|s| s.summary()))
    }

    /// Why `backend` draws on the CPU twins, once a scene needed its device
    /// and none was had (for notes); `None` otherwise.
    pub fn cpu_reason(&self, backend: Backend) -> Option<String> {
        if backend == Backend::Cpu {
            return None;
        }
        self.devices.cpu_reason(backend)
    }

    /// Parses `data` (SVG, or gzip-compressed SVGZ) and encodes it at the
    /// size `options` ask for.
    pub fn encode_svg(&self, data: &[u8], options: &Options) -> Result<Scene, Error> {
        let parsed = crate::parse::parse(data, options)?;
        let mut scene = self.encode_tree(&parsed.tree, options)?;
        scene.parse = parsed.took;
        scene.fonts_loaded = parsed.fonts_loaded;
        scene.font_load = parsed.font_load;
        scene.warnings = parsed.warnings;
        Ok(scene)
    }

    /// Encodes a usvg tree at the size and area `options` ask for.
    pub fn encode_tree(&self, tree: &usvg::Tree, options: &Options) -> Result<Scene, Error> {
        let svg_size = (tree.size().width(), tree.size().height());
        let t = Instant::now();
        let placed = crate::area::place(tree, options)?;
        let size = placed.size;
        let mut eo = size.encode_options();
        eo.anti_aliased = options.anti_alias.coverage();
        let encoding = strokex_encode::encode(placed.tree.as_ref().unwrap_or(tree), &eo)?;
        Ok(Scene {
            svg_size,
            size,
            encoding,
            parse: Duration::ZERO,
            encode: t.elapsed(),
            fonts_loaded: 0,
            font_load: Duration::ZERO,
            warnings: Vec::new(),
        })
    }

    /// Renders SVG bytes.
    pub fn render_svg(&self, data: &[u8], options: &Options) -> Result<Image, Error> {
        let scene = self.encode_svg(data, options)?;
        self.render_scene(&scene, options)
    }

    /// Renders a usvg tree.
    pub fn render_tree(&self, tree: &usvg::Tree, options: &Options) -> Result<Image, Error> {
        let scene = self.encode_tree(tree, options)?;
        self.render_scene(&scene, options)
    }

    /// Renders an encoded scene: expands it and rasterizes it where
    /// `options.backend` says.
    pub fn render_scene(&self, scene: &Scene, options: &Options) -> Result<Image, Error> {
        let mut image = self.render_encoding(&scene.encoding, options)?;
        let s = &mut image.stats;
        s.parse = scene.parse;
        s.encode = scene.encode;
        s.fonts_loaded = scene.fonts_loaded;
        s.font_load = scene.font_load;
        image.warnings =
            crate::warnings::merge(&scene.warnings, std::mem::take(&mut image.warnings));
        Ok(image)
    }

    /// Renders an encoding made by `strokex_encode` (at a size and root
    /// transform of the caller's choosing): expands it and rasterizes it
    /// where `options.backend` says. The size fields of `options` are not
    /// used.
    pub fn render_encoding(&self, enc: &Encoding, options: &Options) -> Result<Image, Error> {
        check_tolerance(options.tolerance)?;
        let offscreen = crate::placement::scene_on_cpu(enc);
        let resolved =
            crate::images::resolve(enc, options.tolerance, options.anti_alias.coverage());
        let enc = resolved.enc.as_ref();
        let mut target = self.devices.target(options.backend, enc)?;
        if offscreen.is_some() {
            // Filter layers and pattern tiles are drawn (and filtered) on
            // the CPU twins; the scene around them is drawn there too, so
            // that its bytes are the same on either backend (the GPU's soup
            // and image sampling may differ from the CPU's in a last bit).
            target = crate::backend::Target::Cpu;
        }
        let t = Instant::now();
        let soup = target.expand(enc, options.tolerance)?;
        let expand = t.elapsed();
        let t = Instant::now();
        let (rendered, mut raster_backend) = target.rasterize(enc, &soup, options.background)?;
        if let (Some(why), false) = (offscreen, options.backend == crate::Backend::Cpu) {
            raster_backend = format!("cpu: {why}");
        }
        let raster = t.elapsed();
        let not_drawn: BTreeSet<&'static str> = rendered
            .warnings
            .iter()
            .chain(&enc.unsupported)
            .copied()
            .collect();
        let mut warnings = Vec::new();
        if !not_drawn.is_empty() {
            warnings.push(Warning::NotDrawn(not_drawn.into_iter().collect()));
        }
        warnings.extend(resolved.warnings);
        let img = rendered.image;
        Ok(Image {
            width: img.width,
            height: img.height,
            rgba: img.rgba,
            warnings,
            stats: RenderStats {
                expand,
                raster,
                paths: enc.n_paths(),
                segments: enc.path_tags.len(),
                lines: soup.lines.len(),
                expand_backend: target.name(),
                raster_backend,
                adapter: target.adapter(),
                offscreen: resolved.offscreen,
                ..RenderStats::default()
            },
        })
    }

    /// Where each stage of `enc` would run under `backend`, and why
    /// ([`crate::placement`]): the device is made (or looked for) as a
    /// render would, so `Backend::Gpu` without an adapter is the same
    /// error.
    pub fn placement(
        &self,
        enc: &Encoding,
        backend: Backend,
    ) -> Result<crate::placement::Placement, Error> {
        let target = self.devices.target(backend, enc)?;
        let why = match (target.adapter(), backend) {
            (Some(_), _) => String::new(),
            (None, Backend::Cpu) => "--backend cpu".to_string(),
            (None, Backend::Auto) if enc.path_tags.len() < crate::AUTO_GPU_MIN_SEGMENTS => {
                format!(
                    "auto: fewer than {} segments, which the CPU twins draw in less time than \
                     making a device takes",
                    crate::AUTO_GPU_MIN_SEGMENTS
                )
            }
            (None, _) => self
                .devices
                .cpu_reason(backend)
                .unwrap_or_else(|| "no GPU".to_string()),
        };
        let device = target.adapter().map(|a| format!("adapter: {a}"));
        Ok(crate::placement::placement(enc, backend, device, why))
    }

    /// Parses `data` and encodes it for outlines ([`crate::outlines`]): at
    /// the output size `options` ask for with no raster limit, nothing
    /// culled.
    pub fn encode_outline_svg(&self, data: &[u8], options: &Options) -> Result<Scene, Error> {
        let parsed = crate::parse::parse(data, options)?;
        let tree = &parsed.tree;
        let svg_size = (tree.size().width(), tree.size().height());
        let size = crate::size::outline_size(svg_size, options)?;
        let t = Instant::now();
        let mut eo = size.encode_options();
        eo.anti_aliased = options.anti_alias.coverage();
        let encoding = strokex_encode::encode_all(tree, &eo)?;
        Ok(Scene {
            svg_size,
            size,
            encoding,
            parse: parsed.took,
            encode: t.elapsed(),
            fonts_loaded: parsed.fonts_loaded,
            font_load: parsed.font_load,
            warnings: parsed.warnings,
        })
    }

    /// The outlines of SVG bytes: every painted path (fills and strokes,
    /// clip paths left out) as closed loops of lines in output pixels, with
    /// no raster size limit and nothing culled ([`crate::outlines`]).
    pub fn expand_svg(&self, data: &[u8], options: &Options) -> Result<Outlines, Error> {
        let scene = self.encode_outline_svg(data, options)?;
        self.expand_scene(&scene, options)
    }

    /// [`Renderer::expand_svg`] of an encoded scene.
    pub fn expand_scene(&self, scene: &Scene, options: &Options) -> Result<Outlines, Error> {
        check_tolerance(options.tolerance)?;
        let enc = &scene.encoding;
        let target = self.devices.target(options.backend, enc)?;
        let t = Instant::now();
        let soup = target.expand(enc, options.tolerance)?;
        let took = t.elapsed();
        let mut outlines = Outlines::new(
            enc,
            &soup,
            options.tolerance,
            target.name(),
            target.adapter(),
            took,
        )?;
        outlines.warnings = scene.warnings.clone();
        Ok(outlines)
    }
}

/// A tolerance the stroker accepts, checked before any device is touched.
fn check_tolerance(tol: f32) -> Result<(), Error> {
    if tol.is_finite() && tol > 0.0 {
        Ok(())
    } else {
        Err(Error::Options(format!(
            "tolerance {tol} is not a finite number above 0"
        )))
    }
}

/// The renderer the free functions share, so that a process creates each
/// device once.
fn shared() -> &'static Renderer {
    static SHARED: OnceLock<Renderer> = OnceLock::new();
    SHARED.get_or_init(Renderer::new)
}

/// Renders SVG bytes (or gzip-compressed SVGZ) as `options` say.
pub fn render_svg(data: &[u8], options: &Options) -> Result<Image, Error> {
    shared().render_svg(data, options)
}

/// Renders a usvg tree as `options` say (its parse options are the
/// caller's; `options`' font and resource fields are not used).
pub fn render_tree(tree: &usvg::Tree, options: &Options) -> Result<Image, Error> {
    shared().render_tree(tree, options)
}

/// The outlines of SVG bytes: see [`Renderer::expand_svg`].
pub fn expand_svg(data: &[u8], options: &Options) -> Result<Outlines, Error> {
    shared().expand_svg(data, options)
}
