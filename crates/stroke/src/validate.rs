//! Input checks before expansion: non-finite numbers anywhere in the
//! geometry, transforms or styles are rejected with an error naming where
//! they are, so that NaN never reaches the output; structural errors of the
//! streams (16-bit coordinates, index ranges) are reported as malformed.

use strokex_encode::{Encoding, Style, TagMonoid};

use crate::StrokeError;

/// Check `enc` with its exclusive tag scan `monoids`.
pub fn validate(enc: &Encoding, monoids: &[TagMonoid]) -> Result<(), StrokeError> {
    validate_last(enc, monoids.last())
}

/// [`validate`] given only the exclusive prefix of the last tag (all the
/// checks need), so a caller without the whole scan can run it.
pub fn validate_last(enc: &Encoding, last_monoid: Option<&TagMonoid>) -> Result<(), StrokeError> {
    for (i, p) in enc.path_data.iter().enumerate() {
        if !(p[0].is_finite() && p[1].is_finite()) {
            return Err(StrokeError::NonFinite(format!(
                "path data point {i}: {p:?}"
            )));
        }
    }
    for (i, t) in enc.transforms.iter().enumerate() {
        if t.0.iter().any(|v| !v.is_finite()) {
            return Err(StrokeError::NonFinite(format!("transform {i}: {:?}", t.0)));
        }
    }
    for (i, s) in enc.styles.iter().enumerate() {
        if let Style::Stroke(s) = s {
            let finite = s.width.is_finite()
                && s.miter_limit.is_finite()
                && s.dash_offset.is_finite()
                && s.dash_array.iter().all(|d| d.is_finite());
            if !finite {
                return Err(StrokeError::NonFinite(format!("stroke style {i}: {s:?}")));
            }
        }
    }
    for (i, t) in enc.path_tags.iter().enumerate() {
        if !t.is_f32() {
            return Err(StrokeError::Malformed(format!(
                "tag {i}: 16-bit coordinates"
            )));
        }
        if t.count() == 0 {
            return Err(StrokeError::Malformed(format!(
                "tag {i}: coordinate count 0"
            )));
        }
    }
    if let (Some(&last_m), Some(&last_t)) = (last_monoid, enc.path_tags.last()) {
        let total = last_m.combine(TagMonoid::new(last_t));
        if total.path_ix as usize != enc.draws.len() {
            return Err(StrokeError::Malformed(format!(
                "{} path-end bits but {} draws",
                total.path_ix,
                enc.draws.len()
            )));
        }
        if !last_t.is_path_end() {
            return Err(StrokeError::Malformed(
                "last tag has no path-end bit".into(),
            ));
        }
    } else if !enc.draws.is_empty() {
        return Err(StrokeError::Malformed("draws without path tags".into()));
    }
    Ok(())
}
