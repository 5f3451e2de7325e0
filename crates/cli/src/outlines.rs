//! Outlines: the line soup of every painted path, the output of
//! `strokex expand`, and its two file formats.
//!
//! Outlines are geometry, not pixels: the scene is encoded at the output
//! size with no raster limit (`--max-pixels` and the 65,536-pixel side are
//! for rendering; [`crate::size::outline_size`]) and nothing is culled
//! (paths outside the viewBox or invisible are expanded like any other;
//! `strokex_encode::encode_all`): [`crate::Renderer::encode_outline_svg`]. Every painted path (fills included, in
//! paint order; clip paths are not painted and left out) is a list of
//! directed lines in output pixels that form closed loops under the
//! nonzero rule. A mask's content is not painted either: it is left out,
//! and the mask is named among what the outlines drop.
//!
//! * JSON: `{"tolerance": T, "width": W, "height": H, "paths": [{"id": ID,
//!   "kind": "fill"|"stroke", "fill_rule": "nonzero"|"evenodd", "opacity":
//!   O, "paint": PAINT, "segments": [[x0, y0, x1, y1], ...]}, ...]}`, one
//!   entry per painted path. `ID` is the written id (below), or the path's
//!   number among the painted paths when the element has none. `fill_rule`
//!   is the rule the outline is filled with: the fill's own for fills,
//!   `nonzero` for stroke outlines. `PAINT` is `{"type": "solid", "rgba":
//!   [r, g, b, a]}` (0..1, straight), `{"type": "linear", "x1", "y1", "x2",
//!   "y2", ...}` or `{"type": "radial", "cx", "cy", "r", "fx", "fy", "fr",
//!   ...}` with `"transform": [a, b, c, d, e, f]` (gradient space to output
//!   pixels, SVG matrix order), `"spread"` and `"stops": [{"offset",
//!   "rgba"}]`, or `{"type": NAME}` for a paint not drawn yet (`pattern`).
//!   Numbers are the f32 values in their shortest round-trip form.
//! * SVG ("stroke to path"): the lines of each path chained into contours
//!   (a line follows another when its start point equals, bit for bit, the
//!   other's end point), one `<path>` per painted path, filled with the
//!   path's paint: its solid colour or its gradient (written into `<defs>`
//!   in output pixels, `gradientUnits="userSpaceOnUse"`), and its opacity.
//!   Stroke outlines and non-zero fills use `nonzero`; even-odd fills keep
//!   `evenodd`. Lines that do not chain into closed loops are written as
//!   open subpaths, and counted.
//!
//! Ids are unique in both formats: an element with a fill and a stroke
//! gives `ID` (the fill) and `ID-stroke`; an id taken already gets `-2`,
//! `-3`, … ; gradients are `gradient-N`, also kept apart from element ids.
//!
//! What neither format keeps is listed in [`Outlines::dropped`] (group
//! opacity, clips, masks, blend modes, the pixels of images and patterns,
//! a filtered group's content (its outline is its layer's rectangle), and
//! the features not drawn yet), so that a caller can warn: the SVG renders like
//! the input exactly when that list is empty.

use std::collections::{BTreeSet, HashMap};
use std::fmt::Write as _;
use std::time::Duration;

use serde::Serialize;
use strokex_encode::{
    Color, Encoding, FillRule, Gradient, GradientKind, Line, LineSoup, Paint, Spread, Style,
};

use crate::{Error, Warning};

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
    /// Features of the scene that are not drawn yet (filters, patterns, …),
    /// sorted, each once.
    pub not_drawn: Vec<&'static str>,
    /// What the outlines leave out (module docs): `"group opacity"`,
    /// `"clip-path"`, then [`Outlines::not_drawn`]; sorted, each once.
    pub dropped: Vec<&'static str>,
    /// What the parser warned about.
    pub warnings: Vec<Warning>,
}

