//! Exact stroke outline of a single cubic Bézier, in f64.
//!
//! The outline is the two parallel curves q±(t) = p(t) ± h·n(t), n = perp(T)
//! the unit left normal, joined by the end caps (butt: a segment; square: the
//! half-square of side h beyond the end; round: a half circle of radius h).
//!
//! Parallel-curve geometry (derived here, checked in `oracle_selfcheck.rs` by
//! finite differences): with Frenet frame dT/ds = κN, dN/ds = −κT and N = n,
//! q = p + h·n has dq/ds = (1 − hκ)·T, so its speed is |p'|·(1 − hκ) and, while
//! 1 − hκ > 0, its tangent is T and its curvature is κ_h = κ / (1 − hκ)
//! (for the −h side replace h by −h).
//!
//! Near-zero derivative: where |p'(t)| vanishes the tangent is the limit
//! direction of p'(t) ≈ (t − t_c)·p''(t_c): +p'' approaching from the right,
//! −p'' from the left (and p''' if p'' vanishes too).
//!
//! Sampling: each parallel curve is subdivided adaptively in t until, on every
//! piece, the chord-sagitta bound K·L²/8 ≤ eps (K an upper estimate of |κ_h|
//! from 5 samples plus their spread, L ≥ arc length estimate, K·L ≤ 1/2), and
//! the measured deviation of the interior samples from the chord is ≤ eps.
//! The resulting polyline P is then within eps of the exact curve C in both
//! directions, so any distance measured against P is within ±eps of the
//! distance against C.

use super::geom::{v2, Seg, V2};

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Cap {
    Butt,
    Square,
    Round,
}

pub const CAPS: [Cap; 3] = [Cap::Butt, Cap::Square, Cap::Round];

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cubic {
    pub p: [V2; 4],
}

impl Cubic {
    pub fn new(p: [V2; 4]) -> Cubic {
        Cubic { p }
    }
    pub fn eval(&self, t: f64) -> V2 {
        let [p0, p1, p2, p3] = self.p;
        let mt = 1.0 - t;
        p0 * (mt * mt * mt) + p1 * (3.0 * mt * mt * t) + p2 * (3.0 * mt * t * t) + p3 * (t * t * t)
    }
    pub fn d1(&self, t: f64) -> V2 {
        let [p0, p1, p2, p3] = self.p;
        let mt = 1.0 - t;
        (p1 - p0) * (3.0 * mt * mt) + (p2 - p1) * (6.0 * mt * t) + (p3 - p2) * (3.0 * t * t)
    }
    pub fn d2(&self, t: f64) -> V2 {
        let [p0, p1, p2, p3] = self.p;
        (p2 - p1 * 2.0 + p0) * (6.0 * (1.0 - t)) + (p3 - p2 * 2.0 + p1) * (6.0 * t)
    }
    pub fn d3(&self) -> V2 {
        let [p0, p1, p2, p3] = self.p;
        (p3 - p2 * 3.0 + p1 * 3.0 - p0) * 6.0
    }
    /// Size of the control polygon, the scale for "near zero" tests.
    pub fn scale(&self) -> f64 {
        let [p0, p1, p2, p3] = self.p;
        (p1 - p0).len() + (p2 - p1).len() + (p3 - p2).len()
    }
    /// Unit tangent, with the limit direction where p'(t) vanishes.
    /// `None` only for a cubic whose derivatives all vanish (a point).
    pub fn tangent(&self, t: f64) -> Option<V2> {
        let eps = 1e-12 * self.scale().max(1e-300);
        let d1 = self.d1(t);
        if d1.len() > eps {
            return Some(d1.normalize());
        }
        // p'(t) ≈ (t−t_c)·p'': at the start (and approaching from the right)
        // the direction is +p''; at t = 1 the curve arrives from the left.
        let sign = if t >= 1.0 { -1.0 } else { 1.0 };
        let d2 = self.d2(t);
        if d2.len() > eps {
            return Some((d2 * sign).normalize());
        }
        let d3 = self.d3();
        if d3.len() > eps {
            return Some(d3.normalize());
        }
        None
    }
    /// Signed curvature κ = (p' × p'') / |p'|³ (positive turning left).
    pub fn curvature(&self, t: f64) -> f64 {
        let d1 = self.d1(t);
        let l = d1.len();
        d1.cross(self.d2(t)) / (l * l * l)
    }
    /// Point of the parallel curve at signed offset `h` (left for h > 0).
    pub fn offset_point(&self, t: f64, h: f64) -> V2 {
        let n = self.tangent(t).unwrap_or(v2(1.0, 0.0)).perp();
        self.eval(t) + n * h
    }
    /// Curvature of the parallel curve: κ_h = κ / (1 − hκ).
    pub fn offset_curvature(&self, t: f64, h: f64) -> f64 {
        let k = self.curvature(t);
        k / (1.0 - h * k)
    }
    /// Speed of the parallel curve: |p'|·|1 − hκ|.
    pub fn offset_speed(&self, t: f64, h: f64) -> f64 {
        self.d1(t).len() * (1.0 - h * self.curvature(t)).abs()
    }
    /// Largest |κ| along the curve: 1024 samples then a golden-section
    /// refinement around the best one. Infinite where p' vanishes.
    pub fn max_abs_curvature(&self) -> f64 {
        const N: usize = 1024;
        let f = |t: f64| self.curvature(t).abs();
        let mut best_i = 0;
        let mut best = f(0.0);
        for i in 1..=N {
            let v = f(i as f64 / N as f64);
            // An infinite or NaN sample wins: it flags a vanishing p'.
            if v.is_nan() || v > best {
                best = v;
                best_i = i;
            }
        }
        if !best.is_finite() {
            return f64::INFINITY;
        }
        let mut lo = (best_i as f64 - 1.0).max(0.0) / N as f64;
        let mut hi = (best_i as f64 + 1.0).min(N as f64) / N as f64;
        let g = 0.5 * (5f64.sqrt() - 1.0);
        for _ in 0..60 {
            let a = hi - g * (hi - lo);
            let b = lo + g * (hi - lo);
            if f(a) > f(b) {
                hi = b;
            } else {
                lo = a;
            }
        }
        let v = f(0.5 * (lo + hi));
        if v.is_finite() {
            best.max(v)
        } else {
            f64::INFINITY
        }
    }
}

