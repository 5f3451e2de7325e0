//! `strokex render IN.svg OUT.png`.
//!
//! Rendering arrives with the rasterizer. Until then this command does
//! everything before it, so that bad input, a bad output path or a missing
//! GPU already fail with their real errors: it checks the output path,
//! loads and encodes the SVG, picks the backend, then reports that
//! rendering is not available and exits 1. It never falls back to another
//! renderer and never creates the output file.

use anyhow::{anyhow, Result};

use crate::args::RenderArgs;
use crate::context::Context;

pub fn run(args: &RenderArgs, ctx: &Context) -> Result<()> {
    crate::output::check_output_path(&args.output)?;
    let scene = crate::load::load_scene(&args.input, &args.size, ctx)?;
    super::warn_unsupported(&scene, ctx);
    let selection = strokex_gpu::select_backend(args.backend.into()).map_err(|e| {
        anyhow!("--backend {:?}: {e}", args.backend).context("choosing the backend")
    })?;
    match &selection {
        strokex_gpu::Selection::Gpu(gpu) => {
            ctx.note(format_args!("backend: GPU, {}", gpu.summary()))
        }
        strokex_gpu::Selection::Cpu { reason } => {
            ctx.note(format_args!("backend: CPU twin ({reason})"))
        }
    }
    ctx.note(format_args!("tolerance {} px", args.tolerance));
    Err(anyhow!(
        "{}: rendering is not available yet (it lands with the rasterizer); \
         the SVG was parsed and encoded ({} paths) and {} was not written",
        args.input.display(),
        scene.encoding.n_paths(),
        args.output.display()
    ))
}
