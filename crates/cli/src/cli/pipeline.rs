//! One file rendered and written: the one code path of single-file and
//! batch rendering, so both give the same bytes. The library renders
//! ([`strokex::Renderer`]); this reads the input (a file, or standard input
//! for `-`), prints the `-v` notes, words the warnings, and writes the PNG
//! atomically ([`crate::cli::output::write_atomic`]) or to standard output.

use std::path::Path;
use std::sync::atomic::{AtomicBool, Ordering};

use anyhow::{anyhow, Context as _, Result};
use strokex::{Backend, Image, Renderer, AUTO_GPU_MIN_SEGMENTS};

use crate::cli::args::{is_stdio, RenderOptions};
use crate::cli::context::Context;

/// How an input is named in messages: its path, or `<stdin>`.
pub fn shown(path: &Path) -> String {
    if is_stdio(path) {
        "<stdin>".to_string()
    } else {
        path.display().to_string()
    }
}

/// The warnings of one file as one line, `FILE: w1; w2`, or `None`.
pub fn warning_line(shown: &str, warnings: &[strokex::Warning]) -> Option<String> {
    (!warnings.is_empty()).then(|| {
        let all: Vec<String> = warnings.iter().map(|w| w.to_string()).collect();
        format!("{shown}: {}", all.join("; "))
    })
}

/// The bytes of an input file, or of standard input for `-`. Errors name
/// no file (the caller adds it).
pub fn read_input(path: &Path) -> Result<Vec<u8>> {
    if is_stdio(path) {
        let mut buf = Vec::new();
        std::io::Read::read_to_end(&mut std::io::stdin().lock(), &mut buf)
            .map_err(|e| anyhow!("cannot read standard input: {e}"))?;
        return Ok(buf);
    }
    if path.is_dir() {
        return Err(anyhow!("is a directory, not an SVG file"));
    }
    std::fs::read(path).map_err(|e| anyhow!("cannot read: {e}"))
}

/// The renderer for `backend`, with its device made ready (so that `gpu`
/// without an adapter fails before any work), and the `-v` note that says
/// what runs.
pub fn renderer(backend: Backend, ctx: &Context) -> Result<Renderer> {
    let r = Renderer::new();
    match backend {
        Backend::Auto => ctx.note(format_args!(
            "backend: auto: the CPU twin for scenes under {AUTO_GPU_MIN_SEGMENTS} segments, \
             a hardware GPU (probed when first needed) for larger ones, \
             which also rasterizes them"
        )),
        Backend::Gpu => {
            // `prepare` fails for `gpu` without an adapter, so one is named.
            let adapter = r.prepare(backend)?.unwrap_or_default();
            ctx.note(format_args!(
                "backend: GPU stroke expansion and rasterizing on {adapter}"
            ));
        }
        Backend::Cpu => ctx.note("backend: CPU twin (--backend cpu)"),
    }
    Ok(r)
}

/// Notes, once per process, what `auto` chose the first time a scene was
/// large enough to look for a GPU.
pub fn note_auto_choice(
    renderer: &Renderer,
    backend: Backend,
    segments: usize,
    adapter: Option<&str>,
    ctx: &Context,
) {
    static NOTED: AtomicBool = AtomicBool::new(false);
    if backend != Backend::Auto || segments < AUTO_GPU_MIN_SEGMENTS {
        return;
    }
    if NOTED.swap(true, Ordering::Relaxed) {
        return;
    }
    match adapter {
        Some(a) => ctx.note(format_args!(
            "backend: auto: GPU stroke expansion and rasterizing on {a} for scenes of \
             {AUTO_GPU_MIN_SEGMENTS} segments or more"
        )),
        None => ctx.note(format_args!(
            "backend: auto: CPU twin for every scene ({})",
            renderer.cpu_reason(backend).unwrap_or_default()
        )),
    }
}

/// The `-v` notes of one render.
fn note_render(image: &Image, tol: f32, ctx: &Context) {
    let s = image.stats();
    if s.fonts_loaded > 0 {
        ctx.note(format_args!(
            "loaded {} system font faces in {:.0?}",
            s.fonts_loaded, s.font_load
        ));
    }
    ctx.note(format_args!("parsed in {:.1?}", s.parse));
    ctx.note(format_args!(
        "encoded {} paths, {} segments in {:.1?}; output {}x{} px",
        s.paths,
        s.segments,
        s.encode,
        image.width(),
        image.height()
    ));
    ctx.note(format_args!("tolerance {tol} px"));
    ctx.note(format_args!(
        "expanded {} paths into {} lines in {:.1?} ({})",
        s.paths, s.lines, s.expand, s.expand_backend
    ));
    let o = &s.offscreen;
    if o.filter_layers + o.pattern_tiles > 0 {
        ctx.note(format_args!(
            "offscreen: {} filtered group layer(s) and {} pattern tile(s), {} px, drawn and \
             filtered on the CPU twins in {:.1?}",
            o.filter_layers, o.pattern_tiles, o.pixels, o.took
        ));
    }
    ctx.note(format_args!(
        "rasterized {}x{} px in {:.1?} ({})",
        image.width(),
        image.height(),
        s.raster,
        s.raster_backend
    ));
}

/// Renders `input` (warnings worded for the caller to print: "FILE: not
/// drawn yet: …"). Errors name the input.
pub fn render_input(
    input: &Path,
    opts: &RenderOptions,
    ctx: &Context,
    renderer: &Renderer,
) -> Result<(Image, Option<String>)> {
    let shown = shown(input);
    let data = read_input(input).with_context(|| shown.clone())?;
    let options = opts.options_for(input).with_context(|| shown.clone())?;
    let image = renderer
        .render_svg(&data, &options)
        .with_context(|| shown.clone())?;
    note_render(&image, options.tolerance, ctx);
    let s = image.stats();
    note_auto_choice(
        renderer,
        options.backend,
        s.segments,
        s.adapter.as_deref(),
        ctx,
    );
    let warning = warning_line(&shown, image.warnings());
    Ok((image, warning))
}

/// Writes a PNG to `output` atomically, or to standard output for `-`.
pub fn write_output(output: &Path, png: &[u8], ctx: &Context) -> Result<()> {
    if is_stdio(output) {
        use std::io::Write as _;
        let mut out = std::io::stdout().lock();
        return out
            .write_all(png)
            .and_then(|()| out.flush())
            .map_err(|e| anyhow!("writing the PNG to standard output: {e}"));
    }
    crate::cli::output::write_atomic(output, png)?;
    ctx.note(format_args!("wrote {}", output.display()));
    Ok(())
}

/// Renders `input` to `output` and writes the PNG. Returns the warnings'
/// text, if any, for the caller to print. Errors name the input (or the
/// output, for writing errors).
pub fn render_file(
    input: &Path,
    output: &Path,
    opts: &RenderOptions,
    ctx: &Context,
    renderer: &Renderer,
) -> Result<Option<String>> {
    if !is_stdio(output) {
        crate::cli::output::check_output_path(output)?;
    }
    let (image, warning) = render_input(input, opts, ctx, renderer)?;
    write_output(output, &image.to_png(), ctx)?;
    Ok(warning)
}
