//! Runs one filter's primitives over a layer (Filter Effects 1, §9–§10:
//! filter region, primitive subregions, named results).
//!
//! The geometry follows resvg 0.50, whose renders are the suite's
//! references:
//!
//! - The filter region is the filter's user-space rectangle mapped by the
//!   layer transform, floored at its origin with its size rounded up
//!   ([`IntRect::from_rect_size_ceil`]), then cut to the layer. All
//!   intermediate images have that size; pixels outside it are never
//!   touched.
//! - Each primitive's subregion is computed the same way; a result is
//!   cleared outside its subregion. feOffset is the exception: it is not
//!   clipped, and when its input is a named result it inherits that
//!   result's subregion (which feTile then repeats).
//! - An input that names no earlier result (usvg already maps those to the
//!   previous result or SourceGraphic) reads SourceGraphic.
//! - The last primitive's result, in sRGB, replaces the layer inside the
//!   region; the layer is transparent outside it.
//!
//! A result is dropped after the last primitive that reads it, so a long
//! chain keeps only the images it still needs.

use std::collections::BTreeMap;
use std::sync::Arc;

use usvg::filter::{ColorInterpolation, Filter, Input, Kind, Primitive};
use usvg::Transform;

use crate::fe;
use crate::image::Image;
use crate::limits::{Limits, Problem};
use crate::pixmap::{byte_len, try_zeroed, Pixmap};
use crate::rect::IntRect;
use crate::{cost, GroupRenderer};

/// Work units spent so far by one [`crate::apply`] call, across its filters.
#[derive(Debug, Default)]
pub(crate) struct Budget {
    pub spent: u64,
}

/// What every primitive of one filter run sees.
pub(crate) struct Ctx<'a> {
    /// Region size in pixels.
    pub w: u32,
    pub h: u32,
    /// User space to region pixels.
    pub ts: Transform,
    pub renderer: &'a dyn GroupRenderer,
    source: Arc<Vec<u8>>,
    source_alpha: Option<Arc<Vec<u8>>>,
}

impl Ctx<'_> {
    pub fn full(&self) -> IntRect {
        IntRect {
            x: 0,
            y: 0,
            width: self.w,
            height: self.h,
        }
    }

    pub fn len(&self) -> usize {
        self.w as usize * self.h as usize * 4
    }

    /// A transparent region-sized buffer.
    pub fn zeroed(&self) -> Result<Vec<u8>, Problem> {
        try_zeroed(self.len()).ok_or(Problem::AllocationFailed {
            bytes: self.len() as u64,
        })
    }
}

/// The results so far, by index, and the latest index of each name.
#[derive(Default)]
struct Results {
    images: Vec<Option<Image>>,
    latest: BTreeMap<String, usize>,
}

impl Results {
    fn push(&mut self, name: &str, image: Image) {
        self.latest.insert(name.to_string(), self.images.len());
        self.images.push(Some(image));
    }

    /// The latest result called `name`, when it is still alive.
    fn find(&self, name: &str) -> Option<&Image> {
        let &i = self.latest.get(name)?;
        self.images[i].as_ref()
    }
}

