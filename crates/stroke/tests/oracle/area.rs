//! Area error of a stroke: the nonzero region of a line soup against the
//! exact stroked region, as the area of their symmetric difference (issue
//! 16). The Hausdorff measure ([`super::hausdorff`]) decides smooth cases;
//! where the exact stroke's outlines do not coincide (degenerate control
//! points, cusps, tiny curves under wide pens) a region can be right while a
//! boundary piece lies far inside it, so the region itself is compared.
//!
//! Exact regions (f64):
//! * round caps: the Minkowski sum of the curve and the pen's disc of radius
//!   h, i.e. every point within h of the curve. The curve is sampled to a
//!   polyline within `eps` of it ([`super::exact::sample_offset`] at offset
//!   0), and the region is the union of the capsules (segment ⊕ disc) of its
//!   pieces, which is within `eps` of the true region in the Hausdorff sense.
//! * butt and square caps: the nonzero region of the exact weak outline
//!   ([`super::exact::outline`]: both parallel curves and the caps), with the
//!   pen's disc added at every cusp of the centre curve. At a cusp the normal
//!   turns by π at (almost) one point, so the line swept along the curve
//!   covers the whole disc of radius h round the tip (p + h·n and p − h·n
//!   sweep its two halves), while the weak outline's nonzero region can have
//!   a hole there (the two half circles wind against each other where the
//!   curve runs back less than h). A cusp is where the tangent reverses
//!   (turns by more than π − [`CUSP_TURN_MARGIN`]) within a parameter step of
//!   [`CUSP_DT`] = 2⁻¹⁷, half the finest piece of the stroker's spiral fit
//!   (2⁻¹⁶), which cannot resolve such a turn and draws it as an exact
//!   cusp, or where the sampler forces a vertex across a reversal (an exact
//!   cusp). A reversal spread over more than that is a near cusp, which the
//!   fit follows, and whose exact weak outline is the reference as it is
//!   (with whatever hole its windings leave).
//!
//! Measure: on horizontal scanlines spaced `g` apart (midpoint rule), both
//! regions are exact unions of intervals (the soup's by its crossings and
//! nonzero winding, the capsules' by solving each capsule's intersection);
//! the length of their symmetric difference is summed times `g`. With g =
//! tol / 4 the quadrature error is far below the tolerance band the result
//! is compared with, and so is the sampling's (the exact curves within
//! tol / 100, moving the exact region by at most that across its boundary:
//! 1% of the band).
//!
//! Band (the issue's): an outline within T of the exact one everywhere
//! moves the region by at most T across its boundary, whose length is at
//! most 2·length + 2π·h for a curve of arc length `length` (two sides and
//! the caps' half circles at most), so the area error is at most
//! T·(2·length + 2π·h).

use super::exact::{outline, sample_offset, Cap, Cubic};
use super::geom::{Seg, V2};

/// A reversal of the tangent within this step of t is a cusp (module docs).
pub const CUSP_DT: f64 = 1.0 / 131072.0;
/// ...turning by more than π minus this.
pub const CUSP_TURN_MARGIN: f64 = 0.05;

/// Points of the centre curve where its tangent reverses within
/// [`CUSP_DT`] of t.
pub fn cusps(c: &Cubic) -> Vec<V2> {
    let n = (1.0 / CUSP_DT) as usize;
    let lim = -(CUSP_TURN_MARGIN.cos());
    let tan = |i: usize| c.tangent(i as f64 * CUSP_DT);
    let mut out = Vec::new();
    let mut prev = tan(0);
    for i in 1..=n {
        let cur = tan(i);
        if let (Some(a), Some(b)) = (prev, cur) {
            if a.dot(b) < lim {
                out.push(c.eval((i as f64 - 0.5) * CUSP_DT));
            }
        }
        prev = cur;
    }
    out.dedup_by(|a, b| (*a - *b).len() < 1e-9);
    out
}

/// Disjoint x intervals of one scanline.
pub type Intervals = [(f64, f64)];

