//! feMorphology (Filter Effects 1, §15.18): each channel of the
//! premultiplied result is the minimum (`erode`) or maximum (`dilate`) of
//! that channel over the `2rx + 1` x `2ry + 1` rectangle around the pixel.
//!
//! Radii are in layer pixels (the engine scales them), rounded to whole
//! pixels and capped at the image size. Where the rectangle leaves the
//! image only the pixels inside count (resvg's behaviour). A radius that is
//! not positive before rounding disables the primitive: the result is
//! transparent.
//!
//! The rectangle is separable (rows, then columns), and each 1-D pass is
//! the van Herk / Gil-Werman algorithm: split the padded line into blocks
//! of the window's length k, take running extrema forward and backward in
//! each block; every window spans one block boundary, so its extremum is
//! that of one suffix and one prefix value. Three comparisons a sample,
//! whatever the radius.

use rayon::prelude::*;
use usvg::filter::MorphologyOperator;

use super::util::transpose;

/// Applies the operator with radii (`rx`, `ry`) in pixels to `data`.
pub fn apply(op: MorphologyOperator, rx: f32, ry: f32, w: u32, h: u32, data: &mut Vec<u8>) {
    if !(rx > 0.0 && ry > 0.0) {
        data.fill(0);
        return;
    }
    // `as` saturates, so a huge radius becomes the image size.
    let rx = (rx.round() as u64).min(w as u64 - 1) as usize;
    let ry = (ry.round() as u64).min(h as u64 - 1) as usize;
    let (w, h) = (w as usize, h as usize);
    if rx > 0 {
        pass(op, rx, w, data);
    }
    if ry > 0 {
        let mut t = transpose(data, w, h);
        pass(op, ry, h, &mut t);
        *data = transpose(&t, h, w);
    }
}

/// Every row (of `w` pixels) of `data` through the 1-D window of radius r.
fn pass(op: MorphologyOperator, r: usize, w: usize, data: &mut [u8]) {
    let dilate = op == MorphologyOperator::Dilate;
    data.par_chunks_exact_mut(w * 4)
        .for_each_init(Scratch::default, |s, row| line(dilate, r, row, s));
}

#[derive(Default)]
struct Scratch {
    padded: Vec<[u8; 4]>,
    prefix: Vec<[u8; 4]>,
    suffix: Vec<[u8; 4]>,
}

#[inline]
fn pick(dilate: bool, a: [u8; 4], b: [u8; 4]) -> [u8; 4] {
    if dilate {
        [
            a[0].max(b[0]),
            a[1].max(b[1]),
            a[2].max(b[2]),
            a[3].max(b[3]),
        ]
    } else {
        [
            a[0].min(b[0]),
            a[1].min(b[1]),
            a[2].min(b[2]),
            a[3].min(b[3]),
        ]
    }
}

/// One line in place: out[i] = extremum of in[i - r ..= i + r] (clipped).
fn line(dilate: bool, r: usize, row: &mut [u8], s: &mut Scratch) {
    let n = row.len() / 4;
    let k = 2 * r + 1;
    // The identity of the operation pads the line: the window is then
    // exactly the clipped one.
    let pad = if dilate { [0u8; 4] } else { [255u8; 4] };
    let len = n + 2 * r;
    s.padded.clear();
    s.padded.resize(len, pad);
    for i in 0..n {
        s.padded[r + i].copy_from_slice(&row[i * 4..i * 4 + 4]);
    }
    s.prefix.clear();
    s.prefix.resize(len, pad);
    s.suffix.clear();
    s.suffix.resize(len, pad);
    for start in (0..len).step_by(k) {
        let end = (start + k).min(len);
        let mut acc = pad;
        for j in start..end {
            acc = pick(dilate, acc, s.padded[j]);
            s.prefix[j] = acc;
        }
        let mut acc = pad;
        for j in (start..end).rev() {
            acc = pick(dilate, acc, s.padded[j]);
            s.suffix[j] = acc;
        }
    }
    // Window of output i is padded[i ..= i + 2r].
    for i in 0..n {
        let v = pick(dilate, s.suffix[i], s.prefix[i + k - 1]);
        row[i * 4..i * 4 + 4].copy_from_slice(&v);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Brute force: extremum over the clipped rectangle.
    fn naive(
        op: MorphologyOperator,
        rx: usize,
        ry: usize,
        w: usize,
        h: usize,
        d: &[u8],
    ) -> Vec<u8> {
        let mut out = vec![0; d.len()];
        for y in 0..h {
            for x in 0..w {
                for c in 0..4 {
                    let mut v = if op == MorphologyOperator::Dilate {
                        0
                    } else {
                        255
                    };
                    for yy in y.saturating_sub(ry)..=(y + ry).min(h - 1) {
                        for xx in x.saturating_sub(rx)..=(x + rx).min(w - 1) {
                            let s = d[(yy * w + xx) * 4 + c];
                            v = if op == MorphologyOperator::Dilate {
                                v.max(s)
                            } else {
                                v.min(s)
                            };
                        }
                    }
                    out[(y * w + x) * 4 + c] = v;
                }
            }
        }
        out
    }

    #[test]
    fn matches_brute_force() {
        let (w, h) = (23usize, 17usize);
        // A deterministic pseudo-random image.
        let mut x = 12345u32;
        let img: Vec<u8> = (0..w * h * 4)
            .map(|_| {
                x = x.wrapping_mul(1103515245).wrapping_add(12345);
                (x >> 16) as u8
            })
            .collect();
        for op in [MorphologyOperator::Erode, MorphologyOperator::Dilate] {
            for (rx, ry) in [(1, 1), (2, 5), (7, 0), (30, 30)] {
                let mut d = img.clone();
                apply(
                    op,
                    rx as f32 + 0.2,
                    ry as f32 + 0.4,
                    w as u32,
                    h as u32,
                    &mut d,
                );
                let (crx, cry) = (rx.min(w - 1), ry.min(h - 1));
                assert_eq!(d, naive(op, crx, cry, w, h, &img), "{op:?} {rx} {ry}");
            }
        }
    }

    #[test]
    fn non_positive_radius_clears() {
        let mut d = vec![9; 16];
        apply(MorphologyOperator::Dilate, 0.0, 3.0, 2, 2, &mut d);
        assert_eq!(d, vec![0; 16]);
    }

    #[test]
    fn dilate_single_pixel() {
        // A 5 x 1 line with one white pixel in the middle, radius 1.
        let mut d = vec![0u8; 20];
        d[8..12].copy_from_slice(&[255; 4]);
        apply(MorphologyOperator::Dilate, 1.0, 1.0, 5, 1, &mut d);
        assert_eq!(&d[..4], &[0; 4]);
        assert_eq!(&d[4..16], &[255; 12]);
        assert_eq!(&d[16..], &[0; 4]);
    }
}
