//! feTurbulence (Filter Effects 1, §15.22): Perlin noise by the
//! specification's reference algorithm, so every renderer makes the same
//! pattern for a seed.
//!
//! - Random numbers: the Park–Miller "minimal standard" generator,
//!   `seed' = 16807 · seed mod (2³¹ - 1)`, computed with Schrage's
//!   decomposition (q = m / a, r = m mod a) so that nothing overflows 32
//!   bits; seeds <= 0 map to `-(seed mod (m - 1)) + 1`, seeds above m - 1
//!   to m - 1.
//! - Lattice: for each of the 4 channels and each of 256 lattice points, a
//!   gradient `((rand mod 512) - 256) / 256` per coordinate, normalised;
//!   then a permutation of 0..256 shuffled by swapping entry i (from 255
//!   down to 1) with entry `rand mod 256`; both tables are extended by
//!   their first 258 entries so that lookups never wrap.
//! - noise2: the lattice cell of (x + 4096, y + 4096), gradients at its four
//!   corners dotted with the offsets, blended by the s-curve 3t² - 2t³.
//! - turbulence: the sum over octaves of noise (fractalNoise) or |noise|
//!   (turbulence) at doubling frequency and halving weight; with
//!   stitchTiles the base frequencies are moved to fit a whole number of
//!   periods in the tile (the primitive subregion) and lattice points wrap.
//! - Colour: fractalNoise maps n to (n + 1) / 2, turbulence uses n; then
//!   clamped and taken as straight RGBA in the primitive's colour space.
//!
//! The noise is sampled at the user-space point of each pixel's corner
//! (resvg's choice), only inside the primitive subregion. Octaves past the
//! 32nd change no 8-bit value ([`crate::cost::MAX_USEFUL_OCTAVES`]) and are
//! skipped, which bounds the cost of a hostile `numOctaves`.

use rayon::prelude::*;
use usvg::filter::{Turbulence, TurbulenceKind};
use usvg::{NonZeroRect, Transform};

use super::util::clamp_nan;
use crate::color::premul;
use crate::cost::MAX_USEFUL_OCTAVES;
use crate::rect::IntRect;

const M: i64 = 2_147_483_647; // 2^31 - 1
const A: i64 = 16_807; // 7^5
const Q: i64 = M / A;
const R: i64 = M % A;
const B: usize = 256;
const PERLIN_N: i64 = 4096;

/// One step of the minimal standard generator (Schrage's method).
pub fn random(seed: i64) -> i64 {
    let r = A * (seed % Q) - R * (seed / Q);
    if r <= 0 {
        r + M
    } else {
        r
    }
}

/// The seed the generator starts from.
pub fn setup_seed(seed: i64) -> i64 {
    let mut s = seed;
    if s <= 0 {
        s = -(s % (M - 1)) + 1;
    }
    if s > M - 1 {
        s = M - 1;
    }
    s
}

/// The permutation and the per-channel gradients.
pub struct Lattice {
    pub perm: Vec<usize>,
    pub grad: Vec<[[f64; 2]; B + B + 2]>,
}

impl Lattice {
    pub fn new(seed: i32) -> Lattice {
        let mut s = setup_seed(seed as i64);
        let mut perm = vec![0usize; B + B + 2];
        let mut grad = vec![[[0.0f64; 2]; B + B + 2]; 4];
        for g in grad.iter_mut() {
            for (i, gi) in g.iter_mut().take(B).enumerate() {
                perm[i] = i;
                for v in gi.iter_mut() {
                    s = random(s);
                    *v = ((s % (2 * B as i64)) - B as i64) as f64 / B as f64;
                }
                let len = (gi[0] * gi[0] + gi[1] * gi[1]).sqrt();
                // The generator can give (0, 0) only if both draws are 256
                // mod 512; the reference divides anyway: keep it finite.
                if len > 0.0 {
                    gi[0] /= len;
                    gi[1] /= len;
                }
            }
        }
        for i in (1..B).rev() {
            s = random(s);
            let j = (s % B as i64) as usize;
            perm.swap(i, j);
        }
        for i in 0..B + 2 {
            perm[B + i] = perm[i];
            for g in grad.iter_mut() {
                g[B + i] = g[i];
            }
        }
        Lattice { perm, grad }
    }
}

/// Stitching state: lattice widths and where they wrap.
#[derive(Clone, Copy)]
struct Stitch {
    width: i64,
    height: i64,
    wrap_x: i64,
    wrap_y: i64,
}

fn s_curve(t: f64) -> f64 {
    t * t * (3.0 - 2.0 * t)
}

fn lerp(t: f64, a: f64, b: f64) -> f64 {
    a + t * (b - a)
}

/// Saturating float to integer, as the lattice coordinate.
fn floor_int(t: f64) -> i64 {
    // `as` truncates towards zero (t >= 0 here for sane inputs) and
    // saturates for huge ones.
    t as i64
}

