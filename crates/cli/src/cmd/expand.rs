//! `strokex expand IN.svg -o OUT.json|OUT.svg`: stroke expansion only, the
//! outlines written as JSON or SVG.
//!
//! The scene is encoded, then expanded by the backend's stroke kernels
//! (`--backend`: the GPU kernels, or their CPU twin
//! `strokex_stroke::expand_cpu`; see [`Expander`]) into a line soup in
//! output pixels: for every drawn path (fills included, in draw order),
//! directed lines that form closed loops under the nonzero rule. Both
//! backends write the same format; `--backend gpu` without an adapter is an
//! error, never a silent fallback.
//!
//! * JSON: `{"tolerance": T, "paths": [{"id": ID, "segments":
//!   [[x0, y0, x1, y1], ...]}, ...]}`, one entry per drawn path; `ID` is
//!   the element id, or the path index as a string when it has none.
//!   Numbers are the f32 values, written in their shortest round-trip form.
//! * SVG ("stroke to path"): the lines of each path chained into contours
//!   (a line follows another when its start point equals, bit for bit, the
//!   other's end point), one `<path>` per drawn path, filled with the
//!   path's solid colour (black for gradients and other paints) and its
//!   opacity. Stroke outlines and non-zero fills use `nonzero`; even-odd
//!   fills keep `evenodd`, so the result renders like the original (group
//!   opacity, clips, masks and gradients aside). Lines that do not chain
//!   into closed loops are written as open subpaths, with a warning.
//!
//! The output is written atomically (`output::write_atomic`).

use std::borrow::Cow;
use std::collections::HashMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use anyhow::{anyhow, bail, Context as _, Result};
use clap::Args;
use serde::Serialize;
use strokex_encode::{Encoding, FillRule, Paint, Style};
use strokex_stroke::{Line, LineSoup};

use crate::args::{parse_tolerance, Backend, SizeArgs, DEFAULT_TOLERANCE};
use crate::context::Context;
use crate::expander::Expander;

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
    /// Which stroke expansion runs: `gpu` (any adapter, lavapipe included;
    /// an error without one), `cpu` (the CPU twin) or `auto` (a hardware GPU
    /// if there is one, else the CPU twin).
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
    let input = args.input.display().to_string();
    let expander = Expander::select(args.backend, ctx)
        .with_context(|| format!("{input}: {} was not written", args.output.display()))?;
    let scene = crate::load::load_scene(&args.input, &args.size, ctx)?;
    super::warn_unsupported(&scene, ctx);
    let enc = &scene.encoding;
    let t = std::time::Instant::now();
    let soup = expander
        .expand(enc, args.tolerance)
        .map_err(|e| anyhow!("stroke expansion: {e}"))
        .with_context(|| input.clone())?;
    check_finite(enc, &soup).with_context(|| input.clone())?;
    ctx.note(format_args!(
        "expanded {} paths into {} lines in {:.1?} (tolerance {} px)",
        enc.n_paths(),
        soup.lines.len(),
        t.elapsed(),
        args.tolerance
    ));
    let bytes = match format {
        ExpandFormat::Json => to_json(enc, &soup, args.tolerance)?.into_bytes(),
        ExpandFormat::Svg => {
            let svg = to_svg(enc, &soup);
            if svg.open_lines > 0 {
                ctx.warn(format_args!(
                    "{input}: {} of {} lines do not chain into closed outlines; \
                     they are written as open subpaths",
                    svg.open_lines,
                    soup.lines.len()
                ));
            }
            svg.text.into_bytes()
        }
    };
    crate::output::write_atomic(&args.output, &bytes)?;
    ctx.note(format_args!("wrote {}", args.output.display()));
    Ok(())
}

/// JSON has no NaN or infinity: reject them rather than write `null`.
fn check_finite(enc: &Encoding, soup: &LineSoup) -> Result<()> {
    for i in 0..enc.n_paths() {
        let bad = soup
            .path_lines(i)
            .iter()
            .any(|l| !l.p0.iter().chain(&l.p1).all(|v| v.is_finite()));
        if bad {
            bail!("stroke expansion: path {i} has a non-finite coordinate");
        }
    }
    Ok(())
}

