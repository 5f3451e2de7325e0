//! feConvolveMatrix (Filter Effects 1, §15.13):
//!
//! `RESULT(x, y) = Σᵢ Σⱼ SOURCE(x - targetX + j, y - targetY + i) ·
//! K(orderX - j - 1, orderY - i - 1) / divisor + bias · ALPHA(x, y)`
//!
//! on premultiplied colour, alpha included, then alpha clamped to [0, 1]
//! and colour to [0, alpha]. With `preserveAlpha` the colour is convolved
//! straight, the source alpha kept, and the result premultiplied. `ALPHA`
//! is the result's (unclamped) alpha, as resvg reads it. Pixels beyond the
//! input image come from the edge mode: `duplicate` repeats the nearest
//! edge pixel, `wrap` takes the opposite side, `none` reads transparent
//! black. `kernelUnitLength` is not in usvg's tree; the kernel steps one
//! pixel.

use rayon::prelude::*;
use usvg::filter::{ConvolveMatrix, EdgeMode};

use super::util::clamp_nan;
use crate::color::unpremul;

/// Maps a sample coordinate to the image, or `None` for transparent.
fn edge(i: i64, n: i64, mode: EdgeMode) -> Option<usize> {
    if (0..n).contains(&i) {
        return Some(i as usize);
    }
    match mode {
        EdgeMode::None => None,
        EdgeMode::Duplicate => Some(i.clamp(0, n - 1) as usize),
        EdgeMode::Wrap => Some(i.rem_euclid(n) as usize),
    }
}

