//! feGaussianBlur (Filter Effects 1, §15.17): a separable blur with the x
//! deviation along rows and the y deviation along columns, on
//! premultiplied colour, pixels beyond the image transparent black.
//! The cost is linear in pixels whatever the deviation.
//!
//! Two methods, chosen as resvg 0.50 chooses them (its renders are the
//! suite's references, and a blurred edge's faint tail is where a
//! different method shows: at alpha 3/255 one level of alpha moves the
//! un-premultiplied colour by dozens):
//!
//! - **Successive box blurs** when either deviation is at least 2 px. The
//!   specification allows box blurs there; its three boxes of size
//!   `floor(s · 3√(2π)/4 + 0.5)` have a variance between 0.89 and 1.13 s²
//!   (s from 2 to 20) and tails that end early. Here n = 5 boxes of odd
//!   widths wl and wl + 2 are used: a box of width w has variance
//!   (w² - 1)/12, and m boxes of wl with n - m of wl + 2 have the
//!   Gaussian's variance when `m (wl² - 1) + (n - m)((wl + 2)² - 1) =
//!   12 s²`; m is that solution rounded and held to [0, n]. wl is the odd
//!   width at or below `√(12 s²/n) + 1` — resvg's starting point, slightly
//!   wider than the variance-matching `√(12 s²/n + 1)`; the suite's
//!   references show it (at s = 3 they are five boxes of 5, variance 10,
//!   not 3 5 5 5 5, variance 8.7). Over s from 2 to 20 the variance is
//!   0.83 to 1.25 s² and the response is within 2 to 13 % of the
//!   Gaussian's peak (the tests measure it). Each box is a running sum of
//!   integers, rounded to a byte after each pass, columns then rows for
//!   each box in turn, as the references were made. Measured with
//!   `tests/suite.rs` while the engine was being written: the
//!   specification's three boxes passed 275 of the 355 suite files, five
//!   variance-matched boxes without per-pass rounding 290, with it 308,
//!   with the recursive filter below 2 px 317, and from resvg's starting
//!   width 331 (the other primitives unchanged between these runs).
//! - **A recursive (IIR) filter** for smaller deviations, where boxes of
//!   width 1 or 3 cannot approximate a Gaussian: Alvarez and Mazorra's
//!   cascade of K = 4 first-order filters (as described by Getreuer,
//!   "A Survey of Gaussian Convolution Algorithms", 2013). With
//!   λ = s² / 2K and ν = (1 + 2λ - √(1 + 4λ)) / 2λ, each of the K steps runs
//!   `y[i] += ν y[i - 1]` forwards then backwards along the line (nothing
//!   before the first sample); the result is scaled by (ν / λ)^K per
//!   blurred axis, which makes the DC gain 1 since (1 - ν)² = ν / λ. The
//!   result is quantised by truncation, as resvg does.
//!
//! Deviations under 0.05 px are no blur on that axis (as resvg).

use rayon::prelude::*;

use crate::limits::Problem;

/// From this deviation (px, on either axis) the box method is used.
pub const BOX_FROM: f64 = 2.0;

/// Boxes per axis in the box method.
pub const BOXES: usize = 5;

/// Deviations in layer pixels; a zero axis is not blurred.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Deviation {
    pub x: f64,
    pub y: f64,
}

impl Deviation {
    /// `stdDeviation` (user units) scaled by the layer's (sx, sy); `None`
    /// when both are zero (the primitive passes its input through).
    pub fn resolve(dx: f32, dy: f32, sx: f32, sy: f32) -> Option<Deviation> {
        let x = dx as f64 * sx as f64;
        let y = dy as f64 * sy as f64;
        if x == 0.0 && y == 0.0 {
            return None;
        }
        // NaN and tiny deviations are no blur; an infinite one is a huge
        // finite one (it blurs everything to nothing visible).
        let clean = |v: f64| {
            if v.is_nan() || v < 0.05 {
                0.0
            } else {
                v.min(1e15)
            }
        };
        Some(Deviation {
            x: clean(x),
            y: clean(y),
        })
    }
}

