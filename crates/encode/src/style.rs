//! usvg fill and stroke attributes to entries of the style stream.
//!
//! Dashes follow SVG 2 (painting, `stroke-dasharray`): a negative value or a
//! zero sum means a solid stroke, an odd-length list is repeated to even
//! length. usvg 0.50 already applies all three rules while parsing
//! (`conv_dasharray`), so [`normalize_dashes`] is idempotent on its output;
//! it exists so that the stream contract holds for any `usvg::Stroke`.
//! The dash offset is kept as given, negative values included.

use crate::{Cap, FillRule, Join, Stroke, Style};

pub(crate) fn fill_style(rule: usvg::FillRule) -> Style {
    Style::Fill(match rule {
        usvg::FillRule::NonZero => FillRule::NonZero,
        usvg::FillRule::EvenOdd => FillRule::EvenOdd,
    })
}

/// The stroke style, or the name of the first non-finite attribute.
pub(crate) fn stroke_style(s: &usvg::Stroke) -> Result<Style, &'static str> {
    let width = s.width().get();
    if !width.is_finite() {
        return Err("stroke width");
    }
    let miter_limit = s.miterlimit().get();
    if !miter_limit.is_finite() {
        return Err("stroke miter limit");
    }
    let dash_offset = s.dashoffset();
    if !dash_offset.is_finite() {
        return Err("stroke dash offset");
    }
    let raw = s.dasharray().unwrap_or(&[]);
    if raw.iter().any(|d| !d.is_finite()) {
        return Err("stroke dash array");
    }
    let cap = match s.linecap() {
        usvg::LineCap::Butt => Cap::Butt,
        usvg::LineCap::Round => Cap::Round,
        usvg::LineCap::Square => Cap::Square,
    };
    Ok(Style::Stroke(Stroke {
        width,
        join: match s.linejoin() {
            usvg::LineJoin::Miter => Join::Miter,
            usvg::LineJoin::MiterClip => Join::MiterClip,
            usvg::LineJoin::Round => Join::Round,
            usvg::LineJoin::Bevel => Join::Bevel,
        },
        start_cap: cap,
        end_cap: cap,
        miter_limit,
        dash_array: normalize_dashes(raw),
        dash_offset,
    }))
}

/// SVG 2 dash array rules (see the module docs); empty means solid. Input
/// values must be finite.
pub fn normalize_dashes(dashes: &[f32]) -> Vec<f32> {
    if dashes.iter().any(|&d| d < 0.0) {
        return Vec::new();
    }
    // Summed in f64 so that many tiny positive values are not lost.
    let sum: f64 = dashes.iter().map(|&d| f64::from(d)).sum();
    if sum <= 0.0 {
        return Vec::new();
    }
    let mut out = dashes.to_vec();
    if out.len() % 2 == 1 {
        out.extend_from_slice(dashes);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dash_rules() {
        assert_eq!(normalize_dashes(&[]), Vec::<f32>::new());
        assert_eq!(normalize_dashes(&[5.0]), vec![5.0, 5.0]);
        assert_eq!(
            normalize_dashes(&[1.0, 2.0, 3.0]),
            vec![1.0, 2.0, 3.0, 1.0, 2.0, 3.0]
        );
        assert_eq!(normalize_dashes(&[4.0, 1.0]), vec![4.0, 1.0]);
        assert_eq!(normalize_dashes(&[0.0, 0.0]), Vec::<f32>::new());
        assert_eq!(normalize_dashes(&[3.0, -1.0]), Vec::<f32>::new());
        // Idempotent on valid output.
        let v = normalize_dashes(&[1.0, 2.0, 3.0]);
        assert_eq!(normalize_dashes(&v), v);
    }
}
