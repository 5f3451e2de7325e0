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
