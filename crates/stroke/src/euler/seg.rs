//! The Euler spiral segment type and its evaluation (paper §3, §7).
//!
//! A segment is stored in normalized form: unit arc length, u = s - 1/2,
//! tangent angle θ(u) = c + k0 u + k1 u²/2 (see [`super::hermite`]), plus a
//! complex `frame` that maps the normalized position integral onto the plane:
//! point(s) = p0 + frame ⊗ ∫_{-1/2}^{s-1/2} exp(iθ) du. The frame is
//! chord ⊗ conj(V)/|V|² with V the integral over the whole segment, so the
//! spiral reaches p1 even where the Hermite polynomial leaves a small residual
//! chord angle; |frame| = |chord|/|V| is the arc length. Curvature in local
//! units is κ(s) = (k0 + k1 (s - 1/2)) / L with L the arc length.

use std::cell::RefCell;

use super::hermite;
use super::integral::{spiral_integral, spiral_phases, spiral_sum};
use super::trig::sin_cos_batch;
use super::vec2::Vec2;

/// Below this |V| (chord / arc length) the spiral is nearly closed and its
/// frame would blow up; such a segment is replaced by a straight one. Only
/// reachable at the subdivision depth cap or for tiny curves, where the
/// straight segment is within tolerance anyway (see `cubic.rs`).
pub const MIN_CHORD_RATIO: f32 = 0.05;

/// An Euler spiral segment (curvature linear in arc length) between two
/// points, approximating a source segment's parameter range [t0, t1].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EulerSeg {
    /// Start and end points; shared bit-exactly with the neighbours.
    pub p0: Vec2,
    pub p1: Vec2,
    /// Unit tangents of the *source* curve at the ends. Used for the offset
    /// end points so that consecutive segments' offset polylines meet exactly.
    pub tan0: Vec2,
    pub tan1: Vec2,
    /// Chord-relative end angles: start tangent is at -th0 from the chord, end
    /// tangent at +th1 (an arc turning counter-clockwise has th0 = th1 > 0).
    pub th0: f32,
    pub th1: f32,
    /// Normalized curvature parameters: k0 = κ(mid) L, k1 = κ' L².
    pub k0: f32,
    pub k1: f32,
    /// Tangent angle at the midpoint, in the frame's coordinates.
    pub c: f32,
    /// Complex factor mapping the normalized integral to local coordinates.
    pub frame: Vec2,
    /// Source parameter range.
    pub t0: f32,
    pub t1: f32,
}

impl EulerSeg {
    /// The straight segment p0 → p1 (also used for degenerate input).
    pub fn line(p0: Vec2, p1: Vec2, t0: f32, t1: f32) -> EulerSeg {
        let chord = p1 - p0;
        let len = chord.length();
        let tan = if len > 0.0 {
            chord * (1.0 / len)
        } else {
            Vec2::new(1.0, 0.0)
        };
        EulerSeg::straight(p0, p1, tan, tan, t0, t1)
    }

    fn straight(p0: Vec2, p1: Vec2, tan0: Vec2, tan1: Vec2, t0: f32, t1: f32) -> EulerSeg {
        EulerSeg {
            p0,
            p1,
            tan0,
            tan1,
            th0: 0.0,
            th1: 0.0,
            k0: 0.0,
            k1: 0.0,
            c: 0.0,
            frame: p1 - p0,
            t0,
            t1,
        }
    }

    /// The spiral from p0 to p1 with unit end tangents `tan0`, `tan1`, by
    /// geometric Hermite interpolation.
    pub fn from_tangents(p0: Vec2, p1: Vec2, tan0: Vec2, tan1: Vec2, t0: f32, t1: f32) -> EulerSeg {
        let chord = p1 - p0;
        let th0 = -chord.cross(tan0).atan2(chord.dot(tan0));
        let th1 = chord.cross(tan1).atan2(chord.dot(tan1));
        if chord.length_squared() == 0.0 || (th0 == 0.0 && th1 == 0.0) {
            let mut s = EulerSeg::straight(p0, p1, tan0, tan1, t0, t1);
            s.th0 = th0;
            s.th1 = th1;
            return s;
        }
        let (k0, k1, c) = hermite::from_angles(th0, th1);
        let v = spiral_integral(c, k0, k1, -0.5, 0.5);
        let v2 = v.length_squared();
        if v2.is_nan() || v2 < MIN_CHORD_RATIO * MIN_CHORD_RATIO {
            let mut s = EulerSeg::straight(p0, p1, tan0, tan1, t0, t1);
            s.th0 = th0;
            s.th1 = th1;
            return s;
        }
        EulerSeg {
            p0,
            p1,
            tan0,
            tan1,
            th0,
            th1,
            k0,
            k1,
            c,
            frame: chord.cmul_conj(v) * (1.0 / v2),
            t0,
            t1,
        }
    }

