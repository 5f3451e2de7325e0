//! Integer pixel rectangles and the float-to-integer rounding the filter
//! regions use.
//!
//! resvg 0.50 turns a transformed filter region or primitive subregion into
//! pixels by flooring its origin and rounding its *size* up (not its far
//! edge): x = 10.5, width = 10 covers pixels 10..20. The suite's reference
//! images encode that, so [`IntRect::from_rect_size_ceil`] does the same.
//! A layer's box ([`IntRect::round_out`]) rounds the far edge up instead.

/// A rectangle of whole pixels: `x..x + width`, `y..y + height`, never
/// empty, far edges within `i32`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct IntRect {
    /// Left edge.
    pub x: i32,
    /// Top edge.
    pub y: i32,
    /// Width, at least 1.
    pub width: u32,
    /// Height, at least 1.
    pub height: u32,
}

/// `f as i32` saturates and maps NaN to 0; callers reject NaN earlier.
fn to_i32(f: f32) -> i32 {
    f as i32
}

impl IntRect {
    /// A rectangle, when both sides are positive and the far edges fit `i32`.
    pub fn from_xywh(x: i32, y: i32, width: u32, height: u32) -> Option<IntRect> {
        if width == 0 || height == 0 {
            return None;
        }
        x.checked_add(i32::try_from(width).ok()?)?;
        y.checked_add(i32::try_from(height).ok()?)?;
        Some(IntRect {
            x,
            y,
            width,
            height,
        })
    }

    /// From edges, when right > left and bottom > top.
    pub fn from_ltrb(left: i32, top: i32, right: i32, bottom: i32) -> Option<IntRect> {
        let w = (right as i64) - (left as i64);
        let h = (bottom as i64) - (top as i64);
        if w <= 0 || h <= 0 {
            return None;
        }
        IntRect::from_xywh(left, top, u32::try_from(w).ok()?, u32::try_from(h).ok()?)
    }

    /// Right edge (exclusive).
    pub fn right(&self) -> i32 {
        self.x + self.width as i32
    }

    /// Bottom edge (exclusive).
    pub fn bottom(&self) -> i32 {
        self.y + self.height as i32
    }

    /// Number of pixels.
    pub fn area(&self) -> u64 {
        self.width as u64 * self.height as u64
    }

    /// Floor the origin, round the size up (at least 1): how resvg 0.50
    /// turns filter regions and subregions into pixels.
    pub fn from_rect_size_ceil(r: usvg::Rect) -> Option<IntRect> {
        let finite = [r.x(), r.y(), r.width(), r.height()];
        if !finite.iter().all(|v| v.is_finite()) {
            return None;
        }
        let w = r.width().ceil().max(1.0);
        let h = r.height().ceil().max(1.0);
        if w > i32::MAX as f32 || h > i32::MAX as f32 {
            return None;
        }
        IntRect::from_xywh(
            to_i32(r.x().floor()),
            to_i32(r.y().floor()),
            w as u32,
            h as u32,
        )
    }

    /// Floor the near edges, ceil the far ones (saturating), at least 1 px.
    pub fn round_out(r: usvg::Rect) -> Option<IntRect> {
        let finite = [r.left(), r.top(), r.right(), r.bottom()];
        if !finite.iter().all(|v| v.is_finite()) {
            return None;
        }
        let l = to_i32(r.left().floor());
        let t = to_i32(r.top().floor());
        let rr = to_i32(r.right().ceil());
        let b = to_i32(r.bottom().ceil());
        let w = (rr.saturating_sub(l)).max(1) as u32;
        let h = (b.saturating_sub(t)).max(1) as u32;
        IntRect::from_xywh(l, t, w, h)
    }

    /// The part of `self` inside `bounds`, if any.
    pub fn intersect(&self, bounds: &IntRect) -> Option<IntRect> {
        IntRect::from_ltrb(
            self.x.max(bounds.x),
            self.y.max(bounds.y),
            self.right().min(bounds.right()),
            self.bottom().min(bounds.bottom()),
        )
    }

    /// Moved by (dx, dy), when the far edges still fit.
    pub fn translate(&self, dx: i32, dy: i32) -> Option<IntRect> {
        IntRect::from_xywh(
            self.x.checked_add(dx)?,
            self.y.checked_add(dy)?,
            self.width,
            self.height,
        )
    }

    /// As a float rectangle.
    pub fn to_rect(&self) -> Option<usvg::Rect> {
        usvg::Rect::from_xywh(
            self.x as f32,
            self.y as f32,
            self.width as f32,
            self.height as f32,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn size_ceil_rounds_size_not_edge() {
        let r = usvg::Rect::from_xywh(10.5, -0.5, 10.0, 2.2).unwrap();
        let i = IntRect::from_rect_size_ceil(r).unwrap();
        assert_eq!((i.x, i.y, i.width, i.height), (10, -1, 10, 3));
        let r = usvg::Rect::from_xywh(10.5, -0.5, 10.0, 2.2).unwrap();
        let o = IntRect::round_out(r).unwrap();
        assert_eq!((o.x, o.y, o.width, o.height), (10, -1, 11, 3));
    }

    #[test]
    fn intersect_and_overflow() {
        let a = IntRect::from_xywh(0, 0, 10, 10).unwrap();
        let b = IntRect::from_xywh(5, -5, 10, 10).unwrap();
        assert_eq!(a.intersect(&b), IntRect::from_xywh(5, 0, 5, 5));
        let c = IntRect::from_xywh(10, 0, 1, 1).unwrap();
        assert_eq!(a.intersect(&c), None);
        assert!(IntRect::from_xywh(i32::MAX - 1, 0, 2, 1).is_none());
        let huge = usvg::Rect::from_xywh(-1e30, -1e30, 2e30, 2e30).unwrap();
        assert!(IntRect::from_rect_size_ceil(huge).is_none());
        assert!(IntRect::round_out(huge).is_some());
    }
}
