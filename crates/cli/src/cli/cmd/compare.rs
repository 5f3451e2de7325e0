//! `strokex compare EXPECTED.png ACTUAL.png`, and the comparison `render
//! --expect` makes ([`crate::cli::golden`]).
//!
//! Both images are decoded to straight RGBA8. A pixel differs when some
//! channel differs by more than `--channel-tolerance` (default 1); pixels
//! transparent in both never differ (their colour channels mean nothing),
//! as in resvg's test harness. The images match when the share of
//! differing pixels (of all pixels) is at most `--max-diff-share` (default
//! 0). The result is printed as `differing pixels: D of T (P%), max
//! channel difference: M`.
//!
//! Exit codes, as `cmp`: 0 the images match (a stale diff image at the
//! diff path is removed, so a diff on disk always belongs to a failure); 1
//! they differ beyond the thresholds or in size (beyond the thresholds a
//! diff image is written: expected | difference | actual side by side, to
//! `--diff` or `<actual-stem>.diff.png` next to ACTUAL); 2 they cannot be
//! compared (missing, unreadable, not a PNG, or the diff would overwrite an
//! input, or a file at the diff path that strokex did not write).
//!
//! Only diff images strokex wrote are replaced or removed: each carries a
//! PNG text chunk ([`DIFF_MARK`]), and a file at the diff path without it
//! (a user's own image of that name, a golden image) is left as it is: on
//! a match with a note, beyond the thresholds with exit 2.
//!
//! The difference panel amplifies: black where the pixels are equal, red
//! from 128 (a difference of 1) to 255 (of 255) where they differ beyond
//! the channel tolerance, blue on the same scale where they differ within
//! it, so a change of one level is as visible as any other.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{anyhow, Context as _, Result};

use crate::cli::args::{CompareArgs, CompareOptions};
use crate::cli::context::Context;
use crate::cli::exit::trouble;

