//! Seeded random single-cubic stroke cases.
//!
//! Control points are uniform in a 100 × 100 px box (the scale of typical
//! SVG content at 1:1). The half width h is drawn as a uniform fraction in
//! [0.05, 0.9] of the minimum radius of curvature r_min = 1/max|κ| (computed
//! by `Cubic::max_abs_curvature`), capped at 25 px; cubics with r_min < 0.5 px
//! (near-cusps) or a control polygon shorter than 1 px are rejected and
//! redrawn. So h < r_min everywhere and the parallel curves have no cusps.

use super::exact::{Cap, Cubic, CAPS};
use super::geom::{v2, V2};

/// SplitMix64: small, seedable, good enough for test-case generation.
#[derive(Clone, Debug)]
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Rng {
        Rng(seed)
    }
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in [0, 1).
    pub fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }
}

#[derive(Clone, Copy, Debug)]
pub struct Case {
    /// Seed that regenerates this case with [`case_from_seed`].
    pub seed: u64,
    pub cubic: Cubic,
    /// Half the stroke width.
    pub h: f64,
    pub cap: Cap,
    pub r_min: f64,
}

impl Case {
    pub fn width(&self) -> f64 {
        2.0 * self.h
    }
    /// A reproduction line for failure messages.
    pub fn describe(&self) -> String {
        let p = self.cubic.p;
        format!(
            "seed={} pts=[({:?},{:?}),({:?},{:?}),({:?},{:?}),({:?},{:?})] width={:?} cap={:?} r_min={:.4}",
            self.seed,
            p[0].x,
            p[0].y,
            p[1].x,
            p[1].y,
            p[2].x,
            p[2].y,
            p[3].x,
            p[3].y,
            self.width(),
            self.cap,
            self.r_min
        )
    }
}

/// The case for one seed (deterministic; rejection sampling inside).
pub fn case_from_seed(seed: u64) -> Case {
    let mut rng = Rng::new(seed);
    loop {
        let mut p = [V2::default(); 4];
        for q in p.iter_mut() {
            *q = v2(rng.range(0.0, 100.0), rng.range(0.0, 100.0));
        }
        let cubic = Cubic::new(p);
        let cap = CAPS[(rng.next_u64() % 3) as usize];
        let frac = rng.range(0.05, 0.9);
        if cubic.scale() < 1.0 {
            continue;
        }
        let r_min = 1.0 / cubic.max_abs_curvature();
        // NaN (a point-like cubic) is rejected too.
        if r_min.is_nan() || r_min < 0.5 {
            continue;
        }
        let h = (frac * r_min).min(25.0);
        return Case {
            seed,
            cubic,
            h,
            cap,
            r_min,
        };
    }
}

/// `n` cases with seeds base, base+1, …
pub fn cases(base: u64, n: usize) -> impl Iterator<Item = Case> {
    (0..n as u64).map(move |i| case_from_seed(base.wrapping_add(i)))
}

/// The generated corner categories of issue 16: inputs where the exact
/// stroke's outlines may not coincide (or where f32 is stretched), each drawn
/// with every cap (the caller loops over caps and joins).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Category {
    /// p1 = p0 and/or p2 = p3.
    Coincident,
    /// A control point within 10⁻⁴..10⁻² px of its end point.
    NearCoincident,
    /// All four points on one line, running back over itself.
    Collinear,
    /// A control point a short way behind its end point (against the
    /// curve's direction): the curve starts (or ends) with a cusp or
    /// near-cusp a tiny distance from the end.
    CuspAtEnd,
    /// The whole curve within 10⁻³..10⁻² px, under a pen of 2 to 60 px.
    Tiny,
    /// Control points 0.01..0.5 px off the chord of a 50..140 px curve,
    /// under a pen of 40 to 200 px.
    NearLine,
    /// An ordinary smooth case ([`case_from_seed`]) moved to near 10⁵.
    Far,
}

pub const CATEGORIES: [Category; 7] = [
    Category::Coincident,
    Category::NearCoincident,
    Category::Collinear,
    Category::CuspAtEnd,
    Category::Tiny,
    Category::NearLine,
    Category::Far,
];

fn rand_pt(rng: &mut Rng, lo: f64, hi: f64) -> V2 {
    v2(rng.range(lo, hi), rng.range(lo, hi))
}

fn rand_dir(rng: &mut Rng) -> V2 {
    let a = rng.range(0.0, std::f64::consts::TAU);
    v2(a.cos(), a.sin())
}

