//! Hand-built encodings for the compositor tests: polygons written into the
//! streams as line segments (so the stream decoder can flatten clip
//! encodings), plus the same polygons as line soup.
#![allow(dead_code)]

use strokex_encode::{
    bits, decode, Clip, Color, Draw, Encoding, FillRule, Gradient, GradientKind, Group, Paint,
    PathTag, Spread, Stop, Style, Transform,
};
use strokex_raster::{polygon, LineSeg};

pub struct SceneBuilder {
    pub enc: Encoding,
    pub lines: Vec<Vec<LineSeg>>,
}

pub fn rgba(r: f32, g: f32, b: f32, a: f32) -> Color {
    Color { r, g, b, a }
}

pub fn solid(r: f32, g: f32, b: f32) -> Paint {
    Paint::Solid(rgba(r, g, b, 1.0))
}

pub fn rect(x0: f32, y0: f32, x1: f32, y1: f32) -> Vec<[f32; 2]> {
    vec![[x0, y0], [x1, y0], [x1, y1], [x0, y1]]
}

pub fn linear(x1: f32, x2: f32, spread: Spread) -> Paint {
    Paint::Gradient(Gradient {
        kind: GradientKind::Linear {
            x1,
            y1: 0.0,
            x2,
            y2: 0.0,
        },
        transform: Transform::IDENTITY,
        spread,
        stops: vec![
            Stop {
                offset: 0.0,
                color: rgba(0.0, 0.0, 0.0, 1.0),
            },
            Stop {
                offset: 1.0,
                color: rgba(1.0, 1.0, 1.0, 1.0),
            },
        ],
    })
}

impl SceneBuilder {
    pub fn new(width: u32, height: u32) -> SceneBuilder {
        SceneBuilder {
            enc: Encoding {
                width,
                height,
                groups: vec![Group {
                    parent: 0,
                    opacity: 1.0,
                    clip: None,
                    unsupported: Vec::new(),
                }],
                ..Encoding::default()
            },
            lines: Vec::new(),
        }
    }

    pub fn group(&mut self, parent: u32, opacity: f32, clip: Option<u32>) -> u32 {
        self.enc.groups.push(Group {
            parent,
            opacity,
            clip,
            unsupported: Vec::new(),
        });
        self.enc.groups.len() as u32 - 1
    }

    pub fn fill(
        &mut self,
        pts: &[[f32; 2]],
        rule: FillRule,
        paint: Paint,
        opacity: f32,
        group: u32,
    ) {
        let enc = &mut self.enc;
        let first_tag = enc.path_tags.len();
        enc.path_data.push(pts[0]);
        for i in 0..pts.len() {
            enc.path_data.push(pts[(i + 1) % pts.len()]);
            let mut t = bits::F32 | bits::LINE;
            if i == pts.len() - 1 {
                t |= bits::SUBPATH_END | bits::PATH_END;
            }
            enc.path_tags.push(PathTag(t));
        }
        let mut first = bits::STYLE;
        if enc.transforms.is_empty() {
            enc.transforms.push(Transform::IDENTITY);
            first |= bits::TRANSFORM;
        }
        enc.path_tags[first_tag].0 |= first;
        enc.styles.push(Style::Fill(rule));
        if let Paint::Unsupported(what) = paint {
            if !enc.unsupported.contains(&what) {
                enc.unsupported.push(what);
            }
        }
        enc.draws.push(Draw {
            paint,
            opacity,
            group,
            id: String::new(),
        });
        self.lines.push(polygon(pts));
    }

    /// Adds `clip` (built as its own scene, fill-only) to this scene's clips.
    pub fn clip(&mut self, clip: SceneBuilder, inner: Option<u32>) -> u32 {
        self.enc.clips.push(Clip {
            encoding: clip.enc,
            clip: inner,
        });
        self.enc.clips.len() as u32 - 1
    }
}

/// A clip flattener for line-only encodings: decodes the streams and maps
/// the points to pixels.
pub fn flatten_lines(enc: &Encoding) -> Result<Vec<Vec<LineSeg>>, String> {
    let paths = decode(enc).map_err(|e| e.to_string())?;
    let mut out = vec![Vec::new(); enc.draws.len()];
    for p in paths {
        for sp in &p.subpaths {
            for s in &sp.segments {
                let pts = s.points();
                if pts.len() != 2 {
                    return Err("curves are not supported by the test flattener".into());
                }
                out[p.path as usize].push(LineSeg::new(
                    p.transform.apply(pts[0]),
                    p.transform.apply(pts[1]),
                ));
            }
        }
    }
    Ok(out)
}