/// A sampled polyline plus how the sampling went.
#[derive(Clone, Debug, Default)]
pub struct Sampled {
    pub pts: Vec<V2>,
    /// Pieces accepted only because the t-interval became tiny (the sagitta
    /// bound was not established there). Zero for every valid test case.
    pub forced: usize,
    /// Centre points of the forced pieces across which the tangent reverses
    /// (turns by more than π/2): exact cusps of the centre curve.
    pub forced_at: Vec<V2>,
}

/// Sample the parallel curve at offset `h` over t ∈ [0, 1] so that the
/// polyline is within `eps` of the curve (see the module docs).
pub fn sample_offset(c: &Cubic, h: f64, eps: f64) -> Sampled {
    let mut out = Sampled {
        pts: vec![c.offset_point(0.0, h)],
        forced: 0,
        forced_at: Vec::new(),
    };
    // Explicit stack of intervals, popped left to right. Start with a few
    // pieces so that the 5-sample estimates see the whole curve.
    const START: usize = 8;
    let mut stack = Vec::with_capacity(64);
    for i in (0..START).rev() {
        stack.push((i as f64 / START as f64, (i + 1) as f64 / START as f64));
    }
    while let Some((t0, t1)) = stack.pop() {
        let mut q = [V2::default(); 5];
        let mut kmax = 0.0f64;
        let mut kmin = f64::INFINITY;
        for (i, qi) in q.iter_mut().enumerate() {
            let t = t0 + (t1 - t0) * i as f64 / 4.0;
            *qi = c.offset_point(t, h);
            let k = c.offset_curvature(t, h).abs();
            kmax = kmax.max(k);
            kmin = kmin.min(k);
        }
        // Upper estimate of |κ_h| on the piece: max sample plus the spread.
        let k_est = kmax + (kmax - kmin);
        let mut l_est = 0.0;
        for w in q.windows(2) {
            l_est += (w[1] - w[0]).len();
        }
        // Sum of sub-chords underestimates arc length; the excess is
        // second order in the turning, far below 10% when K·L ≤ 1/2.
        l_est *= 1.1;
        let chord = (q[0], q[4]);
        let dev = (1..4)
            .map(|i| super::geom::dist_point_seg(q[i], chord))
            .fold(0.0, f64::max);
        let ok = k_est.is_finite()
            && k_est * l_est <= 0.5
            && k_est * l_est * l_est / 8.0 <= eps
            && dev <= eps;
        if ok {
            out.pts.push(q[4]);
        } else if t1 - t0 < 1e-9 {
            out.forced += 1;
            out.pts.push(q[4]);
            if let (Some(a), Some(b)) = (c.tangent(t0), c.tangent(t1)) {
                if a.dot(b) < 0.0 {
                    out.forced_at.push(c.eval(0.5 * (t0 + t1)));
                }
            }
        } else {
            let tm = 0.5 * (t0 + t1);
            stack.push((tm, t1));
            stack.push((t0, tm));
        }
    }
    out
}