/// Applies `filter` to `layer` with `ts` (user space to layer pixels).
/// On success the layer holds the result; on failure it is untouched and
/// the caller clears it.
pub(crate) fn run(
    filter: &Filter,
    ts: Transform,
    layer: &mut Pixmap,
    renderer: &dyn GroupRenderer,
    limits: &Limits,
    budget: &mut Budget,
) -> Result<(), Problem> {
    if !transform_is_finite(&ts) {
        return Err(Problem::InvalidTransform);
    }
    if byte_len(layer.width(), layer.height()) != Some(layer.data().len()) {
        return Err(Problem::BadSource);
    }
    let region = filter
        .rect()
        .transform(ts)
        .and_then(|r| IntRect::from_rect_size_ceil(r.to_rect()))
        .ok_or(Problem::InvalidRegion)?;
    let layer_rect =
        IntRect::from_xywh(0, 0, layer.width(), layer.height()).ok_or(Problem::BadSource)?;
    let region = region
        .intersect(&layer_rect)
        .ok_or(Problem::InvalidRegion)?;
    if region.area() > limits.max_image_pixels {
        return Err(Problem::ImageTooLarge {
            width: region.width,
            height: region.height,
            limit: limits.max_image_pixels,
        });
    }

    let source = crop(layer, region)?;
    let mut ctx = Ctx {
        w: region.width,
        h: region.height,
        ts: ts.post_translate(-region.x as f32, -region.y as f32),
        renderer,
        source: Arc::new(source),
        source_alpha: None,
    };

    let primitives = filter.primitives();
    let dies_after = death_schedule(primitives);
    let px = region.area();
    let mut results = Results::default();
    let mut live: u64 = 0;

    for (i, prim) in primitives.iter().enumerate() {
        let kind = prim.kind();
        if let Kind::ConvolveMatrix(c) = kind {
            let entries = c.matrix().columns() as u64 * c.matrix().rows() as u64;
            if entries > limits.max_kernel_entries {
                return Err(Problem::KernelTooLarge {
                    primitive: i,
                    entries,
                    limit: limits.max_kernel_entries,
                });
            }
        }
        let (sx, sy) = ctx.ts.get_scale();
        let work = px.saturating_mul(cost::per_pixel(kind, sx, sy));
        budget.spent = budget.spent.saturating_add(work);
        if budget.spent > limits.max_work {
            return Err(Problem::WorkLimit {
                primitive: i,
                kind: cost::name(kind),
                limit: limits.max_work,
            });
        }
        // The new result plus two temporaries besides the live results.
        if (live + 3).saturating_mul(px) > limits.max_live_pixels {
            return Err(Problem::MemoryLimit {
                primitive: i,
                limit: limits.max_live_pixels,
            });
        }

        let mut subregion = subregion(prim, &ctx)?;
        if let Kind::Offset(o) = kind {
            if let Input::Reference(name) = o.input() {
                if let Some(img) = results.find(name) {
                    subregion = img.region;
                }
            }
        }

        let mut result = primitive(prim, subregion, &mut ctx, &results)?;
        if !matches!(kind, Kind::Offset(_)) && subregion != ctx.full() {
            let space = result.space;
            let mut data = result.into_data();
            clear_outside(&mut data, ctx.w, ctx.h, subregion);
            result = Image::new(data, subregion, space);
        }
        result.region = subregion;
        results.push(prim.result(), result);
        live += 1;
        // Drop what no later primitive reads (the last result is the output).
        if i + 1 < primitives.len() {
            for &j in &dies_after[i] {
                if results.images[j].take().is_some() {
                    live -= 1;
                }
            }
        }
    }

    let out = results
        .images
        .pop()
        .flatten()
        .ok_or(Problem::InvalidRegion)?;
    let out = out.into_space(ColorInterpolation::SRGB);
    write_back(layer, region, &out.data);
    Ok(())
}

fn transform_is_finite(ts: &Transform) -> bool {
    [ts.sx, ts.ky, ts.kx, ts.sy, ts.tx, ts.ty]
        .iter()
        .all(|v| v.is_finite())
}

/// For each primitive i, the results no primitive after i reads: a name
/// read by primitive j means the latest result of that name before j. A
/// result nobody reads dies right after it is made.
fn death_schedule(primitives: &[Primitive]) -> Vec<Vec<usize>> {
    let mut last: Vec<usize> = (0..primitives.len()).collect();
    let mut latest: BTreeMap<&str, usize> = BTreeMap::new();
    for (j, p) in primitives.iter().enumerate() {
        for input in inputs(p.kind()) {
            if let Input::Reference(name) = input {
                if let Some(&i) = latest.get(name.as_str()) {
                    last[i] = j;
                }
            }
        }
        latest.insert(p.result(), j);
    }
    let mut dies = vec![Vec::new(); primitives.len()];
    for (i, &l) in last.iter().enumerate() {
        dies[l].push(i);
    }
    dies
}

/// The inputs a primitive reads.
fn inputs(kind: &Kind) -> Vec<&Input> {
    match kind {
        Kind::Blend(fe) => vec![fe.input1(), fe.input2()],
        Kind::Composite(fe) => vec![fe.input1(), fe.input2()],
        Kind::DisplacementMap(fe) => vec![fe.input1(), fe.input2()],
        Kind::Merge(fe) => fe.inputs().iter().collect(),
        Kind::ColorMatrix(fe) => vec![fe.input()],
        Kind::ComponentTransfer(fe) => vec![fe.input()],
        Kind::ConvolveMatrix(fe) => vec![fe.input()],
        Kind::DiffuseLighting(fe) => vec![fe.input()],
        Kind::SpecularLighting(fe) => vec![fe.input()],
        Kind::DropShadow(fe) => vec![fe.input()],
        Kind::GaussianBlur(fe) => vec![fe.input()],
        Kind::Morphology(fe) => vec![fe.input()],
        Kind::Offset(fe) => vec![fe.input()],
        Kind::Tile(fe) => vec![fe.input()],
        Kind::Flood(_) | Kind::Image(_) | Kind::Turbulence(_) => Vec::new(),
    }
}

fn subregion(prim: &Primitive, ctx: &Ctx) -> Result<IntRect, Problem> {
    prim.rect()
        .transform(ctx.ts)
        .and_then(|r| IntRect::from_rect_size_ceil(r.to_rect()))
        .ok_or(Problem::InvalidRegion)
}

