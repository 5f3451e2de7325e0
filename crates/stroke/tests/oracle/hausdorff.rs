//! Certified Hausdorff distance between two line soups.
//!
//! The directed distance sup_{x ∈ A} dist(x, B) is bounded from both sides by
//! branch and bound along each segment of A. On a sub-interval [a, b]:
//! * lower bound: max(dist(a, B), dist(b, B)) (these are exact values);
//! * upper bound 1 (convexity): for any single segment σ of B, x ↦ dist(x, σ)
//!   is convex along a line, so dist(x, B) ≤ dist(x, σ) ≤
//!   max(dist(a, σ), dist(b, σ)); σ is tried as the nearest segment of a and
//!   of b;
//! * upper bound 2 (Lipschitz): dist(·, B) is 1-Lipschitz, so on the interval
//!   it is ≤ (dist(a) + dist(b) + |b − a|) / 2.
//!
//! An interval is split at its midpoint until its upper bound is within `eps`
//! of the largest lower bound seen so far (or its length is below `eps`, where
//! bound 2 is within eps/2). The result brackets the true directed distance
//! with upper − lower ≤ eps.
//!
//! Nearest-segment queries use a uniform grid (CSR cell lists) searched in
//! square rings outward, stopping once the best distance is below the
//! distance to every unvisited cell.

use super::geom::{dist_point_seg, Seg, V2};

/// Uniform-grid index over a set of segments.
#[derive(Debug)]
pub struct SegIndex {
    segs: Vec<Seg>,
    x0: f64,
    y0: f64,
    cell: f64,
    nx: usize,
    ny: usize,
    starts: Vec<u32>,
    items: Vec<u32>,
}

impl SegIndex {
    /// Build an index. `segs` must be non-empty and finite.
    pub fn new(segs: &[Seg]) -> SegIndex {
        assert!(!segs.is_empty(), "SegIndex over an empty segment set");
        let (mut x0, mut y0, mut x1, mut y1) = (f64::MAX, f64::MAX, f64::MIN, f64::MIN);
        let mut total_len = 0.0;
        for s in segs {
            for p in [s.0, s.1] {
                assert!(p.is_finite(), "non-finite segment in SegIndex");
                x0 = x0.min(p.x);
                y0 = y0.min(p.y);
                x1 = x1.max(p.x);
                y1 = y1.max(p.y);
            }
            total_len += (s.1 - s.0).len();
        }
        let w = (x1 - x0).max(1e-9);
        let hgt = (y1 - y0).max(1e-9);
        // Cells about as large as an average segment, and about as many cells
        // as segments, capped so memory stays small.
        let n = segs.len() as f64;
        let cell = (total_len / n)
            .max((w * hgt / n).sqrt())
            .max(w.max(hgt) / 1024.0)
            .max(1e-9);
        let nx = ((w / cell).floor() as usize + 1).min(1024);
        let ny = ((hgt / cell).floor() as usize + 1).min(1024);
        let mut counts = vec![0u32; nx * ny + 1];
        let cell_range = |s: &Seg| {
            let cx0 = (((s.0.x.min(s.1.x) - x0) / cell) as usize).min(nx - 1);
            let cx1 = (((s.0.x.max(s.1.x) - x0) / cell) as usize).min(nx - 1);
            let cy0 = (((s.0.y.min(s.1.y) - y0) / cell) as usize).min(ny - 1);
            let cy1 = (((s.0.y.max(s.1.y) - y0) / cell) as usize).min(ny - 1);
            (cx0, cx1, cy0, cy1)
        };
        for s in segs {
            let (cx0, cx1, cy0, cy1) = cell_range(s);
            for cy in cy0..=cy1 {
                for cx in cx0..=cx1 {
                    counts[cy * nx + cx + 1] += 1;
                }
            }
        }
        for i in 1..counts.len() {
            counts[i] += counts[i - 1];
        }
        let starts = counts.clone();
        let mut fill = counts;
        let mut items = vec![0u32; *starts.last().unwrap_or(&0) as usize];
        for (i, s) in segs.iter().enumerate() {
            let (cx0, cx1, cy0, cy1) = cell_range(s);
            for cy in cy0..=cy1 {
                for cx in cx0..=cx1 {
                    let c = cy * nx + cx;
                    items[fill[c] as usize] = i as u32;
                    fill[c] += 1;
                }
            }
        }
        SegIndex {
            segs: segs.to_vec(),
            x0,
            y0,
            cell,
            nx,
            ny,
            starts,
            items,
        }
    }

    pub fn seg(&self, i: usize) -> Seg {
        self.segs[i]
    }

