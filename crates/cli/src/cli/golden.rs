//! `render IN.svg OUT.png --expect GOLDEN.png [--update]`: golden-image
//! tests that never destroy a golden.
//!
//! Before any work:
//! * OUT and GOLDEN may not be the same file, after resolving relative
//!   paths, `..` and symbolic links (also a link that points at the golden,
//!   and an OUT that does not exist yet in the golden's folder): refused,
//!   exit 2, nothing written. Rendering over the golden and then comparing
//!   it with itself would always pass.
//! * Without `--update`, a golden that exists but cannot be read or is not
//!   a PNG is trouble (exit 2).
//! * The diff image may not be either file (exit 2).
//!
//! Then OUT is written (always: a failing test leaves its output to look
//! at) and compared with GOLDEN in memory, as `strokex compare` would:
//!
//! | golden | without `--update` | with `--update` |
//! | --- | --- | --- |
//! | matches | exit 0, stale diff removed | "unchanged", exit 0 |
//! | differs | diff image written, exit 1 | "replaced", exit 0 |
//! | missing | "accept it with --update", exit 1 | "created", exit 0 |
//! | unreadable | exit 2 (before rendering) | "replaced", exit 0 |
//!
//! `STROKEX_UPDATE_GOLDEN=1` (or `true`, `yes`) is `--update`, for test
//! scripts run in bulk (as insta's `INSTA_UPDATE`). The golden is written
//! atomically with the bytes of OUT.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{anyhow, Context as _, Result};

use crate::cli::args::{is_stdio, CompareOptions};
use crate::cli::cmd::compare::{self, check_diff_path, read_image, remove_stale_diff, Rgba};
use crate::cli::exit::trouble;

/// What was found at the golden's path before rendering.
#[derive(Debug)]
pub enum Golden {
    Missing,
    Read(Rgba),
    /// Unreadable or not a PNG (only kept with `--update`): why.
    Broken(String),
}

/// A golden check, prepared before rendering.
#[derive(Debug)]
pub struct Check {
    pub golden: PathBuf,
    pub found: Golden,
    pub diff: PathBuf,
    pub update: bool,
}

/// The preflight checks (module docs); `output` is a path or `-`.
pub fn prepare(golden: &Path, output: &Path, t: &CompareOptions, update: bool) -> Result<Check> {
    if !is_stdio(output) && compare::same_file(output, golden) {
        return Err(trouble(anyhow!(
            "{} is the golden {}: refusing to render over it (nothing written); write the \
             output elsewhere, and --update replaces the golden when they differ",
            output.display(),
            golden.display()
        )));
    }
    // With the output on standard output, the diff goes next to the golden.
    let next_to = if is_stdio(output) { golden } else { output };
    let diff = compare::diff_path(t, next_to);
    let mut inputs = vec![golden];
    if !is_stdio(output) {
        inputs.push(output);
    }
    check_diff_path(&diff, &inputs)?;
    let found = if !golden.exists() && golden.symlink_metadata().is_err() {
        Golden::Missing
    } else {
        match read_image(golden) {
            Ok(img) => Golden::Read(img),
            Err(e) if update => Golden::Broken(format!("{e:#}")),
            Err(e) => return Err(e),
        }
    };
    Ok(Check {
        golden: golden.to_path_buf(),
        found,
        diff,
        update,
    })
}

impl Check {
    /// Compares the rendered image (already written to `output`) with the
    /// golden, and updates the golden if asked (module docs).
    pub fn finish(
        self,
        image: &strokex::Image,
        png: &[u8],
        output: &Path,
        t: &CompareOptions,
    ) -> Result<ExitCode> {
        let out_shown = if is_stdio(output) {
            "<stdout>".to_string()
        } else {
            output.display().to_string()
        };
        let g_shown = self.golden.display().to_string();
        let actual = Rgba {
            width: image.width(),
            height: image.height(),
            rgba: image.pixels().to_vec(),
        };
        let why = match &self.found {
            Golden::Missing if !self.update => {
                let copy = if is_stdio(output) {
                    String::new()
                } else {
                    format!(", or copy {out_shown} to {g_shown}")
                };
                return Err(anyhow!(
                    "no such golden image; the output is {out_shown}: accept it with --update \
                     (or STROKEX_UPDATE_GOLDEN=1){copy}"
                ))
                .context(g_shown);
            }
            Golden::Missing => "there was none".to_string(),
            Golden::Broken(e) => format!("it could not be compared: {e}"),
            Golden::Read(g) if !self.update => {
                let names = compare::Names {
                    expected: g_shown,
                    actual: out_shown,
                };
                compare::report(g, &actual, t, &names, &self.diff, is_stdio(output))?;
                return Ok(ExitCode::SUCCESS);
            }
            Golden::Read(g) => {
                if (g.width, g.height) != (actual.width, actual.height) {
                    format!("its size was {}x{}", g.width, g.height)
                } else {
                    let (_, stats) = compare::diff(g, &actual, t.channel_tolerance);
                    if stats.within(t) {
                        remove_stale_diff(&self.diff)?;
                        eprintln!("strokex: {g_shown}: unchanged (it matches {out_shown})");
                        return Ok(ExitCode::SUCCESS);
                    }
                    format!("it differed: {}", stats.summary())
                }
            }
        };
        crate::cli::output::write_atomic(&self.golden, png)?;
        remove_stale_diff(&self.diff)?;
        let verb = if matches!(self.found, Golden::Missing) {
            "created"
        } else {
            "replaced"
        };
        eprintln!("strokex: {g_shown}: {verb} from {out_shown} ({why})");
        Ok(ExitCode::SUCCESS)
    }
}
