//! `strokex compare EXPECTED.png ACTUAL.png` (and `render --expect`).
//!
//! Both images are decoded to straight RGBA8. A pixel differs when some
//! channel differs by more than `--channel-tolerance` (default 1); the
//! images match when the share of differing pixels is at most
//! `--max-diff-share` (default 0). The result is printed as `differing
//! pixels: D of T (P%), max channel difference: M`. Beyond the thresholds
//! the command writes a diff image (expected | diff | actual side by side,
//! the diff as red intensity of each pixel's largest channel difference)
//! to `--diff` or `<actual-stem>.diff.png` next to ACTUAL, and exits 1.
//! Unreadable files and different sizes are errors (exit 1).

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{anyhow, Context as _, Result};

use crate::cli::args::{CompareArgs, CompareOptions};
use crate::cli::context::Context;

pub fn run(args: &CompareArgs, _ctx: &Context) -> Result<ExitCode> {
    compare_files(&args.expected, &args.actual, &args.thresholds)?;
    Ok(ExitCode::SUCCESS)
}

/// A decoded image: size and straight RGBA8.
#[derive(Debug, Clone, PartialEq)]
pub struct Rgba {
    pub width: u32,
    pub height: u32,
    pub rgba: Vec<u8>,
}

/// How two images of the same size differ.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stats {
    pub differing: u64,
    pub total: u64,
    pub max_diff: u8,
}

impl Stats {
    pub fn share(&self) -> f64 {
        if self.total == 0 {
            0.0
        } else {
            self.differing as f64 / self.total as f64
        }
    }

    pub fn within(&self, t: &CompareOptions) -> bool {
        self.share() <= t.max_diff_share
    }

    /// `differing pixels: D of T (P%), max channel difference: M`.
    pub fn summary(&self) -> String {
        let pct = 100.0 * self.share();
        // A few differing pixels in a large image are not "0.00%".
        let pct = if self.differing > 0 && pct < 0.01 {
            "<0.01".to_string()
        } else {
            format!("{pct:.2}")
        };
        format!(
            "differing pixels: {} of {} ({pct}%), max channel difference: {}",
            self.differing, self.total, self.max_diff
        )
    }
}

/// Read a PNG (any format the build decodes, detected from the bytes).
/// Errors name the file.
pub fn read_image(path: &Path) -> Result<Rgba> {
    let shown = path.display().to_string();
    (|| -> Result<Rgba> {
        if path.is_dir() {
            return Err(anyhow!("is a directory, not an image"));
        }
        let bytes = std::fs::read(path).map_err(|e| anyhow!("cannot read: {e}"))?;
        let img = image::load_from_memory(&bytes)
            .map_err(|e| anyhow!("cannot decode the image: {e}"))?
            .to_rgba8();
        Ok(Rgba {
            width: img.width(),
            height: img.height(),
            rgba: img.into_raw(),
        })
    })()
    .with_context(|| shown)
}

/// Each pixel's largest channel difference, and the statistics.
pub fn diff(expected: &Rgba, actual: &Rgba, channel_tolerance: u8) -> (Vec<u8>, Stats) {
    let per_pixel: Vec<u8> = expected
        .rgba
        .chunks_exact(4)
        .zip(actual.rgba.chunks_exact(4))
        .map(|(p, q)| {
            p.iter()
                .zip(q)
                .map(|(a, b)| a.abs_diff(*b))
                .max()
                .unwrap_or(0)
        })
        .collect();
    let stats = Stats {
        differing: per_pixel.iter().filter(|&&d| d > channel_tolerance).count() as u64,
        total: per_pixel.len() as u64,
        max_diff: per_pixel.iter().copied().max().unwrap_or(0),
    };
    (per_pixel, stats)
}

/// Expected | diff | actual side by side (3x the width); the diff panel is
/// opaque black with red = the pixel's largest channel difference.
pub fn diff_image(expected: &Rgba, actual: &Rgba, per_pixel: &[u8]) -> Rgba {
    let (w, h) = (expected.width as usize, expected.height as usize);
    let mut rgba = Vec::with_capacity(w * h * 12);
    for y in 0..h {
        let row = y * w * 4..(y + 1) * w * 4;
        rgba.extend_from_slice(&expected.rgba[row.clone()]);
        for &d in &per_pixel[y * w..(y + 1) * w] {
            rgba.extend_from_slice(&[d, 0, 0, 255]);
        }
        rgba.extend_from_slice(&actual.rgba[row]);
    }
    Rgba {
        width: expected.width * 3,
        height: expected.height,
        rgba,
    }
}

/// Where the diff image goes by default: `<actual-stem>.diff.png` next to
/// ACTUAL.
pub fn default_diff_path(actual: &Path) -> PathBuf {
    let stem = actual
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "actual".to_string());
    actual.with_file_name(format!("{stem}.diff.png"))
}

