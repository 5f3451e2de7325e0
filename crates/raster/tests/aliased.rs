//! Aliased coverage (`strokex_raster::aliased`, what `shape-rendering`
//! `crispEdges` / `optimizeSpeed` draws) through the whole CPU rasterizer
//! (viewport clip, tile binning, backdrops, the fine stage, compositing)
//! against an independent rule: the winding number at each pixel centre by
//! direct ray casting in f64 over the polygon's own edges, with tiny-skia's
//! half-open conventions (an edge from `y0 < y1` takes part in a row whose
//! centre `cy` has `y0 < cy ≤ y1`, and counts when it crosses left of the
//! centre). Pixels whose centre lies within 1e-3 px of an edge are left
//! out (f32 and f64 may round such a tie either way).
//!
//! Asserted: every output pixel is wholly painted or untouched (alpha 0 or
//! 255), and exactly where the rule says, for seeded random polygons (self
//! crossing, reaching beyond every side of the image) under both fill
//! rules, and inside an aliased clip.

mod common;

use common::{solid, SceneBuilder};
use strokex_encode::FillRule;
use strokex_raster::render_cpu;

/// The winding at `(cx, cy)` by ray casting, and whether an edge passes
/// within `eps` of it.
fn ray_winding(pts: &[[f32; 2]], cx: f64, cy: f64, eps: f64) -> (i32, bool) {
    let mut w = 0;
    let mut near = false;
    for i in 0..pts.len() {
        let a = pts[i].map(f64::from);
        let b = pts[(i + 1) % pts.len()].map(f64::from);
        // Distance from the centre to the segment.
        let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
        let len2 = dx * dx + dy * dy;
        let t = if len2 > 0.0 {
            (((cx - a[0]) * dx + (cy - a[1]) * dy) / len2).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let (qx, qy) = (a[0] + t * dx, a[1] + t * dy);
        if ((qx - cx).powi(2) + (qy - cy).powi(2)).sqrt() < eps {
            near = true;
        }
        let (top, bot, s) = if b[1] > a[1] { (a, b, 1) } else { (b, a, -1) };
        if top[1] < cy && cy <= bot[1] {
            let x = top[0] + (cy - top[1]) * (bot[0] - top[0]) / (bot[1] - top[1]);
            if x < cx {
                w += s;
            }
        }
    }
    (w, near)
}

fn inside(w: i32, rule: FillRule) -> bool {
    match rule {
        FillRule::NonZero => w != 0,
        FillRule::EvenOdd => w % 2 != 0,
    }
}

struct Rng(u64);

impl Rng {
    fn next(&mut self) -> f32 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        ((self.0 >> 40) as f32) / (1u64 << 24) as f32
    }
}

/// A random polygon over `[-10, w + 10] × [-10, h + 10]`, a quarter of its
/// points snapped to pixel centres or pixel corners.
fn polygon(rng: &mut Rng, n: usize, w: f32, h: f32) -> Vec<[f32; 2]> {
    (0..n)
        .map(|_| {
            let mut p = [
                rng.next() * (w + 20.0) - 10.0,
                rng.next() * (h + 20.0) - 10.0,
            ];
            match (rng.next() * 8.0) as u32 {
                0 => p = p.map(|v| v.floor() + 0.5),
                1 => p = p.map(f32::floor),
                _ => {}
            }
            p
        })
        .collect()
}

fn check(pts: &[[f32; 2]], rule: FillRule, clip: Option<&[[f32; 2]]>, w: u32, h: u32, what: &str) {
    let mut s = SceneBuilder::new(w, h);
    if let Some(c) = clip {
        s.begin(1.0, true);
        s.fill(pts, rule, solid(0.0, 0.0, 0.0), 1.0);
        s.begin_clip();
        s.fill(c, FillRule::NonZero, solid(0.0, 0.0, 0.0), 1.0);
        s.end_clip();
        s.end();
    } else {
        s.fill(pts, rule, solid(0.0, 0.0, 0.0), 1.0);
    }
    let mut enc = s.encoding();
    for d in &mut enc.draws {
        d.coverage = strokex_encode::Coverage::Aliased;
    }
    let img = render_cpu(&enc, &s.lines, None).unwrap();
    let mut checked = 0;
    for y in 0..h {
        for x in 0..w {
            let a = img.pixel(x, y)[3];
            assert!(a == 0 || a == 255, "{what}: pixel ({x},{y}) alpha {a}");
            let (cx, cy) = (f64::from(x) + 0.5, f64::from(y) + 0.5);
            let (wd, near) = ray_winding(pts, cx, cy, 1e-3);
            let mut want = inside(wd, rule);
            let mut tie = near;
            if let Some(c) = clip {
                let (wc, near_c) = ray_winding(c, cx, cy, 1e-3);
                want &= wc != 0;
                tie |= near_c;
            }
            if tie {
                continue;
            }
            checked += 1;
            assert_eq!(a == 255, want, "{what}: pixel ({x},{y}) winding {wd}");
        }
    }
    assert!(
        checked > (w * h / 2) as usize,
        "{what}: only {checked} pixels checked"
    );
}

#[test]
fn random_polygons_match_ray_casting_at_centres() {
    let mut rng = Rng(0x5eed_1234_abcd_0001);
    for i in 0..60 {
        let (w, h) = (40 + (i % 3) * 13, 37 + (i % 4) * 11);
        let n = 3 + i as usize % 9;
        let pts = polygon(&mut rng, n, w as f32, h as f32);
        for rule in [FillRule::NonZero, FillRule::EvenOdd] {
            check(&pts, rule, None, w, h, &format!("polygon {i} {rule:?}"));
        }
    }
}

#[test]
fn aliased_clip_of_an_aliased_fill() {
    let mut rng = Rng(0x0dd_ba11);
    for i in 0..20 {
        let pts = polygon(&mut rng, 7, 48.0, 40.0);
        let clip = polygon(&mut rng, 5, 48.0, 40.0);
        check(
            &pts,
            FillRule::EvenOdd,
            Some(&clip),
            48,
            40,
            &format!("clipped {i}"),
        );
    }
}

/// An axis-aligned square on pixel centres covers what tiny-skia's
/// rounding gives: columns and rows whose centre is past the left and top
/// edges, up to and including those on the right and bottom edges.
#[test]
fn square_on_pixel_centres() {
    let mut s = SceneBuilder::new(24, 24);
    s.fill(
        &common::rect(2.5, 3.5, 20.5, 17.5),
        FillRule::NonZero,
        solid(0.0, 0.0, 0.0),
        1.0,
    );
    let mut enc = s.encoding();
    enc.draws[0].coverage = strokex_encode::Coverage::Aliased;
    let img = render_cpu(&enc, &s.lines, None).unwrap();
    for y in 0..24 {
        for x in 0..24 {
            let want = (3..=20).contains(&x) && (4..=17).contains(&y);
            assert_eq!(img.pixel(x, y)[3] == 255, want, "({x},{y})");
        }
    }
}
