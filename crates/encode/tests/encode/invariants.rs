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
    if enc.groups.is_empty() || enc.groups[0].parent != 0 {
        return Err("groups[0] must be the root".into());
    }
    for (i, g) in enc.groups.iter().enumerate().skip(1) {
        if g.parent as usize >= i {
            return Err(format!("group {i}: parent {} not before it", g.parent));
        }
        if let Some(c) = g.clip {
            if c as usize >= enc.clips.len() {
                return Err(format!("group {i}: clip out of range"));
            }
        }
    }
    for d in &enc.draws {
        if d.group as usize >= enc.groups.len() {
            return Err("draw group out of range".into());
        }
    }
    let mut sorted = enc.unsupported.clone();
    sorted.sort();
    sorted.dedup();
    if sorted != enc.unsupported {
        return Err("unsupported list not sorted and unique".into());
    }
    for (k, c) in enc.clips.iter().enumerate() {
        if c.encoding.styles.iter().any(|s| s.is_stroke()) {
            return Err(format!("clip {k}: stroke style in a clip"));
        }
        if let Some(cc) = c.clip {
            if cc as usize >= k {
                return Err(format!("clip {k}: nested clip {cc} not before it"));
            }
        }
        check_structure(&c.encoding).map_err(|e| format!("clip {k}: {e}"))?;
    }
    Ok(())
}