    /// Distance from `p` to the nearest segment, and that segment's index.
    pub fn nearest(&self, p: V2) -> (f64, usize) {
        let fx = (p.x - self.x0) / self.cell;
        let fy = (p.y - self.y0) / self.cell;
        let cx = (fx.floor().max(0.0) as usize).min(self.nx - 1) as isize;
        let cy = (fy.floor().max(0.0) as usize).min(self.ny - 1) as isize;
        let (nx, ny) = (self.nx as isize, self.ny as isize);
        let mut best = (f64::INFINITY, 0usize);
        let visit = |x: isize, y: isize, best: &mut (f64, usize)| {
            if x < 0 || y < 0 || x >= nx || y >= ny {
                return;
            }
            let c = (y * nx + x) as usize;
            for &i in &self.items[self.starts[c] as usize..self.starts[c + 1] as usize] {
                let d = dist_point_seg(p, self.segs[i as usize]);
                if d < best.0 {
                    *best = (d, i as usize);
                }
            }
        };
        let mut r: isize = 0;
        loop {
            if r == 0 {
                visit(cx, cy, &mut best);
            } else {
                for x in cx - r..=cx + r {
                    visit(x, cy - r, &mut best);
                    visit(x, cy + r, &mut best);
                }
                for y in cy - r + 1..cy + r {
                    visit(cx - r, y, &mut best);
                    visit(cx + r, y, &mut best);
                }
            }
            // Distance from p to every unvisited cell: beyond each side of the
            // visited square that is not the grid's own boundary.
            let mut lb = f64::INFINITY;
            if cx - r > 0 {
                lb = lb.min(p.x - (self.x0 + (cx - r) as f64 * self.cell));
            }
            if cx + r < nx - 1 {
                lb = lb.min(self.x0 + (cx + r + 1) as f64 * self.cell - p.x);
            }
            if cy - r > 0 {
                lb = lb.min(p.y - (self.y0 + (cy - r) as f64 * self.cell));
            }
            if cy + r < ny - 1 {
                lb = lb.min(self.y0 + (cy + r + 1) as f64 * self.cell - p.y);
            }
            if best.0 <= lb || lb == f64::INFINITY {
                return best;
            }
            r += 1;
        }
    }
}

/// Two-sided bracket of a distance.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Bracket {
    pub lower: f64,
    pub upper: f64,
    /// A point of A at which `lower` is attained (for failure reports).
    pub witness: V2,
}

/// A piece of A still to bound: its end points, each with (distance to B,
/// index of the nearest segment of B).
type PendingPiece = (V2, (f64, usize), V2, (f64, usize));

/// Directed Hausdorff distance sup_{x ∈ ∪A} dist(x, ∪B), bracketed to `eps`.
pub fn directed(a: &[Seg], b: &SegIndex, eps: f64) -> Bracket {
    let mut out = Bracket::default();
    let mut stack: Vec<PendingPiece> = Vec::new();
    for &(p0, p1) in a {
        let n0 = b.nearest(p0);
        let n1 = b.nearest(p1);
        stack.push((p0, n0, p1, n1));
        while let Some((pa, na, pb, nb)) = stack.pop() {
            let lower = na.0.max(nb.0);
            if lower > out.lower {
                out.lower = lower;
                out.witness = if na.0 >= nb.0 { pa } else { pb };
            }
            let l = (pb - pa).len();
            let ub_conv_a = na.0.max(dist_point_seg(pb, b.seg(na.1)));
            let ub_conv_b = nb.0.max(dist_point_seg(pa, b.seg(nb.1)));
            let ub_lip = 0.5 * (na.0 + nb.0 + l);
            let ub = ub_conv_a.min(ub_conv_b).min(ub_lip);
            if ub <= out.lower + eps || l < eps {
                out.upper = out.upper.max(ub);
            } else {
                let pm = pa.lerp(pb, 0.5);
                let nm = b.nearest(pm);
                stack.push((pm, nm, pb, nb));
                stack.push((pa, na, pm, nm));
            }
        }
    }
    out.upper = out.upper.max(out.lower);
    out
}

/// Both directed distances between soup `soup` and reference `exact`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Hausdorff {
    /// soup → exact: how far the soup strays from the outline.
    pub soup_to_exact: Bracket,
    /// exact → soup: how far the outline is from being covered.
    pub exact_to_soup: Bracket,
}

impl Hausdorff {
    pub fn upper(&self) -> f64 {
        self.soup_to_exact.upper.max(self.exact_to_soup.upper)
    }
    pub fn lower(&self) -> f64 {
        self.soup_to_exact.lower.max(self.exact_to_soup.lower)
    }
}

pub fn hausdorff(soup: &[Seg], exact: &[Seg], eps: f64) -> Hausdorff {
    let si = SegIndex::new(soup);
    let ei = SegIndex::new(exact);
    Hausdorff {
        soup_to_exact: directed(soup, &ei, eps),
        exact_to_soup: directed(exact, &si, eps),
    }
}
