//! Structural invariants every encoding must satisfy, whatever the scene.

use strokex_encode::{exclusive_scan, Encoding, SegmentIndices, TagMonoid};

/// Checks the stream layout rules of streams.rs and tag.rs; returns the
/// first violation.
pub fn check_structure(enc: &Encoding) -> Result<(), String> {
    let tags = &enc.path_tags;
    let scan = exclusive_scan(tags);
    let total = tags
        .iter()
        .fold(TagMonoid::IDENTITY, |a, &t| a.combine(TagMonoid::new(t)));
    if total.path_ix as usize != enc.draws.len() {
        return Err(format!(
            "{} path ends, {} draws",
            total.path_ix,
            enc.draws.len()
        ));
    }
    if total.trans_ix as usize != enc.transforms.len() {
        return Err("transform bits != transform entries".into());
    }
    if total.style_ix as usize != enc.styles.len() {
        return Err("style bits != style entries".into());
    }
    if total.pathseg_offset as usize != enc.path_data.len() {
        return Err(format!(
            "monoid point total {} != path data length {}",
            total.pathseg_offset,
            enc.path_data.len()
        ));
    }
    if let Some(last) = tags.last() {
        if !(last.is_path_end() && last.is_subpath_end()) {
            return Err("last tag does not end a path and subpath".into());
        }
        if !(tags[0].has_transform() && tags[0].has_style()) {
            return Err("first tag lacks transform/style bit".into());
        }
    } else if !(enc.draws.is_empty() && enc.path_data.is_empty() && enc.transforms.is_empty()) {
        return Err("no tags but other streams are not empty".into());
    }
    for (i, (&t, &m)) in tags.iter().zip(&scan).enumerate() {
        if !t.is_f32() {
            return Err(format!("tag {i}: F32 bit missing"));
        }
        if !(1..=3).contains(&t.count()) {
            return Err(format!("tag {i}: count {}", t.count()));
        }
        let first_of_path = i == 0 || tags[i - 1].is_path_end();
        if !first_of_path && (t.has_transform() || t.has_style()) {
            return Err(format!("tag {i}: transform/style bit inside a path"));
        }
        if t.is_path_end() && !t.is_subpath_end() {
            return Err(format!("tag {i}: path end without subpath end"));
        }
        let ix = SegmentIndices::resolve(t, m);
        let stroke = enc.styles[ix.style as usize].is_stroke();
        if stroke && t.is_subpath_end() && t.count() != 2 {
            return Err(format!("tag {i}: stroke marker count {}", t.count()));
        }
        if t.is_closed() && !(stroke && t.is_subpath_end()) {
            return Err(format!("tag {i}: CLOSED bit off a stroke marker"));
        }
        // A stroke subpath has at least one segment before its marker.
        if stroke && t.is_subpath_end() && (first_of_path || tags[i - 1].is_subpath_end()) {
            return Err(format!("tag {i}: marker without segments"));
        }
    }
    for w in enc.transforms.windows(2) {
        if w[0] == w[1] {
            return Err("consecutive equal transform entries (not shared)".into());
        }
    }
    for w in enc.styles.windows(2) {
        if w[0] == w[1] {
            return Err("consecutive equal style entries (not shared)".into());
        }
    }
    if enc.path_data.iter().flatten().any(|v| !v.is_finite()) {
        return Err("non-finite path data".into());
    }
    check_scene(enc)?;
    let mut sorted = enc.unsupported.clone();
    sorted.sort();
    sorted.dedup();
    if sorted != enc.unsupported {
        return Err("unsupported list not sorted and unique".into());
    }
    Ok(())
}

/// The scene stream: balanced, every path drawn once in order, every group
/// opened once in order, a clip exactly after the content of each clipped
/// group (or at the end of a clip, for a clip's own clip), mask spans after
/// that exactly for masked groups, and clip paths fill-only.
fn check_scene(enc: &Encoding) -> Result<(), String> {
    use strokex_encode::SceneItem;
    #[derive(PartialEq)]
    enum Span {
        /// A group: clipped, masked, and how far its tail has come (0
        /// content, 1 clip seen, 2 a mask seen).
        Group(bool, bool, u8),
        Clip,
        Mask,
    }
    let styles = enc.styles_per_path();
    let mut open: Vec<Span> = Vec::new();
    let mut clip_depth = 0;
    let (mut next_draw, mut next_group) = (0u32, 0u32);
    for (at, item) in enc.scene.iter().enumerate() {
        let in_tail = matches!(open.last(), Some(Span::Group(_, _, t)) if *t > 0);
        match *item {
            SceneItem::Draw(i) => {
                if i != next_draw || open.is_empty() || in_tail {
                    return Err(format!("item {at}: draws path {i}, expected {next_draw}"));
                }
                if clip_depth > 0 && styles.get(i as usize).is_some_and(|s| s.is_stroke()) {
                    return Err(format!("item {at}: stroke style in a clip"));
                }
                next_draw += 1;
            }
            SceneItem::Begin(g) => {
                let Some(group) = enc.groups.get(g as usize) else {
                    return Err(format!("item {at}: group {g} out of range"));
                };
                if g != next_group || in_tail {
                    return Err(format!("item {at}: opens group {g}, expected {next_group}"));
                }
                next_group += 1;
                open.push(Span::Group(group.clipped, group.masked, 0));
            }
            SceneItem::BeginClip => {
                match open.last_mut() {
                    Some(Span::Group(true, _, t @ 0)) => *t = 1,
                    Some(Span::Clip) => {}
                    _ => return Err(format!("item {at}: a clip where none belongs")),
                }
                open.push(Span::Clip);
                clip_depth += 1;
            }
            SceneItem::EndClip => {
                if open.pop() != Some(Span::Clip) {
                    return Err(format!("item {at}: EndClip without BeginClip"));
                }
                clip_depth -= 1;
            }
            SceneItem::BeginMask(_) => {
                match open.last_mut() {
                    Some(Span::Group(_, true, t)) => *t = 2,
                    _ => return Err(format!("item {at}: a mask where none belongs")),
                }
                open.push(Span::Mask);
            }
            SceneItem::EndMask => {
                if open.pop() != Some(Span::Mask) {
                    return Err(format!("item {at}: EndMask without BeginMask"));
                }
            }
            SceneItem::End => match open.pop() {
                Some(Span::Group(clipped, masked, t)) => {
                    let ok = match (clipped, masked) {
                        (false, false) => t == 0,
                        (true, false) => t == 1,
                        (_, true) => t == 2,
                    };
                    if !ok {
                        return Err(format!("item {at}: a group's clip or mask is missing"));
                    }
                }
                _ => return Err(format!("item {at}: End without Begin")),
            },
        }
    }
    if !open.is_empty() {
        return Err("scene stream ends with spans open".into());
    }
    if next_draw as usize != enc.draws.len() || next_group as usize != enc.groups.len() {
        return Err("scene stream misses paths or groups".into());
    }
    Ok(())
}