    /// True for a segment with zero curvature everywhere.
    pub fn is_straight(&self) -> bool {
        self.k0 == 0.0 && self.k1 == 0.0
    }

    /// Arc length of the spiral (local units).
    pub fn arc_length(&self) -> f32 {
        self.frame.length()
    }

    /// Curvature at s ∈ [0, 1] (by arc length), local units (1/length);
    /// positive = turning counter-clockwise. 0 for a zero-length segment.
    pub fn curvature(&self, s: f32) -> f32 {
        let len = self.arc_length();
        if len > 0.0 {
            (self.k0 + self.k1 * (s - 0.5)) / len
        } else {
            0.0
        }
    }

    /// Point at fraction s ∈ [0, 1] of the arc length. Exactly p0 at s <= 0
    /// and p1 at s >= 1.
    pub fn eval(&self, s: f32) -> Vec2 {
        self.point_with(s, || {
            spiral_integral(self.c, self.k0, self.k1, -0.5, s - 0.5)
        })
    }

    /// [`EulerSeg::eval`], with the position integral from −1/2 to
    /// s − 1/2 given by `integral` where it is needed (the serial and the
    /// batched evaluation share the rest).
    #[inline]
    fn point_with(&self, s: f32, integral: impl FnOnce() -> Vec2) -> Vec2 {
        if s <= 0.0 {
            return self.p0;
        }
        if s >= 1.0 {
            return self.p1;
        }
        if self.is_straight() {
            return self.p0.lerp(self.p1, s);
        }
        self.p0 + self.frame.cmul(integral())
    }

    /// Unit tangent of the spiral at s. At s <= 0 and s >= 1 this is the
    /// source tangent `tan0` / `tan1` (they differ from the spiral's own end
    /// tangents only by the Hermite residual, see `hermite.rs`).
    pub fn tangent(&self, s: f32) -> Vec2 {
        self.tangent_with(s, self.frame.length(), || {
            Vec2::from_angle(self.tangent_phase(s))
        })
    }

    /// The normalized tangent angle θ at s.
    #[inline]
    fn tangent_phase(&self, s: f32) -> f32 {
        self.c + (s - 0.5) * (self.k0 + 0.5 * self.k1 * (s - 0.5))
    }

    /// [`EulerSeg::tangent`] for arc length `len`, with the unit vector at
    /// [`EulerSeg::tangent_phase`] given by `unit` where it is needed.
    #[inline]
    fn tangent_with(&self, s: f32, len: f32, unit: impl FnOnce() -> Vec2) -> Vec2 {
        if s <= 0.0 {
            return self.tan0;
        }
        if s >= 1.0 {
            return self.tan1;
        }
        if len == 0.0 {
            return self.tan0;
        }
        (self.frame * (1.0 / len)).cmul(unit())
    }

    /// Point on the parallel curve at signed offset h (h > 0: left of the
    /// direction of travel, along the normal (-dy, dx)).
    pub fn eval_offset(&self, s: f32, h: f32) -> Vec2 {
        self.eval(s) + self.tangent(s).perp() * h
    }

    /// [`EulerSeg::eval_offset`] at each of `ss` into `out` (as far as
    /// both reach), the same bits: the phases of every point's position
    /// integral and tangent are gathered first and their sines and cosines
    /// taken as one batch on vector lanes ([`super::trig::sin_cos_batch`]),
    /// then each point is put together in the order `eval_offset` uses
    /// (test `batched_offsets_are_the_serial_bits`).
    pub fn eval_offset_batch(&self, ss: &[f32], h: f32, out: &mut [Vec2]) {
        thread_local! {
            static SCRATCH: RefCell<BatchScratch> = RefCell::default();
        }
        SCRATCH.with(|cell| {
            let x = &mut *cell.borrow_mut();
            x.th.clear();
            x.marks.clear();
            let len = self.frame.length();
            let straight = self.is_straight();
            for &s in ss.iter().take(out.len()) {
                // The tests of `point_with` and `tangent_with`, so that
                // exactly the phases they will read are gathered (a NaN
                // takes their path too).
                let inside = !(s <= 0.0) && !(s >= 1.0);
                let start = x.th.len();
                let hw = if inside && !straight {
                    spiral_phases(self.c, self.k0, self.k1, -0.5, s - 0.5, &mut x.th)
                } else {
                    0.0
                };
                let mid = x.th.len();
                if inside && len != 0.0 {
                    x.th.push(self.tangent_phase(s));
                }
                x.marks.push((start, mid, hw));
            }
            let n = x.th.len();
            x.sin.resize(n, 0.0);
            x.cos.resize(n, 0.0);
            sin_cos_batch(&x.th, &mut x.sin, &mut x.cos);
            for ((&s, &(start, mid, hw)), o) in ss.iter().zip(&x.marks).zip(out.iter_mut()) {
                let p =
                    self.point_with(s, || spiral_sum(hw, &x.sin[start..mid], &x.cos[start..mid]));
                let t = self.tangent_with(s, len, || Vec2::new(x.cos[mid], x.sin[mid]));
                *o = p + t.perp() * h;
            }
        });
    }