/// Log-uniform in [lo, hi].
fn log_range(rng: &mut Rng, lo: f64, hi: f64) -> f64 {
    (rng.range(lo.ln(), hi.ln())).exp()
}

/// The case of category `cat` for one seed (the cap is set by the caller;
/// `r_min` is the minimum radius of curvature where finite).
pub fn corner_case(cat: Category, seed: u64) -> Case {
    let mut rng = Rng::new(seed ^ (cat as u64 + 1).wrapping_mul(0xA24B_AED4_963E_E407));
    let wide = |rng: &mut Rng| 0.5 * log_range(rng, 2.0, 180.0);
    let (p, h) = match cat {
        Category::Coincident => {
            let mut p = [V2::default(); 4];
            for q in p.iter_mut() {
                *q = rand_pt(&mut rng, 0.0, 100.0);
            }
            match rng.next_u64() % 3 {
                0 => p[1] = p[0],
                1 => p[2] = p[3],
                _ => {
                    p[1] = p[0];
                    p[2] = p[3];
                }
            }
            (p, wide(&mut rng))
        }
        Category::NearCoincident => {
            let mut p = [V2::default(); 4];
            for q in p.iter_mut() {
                *q = rand_pt(&mut rng, 0.0, 100.0);
            }
            let d = log_range(&mut rng, 1e-4, 1e-2);
            if rng.next_u64().is_multiple_of(2) {
                p[1] = p[0] + rand_dir(&mut rng) * d;
            } else {
                p[2] = p[3] + rand_dir(&mut rng) * d;
            }
            (p, wide(&mut rng))
        }
        Category::Collinear => {
            let o = rand_pt(&mut rng, 20.0, 80.0);
            let u = rand_dir(&mut rng);
            // Positions along the line: the ends inside, at least one
            // control point beyond the far end or behind the start.
            let s = [
                0.0,
                rng.range(-60.0, 120.0),
                rng.range(-60.0, 120.0),
                rng.range(-40.0, 80.0),
            ];
            (s.map(|s| o + u * s), wide(&mut rng))
        }
        Category::CuspAtEnd => {
            let mut p = [V2::default(); 4];
            for q in p.iter_mut() {
                *q = rand_pt(&mut rng, 0.0, 100.0);
            }
            let d = log_range(&mut rng, 1e-3, 2.0);
            // Straight behind, or off by up to 0.2 rad.
            let a = if rng.next_u64().is_multiple_of(2) {
                0.0
            } else {
                rng.range(-0.2, 0.2)
            };
            let (e, c, k) = if rng.next_u64().is_multiple_of(2) {
                (0, 2, 1)
            } else {
                (3, 1, 2)
            };
            let back = (p[e] - p[c]).normalize();
            let r = v2(
                back.x * a.cos() - back.y * a.sin(),
                back.x * a.sin() + back.y * a.cos(),
            );
            p[k] = p[e] + r * d;
            (p, wide(&mut rng))
        }
        Category::Tiny => {
            let o = rand_pt(&mut rng, 20.0, 80.0);
            let size = log_range(&mut rng, 1e-3, 1e-2);
            let mut p = [V2::default(); 4];
            for q in p.iter_mut() {
                *q = o + rand_pt(&mut rng, 0.0, size);
            }
            (p, 0.5 * log_range(&mut rng, 2.0, 60.0))
        }
        Category::NearLine => {
            let a = rand_pt(&mut rng, 0.0, 40.0);
            let len = rng.range(50.0, 140.0);
            let u = rand_dir(&mut rng);
            let n = u.perp();
            let off = log_range(&mut rng, 0.01, 0.5);
            let s1 = if rng.next_u64().is_multiple_of(2) {
                1.0
            } else {
                -1.0
            };
            let s2 = if rng.next_u64().is_multiple_of(2) {
                1.0
            } else {
                -1.0
            };
            let p = [
                a,
                a + u * (len * rng.range(0.1, 0.45)) + n * (off * s1),
                a + u * (len * rng.range(0.55, 0.9)) + n * (off * s2),
                a + u * len,
            ];
            (p, 0.5 * rng.range(40.0, 200.0))
        }
        Category::Far => {
            let c = case_from_seed(seed);
            let o = v2(1e5 + rng.range(-2e3, 2e3), 1e5 + rng.range(-2e3, 2e3));
            (c.cubic.p.map(|q| q + o), c.h)
        }
    };
    let cubic = Cubic::new(p);
    let r_min = 1.0 / cubic.max_abs_curvature();
    Case {
        seed,
        cubic,
        h,
        cap: Cap::Butt,
        r_min,
    }
}
