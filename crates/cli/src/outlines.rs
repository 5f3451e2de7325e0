//! Outlines: the line soup of every painted path, the output of
//! `strokex expand`, and its two file formats.
//!
//! Every painted path (fills included, in paint order; clip paths are not
//! painted and left out) is a list of directed lines in output pixels that
//! form closed loops under the nonzero rule.
//!
//! * JSON: `{"tolerance": T, "paths": [{"id": ID, "segments":
//!   [[x0, y0, x1, y1], ...]}, ...]}`, one entry per painted path; `ID` is
//!   the element id, or the path's number among the painted paths when it
//!   has none. Numbers are the f32 values, written in their shortest
//!   round-trip form.
//! * SVG ("stroke to path"): the lines of each path chained into contours
//!   (a line follows another when its start point equals, bit for bit, the
//!   other's end point), one `<path>` per painted path, filled with the
//!   path's solid colour (black for gradients and other paints) and its
//!   opacity. Stroke outlines and non-zero fills use `nonzero`; even-odd
//!   fills keep `evenodd`, so the result renders like the original (group
//!   opacity, clips, masks and gradients aside). Lines that do not chain
//!   into closed loops are written as open subpaths, and counted.

use std::borrow::Cow;
use std::collections::HashMap;
use std::fmt::Write as _;
use std::time::Duration;

use serde::Serialize;
use strokex_encode::{Encoding, FillRule, Line, LineSoup, Paint, Style};

use crate::Error;

/// One painted path's outline.
#[derive(Clone, Debug, PartialEq)]
pub struct OutlinePath {
    /// The SVG element id, or empty.
    pub id: String,
    pub style: Style,
    pub paint: Paint,
    /// Fill or stroke opacity.
    pub opacity: f32,
    /// Directed lines in output pixels, closed loops under the nonzero rule.
    pub lines: Vec<Line>,
}

/// The outlines of a scene (module docs).
#[derive(Clone, Debug, PartialEq)]
pub struct Outlines {
    pub width: u32,
    pub height: u32,
    pub tolerance: f32,
    pub paths: Vec<OutlinePath>,
    /// Where the strokes were expanded (`"cpu"` or `"gpu"`) and how long
    /// it took.
    pub backend: &'static str,
    /// The GPU adapter, when one expanded the strokes.
    pub adapter: Option<String>,
    pub took: Duration,
    /// Features of the scene that are not drawn yet (masks, filters, …),
    /// sorted, each once.
    pub not_drawn: Vec<&'static str>,
}

impl Outlines {
    /// The painted paths of `enc` with their lines from `soup`. JSON has no
    /// NaN or infinity, so a non-finite coordinate is an error.
    pub(crate) fn new(
        enc: &Encoding,
        soup: &LineSoup,
        tolerance: f32,
        backend: &'static str,
        adapter: Option<String>,
        took: Duration,
    ) -> Result<Outlines, Error> {
        let clip = enc.clip_paths();
        let styles = enc.styles_per_path();
        let mut paths = Vec::new();
        for (i, draw) in enc.draws.iter().enumerate() {
            if clip[i] {
                continue;
            }
            let lines = soup.path_lines(i);
            if lines
                .iter()
                .any(|l| !l.p0.iter().chain(&l.p1).all(|v| v.is_finite()))
            {
                return Err(Error::Outline(format!(
                    "path {i} has a non-finite coordinate"
                )));
            }
            let style = styles
                .get(i)
                .map_or(Style::Fill(FillRule::NonZero), |s| (*s).clone());
            paths.push(OutlinePath {
                id: draw.id.clone(),
                style,
                paint: draw.paint.clone(),
                opacity: draw.opacity,
                lines: lines.to_vec(),
            });
        }
        Ok(Outlines {
            width: enc.width,
            height: enc.height,
            tolerance,
            paths,
            backend,
            adapter,
            took,
            not_drawn: enc.unsupported.clone(),
        })
    }

    /// Lines over all paths.
    pub fn n_lines(&self) -> usize {
        self.paths.iter().map(|p| p.lines.len()).sum()
    }

    /// The JSON document (module docs), with a final newline.
    pub fn to_json(&self) -> String {
        let paths = self
            .paths
            .iter()
            .enumerate()
            .map(|(i, p)| JsonPath {
                id: path_id(p, i),
                segments: p
                    .lines
                    .iter()
                    .map(|l| [l.p0[0], l.p0[1], l.p1[0], l.p1[1]])
                    .collect(),
            })
            .collect();
        // Finite numbers and strings always serialize.
        let mut s = serde_json::to_string(&JsonOut {
            tolerance: self.tolerance,
            paths,
        })
        .expect("outlines serialize as JSON");
        s.push('\n');
        s
    }

    /// The SVG document (module docs).
    pub fn to_svg(&self) -> SvgOut {
        let (w, h) = (self.width, self.height);
        let mut text = String::new();
        let mut open_lines = 0;
        // Writing to a String cannot fail.
        let _ = writeln!(
            text,
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}">"#
        );
        for p in &self.paths {
            let (rgb, alpha) = match &p.paint {
                Paint::Solid(c) => ([c.r, c.g, c.b].map(channel), c.a),
                _ => ([0, 0, 0], 1.0),
            };
            let opacity = (p.opacity * alpha).clamp(0.0, 1.0);
            let rule = match p.style {
                Style::Fill(FillRule::EvenOdd) => "evenodd",
                _ => "nonzero",
            };
            let mut d = String::new();
            for c in chain(&p.lines) {
                for (k, q) in c.points.iter().enumerate() {
                    let _ = write!(d, "{}{} {}", if k == 0 { 'M' } else { 'L' }, q[0], q[1]);
                }
                if c.closed {
                    d.push('Z');
                } else {
                    open_lines += c.points.len() - 1;
                }
            }
            text.push_str("  <path");
            if !p.id.is_empty() {
                let _ = write!(text, r#" id="{}""#, escape_attr(&p.id));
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

/// The id written for painted path `i`: its element id, else its number.
fn path_id(p: &OutlinePath, i: usize) -> Cow<'_, str> {
    if p.id.is_empty() {
        Cow::Owned(i.to_string())
    } else {
        Cow::Borrowed(&p.id)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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