/// Which draws and groups belong to a mask's content (between
/// `BeginMask` and `EndMask`, at any depth): a mask is not painted, so its
/// paths are no outlines, and what its groups do is dropped with it.
struct MaskContent {
    draws: Vec<bool>,
    groups: Vec<bool>,
}

impl MaskContent {
    fn of(enc: &Encoding) -> MaskContent {
        use strokex_encode::SceneItem;
        let mut out = MaskContent {
            draws: vec![false; enc.draws.len()],
            groups: vec![false; enc.groups.len()],
        };
        let mut depth = 0usize;
        for item in &enc.scene {
            match *item {
                SceneItem::BeginMask(_) => depth += 1,
                SceneItem::EndMask => depth = depth.saturating_sub(1),
                SceneItem::Draw(i) if depth > 0 => {
                    if let Some(d) = out.draws.get_mut(i as usize) {
                        *d = true;
                    }
                }
                SceneItem::Begin(g) if depth > 0 => {
                    if let Some(d) = out.groups.get_mut(g as usize) {
                        *d = true;
                    }
                }
                _ => {}
            }
        }
        out
    }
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
        let masks = MaskContent::of(enc);
        let styles = enc.styles_per_path();
        let mut paths = Vec::new();
        for (i, draw) in enc.draws.iter().enumerate() {
            if clip[i] || masks.draws[i] {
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
        let mut dropped: BTreeSet<&'static str> = enc.unsupported.iter().copied().collect();
        // The groups of a mask's content go with the mask: its region is a
        // clip of the encoder's, not a `clip-path` of the file.
        let painted = || {
            enc.groups
                .iter()
                .zip(&masks.groups)
                .filter(|(_, in_mask)| !**in_mask)
                .map(|(g, _)| g)
        };
        if painted().any(|g| g.opacity < 1.0) {
            dropped.insert("group opacity");
        }
        if painted().any(|g| g.clipped) {
            dropped.insert("clip-path");
        }
        if painted().any(|g| g.masked) {
            dropped.insert("mask");
        }
        if painted().any(|g| g.blend != strokex_encode::BlendMode::Normal) {
            dropped.insert("mix-blend-mode");
        }
        for p in &paths {
            match p.paint {
                Paint::Unsupported(what) => {
                    dropped.insert(what);
                }
                // An outline holds no pixels: the image's rectangle stays,
                // its content is dropped; for a filtered group that
                // rectangle is its layer's, for a pattern the path's own.
                Paint::Image(ref ip) => {
                    dropped.insert(match enc.images.get(ip.image as usize) {
                        Some(strokex_encode::ImageSource::Scene(s)) if s.is_filter_layer() => {
                            "filter"
                        }
                        Some(strokex_encode::ImageSource::Scene(_)) => "pattern",
                        _ => "image",
                    });
                }
                _ => {}
            }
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
            dropped: dropped.into_iter().collect(),
            warnings: Vec::new(),
        })
    }

    /// The id each path is written with (module docs), empty for none.
    pub fn ids(&self) -> Vec<String> {
        let filled: BTreeSet<&str> = self
            .paths
            .iter()
            .filter(|p| !p.style.is_stroke() && !p.id.is_empty())
            .map(|p| p.id.as_str())
            .collect();
        let mut taken = BTreeSet::new();
        self.paths
            .iter()
            .map(|p| {
                if p.id.is_empty() {
                    return String::new();
                }
                let base = if p.style.is_stroke() && filled.contains(p.id.as_str()) {
                    format!("{}-stroke", p.id)
                } else {
                    p.id.clone()
                };
                unique(base, &mut taken)
            })
            .collect()
    }

    /// Lines over all paths.
    pub fn n_lines(&self) -> usize {
        self.paths.iter().map(|p| p.lines.len()).sum()
    }