#[derive(Serialize)]
struct JsonOut<'a> {
    tolerance: f32,
    paths: Vec<JsonPath<'a>>,
}

#[derive(Serialize)]
struct JsonPath<'a> {
    id: Cow<'a, str>,
    segments: Vec<[f32; 4]>,
}

/// The id written for drawn path `i`: its element id, else its index.
fn path_id(enc: &Encoding, i: usize) -> Cow<'_, str> {
    match enc.draws.get(i).map(|d| d.id.as_str()) {
        Some(id) if !id.is_empty() => Cow::Borrowed(id),
        _ => Cow::Owned(i.to_string()),
    }
}

/// The JSON document (see the module docs), with a final newline.
pub fn to_json(enc: &Encoding, soup: &LineSoup, tolerance: f32) -> Result<String> {
    let paths = (0..enc.n_paths())
        .map(|i| JsonPath {
            id: path_id(enc, i),
            segments: soup
                .path_lines(i)
                .iter()
                .map(|l| [l.p0[0], l.p0[1], l.p1[0], l.p1[1]])
                .collect(),
        })
        .collect();
    let mut s = serde_json::to_string(&JsonOut { tolerance, paths })?;
    s.push('\n');
    Ok(s)
}

/// One chained contour: its points in order, and whether the last line
/// ends where the first began.
#[derive(Debug, PartialEq)]
pub struct Contour {
    pub points: Vec<[f32; 2]>,
    pub closed: bool,
}

fn key(p: [f32; 2]) -> (u32, u32) {
    (p[0].to_bits(), p[1].to_bits())
}

/// Chain directed lines into contours: from each unused line, follow an
/// unused line that starts (bit for bit) where the current one ends, until
/// the walk is back at the first line's start (closed) or stuck (open).
/// When every point has as many lines leaving as arriving, as in a line
/// soup, every contour closes. Deterministic for a given line order.
pub fn chain(lines: &[Line]) -> Vec<Contour> {
    let mut starts: HashMap<(u32, u32), Vec<usize>> = HashMap::new();
    // Reversed so that `pop` hands out the earliest line first.
    for (i, l) in lines.iter().enumerate().rev() {
        starts.entry(key(l.p0)).or_default().push(i);
    }
    let mut used = vec![false; lines.len()];
    let mut out = Vec::new();
    for first in 0..lines.len() {
        if used[first] {
            continue;
        }
        used[first] = true;
        let start = key(lines[first].p0);
        let mut points = vec![lines[first].p0, lines[first].p1];
        let mut end = lines[first].p1;
        let closed = loop {
            if key(end) == start {
                break true;
            }
            let next = starts.get_mut(&key(end)).and_then(|c| {
                while let Some(j) = c.pop() {
                    if !used[j] {
                        return Some(j);
                    }
                }
                None
            });
            let Some(j) = next else { break false };
            used[j] = true;
            end = lines[j].p1;
            points.push(end);
        };
        if closed {
            // The closing point repeats the start: `Z` draws that line.
            points.pop();
        }
        out.push(Contour { points, closed });
    }
    out
}

/// An SVG document and the number of lines left in open contours.
#[derive(Debug)]
pub struct SvgOut {
    pub text: String,
    pub open_lines: usize,
}

fn escape_attr(s: &str) -> String {
    let mut o = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => o.push_str("&amp;"),
            '<' => o.push_str("&lt;"),
            '>' => o.push_str("&gt;"),
            '"' => o.push_str("&quot;"),
            '\'' => o.push_str("&apos;"),
            c => o.push(c),
        }
    }
    o
}

fn channel(v: f32) -> u8 {
    // NaN clamps to 0 through the saturating cast.
    (v.clamp(0.0, 1.0) * 255.0).round() as u8
}

