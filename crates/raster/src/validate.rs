//! Structural checks of an encoding before rasterizing: every index the
//! renderer follows must be in range, and the scene stream must be
//! balanced, draw every path once in order, and nest no deeper than
//! [`MAX_NESTING`]. The renderer then indexes without further checks and
//! cannot panic on a malformed encoding.

use crate::RasterError;
use strokex_encode::{Encoding, FillRule, SceneItem, SegmentIndices, Style};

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

/// Deepest nesting of groups and clips the scene stream may have. usvg
/// itself refuses deeper documents long before this.
pub const MAX_NESTING: usize = 1 << 12;

/// Checks the draws, groups and scene stream of an encoding.
pub(crate) fn check(enc: &Encoding) -> Result<(), RasterError> {
    for (i, g) in enc.groups.iter().enumerate() {
        if !(0.0..=1.0).contains(&g.opacity) {
            return Err(bad(format!("group {i}: opacity {}", g.opacity)));
        }
    }
    for (i, d) in enc.draws.iter().enumerate() {
        if !(0.0..=1.0).contains(&d.opacity) {
            return Err(bad(format!("draw {i}: opacity {}", d.opacity)));
        }
    }
    // Open spans, and for a group how far its tail has come.
    enum Span {
        /// A group: its index, whether its clip was seen, masks seen.
        Group(u32, bool, u32),
        /// A clip: whether its own clip was seen.
        Clip(bool),
        Mask,
    }
    let mut open: Vec<Span> = Vec::new();
    let (mut next_draw, mut next_group) = (0u32, 0u32);
    for (at, item) in enc.scene.iter().enumerate() {
        let err = |m: &str| bad(format!("scene item {at}: {m}"));
        match *item {
            SceneItem::Draw(i) => {
                if i != next_draw || i as usize >= enc.draws.len() {
                    return Err(err(&format!("draws path {i}, expected {next_draw}")));
                }
                match open.last() {
                    None => return Err(err("draw outside any group")),
                    Some(Span::Group(_, clip, masks)) if *clip || *masks > 0 => {
                        return Err(err("draw after the group's clip or mask"));
                    }
                    Some(Span::Clip(true)) => return Err(err("draw after a clip's own clip")),
                    _ => {}
                }
                next_draw += 1;
            }
            SceneItem::Begin(g) => {
                if g != next_group || g as usize >= enc.groups.len() {
                    return Err(err(&format!("opens group {g}, expected {next_group}")));
                }
                if let Some(Span::Group(_, clip, masks)) = open.last() {
                    if *clip || *masks > 0 {
                        return Err(err("group after the parent's clip or mask"));
                    }
                }
                next_group += 1;
                open.push(Span::Group(g, false, 0));
            }
            SceneItem::BeginClip => match open.last_mut() {
                Some(Span::Group(g, seen, 0)) if enc.groups[*g as usize].clipped && !*seen => {
                    *seen = true;
                    open.push(Span::Clip(false));
                }
                // A clip of a clip path nests at the end of the clip.
                Some(Span::Clip(seen)) if !*seen => {
                    *seen = true;
                    open.push(Span::Clip(false));
                }
                _ => return Err(err("a clip where none belongs")),
            },
            SceneItem::EndClip => match open.pop() {
                Some(Span::Clip(_)) => {}
                _ => return Err(err("EndClip without BeginClip")),
            },
            SceneItem::BeginMask(_) => match open.last_mut() {
                Some(Span::Group(g, _, masks)) if enc.groups[*g as usize].masked => {
                    *masks += 1;
                    open.push(Span::Mask);
                }
                _ => return Err(err("a mask where none belongs")),
            },
            SceneItem::EndMask => match open.pop() {
                Some(Span::Mask) => {}
                _ => return Err(err("EndMask without BeginMask")),
            },
            SceneItem::End => match open.pop() {
                Some(Span::Group(g, clip, masks)) => {
                    let group = &enc.groups[g as usize];
                    if group.clipped != clip || group.masked != (masks > 0) {
                        return Err(err(&format!(
                            "group {g}: clip or mask missing or not declared"
                        )));
                    }
                }
                _ => return Err(err("End without Begin")),
            },
        }
        if open.len() > MAX_NESTING {
            return Err(err(&format!(
                "groups and clips nested deeper than {MAX_NESTING}"
            )));
        }
    }
    if !open.is_empty() {
        return Err(bad(format!(
            "scene stream ends with {} spans open",
            open.len()
        )));
    }
    if next_draw as usize != enc.draws.len() || next_group as usize != enc.groups.len() {
        return Err(bad(format!(
            "scene stream draws {next_draw} of {} paths and opens {next_group} of {} groups",
            enc.draws.len(),
            enc.groups.len()
        )));
    }
    Ok(())
}
