//! Output of one flatten thread: local-space vertices become device-space
//! lines through the path's transform.
//!
//! All geometry is computed in the path's local (user) space and mapped to
//! device pixels only here, by the one function `Transform::apply` of the
//! encoder: equal local points therefore give equal device points, which
//! keeps the bit-exact watertightness of [`super::tangent`] intact under any
//! transform. Lines that collapse to a point in device space are dropped: a
//! zero-length line contributes the same point to the multiset of starts
//! and of ends, so dropping it cannot open a gap.

use strokex_encode::Transform;

use crate::euler::Vec2;
use crate::soup::Line;

/// Where one thread's lines go.
pub struct Emitter<'a, F: FnMut(Line)> {
    pub transform: Transform,
    pub path_ix: u32,
    pub out: &'a mut F,
}

impl<F: FnMut(Line)> std::fmt::Debug for Emitter<'_, F> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Emitter")
            .field("transform", &self.transform)
            .field("path_ix", &self.path_ix)
            .finish()
    }
}

impl<F: FnMut(Line)> Emitter<'_, F> {
    /// Emit the directed line `a -> b` (local coordinates).
    pub fn line(&mut self, a: Vec2, b: Vec2) {
        let p0 = self.transform.apply(a.to_array());
        let p1 = self.transform.apply(b.to_array());
        if p0 != p1 {
            (self.out)(Line {
                path_ix: self.path_ix,
                p0,
                p1,
            });
        }
    }

    /// Emit the polyline through `pts` in order (`reversed`: every line
    /// flipped, i.e. the polyline walked backwards).
    pub fn polyline(&mut self, pts: &[Vec2], reversed: bool) {
        for w in pts.windows(2) {
            if reversed {
                self.line(w[1], w[0]);
            } else {
                self.line(w[0], w[1]);
            }
        }
    }
}

/// A polyline streamed vertex by vertex whose first and last vertices are
/// forced to given canonical points: the start is fixed at construction,
/// interior vertices are pushed, and [`Chain::finish`] replaces the last
/// pushed vertex by the canonical end. This is how the offset curve of a
/// segment starts and ends exactly at the points its neighbours' joins and
/// caps compute.
#[derive(Debug)]
pub struct Chain {
    prev: Vec2,
    pending: Option<Vec2>,
    reversed: bool,
}

impl Chain {
    pub fn new(start: Vec2, reversed: bool) -> Chain {
        Chain {
            prev: start,
            pending: None,
            reversed,
        }
    }

    /// Append a vertex. The previously pushed vertex, now known not to be
    /// the last one, is emitted.
    pub fn push<F: FnMut(Line)>(&mut self, em: &mut Emitter<'_, F>, v: Vec2) {
        if let Some(p) = self.pending {
            self.emit(em, p);
        }
        self.pending = Some(v);
    }

    /// Close the chain at the canonical end point, dropping the last pushed
    /// vertex (it approximates `end`).
    pub fn finish<F: FnMut(Line)>(self, em: &mut Emitter<'_, F>, end: Vec2) {
        let mut s = self;
        s.pending = None;
        s.emit(em, end);
    }

    fn emit<F: FnMut(Line)>(&mut self, em: &mut Emitter<'_, F>, v: Vec2) {
        if self.reversed {
            em.line(v, self.prev);
        } else {
            em.line(self.prev, v);
        }
        self.prev = v;
    }
}