    /// The JSON document (module docs), with a final newline.
    pub fn to_json(&self) -> String {
        let ids = self.ids();
        let paths = self
            .paths
            .iter()
            .zip(ids)
            .enumerate()
            .map(|(i, (p, id))| JsonPath {
                id: if id.is_empty() { i.to_string() } else { id },
                kind: if p.style.is_stroke() {
                    "stroke"
                } else {
                    "fill"
                },
                fill_rule: fill_rule(&p.style),
                opacity: p.opacity,
                paint: PaintJson(&p.paint),
                segments: p
                    .lines
                    .iter()
                    .map(|l| [l.p0[0], l.p0[1], l.p1[0], l.p1[1]])
                    .collect(),
            })
            .collect();
        // Finite numbers and strings always serialize (`new` refuses
        // non-finite coordinates; paint values come from usvg, which keeps
        // them finite, and a non-finite one would serialize as null).
        let mut s = serde_json::to_string(&JsonOut {
            tolerance: self.tolerance,
            width: self.width,
            height: self.height,
            paths,
        })
        .expect("outlines serialize as JSON");
        s.push('\n');
        s
    }

    /// The SVG document (module docs).
    pub fn to_svg(&self) -> SvgOut {
        let (w, h) = (self.width, self.height);
        let ids = self.ids();
        let mut taken: BTreeSet<String> = ids.iter().filter(|i| !i.is_empty()).cloned().collect();
        let mut defs = String::new();
        let mut body = String::new();
        let mut open_lines = 0;
        for (p, id) in self.paths.iter().zip(&ids) {
            let (fill, alpha) = match &p.paint {
                Paint::Solid(c) => (hex(c), c.a),
                Paint::Gradient(g) => {
                    let gid = unique("gradient-1".into(), &mut taken);
                    write_gradient(&mut defs, &gid, g);
                    (format!("url(#{gid})"), 1.0)
                }
                _ => ("#000000".into(), 1.0),
            };
            let opacity = (p.opacity * alpha).clamp(0.0, 1.0);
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
            body.push_str("  <path");
            if !id.is_empty() {
                let _ = write!(body, r#" id="{}""#, escape_attr(id));
            }
            let _ = writeln!(
                body,
                r#" fill="{fill}" fill-opacity="{opacity}" fill-rule="{}" d="{d}"/>"#,
                fill_rule(&p.style)
            );
        }
        // Writing to a String cannot fail.
        let mut text = String::new();
        let _ = writeln!(
            text,
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}">"#
        );
        if !defs.is_empty() {
            let _ = write!(text, "  <defs>\n{defs}  </defs>\n");
        }
        text.push_str(&body);
        text.push_str("</svg>\n");
        SvgOut { text, open_lines }
    }
}

/// `base`, or `base-2`, `base-3`, … : the first not in `taken` (taken now).
/// A base ending in `-1` counts from there instead (`gradient-1`,
/// `gradient-2`, …).
fn unique(base: String, taken: &mut BTreeSet<String>) -> String {
    let (stem, mut n) = match base.strip_suffix("-1") {
        Some(stem) => (stem.to_string(), 1),
        None => (base.clone(), 1),
    };
    let mut cand = base;
    while taken.contains(&cand) {
        n += 1;
        cand = format!("{stem}-{n}");
    }
    taken.insert(cand.clone());
    cand
}

/// The rule an outline is filled with.
fn fill_rule(style: &Style) -> &'static str {
    match style {
        Style::Fill(FillRule::EvenOdd) => "evenodd",
        _ => "nonzero",
    }
}

/// `#rrggbb` of a straight colour.
fn hex(c: &Color) -> String {
    let [r, g, b] = [c.r, c.g, c.b].map(channel);
    format!("#{r:02x}{g:02x}{b:02x}")
}

fn spread_name(s: Spread) -> &'static str {
    match s {
        Spread::Pad => "pad",
        Spread::Reflect => "reflect",
        Spread::Repeat => "repeat",
    }
}