fn noise2(l: &Lattice, channel: usize, x: f64, y: f64, st: Option<&Stitch>) -> f64 {
    let tx = x + PERLIN_N as f64;
    let ty = y + PERLIN_N as f64;
    let (mut bx0, mut by0) = (floor_int(tx), floor_int(ty));
    let (mut bx1, mut by1) = (bx0.wrapping_add(1), by0.wrapping_add(1));
    let rx0 = tx - floor_int(tx) as f64;
    let ry0 = ty - floor_int(ty) as f64;
    let (rx1, ry1) = (rx0 - 1.0, ry0 - 1.0);
    if let Some(s) = st {
        if bx0 >= s.wrap_x {
            bx0 = bx0.wrapping_sub(s.width);
        }
        if bx1 >= s.wrap_x {
            bx1 = bx1.wrapping_sub(s.width);
        }
        if by0 >= s.wrap_y {
            by0 = by0.wrapping_sub(s.height);
        }
        if by1 >= s.wrap_y {
            by1 = by1.wrapping_sub(s.height);
        }
    }
    let m = (B - 1) as i64;
    let (bx0, bx1, by0, by1) = (
        (bx0 & m) as usize,
        (bx1 & m) as usize,
        (by0 & m) as usize,
        (by1 & m) as usize,
    );
    let i = l.perm[bx0];
    let j = l.perm[bx1];
    let b00 = l.perm[i + by0];
    let b10 = l.perm[j + by0];
    let b01 = l.perm[i + by1];
    let b11 = l.perm[j + by1];
    let g = &l.grad[channel];
    let sx = s_curve(rx0);
    let sy = s_curve(ry0);
    let u = rx0 * g[b00][0] + ry0 * g[b00][1];
    let v = rx1 * g[b10][0] + ry0 * g[b10][1];
    let a = lerp(sx, u, v);
    let u = rx0 * g[b01][0] + ry1 * g[b01][1];
    let v = rx1 * g[b11][0] + ry1 * g[b11][1];
    let b = lerp(sx, u, v);
    lerp(sy, a, b)
}

/// The parameters of one feTurbulence, resolved.
pub struct Params {
    pub base_x: f64,
    pub base_y: f64,
    pub octaves: u32,
    pub fractal: bool,
    /// The tile (user space) when stitching.
    pub tile: Option<(f64, f64, f64, f64)>,
}

/// The noise sum for `channel` at user-space point (x, y).
pub fn turbulence(l: &Lattice, p: &Params, channel: usize, x: f64, y: f64) -> f64 {
    let (mut fx, mut fy) = (p.base_x, p.base_y);
    let mut stitch = None;
    if let Some((tx, ty, tw, th)) = p.tile {
        // A whole number of periods in the tile: the nearer (by ratio) of
        // the rounded-down and rounded-up frequencies.
        let adjust = |f: f64, size: f64| {
            if f == 0.0 {
                return f;
            }
            let lo = (size * f).floor() / size;
            let hi = (size * f).ceil() / size;
            if f / lo < hi / f {
                lo
            } else {
                hi
            }
        };
        fx = adjust(fx, tw);
        fy = adjust(fy, th);
        let width = (tw * fx + 0.5) as i64;
        let height = (th * fy + 0.5) as i64;
        stitch = Some(Stitch {
            width,
            height,
            wrap_x: (tx * fx + PERLIN_N as f64 + width as f64) as i64,
            wrap_y: (ty * fy + PERLIN_N as f64 + height as f64) as i64,
        });
    }
    let (mut vx, mut vy) = (x * fx, y * fy);
    let mut sum = 0.0;
    let mut ratio = 1.0;
    for _ in 0..p.octaves.min(MAX_USEFUL_OCTAVES) {
        let n = noise2(l, channel, vx, vy, stitch.as_ref());
        sum += if p.fractal { n } else { n.abs() } / ratio;
        vx *= 2.0;
        vy *= 2.0;
        ratio *= 2.0;
        if let Some(s) = stitch.as_mut() {
            // Twice the frequency: twice the lattice width, and the wrap
            // point moves with the doubled coordinate (less the 4096 that
            // the doubling added twice).
            s.width = s.width.wrapping_mul(2);
            s.wrap_x = s.wrap_x.wrapping_mul(2).wrapping_sub(PERLIN_N);
            s.height = s.height.wrapping_mul(2);
            s.wrap_y = s.wrap_y.wrapping_mul(2).wrapping_sub(PERLIN_N);
        }
    }
    sum
}

