//! Where a filtered group's layer lies, computed as resvg 0.50 does
//! (`render_group` / `render_layer` in its `render.rs`).
//!
//! Filters run in a space without the rotation and skew of the device
//! transform M = [a c; b d] (columns (a, b) and (c, d)): with
//! `Sx = |(a, b)|`, `Sy = |(c, d)|`, the "rest" R = M · diag(1/Sx, 1/Sy) is
//! the rotation/skew part, and the layer is drawn with R⁻¹ · M =
//! diag(Sx, Sy) plus a translation: a pure scale, so blur deviations,
//! offsets and light positions scale per axis and a zoomed filter stays
//! sharp. The layer is then drawn back to the device through R.
//!
//! The layer covers the group's layer bounding box (usvg: the union of its
//! filter regions) in that space, floored at its origin with its size
//! rounded up, and cut to 5 x the canvas (from -2 to +3 canvas sizes on
//! each axis, mapped by R⁻¹), which bounds huge filter regions.

use usvg::Transform;

use crate::limits::{Limits, Problem};
use crate::rect::IntRect;

/// Where a filtered group's layer lies. The layer is `rect.width` x
/// `rect.height` pixels; its pixel (0, 0) is at `(rect.x, rect.y)` of the
/// rotation-free "rest space", which `rest` maps to device pixels.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FilterLayer {
    /// The layer's pixels in rest-space pixels.
    pub rect: IntRect,
    /// Group user space to layer pixels (a scale and a translation): draw
    /// the group's children into the layer with it, and pass it to
    /// [`crate::apply`].
    pub layer_transform: Transform,
    /// Rest-space pixels to device pixels (the rotation and skew of the
    /// device transform, no translation). Layer pixel (x, y) lies at rest
    /// point (x + rect.x, y + rect.y).
    pub rest: Transform,
}

impl FilterLayer {
    /// Layer pixels to device pixels: `rest` after the shift by the rect's
    /// origin.
    pub fn layer_to_device(&self) -> Transform {
        self.rest
            .pre_translate(self.rect.x as f32, self.rect.y as f32)
    }
}

/// The layer of `group`, which has filters. `device_transform` maps the
/// group's user space (the coordinates of its children: the parent's
/// transform with `group.transform()` already applied) to device pixels;
/// `canvas` is the size of the final image, which bounds the layer as in
/// resvg. `None` when the group has no filters, the transform is
/// degenerate or non-finite, the layer would be empty, or it has more than
/// [`Limits::max_image_pixels`] pixels; [`try_filter_layer`] says which.
pub fn filter_layer(
    group: &usvg::Group,
    device_transform: Transform,
    canvas: (u32, u32),
    limits: &Limits,
) -> Option<FilterLayer> {
    try_filter_layer(group, device_transform, canvas, limits).ok()
}

/// [`filter_layer`], saying why there is no layer.
pub fn try_filter_layer(
    group: &usvg::Group,
    device_transform: Transform,
    canvas: (u32, u32),
    limits: &Limits,
) -> Result<FilterLayer, Problem> {
    let m = device_transform;
    if ![m.sx, m.ky, m.kx, m.sy, m.tx, m.ty]
        .iter()
        .all(|v| v.is_finite())
    {
        return Err(Problem::InvalidTransform);
    }
    if group.filters().is_empty() {
        return Err(Problem::InvalidRegion);
    }
    let sx = m.sx.hypot(m.ky);
    let sy = m.kx.hypot(m.sy);
    if !(sx > 0.0 && sy > 0.0) {
        return Err(Problem::InvalidTransform);
    }
    let rest = Transform::from_row(m.sx / sx, m.ky / sx, m.kx / sy, m.sy / sy, 0.0, 0.0);
    let inv_rest = rest.invert().ok_or(Problem::InvalidTransform)?;

    let (cw, ch) = canvas;
    let cw = i32::try_from(cw).unwrap_or(i32::MAX);
    let ch = i32::try_from(ch).unwrap_or(i32::MAX);
    let max_device = usvg::Rect::from_xywh(
        cw.saturating_mul(-2) as f32,
        ch.saturating_mul(-2) as f32,
        (cw as f32) * 5.0,
        (ch as f32) * 5.0,
    )
    .ok_or(Problem::InvalidRegion)?;
    let max_bbox = max_device
        .transform(inv_rest)
        .and_then(IntRect::round_out)
        .ok_or(Problem::InvalidRegion)?;

    let ts = inv_rest.pre_concat(m);
    let bbox = group
        .layer_bounding_box()
        .and_then(|r| r.transform(ts))
        .ok_or(Problem::InvalidRegion)?;
    let rect = IntRect::from_rect_size_ceil(bbox.to_rect())
        .and_then(|r| r.intersect(&max_bbox))
        .ok_or(Problem::InvalidRegion)?;
    if rect.area() > limits.max_image_pixels {
        return Err(Problem::ImageTooLarge {
            width: rect.width,
            height: rect.height,
            limit: limits.max_image_pixels,
        });
    }
    Ok(FilterLayer {
        rect,
        layer_transform: ts.post_translate(-rect.x as f32, -rect.y as f32),
        rest,
    })
}
