//! `strokex expand IN.svg -o OUT.json|OUT.svg`: stroke expansion only, the
//! outlines written as JSON or SVG ([`strokex::Outlines`] has the formats).
//!
//! The scene is encoded at the output size with no raster limit and nothing
//! culled (outlines are geometry: `--max-pixels` is for `render`), then
//! expanded by the backend's stroke kernels (`--backend`: the GPU kernels
//! or their CPU twin) into a line soup in output pixels. Both backends
//! write the same format; `--backend gpu` without an adapter is an error,
//! never a silent fallback. One warning line names what the parser warned
//! about and what the outlines leave out (group opacity, clips, masks, …).
//! The output is written atomically.

use anyhow::{Context as _, Result};

use crate::cli::args::{ExpandArgs, ExpandFormat};
use crate::cli::context::Context;
use crate::cli::pipeline::{note_auto_choice, read_input, renderer, shown, warning_line};

pub fn run(args: &ExpandArgs, ctx: &Context) -> Result<()> {
    let format = ExpandFormat::from_path(&args.output)?;
    crate::cli::output::check_output_path(&args.output)?;
    let input = shown(&args.input);
    let options = args.options().with_context(|| input.clone())?;
    let renderer = renderer(args.backend.into(), ctx)
        .with_context(|| format!("{input}: {} was not written", args.output.display()))?;
    let data = read_input(&args.input).with_context(|| input.clone())?;
    let scene = renderer
        .encode_outline_svg(&data, &options)
        .with_context(|| input.clone())?;
    let outlines = renderer
        .expand_scene(&scene, &options)
        .with_context(|| input.clone())?;
    note_auto_choice(
        &renderer,
        options.backend,
        scene.encoding.path_tags.len(),
        outlines.adapter.as_deref(),
        ctx,
    );
    let mut warnings: Vec<String> = warning_line(&input, &outlines.warnings)
        .into_iter()
        .collect();
    // Text left out for want of a font is named by its own warning.
    let no_font = outlines
        .warnings
        .iter()
        .any(|w| matches!(w, strokex::Warning::NoFont { .. }));
    let dropped: Vec<&str> = outlines
        .dropped
        .iter()
        .copied()
        .filter(|d| !(no_font && *d == "text"))
        .collect();
    if !dropped.is_empty() {
        let dropped = format!("the outlines leave out: {}", dropped.join(", "));
        match warnings.first_mut() {
            Some(w) => *w = format!("{w}; {dropped}"),
            None => warnings.push(format!("{input}: {dropped}")),
        }
    }
    for w in warnings {
        ctx.warn(w);
    }
    ctx.note(format_args!(
        "expanded {} paths into {} lines in {:.1?} (tolerance {} px)",
        outlines.paths.len(),
        outlines.n_lines(),
        outlines.took,
        args.tolerance
    ));
    let bytes = match format {
        ExpandFormat::Json => outlines.to_json().into_bytes(),
        ExpandFormat::Svg => {
            let svg = outlines.to_svg();
            if svg.open_lines > 0 {
                ctx.warn(format_args!(
                    "{input}: {} of {} lines do not chain into closed outlines; \
                     they are written as open subpaths",
                    svg.open_lines,
                    outlines.n_lines()
                ));
            }
            svg.text.into_bytes()
        }
    };
    crate::cli::output::write_atomic(&args.output, &bytes)?;
    ctx.note(format_args!("wrote {}", args.output.display()));
    Ok(())
}