/// The region's pixels of the layer.
fn crop(layer: &Pixmap, region: IntRect) -> Result<Vec<u8>, Problem> {
    let lw = layer.width() as usize * 4;
    let rw = region.width as usize * 4;
    let mut out = try_zeroed(rw * region.height as usize).ok_or(Problem::AllocationFailed {
        bytes: (rw * region.height as usize) as u64,
    })?;
    let x0 = region.x as usize * 4;
    for (row, dst) in out.chunks_exact_mut(rw).enumerate() {
        let y = region.y as usize + row;
        dst.copy_from_slice(&layer.data()[y * lw + x0..y * lw + x0 + rw]);
    }
    Ok(out)
}

/// Clears the layer and copies `data` (region-sized) into the region.
fn write_back(layer: &mut Pixmap, region: IntRect, data: &[u8]) {
    let lw = layer.width() as usize * 4;
    let rw = region.width as usize * 4;
    let x0 = region.x as usize * 4;
    let buf = layer.data_mut();
    buf.fill(0);
    for (row, src) in data.chunks_exact(rw).enumerate() {
        let y = region.y as usize + row;
        buf[y * lw + x0..y * lw + x0 + rw].copy_from_slice(src);
    }
}

/// Makes every pixel outside `keep` (clipped to the image) transparent.
pub(crate) fn clear_outside(data: &mut [u8], w: u32, h: u32, keep: IntRect) {
    let full = IntRect {
        x: 0,
        y: 0,
        width: w,
        height: h,
    };
    let Some(k) = keep.intersect(&full) else {
        data.fill(0);
        return;
    };
    let row = w as usize * 4;
    for (y, line) in data.chunks_exact_mut(row).enumerate() {
        let y = y as i32;
        if y < k.y || y >= k.bottom() {
            line.fill(0);
        } else {
            line[..k.x as usize * 4].fill(0);
            line[k.right() as usize * 4..].fill(0);
        }
    }
}

/// The image an input names, shared where possible.
fn input(input: &Input, ctx: &mut Ctx, results: &Results) -> Result<Image, Problem> {
    match input {
        Input::SourceGraphic => Ok(Image {
            data: ctx.source.clone(),
            region: ctx.full(),
            space: ColorInterpolation::SRGB,
        }),
        Input::SourceAlpha => {
            if ctx.source_alpha.is_none() {
                let mut a = (*ctx.source).clone();
                for p in a.chunks_exact_mut(4) {
                    p[..3].fill(0);
                }
                ctx.source_alpha = Some(Arc::new(a));
            }
            Ok(Image {
                data: ctx.source_alpha.clone().unwrap_or_default(),
                region: ctx.full(),
                space: ColorInterpolation::SRGB,
            })
        }
        Input::Reference(name) => match results.find(name) {
            Some(img) => Ok(img.clone()),
            // usvg resolves unknown names; a name not found here reads
            // SourceGraphic, as resvg does.
            None => self::input(&Input::SourceGraphic, ctx, results),
        },
    }
}

