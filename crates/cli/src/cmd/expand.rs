//! `strokex expand IN.svg -o OUT.json|OUT.svg`: stroke expansion only, the
//! outlines written as JSON or SVG.
//!
//! STUB: the stroke expansion command is filled in with the stroke crate.
//! For now it validates its arguments, loads and encodes the input (so
//! input errors are real), then reports that it is not available (exit 1)
//! without creating the output.

use std::path::{Path, PathBuf};

use anyhow::{anyhow, Result};
use clap::Args;

use crate::args::{parse_tolerance, Backend, SizeArgs, DEFAULT_TOLERANCE};
use crate::context::Context;

#[derive(Debug, Args)]
pub struct ExpandArgs {
    /// Input SVG file.
    pub input: PathBuf,
    /// Output file: `.json` (outlines as data) or `.svg` (outlines drawn).
    #[arg(short, long, value_name = "OUT")]
    pub output: PathBuf,
    #[command(flatten)]
    pub size: SizeArgs,
    /// Flattening tolerance in device pixels (finite, > 0).
    #[arg(long, value_name = "PX", default_value_t = DEFAULT_TOLERANCE, value_parser = parse_tolerance, allow_negative_numbers = true)]
    pub tolerance: f32,
    #[arg(long, value_enum, default_value_t = Backend::Auto)]
    pub backend: Backend,
}

/// What `-o` asks for, from its extension.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ExpandFormat {
    Json,
    Svg,
}

impl ExpandFormat {
    pub fn from_path(p: &Path) -> Result<ExpandFormat> {
        match p
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase)
            .as_deref()
        {
            Some("json") => Ok(ExpandFormat::Json),
            Some("svg") => Ok(ExpandFormat::Svg),
            _ => Err(anyhow!("{}: output must end in .json or .svg", p.display())),
        }
    }
}

pub fn run(args: &ExpandArgs, ctx: &Context) -> Result<()> {
    let format = ExpandFormat::from_path(&args.output)?;
    crate::output::check_output_path(&args.output)?;
    let scene = crate::load::load_scene(&args.input, &args.size, ctx)?;
    ctx.note(format_args!(
        "expand: {format:?} output, tolerance {} px, backend {:?}",
        args.tolerance, args.backend
    ));
    Err(anyhow!(
        "{}: expand is not available yet (it lands with stroke expansion); \
         the SVG was parsed and encoded ({} paths) and {} was not written",
        scene.path.display(),
        scene.encoding.n_paths(),
        args.output.display()
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn format_from_extension() {
        assert_eq!(
            ExpandFormat::from_path(Path::new("a.json")).unwrap(),
            ExpandFormat::Json
        );
        assert_eq!(
            ExpandFormat::from_path(Path::new("a.SVG")).unwrap(),
            ExpandFormat::Svg
        );
        assert!(ExpandFormat::from_path(Path::new("a.png")).is_err());
        assert!(ExpandFormat::from_path(Path::new("noext")).is_err());
    }
}
