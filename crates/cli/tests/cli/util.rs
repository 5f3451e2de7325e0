//! Temp directories and running the binary.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::atomic::{AtomicUsize, Ordering};

/// A temp directory removed on drop. Unique per process and call, so tests
/// run in parallel without sharing files.
pub struct TempDir(PathBuf);

impl TempDir {
    pub fn new() -> TempDir {
        static N: AtomicUsize = AtomicUsize::new(0);
        let nanos = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map(|d| d.subsec_nanos())
            .unwrap_or(0);
        let dir = std::env::temp_dir().join(format!(
            "strokex-cli-test-{}-{}-{nanos}",
            std::process::id(),
            N.fetch_add(1, Ordering::Relaxed)
        ));
        std::fs::create_dir_all(&dir).unwrap();
        TempDir(dir)
    }

    pub fn path(&self) -> &Path {
        &self.0
    }

    /// Write `bytes` to `name` in this directory and return its path.
    pub fn write(&self, name: &str, bytes: impl AsRef<[u8]>) -> PathBuf {
        let p = self.0.join(name);
        std::fs::write(&p, bytes).unwrap();
        p
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// What a run of the binary produced.
pub struct Run {
    pub code: Option<i32>,
    pub stdout: String,
    pub stderr: String,
}

impl Run {
    fn from_output(o: Output) -> Run {
        Run {
            code: o.status.code(),
            stdout: String::from_utf8_lossy(&o.stdout).into_owned(),
            stderr: String::from_utf8_lossy(&o.stderr).into_owned(),
        }
    }

    /// Assert the exit code, showing both streams when it differs, and
    /// that nothing panicked.
    pub fn expect_code(&self, code: i32) -> &Run {
        assert_eq!(
            self.code,
            Some(code),
            "exit code\n--- stdout\n{}\n--- stderr\n{}",
            self.stdout,
            self.stderr
        );
        assert!(!self.stderr.contains("panicked"), "panic:\n{}", self.stderr);
        self
    }

    /// The stderr lines that strokex itself wrote (drivers may add their
    /// own noise, e.g. Mesa's XDG_RUNTIME_DIR complaint).
    pub fn strokex_lines(&self) -> Vec<&str> {
        self.stderr
            .lines()
            .filter(|l| {
                l.starts_with("strokex:")
                    || l.starts_with("error:") && !l.contains("XDG_RUNTIME_DIR")
            })
            .collect()
    }
}

/// Run `strokex` with `args` in `cwd`.
pub fn strokex_in(cwd: &Path, args: &[&str]) -> Run {
    let out = Command::new(env!("CARGO_BIN_EXE_strokex"))
        .args(args)
        .current_dir(cwd)
        .output()
        .expect("spawn strokex");
    Run::from_output(out)
}

/// A small valid SVG: one fill, two strokes.
pub const SCENE: &str = r#"<svg xmlns="http://www.w3.org/2000/svg" width="100" height="80" viewBox="0 0 100 80">
  <path d="M0 0 H50 V40 H0 Z" fill="red"/>
  <path d="M10 10 C 20 0, 30 0, 40 10" fill="none" stroke="blue" stroke-width="3" stroke-linejoin="round" stroke-linecap="round"/>
  <path d="M0 70 Q 10 60 20 70 L 30 70" fill="none" stroke="green" stroke-dasharray="4 2" stroke-linejoin="bevel"/>
</svg>
"#;