/// The SVG document (see the module docs).
pub fn to_svg(enc: &Encoding, soup: &LineSoup) -> SvgOut {
    let (w, h) = (enc.width, enc.height);
    let styles = enc.styles_per_path();
    let mut text = String::new();
    let mut open_lines = 0;
    // Writing to a String cannot fail.
    let _ = writeln!(
        text,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}">"#
    );
    for (i, draw) in enc.draws.iter().enumerate() {
        let (rgb, alpha) = match &draw.paint {
            Paint::Solid(c) => ([c.r, c.g, c.b].map(channel), c.a),
            _ => ([0, 0, 0], 1.0),
        };
        let opacity = (draw.opacity * alpha).clamp(0.0, 1.0);
        let rule = match styles.get(i) {
            Some(Style::Fill(FillRule::EvenOdd)) => "evenodd",
            _ => "nonzero",
        };
        let mut d = String::new();
        for c in chain(soup.path_lines(i)) {
            for (k, p) in c.points.iter().enumerate() {
                let _ = write!(d, "{}{} {}", if k == 0 { 'M' } else { 'L' }, p[0], p[1]);
            }
            if c.closed {
                d.push('Z');
            } else {
                open_lines += c.points.len() - 1;
            }
        }
        text.push_str("  <path");
        if !draw.id.is_empty() {
            let _ = write!(text, r#" id="{}""#, escape_attr(&draw.id));
        }
        let _ = writeln!(
            text,
            r##" fill="#{:02x}{:02x}{:02x}" fill-opacity="{opacity}" fill-rule="{rule}" d="{d}"/>"##,
            rgb[0], rgb[1], rgb[2]
        );
    }
    text.push_str("</svg>\n");
    SvgOut { text, open_lines }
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

    fn line(p0: [f32; 2], p1: [f32; 2]) -> Line {
        Line { path_ix: 0, p0, p1 }
    }

    #[test]
    fn chain_closes_shuffled_loops() {
        // Two squares, their lines interleaved and out of order.
        let lines = [
            line([1.0, 0.0], [1.0, 1.0]),
            line([10.0, 10.0], [11.0, 10.0]),
            line([0.0, 1.0], [0.0, 0.0]),
            line([11.0, 10.0], [10.0, 10.0]),
            line([0.0, 0.0], [1.0, 0.0]),
            line([1.0, 1.0], [0.0, 1.0]),
        ];
        let c = chain(&lines);
        assert_eq!(c.len(), 2);
        assert!(c.iter().all(|c| c.closed));
        assert_eq!(
            c[0].points,
            vec![[1.0, 0.0], [1.0, 1.0], [0.0, 1.0], [0.0, 0.0]]
        );
        assert_eq!(c[1].points, vec![[10.0, 10.0], [11.0, 10.0]]);
    }

    #[test]
    fn chain_matches_exact_bits_only() {
        // The second line starts 1 ulp away from the first's end: no chain.
        let near = f32::from_bits(1.0f32.to_bits() + 1);
        let lines = [line([0.0, 0.0], [1.0, 0.0]), line([near, 0.0], [0.0, 0.0])];
        let c = chain(&lines);
        assert_eq!(c.len(), 2);
        assert!(c.iter().all(|c| !c.closed));
        // -0.0 and 0.0 differ in bits too.
        let lines = [line([0.0, 0.0], [1.0, 0.0]), line([1.0, 0.0], [-0.0, 0.0])];
        let c = chain(&lines);
        assert_eq!(c.len(), 1);
        assert!(!c[0].closed);
        assert_eq!(c[0].points.len(), 3);
    }

    #[test]
    fn chain_through_a_shared_vertex_uses_every_line_once() {
        // A figure eight: two triangles sharing the point (1, 1).
        let lines = [
            line([0.0, 0.0], [1.0, 1.0]),
            line([1.0, 1.0], [2.0, 0.0]),
            line([2.0, 0.0], [1.0, 1.0]),
            line([1.0, 1.0], [0.0, 2.0]),
            line([0.0, 2.0], [0.0, 0.0]),
        ];
        let c = chain(&lines);
        let total: usize = c.iter().map(|c| c.points.len()).sum();
        assert_eq!(total, lines.len());
        assert!(c.iter().all(|c| c.closed), "{c:?}");
    }

    #[test]
    fn attributes_are_escaped() {
        assert_eq!(escape_attr(r#"a<b>&"c'"#), "a&lt;b&gt;&amp;&quot;c&apos;");
        assert_eq!(channel(0.5), 128);
        assert_eq!(channel(2.0), 255);
        assert_eq!(channel(f32::NAN), 0);
    }
}