fn same_file(a: &Path, b: &Path) -> bool {
    a == b
        || matches!(
            (std::fs::canonicalize(a), std::fs::canonicalize(b)),
            (Ok(x), Ok(y)) if x == y
        )
}

/// Compare `expected` with `actual`, print the summary on stdout, and
/// when they differ beyond the thresholds write the diff image and return
/// an error naming ACTUAL.
pub fn compare_files(expected: &Path, actual: &Path, t: &CompareOptions) -> Result<()> {
    let e = read_image(expected)?;
    let a = read_image(actual)?;
    if (e.width, e.height) != (a.width, a.height) {
        return Err(anyhow!(
            "sizes differ: {} is {}x{}, {} is {}x{}",
            expected.display(),
            e.width,
            e.height,
            actual.display(),
            a.width,
            a.height
        ))
        .context(actual.display().to_string());
    }
    let (per_pixel, stats) = diff(&e, &a, t.channel_tolerance);
    crate::cli::output::print(&format!("{}\n", stats.summary()))?;
    if stats.within(t) {
        return Ok(());
    }
    let diff_path = t.diff.clone().unwrap_or_else(|| default_diff_path(actual));
    let shown_actual = actual.display().to_string();
    let beyond = format!(
        "differs from {} beyond the thresholds (channel tolerance {}, max diff share {})",
        expected.display(),
        t.channel_tolerance,
        t.max_diff_share
    );
    if same_file(&diff_path, expected) || same_file(&diff_path, actual) {
        return Err(anyhow!(
            "{beyond}; the diff image {} would overwrite an input, not written",
            diff_path.display()
        ))
        .context(shown_actual);
    }
    crate::cli::output::check_output_path(&diff_path)?;
    let img = diff_image(&e, &a, &per_pixel);
    let png = strokex::encode_png(img.width, img.height, &img.rgba);
    crate::cli::output::write_atomic(&diff_path, &png)?;
    Err(anyhow!("{beyond}; diff image: {}", diff_path.display())).context(shown_actual)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn img(w: u32, h: u32, px: [u8; 4]) -> Rgba {
        Rgba {
            width: w,
            height: h,
            rgba: px.repeat((w * h) as usize),
        }
    }

    fn opts(tol: u8, share: f64) -> CompareOptions {
        CompareOptions {
            channel_tolerance: tol,
            max_diff_share: share,
            diff: None,
        }
    }

    #[test]
    fn stats_and_thresholds() {
        let a = img(10, 10, [10, 20, 30, 255]);
        let mut b = a.clone();
        b.rgba[4 * 7 + 2] = 80; // pixel 7, blue +50
        b.rgba[4 * 8 + 3] = 254; // pixel 8, alpha -1: within tolerance 1
        let (per_pixel, s) = diff(&a, &b, 1);
        assert_eq!(per_pixel[7], 50);
        assert_eq!(per_pixel[8], 1);
        assert_eq!(
            s,
            Stats {
                differing: 1,
                total: 100,
                max_diff: 50
            }
        );
        assert!(!s.within(&opts(1, 0.0)));
        assert!(s.within(&opts(1, 0.01)));
        assert_eq!(
            s.summary(),
            "differing pixels: 1 of 100 (1.00%), max channel difference: 50"
        );
        let (_, s0) = diff(&a, &b, 0);
        assert_eq!(s0.differing, 2);
        let (_, s50) = diff(&a, &b, 50);
        assert_eq!(s50.differing, 0);
        assert!(s50.within(&opts(50, 0.0)));
    }

    #[test]
    fn tiny_share_is_not_zero_percent() {
        let s = Stats {
            differing: 1,
            total: 1_000_000,
            max_diff: 3,
        };
        assert!(s.summary().contains("(<0.01%)"), "{}", s.summary());
    }

    #[test]
    fn diff_image_layout() {
        let a = img(2, 2, [1, 2, 3, 4]);
        let b = img(2, 2, [5, 6, 7, 8]);
        let (per_pixel, _) = diff(&a, &b, 1);
        let d = diff_image(&a, &b, &per_pixel);
        assert_eq!((d.width, d.height), (6, 2));
        let px = |x: usize, y: usize| &d.rgba[(y * 6 + x) * 4..(y * 6 + x) * 4 + 4];
        assert_eq!(px(1, 1), [1, 2, 3, 4]);
        assert_eq!(px(2, 0), [4, 0, 0, 255]);
        assert_eq!(px(5, 1), [5, 6, 7, 8]);
    }

    #[test]
    fn default_diff_path_is_next_to_actual() {
        assert_eq!(
            default_diff_path(Path::new("out/x.png")),
            Path::new("out/x.diff.png")
        );
        assert_eq!(
            default_diff_path(Path::new("x.png")),
            Path::new("x.diff.png")
        );
    }
}