/// Points of a half circle of radius `r` around `c` from angle `a0`
/// turning clockwise by π, with sagitta r(1 − cos(δ/2)) ≤ eps per step.
fn half_circle(c: V2, r: f64, a0: f64, eps: f64) -> Vec<V2> {
    let step = if eps >= r {
        std::f64::consts::PI
    } else {
        2.0 * (1.0 - eps / r).acos()
    };
    let n = ((std::f64::consts::PI / step).ceil() as usize).clamp(1, 1 << 16);
    (0..=n)
        .map(|i| {
            let a = a0 - std::f64::consts::PI * i as f64 / n as f64;
            c + v2(a.cos(), a.sin()) * r
        })
        .collect()
}

/// The exact outline of a stroked cubic, as one closed polyline within
/// `eps` of the true outline: left side t: 0 → 1, end cap, right side
/// t: 1 → 0, start cap.
#[derive(Clone, Debug)]
pub struct Outline {
    pub segs: Vec<Seg>,
    /// Segments of the two parallel curves only (no caps).
    pub side_segs: Vec<Seg>,
    pub forced: usize,
}

/// Cap polyline at an end point `p` with outward unit tangent `out` (−T at
/// the start, +T at the end), from `from` = p + h·m to `to` = p − h·m where
/// m = −perp(out) … i.e. turning clockwise through p + h·out.
fn cap_points(cap: Cap, p: V2, out: V2, h: f64, eps: f64) -> Vec<V2> {
    // Clockwise from the +90° side of `out`: from = p + h·perp(out).
    let m = out.perp();
    let from = p + m * h;
    let to = p - m * h;
    match cap {
        Cap::Butt => vec![from, to],
        Cap::Square => vec![from, from + out * h, to + out * h, to],
        Cap::Round => half_circle(p, h, m.y.atan2(m.x), eps),
    }
}

pub fn outline(c: &Cubic, h: f64, cap: Cap, eps: f64) -> Outline {
    let left = sample_offset(c, h, eps);
    let right = sample_offset(c, -h, eps);
    let t0 = c.tangent(0.0).unwrap_or(v2(1.0, 0.0));
    let t1 = c.tangent(1.0).unwrap_or(v2(1.0, 0.0));
    let mut side_segs = super::geom::polyline_segs(&left.pts);
    side_segs.extend(super::geom::polyline_segs(&right.pts));
    let mut pts: Vec<V2> = left.pts.clone();
    // End cap: outward = +T1, from perp(T1) side = left(1) to right(1).
    let end = cap_points(cap, c.p[3], t1, h, eps);
    pts.extend_from_slice(&end[1..end.len() - 1]);
    pts.extend(right.pts.iter().rev());
    // Start cap: outward = −T0; perp(−T0) = −n0 is the right side: from
    // right(0) to left(0).
    let start = cap_points(cap, c.p[0], -t0, h, eps);
    pts.extend_from_slice(&start[1..]);
    Outline {
        segs: super::geom::polyline_segs(&pts),
        side_segs,
        forced: left.forced + right.forced,
    }
}
