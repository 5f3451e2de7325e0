//! `strokex render IN.svg OUT.png`.
//!
//! Checks the output path, then renders the SVG with the library
//! ([`strokex::Renderer`]: strokes expanded and rasterized on the GPU or by
//! the CPU twins) and writes an un-premultiplied RGBA8 PNG atomically
//! ([`crate::cli::pipeline::render_file`]): the same input and backend give
//! the same bytes on every run.
//!
//! `--backend gpu` never falls back to the CPU: without an adapter it is an
//! error. Scene features the renderer does not draw (masks, filters,
//! patterns, ...) are named once per file in a warning, unless `--quiet`.

use std::path::Path;
use std::process::ExitCode;

use anyhow::{anyhow, Context as _, Result};

use crate::cli::args::RenderArgs;
use crate::cli::context::Context;
use crate::cli::pipeline::{render_file, renderer};

pub fn run(args: &RenderArgs, input: &Path, output: &Path, ctx: &Context) -> Result<ExitCode> {
    if let Some(expected) = &args.expect {
        // Fail fast on a missing reference, before any work.
        if !expected.is_file() {
            return Err(anyhow!("cannot read: no such file"))
                .context(expected.display().to_string());
        }
    }
    let renderer = renderer(args.opts.backend.into(), ctx)
        .with_context(|| format!("{}: {} was not written", input.display(), output.display()))?;
    if let Some(warning) = render_file(input, output, &args.opts, ctx, &renderer)? {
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
