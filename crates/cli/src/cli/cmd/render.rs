//! `strokex render IN.svg OUT.png` (`-` for standard input or output), and
//! `strokex render --query-all IN.svg`, `strokex render --list-fonts`.
//!
//! Checks the output path (and, with `--expect`, that it is not the golden:
//! [`crate::cli::golden`]), then renders the SVG with the library
//! ([`strokex::Renderer`]: strokes expanded and rasterized on the GPU or by
//! the CPU twins) and writes an un-premultiplied RGBA8 PNG atomically
//! ([`crate::cli::pipeline`]): the same input and backend give the same
//! bytes on every run.
//!
//! `--backend gpu` never falls back to the CPU: without an adapter it is an
//! error. What was not drawn as the file asks (features not drawn yet, text
//! with no matching font, images not loaded, unknown elements) is named
//! once per file in a warning, unless `--quiet`.

use std::path::Path;
use std::process::ExitCode;

use anyhow::{Context as _, Result};

use crate::cli::args::{is_stdio, RenderArgs};
use crate::cli::context::Context;
use crate::cli::pipeline::{read_input, render_input, renderer, shown, write_output};

pub fn run(args: &RenderArgs, input: &Path, output: &Path, ctx: &Context) -> Result<ExitCode> {
    let check = match &args.expect {
        Some(golden) => Some(crate::cli::golden::prepare(
            golden,
            output,
            &args.thresholds,
            args.update_golden(),
        )?),
        None => None,
    };
    if !is_stdio(output) {
        crate::cli::output::check_output_path(output)?;
    }
    let renderer = renderer(args.opts.backend.into(), ctx)
        .with_context(|| format!("{}: {} was not written", shown(input), output.display()))?;
    let (image, warning) = render_input(input, &args.opts, ctx, &renderer)?;
    if let Some(w) = warning {
        ctx.warn(w);
    }
    let png = image.to_png();
    write_output(output, &png, ctx)?;
    match check {
        None => Ok(ExitCode::SUCCESS),
        Some(check) => check.finish(&image, &png, output, &args.thresholds),
    }
}

/// `--query-all IN.svg`: `id,x,y,w,h` per element with an id (resvg's
/// format); an error when there is none.
pub fn query_all(args: &RenderArgs, input: &Path) -> Result<ExitCode> {
    let shown = shown(input);
    let data = read_input(input).with_context(|| shown.clone())?;
    let options = args
        .opts
        .svg
        .options_for(input)
        .with_context(|| shown.clone())?;
    let tree = strokex::parse_svg(&data, &options).with_context(|| shown.clone())?;
    let boxes = strokex::query::element_boxes(&tree);
    if boxes.is_empty() {
        return Err(anyhow::anyhow!("no element has an id")).context(shown);
    }
    let mut text = String::new();
    for line in boxes.iter().filter_map(|b| b.line()) {
        text.push_str(&line);
        text.push('\n');
    }
    crate::cli::output::print(&text)?;
    Ok(ExitCode::SUCCESS)
}

/// `--list-fonts`: the generic families and the faces loaded.
pub fn list_fonts(args: &RenderArgs) -> Result<ExitCode> {
    let fonts = args.opts.svg.fonts.options()?;
    crate::cli::output::print(&crate::cli::args::fonts::list(&fonts))?;
    Ok(ExitCode::SUCCESS)
}
