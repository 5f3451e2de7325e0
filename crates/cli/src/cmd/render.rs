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

use anyhow::{anyhow, Context as _, Result};
use image::ImageEncoder as _;

use crate::args::{Backend, RenderArgs};
use crate::context::Context;

pub fn run(args: &RenderArgs, ctx: &Context) -> Result<()> {
    crate::output::check_output_path(&args.output)?;
    let input = args.input.display().to_string();
    match args.backend {
        Backend::Gpu => {
            return Err(anyhow!(
                "--backend gpu: the GPU rasterizer is not available yet \
                 (use --backend cpu or auto); {} was not written",
                args.output.display()
            ))
            .context(input)
        }
        Backend::Cpu => ctx.note("backend: CPU twin (--backend cpu)"),
        Backend::Auto => {
            ctx.note("backend: CPU twin (--backend auto: the GPU rasterizer is not available yet)")
        }
    }
    let scene = crate::load::load_scene(&args.input, &args.size, ctx)?;
    let enc = &scene.encoding;
    let tol = args.tolerance;
    ctx.note(format_args!("tolerance {tol} px"));

    let t = std::time::Instant::now();
    let soup = strokex_stroke::expand_cpu(enc, tol)
        .map_err(|e| anyhow!("stroke expansion: {e}"))
        .with_context(|| input.clone())?;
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
        args.background,
    )
    .map_err(|e| anyhow!("rasterizing: {e}"))
    .with_context(|| input.clone())?;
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
    if !not_drawn.is_empty() {
        ctx.warn(format_args!(
            "{input}: not drawn yet: {}",
            not_drawn.into_iter().collect::<Vec<_>>().join(", ")
        ));
    }

    let png = encode_png(&rendered.image)
        .map_err(|e| anyhow!("encoding the PNG: {e}"))
        .with_context(|| args.output.display().to_string())?;
    crate::output::write_atomic(&args.output, &png)?;
    ctx.note(format_args!("wrote {}", args.output.display()));
    Ok(())
}

/// The image as an RGBA8 PNG (the raster crate's pixels are already
/// un-premultiplied). The encoder is deterministic.
fn encode_png(img: &strokex_raster::Image) -> Result<Vec<u8>> {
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