/// The area measure of one soup.
#[derive(Clone, Copy, Debug)]
pub struct AreaError {
    /// Area of the symmetric difference.
    pub diff: f64,
    /// Area of the exact region.
    pub exact: f64,
    /// T·(2·length + 2π·h).
    pub band: f64,
}

impl AreaError {
    /// The error as a fraction of the band.
    pub fn of_band(&self) -> f64 {
        self.diff / self.band
    }
}

/// Arc length of the centre curve (its polyline at `eps`).
pub fn arc_length(c: &Cubic, eps: f64) -> f64 {
    let s = sample_offset(c, 0.0, eps);
    s.pts.windows(2).map(|w| (w[1] - w[0]).len()).sum()
}

/// Scanline grid over a y range.
struct Grid {
    y0: f64,
    g: f64,
    n: usize,
}

impl Grid {
    fn y(&self, i: usize) -> f64 {
        self.y0 + (i as f64 + 0.5) * self.g
    }
    /// Scanline indices whose y lies in [lo, hi].
    fn rows(&self, lo: f64, hi: f64) -> std::ops::Range<usize> {
        let a = ((lo - self.y0) / self.g - 0.5).ceil().max(0.0) as usize;
        let b = (((hi - self.y0) / self.g - 0.5).floor() + 1.0).clamp(0.0, self.n as f64) as usize;
        a.min(b)..b
    }
}

/// Nonzero intervals of a soup on each scanline.
fn soup_intervals(soup: &[Seg], grid: &Grid) -> Vec<Vec<(f64, f64)>> {
    let mut cross: Vec<Vec<(f64, i32)>> = vec![Vec::new(); grid.n];
    for &(a, b) in soup {
        if a.y == b.y {
            continue;
        }
        let (lo, hi, w) = if a.y < b.y { (a, b, 1) } else { (b, a, -1) };
        for i in grid.rows(lo.y, hi.y) {
            let y = grid.y(i);
            // Half-open in y so a shared vertex counts once.
            if y < lo.y || y >= hi.y {
                continue;
            }
            let x = lo.x + (hi.x - lo.x) * (y - lo.y) / (hi.y - lo.y);
            cross[i].push((x, w));
        }
    }
    cross
        .into_iter()
        .map(|mut c| {
            c.sort_by(|p, q| p.0.total_cmp(&q.0));
            let mut out = Vec::new();
            let mut wind = 0;
            let mut start = 0.0;
            for (x, w) in c {
                let was = wind != 0;
                wind += w;
                if !was && wind != 0 {
                    start = x;
                } else if was && wind == 0 {
                    out.push((start, x));
                }
            }
            out
        })
        .collect()
}

/// The x interval where the horizontal line at `y` meets the capsule of
/// segment a–b and radius r (convex, so one interval), if any.
fn capsule_interval(a: V2, b: V2, r: f64, y: f64) -> Option<(f64, f64)> {
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    for c in [a, b] {
        let dy = y - c.y;
        if dy.abs() <= r {
            let w = (r * r - dy * dy).sqrt();
            lo = lo.min(c.x - w);
            hi = hi.max(c.x + w);
        }
    }
    // The rectangle part: points whose projection falls inside the segment
    // and whose distance to its line is at most r. Its edges are the two
    // long sides (offset lines) and the two end normals; intersect the
    // scanline with that convex quadrilateral.
    let d = b - a;
    let l = d.len();
    if l > 0.0 {
        let u = d * (1.0 / l);
        let n = u.perp();
        let quad = [a + n * r, b + n * r, b - n * r, a - n * r];
        for k in 0..4 {
            let (p, q) = (quad[k], quad[(k + 1) % 4]);
            if (p.y - y) * (q.y - y) <= 0.0 && p.y != q.y {
                let x = p.x + (q.x - p.x) * (y - p.y) / (q.y - p.y);
                lo = lo.min(x);
                hi = hi.max(x);
            }
        }
    }
    (lo <= hi).then_some((lo, hi))
}