/// The five odd box widths for deviation `s` (all 1 for s = 0): m of
/// width wl and the rest wl + 2, m from the variance equation.
pub fn box_widths(s: f64) -> [u64; BOXES] {
    if !(s > 0.0) {
        return [1; BOXES];
    }
    let n = BOXES as f64;
    let ideal = (12.0 * s * s / n).sqrt() + 1.0;
    // Widths past 2^40 blur any image to nothing; the cap keeps the
    // arithmetic exact.
    let mut wl = ideal.floor().min((1u64 << 40) as f64) as u64;
    if wl & 1 == 0 {
        wl -= 1;
    }
    let l = wl as f64;
    let m = ((n * l * l + 4.0 * n * l + 3.0 * n - 12.0 * s * s) / (4.0 * l + 4.0)).round();
    let m = m.clamp(0.0, n) as usize;
    let mut out = [wl + 2; BOXES];
    for w in out.iter_mut().take(m) {
        *w = wl;
    }
    out
}

/// Blurs premultiplied `data` (`w` x `h`) in place.
pub fn apply(dev: Deviation, w: u32, h: u32, data: &mut [u8]) -> Result<(), Problem> {
    let (w, h) = (w as usize, h as usize);
    if dev.x >= BOX_FROM || dev.y >= BOX_FROM {
        boxes(dev, w, h, data)?;
    } else {
        iir(dev, w, h, data)?;
    }
    // Rounding must not lift a colour above its alpha.
    data.par_chunks_mut(4 * 1024).for_each(|c| {
        for p in c.chunks_exact_mut(4) {
            let a = p[3];
            for v in &mut p[..3] {
                *v = (*v).min(a);
            }
        }
    });
    Ok(())
}

fn alloc<T: Clone>(len: usize, v: T, bytes: usize) -> Result<Vec<T>, Problem> {
    let mut out = Vec::new();
    out.try_reserve_exact(len)
        .map_err(|_| Problem::AllocationFailed {
            bytes: bytes as u64,
        })?;
    out.resize(len, v);
    Ok(out)
}

/// Pixels per column strip in the column passes.
const STRIP: usize = 64;

/// `data`'s rows (`row` elements each, `per_px` elements a pixel) cut into
/// strips of `STRIP` pixels: strip j holds the j-th piece of every row, so
/// columns can be worked on in parallel, strip by strip, while memory
/// stays row-major.
fn column_strips<T>(data: &mut [T], row: usize, per_px: usize) -> Vec<Vec<&mut [T]>> {
    let piece = STRIP * per_px;
    let n = row.div_ceil(piece);
    let mut strips: Vec<Vec<&mut [T]>> = (0..n).map(|_| Vec::new()).collect();
    for r in data.chunks_exact_mut(row) {
        for (j, p) in r.chunks_mut(piece).enumerate() {
            strips[j].push(p);
        }
    }
    strips
}

/// `round(sum / d)` for odd d (no ties), exactly, by integer division.
#[cfg(test)]
fn div_round(sum: u64, d: u64) -> u8 {
    ((sum * 2 + d) / (2 * d)).min(255) as u8
}

/// A running sum of bytes and its rounded division by the box width d.
///
/// `round(sum / d)` is computed by one multiplication with 1/d, which
/// gives the same bytes as exact division (tested against it): for odd d,
/// sum/d lies at least 1/(2d) from any k + 1/2 (2·sum is even, (2k + 1)·d
/// odd), and the product's error is smaller than that.
/// - `u32` with `f32`, for d <= 8191: sums stay below 2^24 (exact in
///   f32), and the error, at most 255 · 2^-23 plus half an ulp of 256
///   (4.6e-5), is below 1/(2 · 8191) = 6.1e-5. Four lanes a vector.
/// - `u64` with `f64`, for wider boxes up to 2^40: the error is at most
///   255 · 2^-51 + 2^-45 ≈ 3e-14, below 1/(2 · 2^40).
trait Acc: Copy + Default + Send + Sync + std::ops::AddAssign + std::ops::SubAssign {
    type Inv: Copy + Send + Sync;
    fn of(v: u8) -> Self;
    fn inv(d: u64) -> Self::Inv;
    fn round(self, inv: Self::Inv) -> u8;
}

/// Widest box for the `u32`/`f32` path.
const NARROW_MAX: u64 = 8191;