pub fn run(args: &CompareArgs, _ctx: &Context) -> Result<ExitCode> {
    let diff_path = diff_path(&args.thresholds, &args.actual);
    check_diff_path(&diff_path, &[&args.expected, &args.actual])?;
    let e = read_image(&args.expected)?;
    let a = read_image(&args.actual)?;
    let shown = Names {
        expected: args.expected.display().to_string(),
        actual: args.actual.display().to_string(),
    };
    report(&e, &a, &args.thresholds, &shown, &diff_path, false)?;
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

/// Decodes a PNG. Errors (exit 2) name the file and say what it is when
/// it is not a PNG.
pub fn decode_png(bytes: &[u8]) -> Result<Rgba> {
    if !bytes.starts_with(b"\x89PNG\r\n\x1a\n") {
        return Err(match strokex::sniff::foreign_format(bytes) {
            Some(f) => anyhow!("not a PNG ({f} data)"),
            None if bytes.is_empty() => anyhow!("not a PNG (the file is empty)"),
            None => anyhow!("not a PNG"),
        });
    }
    let img = image::load_from_memory_with_format(bytes, image::ImageFormat::Png)
        .map_err(|e| anyhow!("cannot decode the PNG: {e}"))?
        .to_rgba8();
    Ok(Rgba {
        width: img.width(),
        height: img.height(),
        rgba: img.into_raw(),
    })
}

/// Reads and decodes a PNG; errors name the file and exit 2.
pub fn read_image(path: &Path) -> Result<Rgba> {
    let shown = path.display().to_string();
    (|| -> Result<Rgba> {
        if path.is_dir() {
            return Err(anyhow!("is a directory, not an image"));
        }
        let bytes = std::fs::read(path).map_err(|e| anyhow!("cannot read: {e}"))?;
        decode_png(&bytes)
    })()
    .with_context(|| shown)
    .map_err(trouble)
}

/// Each pixel's largest channel difference (0 for pixels transparent in
/// both), and the statistics.
pub fn diff(expected: &Rgba, actual: &Rgba, channel_tolerance: u8) -> (Vec<u8>, Stats) {
    let per_pixel: Vec<u8> = expected
        .rgba
        .chunks_exact(4)
        .zip(actual.rgba.chunks_exact(4))
        .map(|(p, q)| {
            if p[3] == 0 && q[3] == 0 {
                return 0;
            }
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

/// The difference panel's pixel for a largest channel difference `d`
/// (module docs): 0 black; else 128 + 127 (d - 1) / 254, in red beyond
/// the tolerance and in blue within it.
pub fn panel_pixel(d: u8, channel_tolerance: u8) -> [u8; 4] {
    if d == 0 {
        return [0, 0, 0, 255];
    }
    let v = 128 + (u16::from(d - 1) * 127 / 254) as u8;
    if d > channel_tolerance {
        [v, 0, 0, 255]
    } else {
        [0, 0, v, 255]
    }
}

/// Expected | difference | actual side by side (3x the width).
pub fn diff_image(expected: &Rgba, actual: &Rgba, per_pixel: &[u8], channel_tolerance: u8) -> Rgba {
    let (w, h) = (expected.width as usize, expected.height as usize);
    let mut rgba = Vec::with_capacity(w * h * 12);
    for y in 0..h {
        let row = y * w * 4..(y + 1) * w * 4;
        rgba.extend_from_slice(&expected.rgba[row.clone()]);
        for &d in &per_pixel[y * w..(y + 1) * w] {
            rgba.extend_from_slice(&panel_pixel(d, channel_tolerance));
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

/// `--diff`, else the default next to `actual`.
pub fn diff_path(t: &CompareOptions, actual: &Path) -> PathBuf {
    t.diff.clone().unwrap_or_else(|| default_diff_path(actual))
}

/// The path a file would have once written: links and `..` resolved. For
/// a path that does not exist yet, its folder resolved and its name kept.
/// `None` when not even the folder resolves.
pub fn resolved(p: &Path) -> Option<PathBuf> {
    if let Ok(c) = std::fs::canonicalize(p) {
        return Some(c);
    }
    // A dangling link: where it points, resolved relative to its folder.
    if let Ok(target) = std::fs::read_link(p) {
        let base = p.parent().unwrap_or(Path::new("."));
        return resolved(&base.join(target));
    }
    let name = p.file_name()?;
    let parent = match p.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    std::fs::canonicalize(parent).ok().map(|d| d.join(name))
}

/// Whether `a` and `b` are (or would be, once written) the same file.
pub fn same_file(a: &Path, b: &Path) -> bool {
    a == b || matches!((resolved(a), resolved(b)), (Some(x), Some(y)) if x == y)
}

/// The diff image must not overwrite an input (exit 2).
pub fn check_diff_path(diff: &Path, inputs: &[&Path]) -> Result<()> {
    for input in inputs {
        if same_file(diff, input) {
            return Err(trouble(anyhow!(
                "the diff image {} would overwrite {}; choose another with --diff",
                diff.display(),
                input.display()
            )));
        }
    }
    Ok(())
}

/// The PNG text chunk (keyword, text) that marks a diff image as written
/// by strokex: only a file that carries it is ever replaced or removed at
/// the diff path, so a user's own file of that name is never lost.
pub const DIFF_MARK: (&str, &str) = ("Software", "strokex compare: diff image");

/// A diff image as PNG, with [`DIFF_MARK`].
pub fn encode_diff_png(img: &Rgba) -> Vec<u8> {
    let mut out = Vec::new();
    let mut enc = png::Encoder::new(&mut out, img.width, img.height);
    enc.set_color(png::ColorType::Rgba);
    enc.set_depth(png::BitDepth::Eight);
    // Into a Vec, with a valid keyword and pixels of the size given (every
    // diff image is built so): none of these can fail.
    enc.add_text_chunk(DIFF_MARK.0.into(), DIFF_MARK.1.into())
        .expect("a valid PNG text keyword");
    let mut w = enc.write_header().expect("PNG header into a Vec");
    w.write_image_data(&img.rgba)
        .expect("RGBA8 pixels of the given size encode as PNG");
    w.finish().expect("PNG end into a Vec");
    out
}

/// Whether `path` is a diff image strokex wrote (a PNG with
/// [`DIFF_MARK`]; only its header chunks are read).
pub fn is_strokex_diff(path: &Path) -> bool {
    let Ok(file) = std::fs::File::open(path) else {
        return false;
    };
    let decoder = png::Decoder::new(std::io::BufReader::new(file));
    let Ok(reader) = decoder.read_info() else {
        return false;
    };
    reader
        .info()
        .uncompressed_latin1_text
        .iter()
        .any(|t| t.keyword == DIFF_MARK.0 && t.text == DIFF_MARK.1)
}

/// Removes a diff image left by an earlier failing run, if there is one.
/// A file there that strokex did not write is left alone, with a note.
pub fn remove_stale_diff(diff: &Path) -> Result<()> {
    if !diff.is_file() {
        return Ok(());
    }
    if !is_strokex_diff(diff) {
        eprintln!(
            "strokex: {}: left alone (at the diff path, but not a diff image strokex wrote)",
            diff.display()
        );
        return Ok(());
    }
    std::fs::remove_file(diff)
        .map_err(|e| anyhow!("cannot remove the stale diff image: {e}"))
        .with_context(|| diff.display().to_string())?;
    Ok(())
}

/// The diff image may replace only a diff image strokex wrote (exit 2
/// otherwise, the file untouched).
pub fn check_diff_replaceable(diff: &Path) -> Result<()> {
    if diff.exists() && !is_strokex_diff(diff) {
        return Err(trouble(anyhow!(
            "the diff image would overwrite {}, which is not a diff image strokex wrote; \
             choose another path with --diff, or move that file",
            diff.display()
        )));
    }
    Ok(())
}

/// How the two images are named in messages.
pub struct Names {
    pub expected: String,
    pub actual: String,
}

/// Compares, prints the summary (on stdout, or stderr when stdout carries
/// an image), removes a stale diff on a match, writes the diff and fails
/// (exit 1) beyond the thresholds or for different sizes.
pub fn report(
    e: &Rgba,
    a: &Rgba,
    t: &CompareOptions,
    names: &Names,
    diff_path: &Path,
    summary_to_stderr: bool,
) -> Result<()> {
    if (e.width, e.height) != (a.width, a.height) {
        return Err(anyhow!(
            "sizes differ: {} is {}x{}, {} is {}x{}",
            names.expected,
            e.width,
            e.height,
            names.actual,
            a.width,
            a.height
        ))
        .context(names.actual.clone());
    }
    let (per_pixel, stats) = diff(e, a, t.channel_tolerance);
    if summary_to_stderr {
        eprintln!("strokex: {}", stats.summary());
    } else {
        crate::cli::output::print(&format!("{}\n", stats.summary()))?;
    }
    if stats.within(t) {
        return remove_stale_diff(diff_path);
    }
    crate::cli::output::check_output_path(diff_path).map_err(trouble)?;
    check_diff_replaceable(diff_path)?;
    let img = diff_image(e, a, &per_pixel, t.channel_tolerance);
    let png = encode_diff_png(&img);
    crate::cli::output::write_atomic(diff_path, &png).map_err(trouble)?;
    Err(anyhow!(
        "differs from {} beyond the thresholds (channel tolerance {}, max diff share {}); \
         diff image: {}",
        names.expected,
        t.channel_tolerance,
        t.max_diff_share,
        diff_path.display()
    ))
    .context(names.actual.clone())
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
    }

    #[test]
    fn transparent_in_both_never_differs() {
        let a = img(2, 1, [255, 0, 0, 0]);
        let mut b = img(2, 1, [0, 0, 255, 0]);
        let (_, s) = diff(&a, &b, 0);
        assert_eq!((s.differing, s.max_diff), (0, 0));
        // Transparent in one only: the colour counts.
        b.rgba[3] = 1;
        let (per_pixel, s) = diff(&a, &b, 0);
        assert_eq!((per_pixel[0], s.differing), (255, 1));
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
    fn the_panel_shows_a_change_of_one() {
        assert_eq!(panel_pixel(0, 0), [0, 0, 0, 255]);
        assert_eq!(panel_pixel(1, 0), [128, 0, 0, 255]);
        assert_eq!(panel_pixel(255, 0), [255, 0, 0, 255]);
        assert_eq!(panel_pixel(1, 1), [0, 0, 128, 255]);
        // Monotonic: a larger difference is never dimmer.
        for d in 1..255u8 {
            assert!(panel_pixel(d + 1, 0)[0] >= panel_pixel(d, 0)[0]);
        }
    }

    #[test]
    fn diff_image_layout() {
        let a = img(2, 2, [1, 2, 3, 4]);
        let b = img(2, 2, [5, 6, 7, 8]);
        let (per_pixel, _) = diff(&a, &b, 1);
        let d = diff_image(&a, &b, &per_pixel, 1);
        assert_eq!((d.width, d.height), (6, 2));
        let px = |x: usize, y: usize| &d.rgba[(y * 6 + x) * 4..(y * 6 + x) * 4 + 4];
        assert_eq!(px(1, 1), [1, 2, 3, 4]);
        assert_eq!(px(2, 0), panel_pixel(4, 1));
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

    #[test]
    fn not_a_png_is_named() {
        let e = decode_png(b"\xff\xd8\xff\xe0").unwrap_err();
        assert_eq!(e.to_string(), "not a PNG (JPEG data)");
        assert_eq!(
            decode_png(b"").unwrap_err().to_string(),
            "not a PNG (the file is empty)"
        );
        assert!(decode_png(b"\x89PNG\r\n\x1a\nbroken").is_err());
    }
}