/// A gradient element for `<defs>`, in output pixels.
fn write_gradient(out: &mut String, id: &str, g: &Gradient) {
    let m = g.transform.0;
    let common = format!(
        r#"id="{id}" gradientUnits="userSpaceOnUse" spreadMethod="{}" gradientTransform="matrix({} {} {} {} {} {})""#,
        spread_name(g.spread),
        m[0],
        m[1],
        m[2],
        m[3],
        m[4],
        m[5]
    );
    let end = match g.kind {
        GradientKind::Linear { x1, y1, x2, y2 } => {
            let _ = writeln!(
                out,
                r#"    <linearGradient {common} x1="{x1}" y1="{y1}" x2="{x2}" y2="{y2}">"#
            );
            "linearGradient"
        }
        GradientKind::Radial {
            cx,
            cy,
            r,
            fx,
            fy,
            fr,
        } => {
            let _ = write!(
                out,
                r#"    <radialGradient {common} cx="{cx}" cy="{cy}" r="{r}" fx="{fx}" fy="{fy}""#
            );
            if fr != 0.0 {
                let _ = write!(out, r#" fr="{fr}""#);
            }
            out.push_str(">\n");
            "radialGradient"
        }
    };
    for s in &g.stops {
        let _ = writeln!(
            out,
            r#"      <stop offset="{}" stop-color="{}" stop-opacity="{}"/>"#,
            s.offset,
            hex(&s.color),
            s.color.a.clamp(0.0, 1.0)
        );
    }
    let _ = writeln!(out, "    </{end}>");
}

#[derive(Serialize)]
struct JsonOut<'a> {
    tolerance: f32,
    width: u32,
    height: u32,
    paths: Vec<JsonPath<'a>>,
}

#[derive(Serialize)]
struct JsonPath<'a> {
    id: String,
    kind: &'static str,
    fill_rule: &'static str,
    opacity: f32,
    paint: PaintJson<'a>,
    segments: Vec<[f32; 4]>,
}

fn rgba(c: &Color) -> [f32; 4] {
    [c.r, c.g, c.b, c.a]
}

/// A paint as JSON (module docs). Written by hand so that numbers stay
/// f32 (shortest round-trip form), as everywhere else in the document.
struct PaintJson<'a>(&'a Paint);

/// A gradient stop as JSON.
#[derive(Serialize)]
struct StopJson {
    offset: f32,
    rgba: [f32; 4],
}

impl Serialize for PaintJson<'_> {
    fn serialize<S: serde::Serializer>(&self, ser: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap as _;
        let mut m = ser.serialize_map(None)?;
        match self.0 {
            Paint::Solid(c) => {
                m.serialize_entry("type", "solid")?;
                m.serialize_entry("rgba", &rgba(c))?;
            }
            Paint::Gradient(g) => {
                match g.kind {
                    GradientKind::Linear { x1, y1, x2, y2 } => {
                        m.serialize_entry("type", "linear")?;
                        for (k, v) in [("x1", x1), ("y1", y1), ("x2", x2), ("y2", y2)] {
                            m.serialize_entry(k, &v)?;
                        }
                    }
                    GradientKind::Radial {
                        cx,
                        cy,
                        r,
                        fx,
                        fy,
                        fr,
                    } => {
                        m.serialize_entry("type", "radial")?;
                        for (k, v) in [
                            ("cx", cx),
                            ("cy", cy),
                            ("r", r),
                            ("fx", fx),
                            ("fy", fy),
                            ("fr", fr),
                        ] {
                            m.serialize_entry(k, &v)?;
                        }
                    }
                }
                m.serialize_entry("transform", &g.transform.0)?;
                m.serialize_entry("spread", spread_name(g.spread))?;
                let stops: Vec<StopJson> = g
                    .stops
                    .iter()
                    .map(|s| StopJson {
                        offset: s.offset,
                        rgba: rgba(&s.color),
                    })
                    .collect();
                m.serialize_entry("stops", &stops)?;
            }
            Paint::Image(_) => m.serialize_entry("type", "image")?,
            Paint::Unsupported(what) => m.serialize_entry("type", what)?,
        }
        m.end()
    }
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