impl Acc for u32 {
    type Inv = f32;
    #[inline]
    fn of(v: u8) -> u32 {
        v as u32
    }
    fn inv(d: u64) -> f32 {
        1.0 / d as f32
    }
    #[inline]
    fn round(self, inv: f32) -> u8 {
        (self as f32 * inv + 0.5) as u8
    }
}

impl Acc for u64 {
    type Inv = f64;
    #[inline]
    fn of(v: u8) -> u64 {
        v as u64
    }
    fn inv(d: u64) -> f64 {
        1.0 / d as f64
    }
    #[inline]
    fn round(self, inv: f64) -> u8 {
        // Through i64: a signed conversion is one instruction, and sums
        // stay far below 2^63.
        (self as i64 as f64 * inv + 0.5) as u8
    }
}

fn boxes(dev: Deviation, w: usize, h: usize, data: &mut [u8]) -> Result<(), Problem> {
    let bx = box_widths(dev.x);
    let by = box_widths(dev.y);
    let mut tmp = alloc(data.len(), 0u8, data.len())?;
    // Ping-pong: each pass reads one buffer and writes the other.
    let mut in_data = true;
    for i in 0..BOXES {
        for (d, columns) in [(by[i], true), (bx[i], false)] {
            if d <= 1 {
                continue;
            }
            let (src, dst): (&[u8], &mut [u8]) = if in_data {
                (data, &mut tmp)
            } else {
                (&tmp, data)
            };
            match (columns, d <= NARROW_MAX) {
                (true, true) => box_columns::<u32>(src, dst, w, h, d),
                (true, false) => box_columns::<u64>(src, dst, w, h, d),
                (false, true) => box_rows::<u32>(src, dst, w, d),
                (false, false) => box_rows::<u64>(src, dst, w, d),
            }
            in_data = !in_data;
        }
    }
    if !in_data {
        data.copy_from_slice(&tmp);
    }
    Ok(())
}

/// One box of odd width `d` along every row: `dst[i] = round(Σ src[i - r
/// ..= i + r] / d)`, r = (d - 1) / 2, zero beyond the row.
fn box_rows<S: Acc>(src: &[u8], dst: &mut [u8], w: usize, d: u64) {
    let r = ((d - 1) / 2).min(w as u64) as usize;
    let q = S::inv(d);
    dst.par_chunks_exact_mut(w * 4)
        .zip(src.par_chunks_exact(w * 4))
        .for_each(|(out, row)| {
            let px = |x: usize| -> [S; 4] {
                let p = &row[x * 4..x * 4 + 4];
                [S::of(p[0]), S::of(p[1]), S::of(p[2]), S::of(p[3])]
            };
            let mut sum = [S::default(); 4];
            for x in 0..=r.min(w - 1) {
                let p = px(x);
                for c in 0..4 {
                    sum[c] += p[c];
                }
            }
            for x in 0..w {
                let o = &mut out[x * 4..x * 4 + 4];
                for c in 0..4 {
                    o[c] = sum[c].round(q);
                }
                if x + r + 1 < w {
                    let p = px(x + r + 1);
                    for c in 0..4 {
                        sum[c] += p[c];
                    }
                }
                if x >= r {
                    let p = px(x - r);
                    for c in 0..4 {
                        sum[c] -= p[c];
                    }
                }
            }
        });
}

/// The same along every column, a strip of columns at a time (the sums of
/// a strip's columns advance together, row by row).
fn box_columns<S: Acc>(src: &[u8], dst: &mut [u8], w: usize, h: usize, d: u64) {
    let r = ((d - 1) / 2).min(h as u64) as usize;
    let q = S::inv(d);
    let row = w * 4;
    column_strips(dst, row, 4)
        .into_par_iter()
        .enumerate()
        .for_each(|(j, mut rows)| {
            let x0 = j * STRIP * 4;
            let sw = rows[0].len();
            let col = |y: usize| &src[y * row + x0..y * row + x0 + sw];
            let mut sum = vec![S::default(); sw];
            for y in 0..=r.min(h - 1) {
                for (s, &v) in sum.iter_mut().zip(col(y)) {
                    *s += S::of(v);
                }
            }
            for (y, out) in rows.iter_mut().enumerate() {
                for (o, &s) in out.iter_mut().zip(&sum) {
                    *o = s.round(q);
                }
                if y + r + 1 < h {
                    for (s, &v) in sum.iter_mut().zip(col(y + r + 1)) {
                        *s += S::of(v);
                    }
                }
                if y >= r {
                    for (s, &v) in sum.iter_mut().zip(col(y - r)) {
                        *s -= S::of(v);
                    }
                }
            }
        });
}