    /// Start and end unit tangents (source tangents).
    pub fn start_tangent(&self) -> Vec2 {
        self.tan0
    }
    pub fn end_tangent(&self) -> Vec2 {
        self.tan1
    }

    /// The piece of this spiral between arc-length fractions s0 < s1 (both
    /// clamped to [0, 1]), itself normalized. Its t0/t1 are interpolated
    /// linearly in s (arc length is not linear in t: treat them as labels).
    pub fn subsegment(&self, s0: f32, s1: f32) -> EulerSeg {
        let s0 = s0.clamp(0.0, 1.0);
        let s1 = s1.clamp(s0, 1.0);
        let p0 = self.eval(s0);
        let p1 = self.eval(s1);
        let tan0 = self.tangent(s0);
        let tan1 = self.tangent(s1);
        let t0 = self.t0 + (self.t1 - self.t0) * s0;
        let t1 = self.t0 + (self.t1 - self.t0) * s1;
        let w = s1 - s0;
        if self.is_straight() || w == 0.0 {
            return EulerSeg::straight(p0, p1, tan0, tan1, t0, t1);
        }
        // θ(um + w v) = c_sub + k0_sub v + k1_sub v²/2, v ∈ [-1/2, 1/2].
        let um = 0.5 * (s0 + s1) - 0.5;
        let k0 = w * (self.k0 + self.k1 * um);
        let k1 = self.k1 * w * w;
        let c = self.c + um * (self.k0 + 0.5 * self.k1 * um);
        let chord = p1 - p0;
        let th0 = -chord.cross(tan0).atan2(chord.dot(tan0));
        let th1 = chord.cross(tan1).atan2(chord.dot(tan1));
        // Same construction as from_tangents: frame maps the whole normalized
        // piece exactly onto its chord.
        let v = spiral_integral(c, k0, k1, -0.5, 0.5);
        let v2 = v.length_squared();
        if v2.is_nan() || v2 == 0.0 {
            return EulerSeg::straight(p0, p1, tan0, tan1, t0, t1);
        }
        EulerSeg {
            p0,
            p1,
            tan0,
            tan1,
            th0,
            th1,
            k0,
            k1,
            c,
            frame: chord.cmul_conj(v) * (1.0 / v2),
            t0,
            t1,
        }
    }
}

/// Buffers of [`EulerSeg::eval_offset_batch`], kept per thread.
#[derive(Debug, Default)]
struct BatchScratch {
    th: Vec<f32>,
    sin: Vec<f32>,
    cos: Vec<f32>,
    /// Per point: where its integral's phases start and end in `th` (its
    /// tangent's phase follows at the end, where it has one), and the
    /// integral's piece width.
    marks: Vec<(usize, usize, f32)>,
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The batch gives `eval_offset`'s bits at every kind of point: the
    /// ends, outside [0, 1], straight and curved spirals, both offsets.
    #[test]
    fn batched_offsets_are_the_serial_bits() {
        let mut next = super::super::xorshift(0x1234_5678);
        for case in 0..2_000 {
            let p0 = Vec2::new((next() * 100.0) as f32, (next() * 100.0) as f32);
            let p1 = Vec2::new((next() * 100.0) as f32, (next() * 100.0) as f32);
            let a0 = ((next() - 0.5) * 3.0) as f32;
            let a1 = ((next() - 0.5) * 3.0) as f32;
            let es = if case % 5 == 0 {
                EulerSeg::line(p0, p1, 0.0, 1.0)
            } else {
                let chord = p1 - p0;
                EulerSeg::from_tangents(
                    p0,
                    p1,
                    chord.rotate(a0.cos(), a0.sin()).normalize(),
                    chord.rotate(a1.cos(), a1.sin()).normalize(),
                    0.0,
                    1.0,
                )
            };
            let mut ss: Vec<f32> = (0..20).map(|_| (next() * 1.2 - 0.1) as f32).collect();
            ss.extend([0.0, 1.0, 0.5, f32::NAN]);
            let h = ((next() - 0.5) * 10.0) as f32;
            let mut out = vec![Vec2::ZERO; ss.len()];
            es.eval_offset_batch(&ss, h, &mut out);
            for (s, o) in ss.iter().zip(&out) {
                let want = es.eval_offset(*s, h);
                assert_eq!(
                    (o.x.to_bits(), o.y.to_bits()),
                    (want.x.to_bits(), want.y.to_bits()),
                    "case {case} s {s} h {h}"
                );
            }
        }
    }
}
