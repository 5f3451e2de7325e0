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

/// Every `.svg` below `dir`, sorted by path.
pub fn svgs(dir: &Path, out: &mut Vec<PathBuf>) {
    let mut entries: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            svgs(&p, out);
        } else if p.extension().is_some_and(|x| x == "svg") {
            out.push(p);
        }
    }
}

/// Run `strokex` with `args` in `cwd`.
pub fn strokex_in(cwd: &Path, args: &[&str]) -> Run {
    strokex_env(cwd, args, &[])
}

/// [`strokex_in`] with extra environment variables.
pub fn strokex_env(cwd: &Path, args: &[&str], env: &[(&str, &str)]) -> Run {
    let out = Command::new(env!("CARGO_BIN_EXE_strokex"))
        .args(args)
        .envs(env.iter().copied())
        .current_dir(cwd)
        .output()
        .expect("spawn strokex");
    Run::from_output(out)
}

/// Environment under which wgpu finds no adapter: Vulkan only, pointed at
/// an ICD file that does not exist.
pub const NO_ADAPTER_ENV: &[(&str, &str)] = &[
    ("WGPU_BACKEND", "vulkan"),
    ("VK_ICD_FILENAMES", "/nonexistent/strokex-no-icd.json"),
    ("VK_DRIVER_FILES", "/nonexistent/strokex-no-icd.json"),
];

/// True when this machine has a wgpu adapter (printing why a GPU test is
/// skipped when not; failing under STROKEX_REQUIRE_GPU=1).
pub fn have_gpu() -> bool {
    strokex_gpu::test_support::gpu_or_skip().is_some()
}

/// A small valid SVG: one fill, two strokes.
pub const SCENE: &str = r#"<svg xmlns="http://www.w3.org/2000/svg" width="100" height="80" viewBox="0 0 100 80">
  <path d="M0 0 H50 V40 H0 Z" fill="red"/>
  <path d="M10 10 C 20 0, 30 0, 40 10" fill="none" stroke="blue" stroke-width="3" stroke-linejoin="round" stroke-linecap="round"/>
  <path d="M0 70 Q 10 60 20 70 L 30 70" fill="none" stroke="green" stroke-dasharray="4 2" stroke-linejoin="bevel"/>
</svg>
"#;

/// The README example (gradient fill, round-joined strokes, a dashed
/// stroke): 200 x 120.
pub fn hello_svg() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../testdata/examples/hello.svg")
}

/// The file names in `dir`, sorted (to check that nothing else, such as a
/// leftover temporary file, was written).
pub fn dir_entries(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

/// A decoded PNG: size and un-premultiplied RGBA8.
pub struct Png {
    pub width: u32,
    pub height: u32,
    pub rgba: Vec<u8>,
}

impl Png {
    pub fn read(path: &Path) -> Png {
        let img = image::open(path)
            .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
            .to_rgba8();
        Png {
            width: img.width(),
            height: img.height(),
            rgba: img.into_raw(),
        }
    }

    pub fn pixel(&self, x: u32, y: u32) -> [u8; 4] {
        let i = ((y * self.width + x) * 4) as usize;
        [
            self.rgba[i],
            self.rgba[i + 1],
            self.rgba[i + 2],
            self.rgba[i + 3],
        ]
    }
}

/// The reference rendering of `svg` by resvg at its own size, as
/// un-premultiplied RGBA8.
pub fn resvg_png(svg: &[u8]) -> Png {
    let tree = usvg::Tree::from_data(svg, &usvg::Options::default()).unwrap();
    let size = tree.size().to_int_size();
    let mut pixmap = tiny_skia::Pixmap::new(size.width(), size.height()).unwrap();
    resvg::render(&tree, tiny_skia::Transform::default(), &mut pixmap.as_mut());
    let rgba = pixmap
        .pixels()
        .iter()
        .flat_map(|p| {
            let c = p.demultiply();
            [c.red(), c.green(), c.blue(), c.alpha()]
        })
        .collect();
    Png {
        width: size.width(),
        height: size.height(),
        rgba,
    }
}

/// How many pixels of two same-sized images differ by more than `by` in
/// some premultiplied channel (so the colour of nearly transparent edge
/// pixels counts as little as it shows).
pub fn pixels_differing(a: &Png, b: &Png, by: u8) -> usize {
    assert_eq!((a.width, a.height), (b.width, b.height), "sizes differ");
    fn premul(p: &[u8]) -> [u32; 4] {
        let a = u32::from(p[3]);
        [
            u32::from(p[0]) * a / 255,
            u32::from(p[1]) * a / 255,
            u32::from(p[2]) * a / 255,
            a,
        ]
    }
    a.rgba
        .chunks(4)
        .zip(b.rgba.chunks(4))
        .filter(|(p, q)| {
            premul(p)
                .iter()
                .zip(premul(q).iter())
                .any(|(x, y)| x.abs_diff(*y) > u32::from(by))
        })
        .count()
}

/// `data` as a gzip stream of stored (uncompressed) deflate blocks, written
/// by hand (RFC 1952 header and CRC-32 trailer, RFC 1951 stored blocks):
/// an SVGZ file without a compressor.
pub fn gzip_stored(data: &[u8]) -> Vec<u8> {
    let mut out = vec![0x1f, 0x8b, 8, 0, 0, 0, 0, 0, 0, 255];
    let chunks: Vec<&[u8]> = if data.is_empty() {
        vec![&[]]
    } else {
        data.chunks(65535).collect()
    };
    for (i, c) in chunks.iter().enumerate() {
        out.push(u8::from(i + 1 == chunks.len()));
        let n = c.len() as u16;
        out.extend_from_slice(&n.to_le_bytes());
        out.extend_from_slice(&(!n).to_le_bytes());
        out.extend_from_slice(c);
    }
    // CRC-32 (ISO 3309, reflected polynomial 0xEDB88320), bit by bit.
    let mut crc = !0u32;
    for &b in data {
        crc ^= u32::from(b);
        for _ in 0..8 {
            crc = if crc & 1 != 0 {
                (crc >> 1) ^ 0xEDB8_8320
            } else {
                crc >> 1
            };
        }
    }
    out.extend_from_slice(&(!crc).to_le_bytes());
    out.extend_from_slice(&(data.len() as u32).to_le_bytes());
    out
}

/// The resvg suite's fonts folder (`../shared/resvg-suite/fonts`), or
/// `None` after saying why the caller skips.
pub fn suite_fonts() -> Option<PathBuf> {
    let d = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/resvg-suite/fonts");
    if d.join("NotoSans-Regular.ttf").is_file() {
        Some(d.canonicalize().unwrap())
    } else {
        eprintln!(
            "skipped: {} is absent (the resvg suite's fonts)",
            d.display()
        );
        None
    }
}