/// Union of intervals, sorted and merged.
fn merge(mut v: Vec<(f64, f64)>) -> Vec<(f64, f64)> {
    v.sort_by(|p, q| p.0.total_cmp(&q.0));
    let mut out: Vec<(f64, f64)> = Vec::with_capacity(v.len());
    for (a, b) in v {
        match out.last_mut() {
            Some(last) if a <= last.1 => last.1 = last.1.max(b),
            _ => out.push((a, b)),
        }
    }
    out
}

/// Total length of intervals (merged, disjoint).
fn total(v: &[(f64, f64)]) -> f64 {
    v.iter().map(|(a, b)| b - a).sum()
}

/// Length of the symmetric difference of two merged interval lists.
fn sym_diff(a: &[(f64, f64)], b: &[(f64, f64)]) -> f64 {
    // |A Δ B| = |A| + |B| - 2|A ∩ B|.
    let (mut i, mut j, mut inter) = (0, 0, 0.0);
    while i < a.len() && j < b.len() {
        let lo = a[i].0.max(b[j].0);
        let hi = a[i].1.min(b[j].1);
        if hi > lo {
            inter += hi - lo;
        }
        if a[i].1 < b[j].1 {
            i += 1;
        } else {
            j += 1;
        }
    }
    total(a) + total(b) - 2.0 * inter
}

/// The area error of `soup` (nonzero) against the exact stroke of cubic `c`
/// with half width `h` and cap `cap`, at tolerance `tol`.
pub fn area_error(c: &Cubic, h: f64, cap: Cap, soup: &[Seg], tol: f64) -> AreaError {
    area_rows(c, h, cap, soup, tol, &mut |_, _, _| {})
}

/// [`area_error`], handing each scanline's y, soup intervals and exact
/// intervals (merged) to `row` (for diagnostic pictures).
pub fn area_rows(
    c: &Cubic,
    h: f64,
    cap: Cap,
    soup: &[Seg],
    tol: f64,
    row: &mut dyn FnMut(f64, &Intervals, &Intervals),
) -> AreaError {
    let eps = 1e-2 * tol;
    let centre = sample_offset(c, 0.0, eps);
    let length: f64 = centre.pts.windows(2).map(|w| (w[1] - w[0]).len()).sum();
    let band = tol * (2.0 * length + 2.0 * std::f64::consts::PI * h);
    // Capsules: every centre piece for round caps; for butt and square caps
    // the discs at exact cusps (forced vertices) only.
    let capsules: Vec<Seg> = match cap {
        Cap::Round => super::geom::polyline_segs(&centre.pts),
        _ => centre
            .forced_at
            .iter()
            .copied()
            .chain(cusps(c))
            .map(|p| (p, p))
            .collect(),
    };
    let weak = match cap {
        Cap::Round => Vec::new(),
        _ => outline(c, h, cap, eps).segs,
    };
    // Bounds of everything.
    let mut ylo = f64::INFINITY;
    let mut yhi = f64::NEG_INFINITY;
    for &(a, b) in soup.iter().chain(&weak) {
        ylo = ylo.min(a.y).min(b.y);
        yhi = yhi.max(a.y).max(b.y);
    }
    for &(a, b) in &capsules {
        ylo = ylo.min(a.y - h).min(b.y - h);
        yhi = yhi.max(a.y + h).max(b.y + h);
    }
    let g = 0.25 * tol;
    let n = (((yhi - ylo) / g).ceil() as usize).clamp(1, 1 << 22);
    let grid = Grid { y0: ylo, g, n };
    let got = soup_intervals(soup, &grid);
    let mut want = soup_intervals(&weak, &grid);
    for &(a, b) in &capsules {
        for i in grid.rows(a.y.min(b.y) - h, a.y.max(b.y) + h) {
            if let Some(iv) = capsule_interval(a, b, h, grid.y(i)) {
                want[i].push(iv);
            }
        }
    }
    let mut diff = 0.0;
    let mut exact = 0.0;
    for (i, (gi, wi)) in got.into_iter().zip(want).enumerate() {
        let gi = merge(gi);
        let wi = merge(wi);
        row(grid.y(i), &gi, &wi);
        diff += sym_diff(&gi, &wi);
        exact += total(&wi);
    }
    AreaError {
        diff: diff * g,
        exact: exact * g,
        band,
    }
}
