//! Output paths and stdout.
//!
//! Output files are checked before any work so that a typo in the output
//! path fails fast with a clear message. Stdout writes go through
//! [`print`], which treats a closed pipe (`strokex info x.svg | head`) as a
//! normal end instead of panicking like `println!`.
//!
//! Output files are written with [`write_atomic`]: the bytes go to a
//! temporary file in the output's directory, which is then renamed over the
//! output, so a failed or interrupted run never leaves a half-written file
//! under the output's name. The file is not synced to disk first: a rename
//! is what keeps outputs whole when the process dies, and an `fsync` per
//! file made batches wait on the disk for every PNG (BENCHMARKS.md, batch
//! conversion). After a power loss the latest outputs may be missing or
//! empty, as with any program that leaves writing back to the OS.

use std::ffi::OsString;
use std::io::Write;
use std::path::{Path, PathBuf};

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
    let parent = parent_dir(out);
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

/// The directory `out` goes in (`.` for a bare file name).
fn parent_dir(out: &Path) -> &Path {
    match out.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    }
}

/// The temporary file [`write_atomic`] writes before renaming it to `out`:
/// `.NAME.tmp-PID` in the same directory (same file system, so the rename
/// is atomic; hidden, and unique per process).
pub fn temp_path(out: &Path) -> Result<PathBuf> {
    let name = out
        .file_name()
        .ok_or_else(|| anyhow!("the output path has no file name"))?;
    let mut tmp = OsString::from(".");
    tmp.push(name);
    tmp.push(format!(".tmp-{}", std::process::id()));
    Ok(parent_dir(out).join(tmp))
}

/// Write `bytes` to `out` atomically: to [`temp_path`] first, then renamed
/// over `out`. On any error the temporary file is removed and `out` is left
/// as it was. Errors name `out`.
pub fn write_atomic(out: &Path, bytes: &[u8]) -> Result<()> {
    let shown = out.display().to_string();
    write_atomic_inner(out, bytes).with_context(|| shown)
}

fn write_atomic_inner(out: &Path, bytes: &[u8]) -> Result<()> {
    let tmp = temp_path(out)?;
    let written = (|| -> std::io::Result<()> {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        drop(f);
        std::fs::rename(&tmp, out)
    })();
    written.map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        anyhow!("cannot write the output: {e}")
    })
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

#[cfg(test)]
mod tests {
    use super::*;

    fn temp_dir(tag: &str) -> PathBuf {
        let d =
            std::env::temp_dir().join(format!("strokex-output-test-{tag}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    fn entries(d: &Path) -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(d)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }

    #[test]
    fn temp_path_is_hidden_next_to_the_output() {
        let t = temp_path(Path::new("dir/out.png")).unwrap();
        assert_eq!(
            t,
            Path::new("dir").join(format!(".out.png.tmp-{}", std::process::id()))
        );
        let t = temp_path(Path::new("out.json")).unwrap();
        assert_eq!(t.parent(), Some(Path::new(".")));
        assert!(temp_path(Path::new("/")).is_err());
    }

    #[test]
    fn write_atomic_writes_and_replaces_leaving_no_temp_file() {
        let d = temp_dir("ok");
        let out = d.join("out.json");
        write_atomic(&out, b"first").unwrap();
        assert_eq!(std::fs::read(&out).unwrap(), b"first");
        write_atomic(&out, b"second").unwrap();
        assert_eq!(std::fs::read(&out).unwrap(), b"second");
        assert_eq!(entries(&d), vec!["out.json".to_string()]);
        std::fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn write_atomic_failure_removes_the_temp_file() {
        let d = temp_dir("fail");
        // A directory where the output should go: the rename fails after
        // the temp file was written.
        let out = d.join("out.png");
        std::fs::create_dir(&out).unwrap();
        std::fs::write(out.join("keep"), b"x").unwrap();
        let e = write_atomic(&out, b"data").unwrap_err();
        let msg = format!("{e:#}");
        assert!(msg.starts_with(&out.display().to_string()), "{msg}");
        assert!(msg.contains("cannot write the output"), "{msg}");
        assert_eq!(entries(&d), vec!["out.png".to_string()]);
        assert!(out.is_dir());
        // A missing directory: the temp file cannot even be created.
        let e = write_atomic(&d.join("missing/out.png"), b"data").unwrap_err();
        assert!(format!("{e:#}").contains("missing/out.png"), "{e:#}");
        std::fs::remove_dir_all(&d).unwrap();
    }
}
