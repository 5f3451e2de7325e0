//! Font options, named as resvg names them, and their library form
//! ([`strokex::FontOptions`]).
//!
//! The generic families default to fontdb's choices, which are resvg's
//! (Times New Roman, Arial, Comic Sans MS, Impact, Courier New). Font files
//! and folders are checked before any rendering: a path that does not
//! exist is an error naming it (resvg warns and goes on, which renders
//! text in the wrong font or not at all).

use std::path::PathBuf;

use anyhow::{anyhow, Result};
use clap::Args;

use super::values::parse_font_size;

#[derive(Debug, Args, Clone, Default, PartialEq)]
pub struct FontArgs {
    /// The family for text that names none [default: Times New Roman].
    #[arg(long, value_name = "FAMILY", help_heading = "Fonts")]
    pub font_family: Option<String>,
    /// The size for text that gives none [default: 12].
    #[arg(long, value_name = "SIZE", value_parser = parse_font_size, help_heading = "Fonts")]
    pub font_size: Option<f32>,
    /// The family `serif` means [default: Times New Roman].
    #[arg(long, value_name = "FAMILY", help_heading = "Fonts")]
    pub serif_family: Option<String>,
    /// The family `sans-serif` means [default: Arial].
    #[arg(long, value_name = "FAMILY", help_heading = "Fonts")]
    pub sans_serif_family: Option<String>,
    /// The family `cursive` means [default: Comic Sans MS].
    #[arg(long, value_name = "FAMILY", help_heading = "Fonts")]
    pub cursive_family: Option<String>,
    /// The family `fantasy` means [default: Impact].
    #[arg(long, value_name = "FAMILY", help_heading = "Fonts")]
    pub fantasy_family: Option<String>,
    /// The family `monospace` means [default: Courier New].
    #[arg(long, value_name = "FAMILY", help_heading = "Fonts")]
    pub monospace_family: Option<String>,
    /// Load this font file (repeatable).
    #[arg(long, value_name = "PATH", help_heading = "Fonts")]
    pub use_font_file: Vec<PathBuf>,
    /// Load every font in this folder, recursively (repeatable).
    #[arg(long, value_name = "DIR", help_heading = "Fonts")]
    pub use_fonts_dir: Vec<PathBuf>,
    /// Do not load the system's fonts (give some with --use-font-file or
    /// --use-fonts-dir, or text is not drawn).
    #[arg(long, help_heading = "Fonts")]
    pub skip_system_fonts: bool,
}

impl FontArgs {
    /// The library's font options. Errors name a font file or folder that
    /// does not exist or is of the wrong kind.
    pub fn options(&self) -> Result<strokex::FontOptions> {
        for f in &self.use_font_file {
            if !f.is_file() {
                return Err(anyhow!(
                    "{}: --use-font-file: no such font file",
                    f.display()
                ));
            }
        }
        for d in &self.use_fonts_dir {
            if !d.is_dir() {
                return Err(anyhow!("{}: --use-fonts-dir: no such folder", d.display()));
            }
        }
        Ok(strokex::FontOptions {
            database: None,
            system_fonts: !self.skip_system_fonts,
            font_files: self.use_font_file.clone(),
            font_dirs: self.use_fonts_dir.clone(),
            default_family: self.font_family.clone(),
            default_size: self.font_size,
            serif: self.serif_family.clone(),
            sans_serif: self.sans_serif_family.clone(),
            cursive: self.cursive_family.clone(),
            fantasy: self.fantasy_family.clone(),
            monospace: self.monospace_family.clone(),
        })
    }
}

/// `--list-fonts`: the generic families and every face loaded from a file,
/// one line each (`PATH: 'Family', index N, STYLE, weight W, STRETCH`).
pub fn list(fonts: &strokex::FontOptions) -> String {
    use std::fmt::Write as _;
    use strokex::usvg::fontdb::{Family, Source};
    let db = strokex::parse::font_database(fonts);
    let mut out = String::new();
    for (name, f) in [
        ("serif", Family::Serif),
        ("sans-serif", Family::SansSerif),
        ("cursive", Family::Cursive),
        ("fantasy", Family::Fantasy),
        ("monospace", Family::Monospace),
    ] {
        let _ = writeln!(out, "{name}: {}", db.family_name(&f));
    }
    let mut faces: Vec<String> = db
        .faces()
        .map(|face| {
            let source = match &face.source {
                Source::File(p) | Source::SharedFile(p, _) => p.display().to_string(),
                Source::Binary(_) => "(in memory)".to_string(),
            };
            let families: Vec<String> =
                face.families.iter().map(|f| format!("'{}'", f.0)).collect();
            format!(
                "{source}: {}, index {}, {:?}, weight {}, {:?}",
                families.join(", "),
                face.index,
                face.style,
                face.weight.0,
                face.stretch
            )
        })
        .collect();
    // fontdb's order depends on the order the folders were read in.
    faces.sort();
    for f in faces {
        let _ = writeln!(out, "{f}");
    }
    out
}
