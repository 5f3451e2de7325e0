//! Output paths and stdout.
//!
//! Output files are checked before any work so that a typo in the output
//! path fails fast with a clear message. Stdout writes go through
//! [`print`], which treats a closed pipe (`strokex info x.svg | head`) as a
//! normal end instead of panicking like `println!`.

use std::io::Write;
use std::path::Path;

use anyhow::{anyhow, Context as _, Result};

/// Check that `out` could be created: its directory exists and is a
/// directory, and `out` is not itself a directory. Errors name `out`.
pub fn check_output_path(out: &Path) -> Result<()> {
    let shown = out.display().to_string();
    check_inner(out).with_context(|| shown)
}

fn check_inner(out: &Path) -> Result<()> {
    if out.as_os_str().is_empty() {
        return Err(anyhow!("empty output path"));
    }
    if out.is_dir() {
        return Err(anyhow!("output is a directory"));
    }
    let parent = match out.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    match std::fs::metadata(parent) {
        Ok(m) if m.is_dir() => Ok(()),
        Ok(_) => Err(anyhow!(
            "cannot create the output: {} is not a directory",
            parent.display()
        )),
        Err(e) => Err(anyhow!(
            "cannot create the output: directory {}: {e}",
            parent.display()
        )),
    }
}

/// Write `text` to stdout. A broken pipe ends quietly.
pub fn print(text: &str) -> Result<()> {
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
        Err(e) => Err(anyhow!("writing to stdout: {e}")),
    }
}
