//! `strokex render IN.svg OUT.png`.
//!
//! Checks the output path, loads and encodes the SVG, expands strokes with
//! the backend's stroke kernels ([`Expander`]: the GPU kernels or their CPU
//! twin), rasterizes where it expanded (the GPU rasterizer or its CPU twin,
//! `Expander::rasterize`) and writes an un-premultiplied RGBA8 PNG atomically
//! (`output::write_atomic`): the same input and backend give the same bytes
//! on every run.
//!
//! `--backend gpu` never falls back to the CPU: without an adapter it is an
//! error. Scene features the renderer does not draw (masks, filters,
//! patterns, ...) are named once per file in a warning, unless `--quiet`.

use std::collections::BTreeSet;
use std::path::Path;
use std::process::ExitCode;

use anyhow::{anyhow, Context as _, Result};
use image::ImageEncoder as _;

use crate::args::{RenderArgs, RenderOptions};
use crate::context::Context;
use crate::expander::Expander;

pub fn run(args: &RenderArgs, ctx: &Context) -> Result<ExitCode> {
    let Some((input, output)) = args.single() else {
        return super::batch::run(args, ctx);
    };
    if let Some(expected) = &args.expect {
        // Fail fast on a missing reference, before any work.
        if !expected.is_file() {
            return Err(anyhow!("cannot read: no such file"))
                .context(expected.display().to_string());
        }
    }
    let expander = Expander::select(args.opts.backend, ctx)
        .with_context(|| format!("{}: {} was not written", input.display(), output.display()))?;
    if let Some(warning) = render_file(input, output, &args.opts, ctx, &expander)? {
        ctx.warn(warning);
    }
    match &args.expect {
        None => Ok(ExitCode::SUCCESS),
        Some(expected) => {
            super::compare::compare_files(expected, output, &args.thresholds)?;
            Ok(ExitCode::SUCCESS)
        }
    }
}

/// Render `input` to `output` with `expander` and write the PNG
/// atomically: the one code path of single-file and batch rendering, so
/// both give the same bytes. Returns the "not drawn yet" warning, if any,
/// for the caller to print. Errors name the input (or the output, for
/// writing errors).
pub fn render_file(
    input: &Path,
    output: &Path,
    opts: &RenderOptions,
    ctx: &Context,
    expander: &Expander,
) -> Result<Option<String>> {
    crate::output::check_output_path(output)?;
    let shown = input.display().to_string();
    let scene = crate::load::load_scene(input, &opts.size, ctx)?;
    let enc = &scene.encoding;
    let tol = opts.tolerance;
    ctx.note(format_args!("tolerance {tol} px"));

    let t = std::time::Instant::now();
    let soup = expander
        .expand(enc, tol)
        .map_err(|e| anyhow!("stroke expansion: {e}"))
        .with_context(|| shown.clone())?;
    ctx.note(format_args!(
        "expanded {} paths into {} lines in {:.1?} ({})",
        enc.n_paths(),
        soup.lines.len(),
        t.elapsed(),
        expander.name_for(enc)
    ));

    let t = std::time::Instant::now();
    let (rendered, raster) = expander
        .rasterize(enc, &soup, tol, opts.background)
        .map_err(|e| anyhow!("rasterizing: {e}"))
        .with_context(|| shown.clone())?;
    ctx.note(format_args!(
        "rasterized {}x{} px in {:.1?} ({raster})",
        rendered.image.width,
        rendered.image.height,
        t.elapsed()
    ));

    // Every feature not drawn, named once for this file.
    let not_drawn: BTreeSet<&str> = rendered
        .warnings
        .iter()
        .chain(&enc.unsupported)
        .copied()
        .collect();
    let warning = (!not_drawn.is_empty()).then(|| {
        format!(
            "{shown}: not drawn yet: {}",
            not_drawn.into_iter().collect::<Vec<_>>().join(", ")
        )
    });

    let png = encode_png(&rendered.image)
        .map_err(|e| anyhow!("encoding the PNG: {e}"))
        .with_context(|| output.display().to_string())?;
    crate::output::write_atomic(output, &png)?;
    ctx.note(format_args!("wrote {}", output.display()));
    Ok(warning)
}

/// The image as an RGBA8 PNG (the raster crate's pixels are already
/// un-premultiplied). The encoder is deterministic.
pub fn encode_png(img: &strokex_raster::Image) -> Result<Vec<u8>> {
    let mut out = Vec::new();
    image::codecs::png::PngEncoder::new(&mut out).write_image(
        &img.rgba,
        img.width,
        img.height,
        image::ExtendedColorType::Rgba8,
    )?;
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn png_round_trips() {
        let img = strokex_raster::Image {
            width: 2,
            height: 1,
            rgba: vec![255, 0, 0, 255, 0, 0, 0, 0],
        };
        let png = encode_png(&img).unwrap();
        let back = image::load_from_memory(&png).unwrap().to_rgba8();
        assert_eq!((back.width(), back.height()), (2, 1));
        assert_eq!(back.as_raw(), &img.rgba);
    }
}
