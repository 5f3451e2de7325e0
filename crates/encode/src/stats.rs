//! What a scene holds and which pipeline stages it needs (`strokex info`).
//!
//! Later stages read [`Stages`] to skip work the scene does not need.

use std::collections::{BTreeMap, BTreeSet};

use crate::{Cap, Encoding, Join, Style};

/// Counts over an encoding, clip paths included (they are paths of the one
/// stream). Segment counts are of encoded segments: inserted closing lines
/// (and the zero-length line of `M x y Z`) count as lines, stroke cap
/// markers are counted apart.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SceneStats {
    pub paths: usize,
    /// Of `paths`, those drawn as clip content (their coverage only).
    pub clip_paths: usize,
    pub fill_paths: usize,
    pub stroke_paths: usize,
    pub subpaths: usize,
    pub lines: usize,
    pub quads: usize,
    pub cubics: usize,
    pub cap_markers: usize,
    /// Stroked paths by join.
    pub joins: BTreeMap<&'static str, usize>,
    /// Stroked paths by cap (start and end cap each counted once per path,
    /// once when equal).
    pub caps: BTreeMap<&'static str, usize>,
    pub dashed: usize,
    /// Largest singular value over all transforms in the transform stream.
    pub max_transform_scale: f32,
    /// Unsupported features present, sorted and unique.
    pub unsupported: Vec<&'static str>,
    /// Paint left out by the encoder (outside the output, or invisible).
    pub skipped: crate::Skipped,
    /// Offscreen scenes ([`crate::SubScene`]), nested ones included:
    /// layers of filtered groups, and pattern tiles.
    pub filter_layers: usize,
    pub pattern_tiles: usize,
    /// Paths inside those offscreen scenes, nested ones included: drawn
    /// into their images, not counted in `paths` or the counts above.
    pub offscreen_paths: usize,
    /// Of `paths`, those drawn without anti-aliasing (`Coverage::Aliased`).
    pub aliased_paths: usize,
    /// Of `paths`, those covered by tiny-skia's 4 × 4 samples
    /// (`Coverage::Sampled`: `--anti-alias resvg`).
    pub sampled_paths: usize,
    /// What the scene uses, offscreen scenes included ([`features`]).
    pub features: BTreeSet<&'static str>,
}

/// The features of `enc` and of its offscreen scenes, by name: `fill`,
/// `stroke`, `dash`, `curves`, `clip`, `mask`, `group opacity`,
/// `blend mode`, `isolation`, `gradient`, `raster image`, `filter`,
/// `pattern`, `aliased` (`shape-rendering` crispEdges / optimizeSpeed),
/// `sampled` (`--anti-alias resvg`).
pub fn features(enc: &Encoding) -> BTreeSet<&'static str> {
    let mut f = BTreeSet::new();
    let mut stack: Vec<&Encoding> = vec![enc];
    while let Some(e) = stack.pop() {
        for style in e.styles_per_path() {
            match style {
                Style::Fill(_) => f.insert("fill"),
                Style::Stroke(s) if !s.dash_array.is_empty() => {
                    f.insert("stroke");
                    f.insert("dash")
                }
                Style::Stroke(_) => f.insert("stroke"),
            };
        }
        // A stroke's cap marker has count 2 but is no curve.
        let scan = crate::exclusive_scan(&e.path_tags);
        for (&tag, &m) in e.path_tags.iter().zip(&scan) {
            let ix = crate::SegmentIndices::resolve(tag, m);
            let stroked = e
                .styles
                .get(ix.style as usize)
                .is_some_and(Style::is_stroke);
            if !(stroked && tag.is_subpath_end()) && matches!(tag.count(), 2 | 3) {
                f.insert("curves");
                break;
            }
        }
        for g in &e.groups {
            for (on, name) in [
                (g.clipped, "clip"),
                (g.masked, "mask"),
                (g.opacity < 1.0, "group opacity"),
                (g.blend != crate::BlendMode::Normal, "blend mode"),
                (g.isolate, "isolation"),
            ] {
                if on {
                    f.insert(name);
                }
            }
        }
        for d in &e.draws {
            match d.coverage {
                crate::Coverage::Aliased => {
                    f.insert("aliased");
                }
                crate::Coverage::Sampled => {
                    f.insert("sampled");
                }
                crate::Coverage::Area => {}
            }
            if let crate::Paint::Gradient(_) = d.paint {
                f.insert("gradient");
            }
        }
        for img in &e.images {
            match img {
                crate::ImageSource::Scene(sub) => {
                    f.insert(if sub.is_filter_layer() {
                        "filter"
                    } else {
                        "pattern"
                    });
                    stack.push(&sub.encoding);
                }
                _ => {
                    f.insert("raster image");
                }
            }
        }
    }
    f
}

