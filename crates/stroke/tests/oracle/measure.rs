//! One measurement: a stroker's line soup for a case against the exact
//! outline, with the sampling error folded into the bracket.
//!
//! Inputs are rounded to f32 first (strokex and tiny-skia take f32) and the
//! exact outline is built from the rounded values, so input rounding is not
//! counted as stroker error.

use super::cases::Case;
use super::exact::{outline, Cubic};
use super::geom::{v2, Seg};
use super::hausdorff::{hausdorff, Hausdorff};

/// Fractions of `tol` spent on the oracle's own sampling and bracketing:
/// the first is used for every case; a case whose bracket straddles `tol`
/// is re-measured with the finer ones until the bracket decides it.
pub const ORACLE_EPS_FRACTIONS: [f64; 5] = [1e-2, 1e-3, 1e-4, 1e-5, 1e-6];

/// The case as the f32 renderers see it.
pub fn rounded(case: &Case) -> Case {
    let mut c = *case;
    for p in c.cubic.p.iter_mut() {
        *p = v2(p.x as f32 as f64, p.y as f32 as f64);
    }
    c.cubic = Cubic::new(c.cubic.p);
    c.h = (case.width() as f32 as f64) * 0.5;
    c
}

#[derive(Clone, Copy, Debug)]
pub struct Measured {
    /// Bracket of the true Hausdorff distance (sampling error included).
    pub lower: f64,
    pub upper: f64,
    pub hd: Hausdorff,
    pub lines: usize,
    /// The precision used (fraction of tol).
    pub eps_fraction: f64,
}

/// Measure `soup` against the exact outline of the (already rounded) case,
/// refining the oracle's precision while the bracket straddles `tol`.
pub fn measure(case: &Case, soup: &[Seg], tol: f64) -> Option<Measured> {
    let mut m = None;
    for frac in ORACLE_EPS_FRACTIONS {
        let cur = measure_at(case, soup, tol, frac)?;
        let decided = cur.upper <= tol || cur.lower > tol;
        m = Some(cur);
        if decided {
            break;
        }
    }
    m
}

/// One measurement at precision `frac`·tol.
pub fn measure_at(case: &Case, soup: &[Seg], tol: f64, frac: f64) -> Option<Measured> {
    if soup.is_empty() {
        return None;
    }
    let eps = frac * tol;
    let out = outline(&case.cubic, case.h, case.cap, eps);
    let hd = hausdorff(soup, &out.segs, eps);
    Some(Measured {
        lower: (hd.lower() - eps).max(0.0),
        upper: hd.upper() + eps,
        hd,
        lines: soup.len(),
        eps_fraction: frac,
    })
}
