//! `strokex render IN.svg OUT.png`.
//!
//! Checks the output path, loads and encodes the SVG, expands strokes with
//! the CPU twin of the stroke kernel (`strokex_stroke::expand_cpu`), then
//! rasterizes with the CPU rasterizer (`strokex_raster::render`) and writes
//! an un-premultiplied RGBA8 PNG atomically (`output::write_atomic`): the
//! same input gives the same bytes on every run.
//!
//! The GPU kernels are not written yet: `--backend auto` runs the CPU twin
//! (`-v` says so) and `--backend gpu` is an error, never a silent fallback
//! to the CPU. Scene features the renderer does not draw (masks, filters,
//! patterns, ...) are named once per file in a warning, unless `--quiet`.

use std::collections::BTreeSet;
use std::path::Path;
use std::process::ExitCode;

use anyhow::{anyhow, Context as _, Result};
use image::ImageEncoder as _;

use crate::args::{Backend, RenderArgs, RenderOptions};
use crate::context::Context;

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
    check_backend(args.opts.backend, Some(output)).context(input.display().to_string())?;
    note_backend(args.opts.backend, ctx);
    if let Some(warning) = render_file(input, output, &args.opts, ctx)? {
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

/// `--backend gpu` is an error (no GPU rasterizer yet), never a silent
/// fallback to the CPU. `output` is named as not written.
pub fn check_backend(backend: Backend, output: Option<&Path>) -> Result<()> {
    if backend == Backend::Gpu {
        let what = match output {
            Some(o) => format!("{} was not written", o.display()),
            None => "nothing was written".to_string(),
        };
        return Err(anyhow!(
            "--backend gpu: the GPU rasterizer is not available yet \
             (use --backend cpu or auto); {what}"
        ));
    }
    Ok(())
}

pub fn note_backend(backend: Backend, ctx: &Context) {
    match backend {
        Backend::Gpu => {}
        Backend::Cpu => ctx.note("backend: CPU twin (--backend cpu)"),
        Backend::Auto => {
            ctx.note("backend: CPU twin (--backend auto: the GPU rasterizer is not available yet)")
        }
    }
}

/// Render `input` to `output` with the CPU twin and write the PNG
/// atomically: the one code path of single-file and batch rendering, so
/// both give the same bytes. Returns the "not drawn yet" warning, if any,
/// for the caller to print. Errors name the input (or the output, for
/// writing errors).
pub fn render_file(
    input: &Path,
    output: &Path,
    opts: &RenderOptions,
    ctx: &Context,
) -> Result<Option<String>> {
    crate::output::check_output_path(output)?;
    let shown = input.display().to_string();
    check_backend(opts.backend, Some(output)).with_context(|| shown.clone())?;
    let scene = crate::load::load_scene(input, &opts.size, ctx)?;
    let enc = &scene.encoding;
    let tol = opts.tolerance;
    ctx.note(format_args!("tolerance {tol} px"));

    let t = std::time::Instant::now();
    let soup = strokex_stroke::expand_cpu(enc, tol)
        .map_err(|e| anyhow!("stroke expansion: {e}"))
        .with_context(|| shown.clone())?;
    ctx.note(format_args!(
        "expanded {} paths into {} lines in {:.1?}",
        enc.n_paths(),
        soup.lines.len(),
        t.elapsed()
    ));

    let t = std::time::Instant::now();
    let rendered = strokex_raster::render(
        enc,
        &soup,
        |e: &strokex_encode::Encoding| strokex_stroke::expand_cpu(e, tol),
        opts.background,
    )
    .map_err(|e| anyhow!("rasterizing: {e}"))
    .with_context(|| shown.clone())?;
    ctx.note(format_args!(
        "rasterized {}x{} px in {:.1?}",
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
