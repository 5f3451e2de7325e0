//! usvg paints to draw-stream paints.
//!
//! usvg 0.50 resolves gradient `objectBoundingBox` units while parsing: it
//! multiplies a bounding-box transform into the gradient transform and keeps
//! `userSpaceOnUse` coordinates (`paint_server.rs`, `process_paint`). So the
//! gradient geometry here is in the path's user space, and the stored
//! transform is `root * path.abs_transform * gradientTransform`, which maps
//! gradient space to output pixels. Stop opacity is folded into stop alpha.

use crate::affine::Affine;
use crate::{Color, Gradient, GradientKind, Paint, Spread, Stop};

fn color(c: usvg::Color, alpha: f32) -> Color {
    Color {
        r: f32::from(c.red) / 255.0,
        g: f32::from(c.green) / 255.0,
        b: f32::from(c.blue) / 255.0,
        a: alpha,
    }
}

fn spread(s: usvg::SpreadMethod) -> Spread {
    match s {
        usvg::SpreadMethod::Pad => Spread::Pad,
        usvg::SpreadMethod::Reflect => Spread::Reflect,
        usvg::SpreadMethod::Repeat => Spread::Repeat,
    }
}

fn stops(s: &[usvg::Stop]) -> Vec<Stop> {
    s.iter()
        .map(|s| Stop {
            offset: s.offset().get(),
            color: color(s.color(), s.opacity().get()),
        })
        .collect()
}

/// Converts a paint. `path_to_pixels` is the path's full transform. Returns
/// the name of the first non-finite quantity on failure.
pub(crate) fn convert(p: &usvg::Paint, path_to_pixels: Affine) -> Result<Paint, &'static str> {
    let gradient = |base: &usvg::BaseGradient, kind: GradientKind, coords: &[f32]| {
        if coords.iter().any(|v| !v.is_finite()) {
            return Err("gradient geometry");
        }
        let transform = path_to_pixels
            .then_apply(Affine::from_usvg(base.transform()))
            .to_f32()
            .ok_or("gradient transform")?;
        let stops = stops(base.stops());
        if stops
            .iter()
            .any(|s| !(s.offset.is_finite() && s.color.a.is_finite()))
        {
            return Err("gradient stop");
        }
        Ok(Paint::Gradient(Gradient {
            kind,
            transform,
            spread: spread(base.spread_method()),
            stops,
        }))
    };
    match p {
        usvg::Paint::Color(c) => Ok(Paint::Solid(color(*c, 1.0))),
        usvg::Paint::LinearGradient(g) => {
            let (x1, y1, x2, y2) = (g.x1(), g.y1(), g.x2(), g.y2());
            gradient(
                g,
                GradientKind::Linear { x1, y1, x2, y2 },
                &[x1, y1, x2, y2],
            )
        }
        usvg::Paint::RadialGradient(g) => {
            let (cx, cy, r, fx, fy, fr) =
                (g.cx(), g.cy(), g.r().get(), g.fx(), g.fy(), g.fr().get());
            gradient(
                g,
                GradientKind::Radial {
                    cx,
                    cy,
                    r,
                    fx,
                    fy,
                    fr,
                },
                &[cx, cy, r, fx, fy, fr],
            )
        }
        usvg::Paint::Pattern(_) => Ok(Paint::Unsupported("pattern")),
    }
}