/// Runs one primitive; the result is not yet clipped to its subregion.
fn primitive(
    prim: &Primitive,
    subregion: IntRect,
    ctx: &mut Ctx,
    results: &Results,
) -> Result<Image, Problem> {
    let cs = prim.color_interpolation();
    let full = ctx.full();
    let (w, h) = (ctx.w, ctx.h);
    let (sx, sy) = ctx.ts.get_scale();
    Ok(match prim.kind() {
        Kind::Blend(fe) => {
            let a = input(fe.input1(), ctx, results)?.into_space(cs);
            let b = input(fe.input2(), ctx, results)?.into_space(cs);
            let mut out = ctx.zeroed()?;
            fe::blend::apply(fe.mode(), &a.data, &b.data, &mut out);
            Image::new(out, full, cs)
        }
        Kind::Composite(fe) => {
            let a = input(fe.input1(), ctx, results)?.into_space(cs);
            let b = input(fe.input2(), ctx, results)?.into_space(cs);
            let mut out = ctx.zeroed()?;
            fe::composite::apply(fe.operator(), &a.data, &b.data, &mut out);
            Image::new(out, full, cs)
        }
        Kind::Merge(fe) => {
            let mut out = ctx.zeroed()?;
            for i in fe.inputs() {
                let img = input(i, ctx, results)?.into_space(cs);
                fe::composite::source_over_in_place(&img.data, &mut out);
            }
            Image::new(out, full, cs)
        }
        Kind::Flood(fe) => {
            let mut out = ctx.zeroed()?;
            fe::flood::fill(fe.color(), fe.opacity().get(), &mut out);
            Image::new(out, full, ColorInterpolation::SRGB)
        }
        Kind::ColorMatrix(fe) => {
            let mut data = input(fe.input(), ctx, results)?.into_space(cs).into_data();
            fe::color_matrix::apply(fe.kind(), &mut data);
            Image::new(data, full, cs)
        }
        Kind::ComponentTransfer(fe) => {
            let mut data = input(fe.input(), ctx, results)?.into_space(cs).into_data();
            fe::component_transfer::apply(fe, &mut data);
            Image::new(data, full, cs)
        }
        Kind::ConvolveMatrix(fe) => {
            let src = input(fe.input(), ctx, results)?.into_space(cs);
            let mut out = ctx.zeroed()?;
            fe::convolve::apply(fe, w, h, &src.data, &mut out);
            Image::new(out, full, cs)
        }
        Kind::Morphology(fe) => {
            let mut data = input(fe.input(), ctx, results)?.into_space(cs).into_data();
            let rx = fe.radius_x().get() * sx;
            let ry = fe.radius_y().get() * sy;
            fe::morphology::apply(fe.operator(), rx, ry, w, h, &mut data);
            Image::new(data, full, cs)
        }
        Kind::GaussianBlur(fe) => {
            let img = input(fe.input(), ctx, results)?;
            match fe::blur::Deviation::resolve(fe.std_dev_x().get(), fe.std_dev_y().get(), sx, sy) {
                // A zero deviation passes the input through (§15.17).
                None => img,
                Some(dev) => {
                    let mut data = img.into_space(cs).into_data();
                    fe::blur::apply(dev, w, h, &mut data)?;
                    Image::new(data, full, cs)
                }
            }
        }
        Kind::DropShadow(fe) => {
            let img = input(fe.input(), ctx, results)?.into_space(cs);
            let out = fe::drop_shadow::apply(fe, cs, sx, sy, w, h, &img.data)?;
            Image::new(out, full, cs)
        }
        Kind::Offset(fe) => {
            let img = input(fe.input(), ctx, results)?;
            let (dx, dy) = (fe.dx() * sx, fe.dy() * sy);
            match fe::offset::whole_pixels(dx, dy) {
                None => img,
                Some((dx, dy)) => {
                    let mut out = ctx.zeroed()?;
                    fe::offset::shift(&img.data, w, h, dx, dy, &mut out);
                    Image::new(out, full, img.space)
                }
            }
        }
        Kind::Tile(fe) => {
            let img = input(fe.input(), ctx, results)?;
            let mut out = ctx.zeroed()?;
            fe::tile::apply(&img.data, w, h, img.region, &mut out);
            Image::new(out, full, img.space)
        }
        Kind::Image(fe) => {
            let mut pix = Pixmap::new(w, h).ok_or(Problem::AllocationFailed {
                bytes: ctx.len() as u64,
            })?;
            let t = Transform::from_row(sx, 0.0, 0.0, sy, subregion.x as f32, subregion.y as f32);
            ctx.renderer.render(fe.root(), t, &mut pix);
            Image::new(pix.into_vec(), full, ColorInterpolation::SRGB)
        }
        Kind::Turbulence(fe) => {
            let mut out = ctx.zeroed()?;
            fe::turbulence::render(fe, ctx.ts, prim.rect(), subregion, w, h, &mut out);
            Image::new(out, full, cs)
        }
        Kind::DisplacementMap(fe) => {
            let src = input(fe.input1(), ctx, results)?.into_space(cs);
            let map = input(fe.input2(), ctx, results)?.into_space(cs);
            let mut out = ctx.zeroed()?;
            let scale = (fe.scale() * sx, fe.scale() * sy);
            fe::displacement::apply(fe, scale, w, h, &src.data, &map.data, &mut out);
            Image::new(out, full, cs)
        }
        Kind::DiffuseLighting(fe) => {
            let src = input(fe.input(), ctx, results)?;
            let mut out = ctx.zeroed()?;
            let light = fe::lighting::Light::new(fe.light_source(), ctx.ts);
            let surface = fe::lighting::Surface {
                scale: fe.surface_scale(),
                color: fe.lighting_color(),
                space: cs,
            };
            let model = fe::lighting::Model::Diffuse {
                kd: fe.diffuse_constant(),
            };
            fe::lighting::apply(&surface, model, &light, w, h, &src.data, &mut out);
            Image::new(out, full, cs)
        }
        Kind::SpecularLighting(fe) => {
            let src = input(fe.input(), ctx, results)?;
            let mut out = ctx.zeroed()?;
            let light = fe::lighting::Light::new(fe.light_source(), ctx.ts);
            let surface = fe::lighting::Surface {
                scale: fe.surface_scale(),
                color: fe.lighting_color(),
                space: cs,
            };
            let model = fe::lighting::Model::Specular {
                ks: fe.specular_constant(),
                exponent: fe.specular_exponent(),
            };
            fe::lighting::apply(&surface, model, &light, w, h, &src.data, &mut out);
            Image::new(out, full, cs)
        }
    })
}
