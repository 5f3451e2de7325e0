//! Structural checks of an encoding before rasterizing: every index the
//! renderer follows must be in range, the group tree must be parent before
//! child, and clip references must not loop. The renderer then indexes
//! without further checks and cannot panic on a malformed encoding.

use crate::RasterError;
use strokex_encode::{Encoding, FillRule, SegmentIndices, Style};

fn bad(msg: String) -> RasterError {
    RasterError::Malformed(msg)
}

/// The fill rule of every path (a stroke outline is filled nonzero), with
/// the style lookup bounds-checked.
pub fn path_rules(enc: &Encoding) -> Result<Vec<FillRule>, RasterError> {
    let scan = strokex_encode::exclusive_scan(&enc.path_tags);
    let mut out = Vec::with_capacity(enc.draws.len());
    for (i, (&tag, &m)) in enc.path_tags.iter().zip(&scan).enumerate() {
        if !tag.is_path_end() {
            continue;
        }
        let ix = SegmentIndices::resolve(tag, m);
        let style = enc.styles.get(ix.style as usize).ok_or_else(|| {
            bad(format!(
                "tag {i}: style index {} of {}",
                ix.style as i64,
                enc.styles.len()
            ))
        })?;
        out.push(match style {
            Style::Fill(rule) => *rule,
            Style::Stroke(_) => FillRule::NonZero,
        });
    }
    if out.len() != enc.draws.len() {
        return Err(bad(format!(
            "{} path ends in the tag stream but {} draws",
            out.len(),
            enc.draws.len()
        )));
    }
    Ok(out)
}

/// Checks groups, draws and clips of one encoding (not its clips' own
/// encodings: those are checked when they are prepared).
pub(crate) fn check(enc: &Encoding) -> Result<(), RasterError> {
    let ng = enc.groups.len();
    let nc = enc.clips.len();
    if ng == 0 && !enc.draws.is_empty() {
        return Err(bad("draws but no root group".into()));
    }
    for (i, g) in enc.groups.iter().enumerate() {
        if i > 0 && g.parent as usize >= i {
            return Err(bad(format!(
                "group {i}: parent {} is not before it",
                g.parent
            )));
        }
        if !(0.0..=1.0).contains(&g.opacity) {
            return Err(bad(format!("group {i}: opacity {}", g.opacity)));
        }
        if let Some(c) = g.clip {
            if c as usize >= nc {
                return Err(bad(format!("group {i}: clip {c} of {nc}")));
            }
        }
    }
    for (i, d) in enc.draws.iter().enumerate() {
        if d.group as usize >= ng {
            return Err(bad(format!("draw {i}: group {} of {ng}", d.group)));
        }
        if !(0.0..=1.0).contains(&d.opacity) {
            return Err(bad(format!("draw {i}: opacity {}", d.opacity)));
        }
    }
    for (i, c) in enc.clips.iter().enumerate() {
        // Follow the clip-of-clip chain; longer than the list means a loop.
        let mut cur = c.clip;
        let mut steps = 0;
        while let Some(n) = cur {
            if n as usize >= nc {
                return Err(bad(format!("clip {i}: clip {n} of {nc}")));
            }
            steps += 1;
            if steps > nc {
                return Err(bad(format!("clip {i}: clip-path references loop")));
            }
            cur = enc.clips[n as usize].clip;
        }
    }
    Ok(())
}