/// Which stages a scene needs.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Stages {
    /// Any path at all: the tag scan and flatten kernel run.
    pub flatten: bool,
    /// Any fill: flattening with no offset.
    pub fill: bool,
    /// Any stroke: offset curves, joins and caps.
    pub stroke: bool,
    /// Any quadratic or cubic: the cubic to Euler spiral conversion. A
    /// lines-only scene skips it.
    pub euler: bool,
    /// Any dashed stroke: the CPU dash pass.
    pub dash: bool,
}

pub fn join_name(j: Join) -> &'static str {
    match j {
        Join::Bevel => "bevel",
        Join::Miter => "miter",
        Join::MiterClip => "miter-clip",
        Join::Round => "round",
    }
}

pub fn cap_name(c: Cap) -> &'static str {
    match c {
        Cap::Butt => "butt",
        Cap::Square => "square",
        Cap::Round => "round",
    }
}

impl SceneStats {
    pub fn from_encoding(enc: &Encoding) -> SceneStats {
        let mut st = SceneStats {
            paths: enc.n_paths(),
            clip_paths: enc.clip_paths().iter().filter(|c| **c).count(),
            max_transform_scale: enc
                .transforms
                .iter()
                .map(|t| t.max_scale())
                .fold(0.0, f32::max),
            unsupported: enc.unsupported.clone(),
            skipped: enc.skipped,
            aliased_paths: enc
                .draws
                .iter()
                .filter(|d| d.coverage == crate::Coverage::Aliased)
                .count(),
            sampled_paths: enc
                .draws
                .iter()
                .filter(|d| d.coverage == crate::Coverage::Sampled)
                .count(),
            features: features(enc),
            ..SceneStats::default()
        };
        let mut stack: Vec<&Encoding> = vec![enc];
        while let Some(e) = stack.pop() {
            for img in &e.images {
                if let crate::ImageSource::Scene(sub) = img {
                    if sub.is_filter_layer() {
                        st.filter_layers += 1;
                    } else {
                        st.pattern_tiles += 1;
                    }
                    st.offscreen_paths += sub.encoding.n_paths();
                    stack.push(&sub.encoding);
                }
            }
        }
        for style in &enc.styles_per_path() {
            match style {
                Style::Fill(_) => st.fill_paths += 1,
                Style::Stroke(s) => {
                    st.stroke_paths += 1;
                    *st.joins.entry(join_name(s.join)).or_default() += 1;
                    *st.caps.entry(cap_name(s.start_cap)).or_default() += 1;
                    if s.end_cap != s.start_cap {
                        *st.caps.entry(cap_name(s.end_cap)).or_default() += 1;
                    }
                    if !s.dash_array.is_empty() {
                        st.dashed += 1;
                    }
                }
            }
        }
        let scan = crate::exclusive_scan(&enc.path_tags);
        for (&tag, &m) in enc.path_tags.iter().zip(&scan) {
            let ix = crate::SegmentIndices::resolve(tag, m);
            // A malformed stream (style index out of range) counts as fill
            // rather than panicking; `decode` reports such streams.
            let stroked = enc
                .styles
                .get(ix.style as usize)
                .is_some_and(Style::is_stroke);
            if tag.is_subpath_end() {
                st.subpaths += 1;
            }
            if stroked && tag.is_subpath_end() {
                st.cap_markers += 1;
                continue;
            }
            match tag.count() {
                1 => st.lines += 1,
                2 => st.quads += 1,
                3 => st.cubics += 1,
                _ => {}
            }
        }
        st
    }

    pub fn stages(&self) -> Stages {
        Stages {
            flatten: self.paths > 0,
            fill: self.fill_paths > 0,
            stroke: self.stroke_paths > 0,
            euler: self.quads + self.cubics > 0,
            dash: self.dashed > 0,
        }
    }
}

impl Encoding {
    /// The style of every path, in draw order, resolved through the
    /// one-to-many style mapping.
    pub fn styles_per_path(&self) -> Vec<&Style> {
        let scan = crate::exclusive_scan(&self.path_tags);
        let mut out = Vec::with_capacity(self.n_paths());
        for (&tag, &m) in self.path_tags.iter().zip(&scan) {
            if tag.is_path_end() {
                let ix = crate::SegmentIndices::resolve(tag, m);
                // Out-of-range indices only occur in malformed streams.
                if let Some(s) = self.styles.get(ix.style as usize) {
                    out.push(s);
                }
            }
        }
        out
    }
}
