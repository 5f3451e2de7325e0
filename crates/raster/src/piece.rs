//! The geometry of one tile piece that the fine stage ([`crate::fine`])
//! and its overlap fix ([`crate::overlap`]) share: its frame (direction,
//! ends, slope), its abscissa at a height, and the ramp integral of the
//! exact-area formula. A leaf module, so that neither of its users
//! imports the other.

use crate::tile::Piece;

/// `H(t) = E[max(t − x, 0)]` for `x` uniform on `[lo, hi]` (the ramp
/// integral of [`crate::fine`]'s docs); `inv2w = 1 / (2 (hi − lo))`, computed once per
/// piece row (it is only used when `lo < t < hi`, so never infinite there).
pub(crate) fn ramp_mean(t: f32, lo: f32, hi: f32, inv2w: f32) -> f32 {
    if t <= lo {
        0.0
    } else if t >= hi {
        t - 0.5 * (lo + hi)
    } else {
        let d = t - lo;
        d * d * inv2w
    }
}

/// A piece's direction, top and bottom end points, and `dx/dy`: computed
/// once per piece (one division), shared by all its rows.
#[inline]
pub(crate) fn piece_frame(p: &Piece) -> (f32, [f32; 2], [f32; 2], f32) {
    let (sign, top, bot) = if p.p1[1] > p.p0[1] {
        (1.0, p.p0, p.p1)
    } else {
        (-1.0, p.p1, p.p0)
    };
    (sign, top, bot, (bot[0] - top[0]) / (bot[1] - top[1]))
}

/// The abscissa of a piece (top end `top`, bottom end `bot`, `slope` =
/// dx/dy) at height `y`, held to the piece's ends (`x_at` in `fine.wgsl`).
#[inline]
pub(crate) fn x_at(top: [f32; 2], bot: [f32; 2], slope: f32, y: f32) -> f32 {
    if y <= top[1] {
        top[0]
    } else if y >= bot[1] {
        bot[0]
    } else {
        let x = top[0] + (y - top[1]) * slope;
        x.clamp(top[0].min(bot[0]), top[0].max(bot[0]))
    }
}