/// Convolves `src` (`w` x `h`) into `out`.
pub fn apply(fe: &ConvolveMatrix, w: u32, h: u32, src: &[u8], out: &mut [u8]) {
    let m = fe.matrix();
    let (cols, rows) = (m.columns() as i64, m.rows() as i64);
    let (tx, ty) = (m.target_x() as i64, m.target_y() as i64);
    let divisor = fe.divisor().get();
    let bias = fe.bias();
    let preserve = fe.preserve_alpha();
    let mode = fe.edge_mode();
    let (wi, hi) = (w as i64, h as i64);

    // Straight colour for preserveAlpha, premultiplied otherwise.
    let straight: Vec<u8>;
    let values: &[u8] = if preserve {
        straight = src
            .chunks_exact(4)
            .flat_map(|p| {
                [
                    unpremul(p[0], p[3]),
                    unpremul(p[1], p[3]),
                    unpremul(p[2], p[3]),
                    p[3],
                ]
            })
            .collect();
        &straight
    } else {
        src
    };
    // The kernel flipped, so that tap (j, i) weighs SOURCE(x - tx + j, y - ty + i).
    let k: Vec<f32> = (0..rows)
        .flat_map(|i| (0..cols).map(move |j| (j, i)))
        .map(|(j, i)| m.get((cols - j - 1) as u32, (rows - i - 1) as u32))
        .collect();

    out.par_chunks_exact_mut(w as usize * 4)
        .enumerate()
        .for_each(|(y, row)| {
            let y = y as i64;
            for x in 0..wi {
                let mut sum = [0.0f32; 4];
                for i in 0..rows {
                    let Some(sy) = edge(y - ty + i, hi, mode) else {
                        continue;
                    };
                    let line = &values[sy * w as usize * 4..(sy + 1) * w as usize * 4];
                    let krow = &k[(i * cols) as usize..((i + 1) * cols) as usize];
                    for (j, &kv) in krow.iter().enumerate() {
                        let Some(sx) = edge(x - tx + j as i64, wi, mode) else {
                            continue;
                        };
                        let p = &line[sx * 4..sx * 4 + 4];
                        sum[0] += p[0] as f32 * kv;
                        sum[1] += p[1] as f32 * kv;
                        sum[2] += p[2] as f32 * kv;
                        sum[3] += p[3] as f32 * kv;
                    }
                }
                // Sums are of bytes: scale to [0, 1] once.
                let sum = sum.map(|v| v / 255.0);
                let src_alpha = values[(y * wi + x) as usize * 4 + 3] as f32 / 255.0;
                let alpha = if preserve {
                    src_alpha
                } else {
                    sum[3] / divisor + bias
                };
                let a = clamp_nan(alpha, 0.0, 1.0);
                let o = &mut row[x as usize * 4..x as usize * 4 + 4];
                for c in 0..3 {
                    let v = sum[c] / divisor + bias * alpha;
                    let v = if preserve {
                        clamp_nan(v, 0.0, 1.0) * a
                    } else {
                        clamp_nan(v, 0.0, a)
                    };
                    o[c] = (v * 255.0 + 0.5) as u8;
                }
                o[3] = (a * 255.0 + 0.5) as u8;
                for c in 0..3 {
                    o[c] = o[c].min(o[3]);
                }
            }
        });
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(snippet: &str) -> ConvolveMatrix {
        match crate::fe::test_util::primitive(snippet) {
            usvg::filter::Kind::ConvolveMatrix(c) => c,
            k => panic!("not a convolve matrix: {k:?}"),
        }
    }

    /// A 3 x 1 image of opaque greys 0, 255, 0 (premultiplied).
    fn line() -> Vec<u8> {
        vec![0, 0, 0, 255, 255, 255, 255, 255, 0, 0, 0, 255]
    }

    #[test]
    fn kernel_is_flipped() {
        // Kernel (1 0 0) flipped is (0 0 1): output(x) = input(x + 1).
        let fe = parse(r#"<feConvolveMatrix order="3 1" kernelMatrix="1 0 0" edgeMode="none"/>"#);
        let mut out = vec![0; 12];
        apply(&fe, 3, 1, &line(), &mut out);
        // x = 0 reads x = 1 (white), x = 1 reads black, x = 2 reads transparent.
        assert_eq!(out, [255, 255, 255, 255, 0, 0, 0, 255, 0, 0, 0, 0]);
    }

    #[test]
    fn edge_modes() {
        let k = r#"order="3 1" kernelMatrix="1 1 1" divisor="3""#;
        let mut out = vec![0; 12];
        let fe = parse(&format!(r#"<feConvolveMatrix {k} edgeMode="duplicate"/>"#));
        apply(&fe, 3, 1, &line(), &mut out);
        // x = 0: (0 + 0 + 255) / 3 = 85 (left edge duplicated: black).
        assert_eq!(&out[..4], &[85, 85, 85, 255]);
        let fe = parse(&format!(r#"<feConvolveMatrix {k} edgeMode="wrap"/>"#));
        apply(&fe, 3, 1, &line(), &mut out);
        // x = 0: wraps to x = 2 (black): 85 again; x = 1: 85.
        assert_eq!(&out[4..8], &[85, 85, 85, 255]);
        let fe = parse(&format!(r#"<feConvolveMatrix {k} edgeMode="none"/>"#));
        apply(&fe, 3, 1, &line(), &mut out);
        // x = 0: (transparent + black + white) / 3: colour 85, alpha 170.
        assert_eq!(&out[..4], &[85, 85, 85, 170]);
    }

    #[test]
    fn bias_and_preserve_alpha() {
        // Identity kernel, bias 0.5: alpha = 1 + 0.5 -> 1; colour
        // 0 + 0.5 * 1.5 = 0.75, clamped to alpha 1 -> 191.
        let fe = parse(r#"<feConvolveMatrix order="1" kernelMatrix="1" bias="0.5"/>"#);
        let mut out = vec![0; 12];
        apply(&fe, 3, 1, &line(), &mut out);
        assert_eq!(&out[..4], &[191, 191, 191, 255]);
        // preserveAlpha on a half-transparent pixel: colour convolved
        // straight (kernel 0.5 -> 0.5 of straight 255), alpha kept.
        let fe = parse(
            r#"<feConvolveMatrix order="1" kernelMatrix="0.5" divisor="1" preserveAlpha="true"/>"#,
        );
        let src = vec![100, 100, 100, 100];
        let mut out = vec![0; 4];
        apply(&fe, 1, 1, &src, &mut out);
        // straight 255 * 0.5 = 0.5, premultiplied by 100/255 -> 50.
        assert_eq!(out, [50, 50, 50, 100]);
    }
}