/// Renders the noise into `out` (`w` x `h` region pixels, premultiplied)
/// inside `keep`; `ts` maps user space to region pixels, `subregion` is
/// the primitive's subregion in user space (the stitching tile).
pub fn render(
    fe: &Turbulence,
    ts: Transform,
    subregion: NonZeroRect,
    keep: IntRect,
    w: u32,
    h: u32,
    out: &mut [u8],
) {
    let Some(inv) = ts.invert() else {
        return;
    };
    let full = IntRect {
        x: 0,
        y: 0,
        width: w,
        height: h,
    };
    let Some(keep) = keep.intersect(&full) else {
        return;
    };
    let lattice = Lattice::new(fe.seed());
    let p = Params {
        base_x: fe.base_frequency_x().get() as f64,
        base_y: fe.base_frequency_y().get() as f64,
        octaves: fe.num_octaves(),
        fractal: fe.kind() == TurbulenceKind::FractalNoise,
        tile: fe.stitch_tiles().then(|| {
            (
                subregion.x() as f64,
                subregion.y() as f64,
                subregion.width() as f64,
                subregion.height() as f64,
            )
        }),
    };
    // The point of pixel (x, y): inv maps a scale and a translation, so
    // each axis depends on one coordinate only.
    let (a, c, e) = (inv.sx as f64, inv.kx as f64, inv.tx as f64);
    let (b, d, f) = (inv.ky as f64, inv.sy as f64, inv.ty as f64);
    out.par_chunks_exact_mut(w as usize * 4)
        .enumerate()
        .for_each(|(y, row)| {
            let y = y as i32;
            if y < keep.y || y >= keep.bottom() {
                return;
            }
            for x in keep.x..keep.right() {
                let (px, py) = (x as f64, y as f64);
                let ux = a * px + c * py + e;
                let uy = b * px + d * py + f;
                let mut rgba = [0u8; 4];
                for (ch, v) in rgba.iter_mut().enumerate() {
                    let n = turbulence(&lattice, &p, ch, ux, uy);
                    let n = if p.fractal {
                        (n * 255.0 + 255.0) / 2.0
                    } else {
                        n * 255.0
                    };
                    *v = (clamp_nan(n as f32, 0.0, 255.0) + 0.5) as u8;
                }
                let o = &mut row[x as usize * 4..x as usize * 4 + 4];
                o[0] = premul(rgba[0], rgba[3]);
                o[1] = premul(rgba[1], rgba[3]);
                o[2] = premul(rgba[2], rgba[3]);
                o[3] = rgba[3];
            }
        });
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn generator_matches_park_miller() {
        // Schrage's method equals the direct product modulo 2^31 - 1.
        let mut s = 1i64;
        for _ in 0..10_000 {
            let direct = (s * A) % M;
            s = random(s);
            assert_eq!(s, direct);
        }
        // The classic check value: 10 000 steps from 1 give 1 043 618 065.
        assert_eq!(s, 1_043_618_065);
        assert_eq!(setup_seed(0), 1);
        assert_eq!(setup_seed(-5), 6);
        assert_eq!(setup_seed(i32::MAX as i64), M - 1);
    }

    #[test]
    fn lattice_is_a_permutation_with_unit_gradients() {
        let l = Lattice::new(7);
        let mut seen = [false; B];
        for &p in &l.perm[..B] {
            seen[p] = true;
        }
        assert!(seen.iter().all(|&s| s));
        assert_eq!(&l.perm[B..B + B], &l.perm[..B]);
        for g in &l.grad {
            for v in &g[..B] {
                assert!(((v[0] * v[0] + v[1] * v[1]).sqrt() - 1.0).abs() < 1e-12);
            }
        }
    }

    #[test]
    fn noise_vanishes_on_lattice_points_and_is_bounded() {
        let l = Lattice::new(0);
        for i in 0..20 {
            // Integer coordinates: all offsets zero at the corner.
            assert_eq!(noise2(&l, 0, i as f64, (i * 3) as f64, None), 0.0);
        }
        for i in 0..1000 {
            let n = noise2(&l, 1, i as f64 * 0.37, i as f64 * 0.11, None);
            assert!(n.abs() <= 1.0, "{n}");
        }
    }

    #[test]
    fn stitched_noise_repeats_with_the_tile() {
        let l = Lattice::new(3);
        let p = Params {
            base_x: 0.05,
            base_y: 0.05,
            octaves: 3,
            fractal: false,
            tile: Some((0.0, 0.0, 100.0, 100.0)),
        };
        // The adjusted frequency fits whole periods in the tile, and the
        // lattice wraps at its right and bottom edges: the noise there
        // equals the noise at the left and top edges, and is continuous
        // up to them (so tiled copies meet without a seam).
        for i in 0..50 {
            let t = i as f64 * 1.7;
            let left = turbulence(&l, &p, 0, 0.0, t);
            assert!((left - turbulence(&l, &p, 0, 100.0, t)).abs() < 1e-9);
            assert!((left - turbulence(&l, &p, 0, 100.0 - 1e-7, t)).abs() < 1e-4);
            let top = turbulence(&l, &p, 2, t, 0.0);
            assert!((top - turbulence(&l, &p, 2, t, 100.0)).abs() < 1e-9);
        }
        // Without stitching the edges differ.
        let free = Params { tile: None, ..p };
        let d: f64 = (0..50)
            .map(|i| {
                let t = i as f64 * 1.7;
                (turbulence(&l, &free, 0, 0.0, t) - turbulence(&l, &free, 0, 100.0, t)).abs()
            })
            .sum();
        assert!(d > 0.1, "{d}");
    }
}
