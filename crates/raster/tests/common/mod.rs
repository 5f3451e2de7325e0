//! Hand-built encodings for the compositor tests: polygons written into the
//! streams as line segments, in a scene stream written item by item, plus
//! the same polygons as line soup.
#![allow(dead_code)]

use strokex_encode::{
    bits, Color, Draw, Encoding, FillRule, Gradient, GradientKind, Group, Paint, PathTag,
    SceneItem, Spread, Stop, Style, Transform,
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
    /// A scene with its root group open (opacity 1, no clip).
    pub fn new(width: u32, height: u32) -> SceneBuilder {
        let mut s = SceneBuilder {
            enc: Encoding {
                width,
                height,
                ..Encoding::default()
            },
            lines: Vec::new(),
        };
        s.begin(1.0, false);
        s
    }

    /// Opens a group; `clipped` when a clip (`begin_clip` … `end_clip`)
    /// follows its content. Returns its index.
    pub fn begin(&mut self, opacity: f32, clipped: bool) -> u32 {
        let g = self.enc.groups.len() as u32;
        self.enc.groups.push(Group {
            opacity,
            clipped,
            ..Group::plain()
        });
        self.enc.scene.push(SceneItem::Begin(g));
        g
    }

    pub fn end(&mut self) {
        self.enc.scene.push(SceneItem::End);
    }

    pub fn begin_clip(&mut self) {
        self.enc.scene.push(SceneItem::BeginClip);
    }

    pub fn end_clip(&mut self) {
        self.enc.scene.push(SceneItem::EndClip);
    }

    /// Draws a polygon where the stream is.
    pub fn fill(&mut self, pts: &[[f32; 2]], rule: FillRule, paint: Paint, opacity: f32) {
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
        enc.scene.push(SceneItem::Draw(enc.draws.len() as u32));
        enc.draws.push(Draw {
            paint,
            opacity,
            id: String::new(),
            coverage: strokex_encode::Coverage::Area,
        });
        self.lines.push(polygon(pts));
    }

    /// The encoding, with the root group closed.
    pub fn encoding(&self) -> Encoding {
        let mut enc = self.enc.clone();
        enc.scene.push(SceneItem::End);
        enc
    }
}