/// Steps of the recursive filter.
const IIR_STEPS: i32 = 4;

/// (λ, ν) of the recursive filter for deviation `s` > 0.
pub fn iir_coefficients(s: f64) -> (f64, f64) {
    let lambda = s * s / (2.0 * IIR_STEPS as f64);
    let nu = (1.0 + 2.0 * lambda - (1.0 + 4.0 * lambda).sqrt()) / (2.0 * lambda);
    (lambda, nu)
}

/// Forward then backward first-order passes over one line (one channel),
/// `IIR_STEPS` times.
fn iir_line(v: &mut [f64], nu: f64) {
    for _ in 0..IIR_STEPS {
        for i in 1..v.len() {
            v[i] += nu * v[i - 1];
        }
        for i in (1..v.len()).rev() {
            v[i - 1] += nu * v[i];
        }
    }
}

fn iir(dev: Deviation, w: usize, h: usize, data: &mut [u8]) -> Result<(), Problem> {
    // One channel at a time in an f64 plane: twice the image's bytes.
    let mut plane = alloc(w * h, 0.0f64, w * h * 8)?;
    let x = (dev.x > 0.0).then(|| iir_coefficients(dev.x));
    let y = (dev.y > 0.0).then(|| iir_coefficients(dev.y));
    let scale: f64 = [x, y]
        .iter()
        .flatten()
        .map(|&(lambda, nu)| (nu / lambda).powi(IIR_STEPS))
        .product();
    for c in 0..4 {
        plane
            .par_chunks_mut(4096)
            .zip(data.par_chunks(4096 * 4))
            .for_each(|(p, d)| {
                for (p, px) in p.iter_mut().zip(d.chunks_exact(4)) {
                    *p = px[c] as f64 / 255.0;
                }
            });
        if let Some((_, nu)) = x {
            plane
                .par_chunks_exact_mut(w)
                .for_each(|row| iir_line(row, nu));
        }
        if let Some((_, nu)) = y {
            // The recursion runs down all columns of a strip at once: row
            // y depends on row y - 1 only, column by column.
            column_strips(&mut plane, w, 1)
                .into_par_iter()
                .for_each(|mut rows| {
                    for _ in 0..IIR_STEPS {
                        for y in 1..rows.len() {
                            let (above, below) = rows.split_at_mut(y);
                            let prev = &above[y - 1];
                            for (v, &p) in below[0].iter_mut().zip(prev.iter()) {
                                *v += nu * p;
                            }
                        }
                        for y in (1..rows.len()).rev() {
                            let (above, below) = rows.split_at_mut(y);
                            let next = &below[0];
                            for (v, &n) in above[y - 1].iter_mut().zip(next.iter()) {
                                *v += nu * n;
                            }
                        }
                    }
                });
        }
        data.par_chunks_mut(4096 * 4)
            .zip(plane.par_chunks(4096))
            .for_each(|(d, p)| {
                for (px, &v) in d.chunks_exact_mut(4).zip(p) {
                    // `as` truncates, saturates and maps NaN to 0.
                    px[c] = (v * scale * 255.0) as u8;
                }
            });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn variance(widths: &[u64]) -> f64 {
        widths.iter().map(|&w| ((w * w) as f64 - 1.0) / 12.0).sum()
    }

    #[test]
    fn box_widths_match_the_variance() {
        for s in [2.0, 2.5, 3.0, 4.7, 6.0, 10.0, 33.3, 150.0] {
            let b = box_widths(s);
            assert!(b.iter().all(|w| w % 2 == 1), "{s}: {b:?}");
            // Widths step by 2, so the variance can miss s² by about one
            // step's share, (wl + 1) / 3 a box; the wider start adds up to
            // one more.
            let err = (variance(&b) - s * s).abs();
            assert!(err <= 2.0 * (b[0] as f64 + 1.0) / 3.0, "{s}: {b:?} {err}");
        }
        // s = 3: start √(12·9/5) + 1 = 5.65 -> wl = 5; m = round((125 + 100
        // + 15 - 108) / 24) = round(5.5) = 6, held to 5: five boxes of 5.
        assert_eq!(box_widths(3.0), [5; 5]);
        // s = 6: start 10.3 -> wl = 9; m = round((405 + 180 + 15 - 432) /
        // 40) = round(4.2) = 4: [9, 9, 9, 9, 11], variance 36.67.
        assert_eq!(box_widths(6.0), [9, 9, 9, 9, 11]);
        assert_eq!(box_widths(0.0), [1; 5]);
    }

    /// The blur of a one-row impulse, as floats (rounding aside).
    fn impulse_response(s: f64, n: usize) -> Vec<f64> {
        let mut line = vec![0.0; n];
        line[n / 2] = 1.0;
        for &wd in &box_widths(s) {
            let r = (wd / 2) as usize;
            let prev = line.clone();
            for (i, v) in line.iter_mut().enumerate() {
                let lo = i.saturating_sub(r);
                let hi = (i + r).min(n - 1);
                *v = prev[lo..=hi].iter().sum::<f64>() / wd as f64;
            }
        }
        line
    }

    #[test]
    fn five_boxes_are_close_to_the_gaussian() {
        // Against the sampled Gaussian of the same deviation: the largest
        // error anywhere (tails included) as a share of its peak, and the
        // variance as a share of s², as measured: resvg's wider start
        // overshoots most at s = 4 (five boxes of 7: 1.25 s², 13 % error),
        // the rounding of m undershoots at s = 2 (five boxes of 3).
        let cases = [
            (2.0, 0.053, 0.833),
            (3.0, 0.084, 1.111),
            (4.0, 0.135, 1.25),
            (6.0, 0.042, 1.019),
            (9.0, 0.022, 0.979),
            (20.0, 0.031, 1.0),
        ];
        for (s, max_err, var) in cases {
            let n = (16.0 * s) as usize | 1;
            let r = impulse_response(s, n);
            let g: Vec<f64> = (0..n)
                .map(|i| {
                    let x = i as f64 - (n / 2) as f64;
                    (-x * x / (2.0 * s * s)).exp() / (s * (2.0 * std::f64::consts::PI).sqrt())
                })
                .collect();
            let peak = g[n / 2];
            let worst = r
                .iter()
                .zip(&g)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max);
            assert!(worst < max_err * peak, "s = {s}: {}", worst / peak);
            let v = variance(&box_widths(s)) / (s * s);
            assert!((v - var).abs() < 0.001, "s = {s}: {v}");
            // The impulse response's own variance is the boxes' sum.
            let m: f64 = r
                .iter()
                .enumerate()
                .map(|(i, x)| x * (i as f64 - (n / 2) as f64).powi(2))
                .sum();
            assert!((m / (s * s) - v).abs() < 1e-6, "s = {s}: {m}");
        }
    }

    #[test]
    fn box_pass_by_hand() {
        // One row 0 0 0 255 0 0 0 through a box of 3: 85 85 85 at 2..=4.
        let mut src = vec![0u8; 7 * 4];
        src[3 * 4..4 * 4].copy_from_slice(&[255; 4]);
        let mut dst = vec![0u8; src.len()];
        box_rows::<u32>(&src, &mut dst, 7, 3);
        let v: Vec<u8> = dst.chunks(4).map(|p| p[0]).collect();
        assert_eq!(v, [0, 0, 85, 85, 85, 0, 0]);
        // The same as a column.
        let mut col = vec![0u8; src.len()];
        box_columns::<u32>(&src, &mut col, 1, 7, 3);
        assert_eq!(col, dst);
        // Rounding: 100 / 3 = 33.3 -> 33; 200 / 3 = 66.7 -> 67.
        assert_eq!((div_round(100, 3), div_round(200, 3)), (33, 67));
    }

    #[test]
    fn reciprocal_rounding_is_exact() {
        // Every sum for the narrow path's small and largest widths.
        for d in (1..400)
            .step_by(2)
            .chain((NARROW_MAX - 40..=NARROW_MAX).step_by(2))
        {
            let q = u32::inv(d);
            for sum in 0..=255 * d {
                assert_eq!((sum as u32).round(q), div_round(sum, d), "{sum} / {d}");
            }
        }
        // The wide path: every sum near each rounding boundary, and
        // pseudo-random sums.
        let mut x = 1u64;
        for d in [NARROW_MAX + 2, 1_000_001, (1 << 31) + 1, (1 << 40) - 1] {
            let q = u64::inv(d);
            for k in 0..255u64 {
                let edge = (2 * k + 1) * d / 2;
                for sum in edge.saturating_sub(3)..=edge + 3 {
                    assert_eq!(sum.round(q), div_round(sum, d), "{sum} / {d}");
                }
            }
            for _ in 0..100_000 {
                x = x
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                let sum = (x >> 11) % (255 * d + 1);
                assert_eq!(sum.round(q), div_round(sum, d), "{sum} / {d}");
            }
        }
    }

    #[test]
    fn columns_match_rows_transposed() {
        let (w, h) = (150usize, 90usize);
        let mut x = 7u32;
        let img: Vec<u8> = (0..w * h * 4)
            .map(|_| {
                x = x.wrapping_mul(1103515245).wrapping_add(12345);
                (x >> 16) as u8
            })
            .collect();
        let t = crate::fe::util::transpose(&img, w, h);
        let mut a = vec![0u8; img.len()];
        box_columns::<u32>(&img, &mut a, w, h, 9);
        let mut b = vec![0u8; img.len()];
        box_rows::<u64>(&t, &mut b, h, 9);
        assert_eq!(a, crate::fe::util::transpose(&b, h, w));
    }

    #[test]
    fn iir_has_unit_gain_and_gaussian_spread() {
        // (1 - ν)² = ν / λ: the cascade's DC gain is 1.
        for s in [0.5, 1.0, 1.9] {
            let (lambda, nu) = iir_coefficients(s);
            assert!(((1.0 - nu).powi(2) - nu / lambda).abs() < 1e-12);
        }
        // An impulse: unit mass, variance close to s² (the K = 4 cascade
        // approximates the Gaussian's spread to within 15 %).
        let s = 1.5;
        let (lambda, nu) = iir_coefficients(s);
        let n = 101;
        let mut v = vec![0.0; n];
        v[50] = 1.0;
        iir_line(&mut v, nu);
        let scale = (nu / lambda).powi(IIR_STEPS);
        let v: Vec<f64> = v.iter().map(|x| x * scale).collect();
        let mass: f64 = v.iter().sum();
        let var: f64 = v
            .iter()
            .enumerate()
            .map(|(i, x)| x * ((i as f64 - 50.0).powi(2)))
            .sum();
        assert!((mass - 1.0).abs() < 1e-9, "{mass}");
        assert!((var / (s * s) - 1.0).abs() < 0.15, "{var}");
    }

    #[test]
    fn mass_is_kept_and_huge_deviation_fades() {
        let (w, h) = (64u32, 64u32);
        let mut d = vec![0u8; (w * h * 4) as usize];
        for y in 24..40 {
            for x in 24..40 {
                let i = ((y * w + x) * 4) as usize;
                d[i..i + 4].copy_from_slice(&[255; 4]);
            }
        }
        let before: u64 = d.iter().skip(3).step_by(4).map(|&v| v as u64).sum();
        apply(Deviation { x: 3.0, y: 3.0 }, w, h, &mut d).unwrap();
        let after: u64 = d.iter().skip(3).step_by(4).map(|&v| v as u64).sum();
        // Ten rounded passes move each pixel by at most five levels.
        assert!(
            before.abs_diff(after) < 5 * (w * h) as u64,
            "{before} {after}"
        );
        assert!(after > before * 9 / 10, "{before} {after}");
        let mut e = vec![255u8; 16];
        apply(Deviation { x: 1e12, y: 1e12 }, 2, 2, &mut e).unwrap();
        assert!(e.iter().all(|&v| v == 0));
    }

    #[test]
    fn resolve() {
        assert_eq!(Deviation::resolve(0.0, 0.0, 2.0, 2.0), None);
        let d = Deviation::resolve(1.0, 0.01, 2.0, 2.0).unwrap();
        assert_eq!((d.x, d.y), (2.0, 0.0));
    }
}
