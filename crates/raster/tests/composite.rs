//! Compositing: source-over, opacity, group layers, gradients, clips,
//! unsupported features, determinism.

mod common;

use common::*;
use strokex_encode::{FillRule, Paint, Spread};
use strokex_raster::{render, Image, RasterError, Rendered};

const NZ: FillRule = FillRule::NonZero;

fn draw(s: &SceneBuilder, bg: Option<[u8; 4]>) -> Rendered {
    render(&s.encoding(), &s.lines, bg).unwrap()
}

/// Expected RGBA8 of a premultiplied f32 colour, by the documented rule.
fn q(p: [f32; 4]) -> [u8; 4] {
    strokex_raster::to_rgba8(p)
}

#[test]
fn solid_source_over_on_premultiplied_values() {
    let mut s = SceneBuilder::new(40, 40);
    s.fill(&rect(0.0, 0.0, 30.0, 30.0), NZ, solid(1.0, 0.0, 0.0), 1.0);
    s.fill(&rect(10.0, 10.0, 40.0, 40.0), NZ, solid(0.0, 0.0, 1.0), 0.5);
    // Half-covered column at x = 35.5 .. a rect edge at 35.5? use opacity.
    let img = draw(&s, None).image;
    assert_eq!(img.pixel(5, 5), [255, 0, 0, 255]);
    // Blue at 50% over red: premultiplied (0.5, 0, 0.5, 1).
    assert_eq!(img.pixel(20, 20), q([0.5, 0.0, 0.5, 1.0]));
    assert_eq!(img.pixel(20, 20), [128, 0, 128, 255]);
    // Blue at 50% over transparent: (0, 0, 0.5, 0.5) -> straight blue, a=128.
    assert_eq!(img.pixel(35, 35), [0, 0, 255, 128]);
    assert_eq!(img.pixel(35, 5), [0, 0, 0, 0]);
}

#[test]
fn background_and_partial_coverage() {
    let mut s = SceneBuilder::new(20, 20);
    // Right edge at x = 10.5: pixel column 10 is half covered.
    s.fill(&rect(0.0, 0.0, 10.5, 20.0), NZ, solid(0.0, 1.0, 0.0), 0.25);
    let img = draw(&s, Some([255, 255, 255, 255])).image;
    // 0.25 green over white: (0.75, 1, 0.75, 1).
    assert_eq!(img.pixel(3, 3), q([0.75, 1.0, 0.75, 1.0]));
    assert_eq!(img.pixel(3, 3), [191, 255, 191, 255]);
    // Half coverage: k = 0.5, source alpha 0.125 -> (0.875, 1, 0.875, 1).
    assert_eq!(img.pixel(10, 3), q([0.875, 1.0, 0.875, 1.0]));
    assert_eq!(img.pixel(15, 3), [255, 255, 255, 255]);
    // Without background: half-covered opaque red is (255, 0, 0, 128).
    let mut s = SceneBuilder::new(20, 20);
    s.fill(&rect(0.0, 0.0, 10.5, 20.0), NZ, solid(1.0, 0.0, 0.0), 1.0);
    let img = draw(&s, None).image;
    assert_eq!(img.pixel(10, 3), [255, 0, 0, 128]);
}

#[test]
fn group_opacity_differs_from_per_shape_opacity() {
    // Two overlapping opaque shapes in a group at 50%...
    let mut g = SceneBuilder::new(40, 40);
    g.begin(0.5, false);
    g.fill(&rect(0.0, 0.0, 30.0, 30.0), NZ, solid(1.0, 0.0, 0.0), 1.0);
    g.fill(&rect(10.0, 10.0, 40.0, 40.0), NZ, solid(0.0, 0.0, 1.0), 1.0);
    g.end();
    let gi = draw(&g, None).image;
    // ...show only the top shape in the overlap, at half alpha.
    assert_eq!(gi.pixel(20, 20), [0, 0, 255, 128]);
    assert_eq!(gi.pixel(5, 5), [255, 0, 0, 128]);
    // Each shape at 50%: the red shows through the blue.
    let mut p = SceneBuilder::new(40, 40);
    p.fill(&rect(0.0, 0.0, 30.0, 30.0), NZ, solid(1.0, 0.0, 0.0), 0.5);
    p.fill(&rect(10.0, 10.0, 40.0, 40.0), NZ, solid(0.0, 0.0, 1.0), 0.5);
    let pi = draw(&p, None).image;
    assert_eq!(pi.pixel(20, 20), q([0.25, 0.0, 0.5, 0.75]));
    assert_ne!(pi.pixel(20, 20), gi.pixel(20, 20));
    // Nested groups multiply opacities.
    let mut n = SceneBuilder::new(16, 16);
    n.begin(0.5, false);
    n.begin(0.5, false);
    n.fill(&rect(0.0, 0.0, 16.0, 16.0), NZ, solid(1.0, 1.0, 1.0), 1.0);
    n.end();
    n.end();
    assert_eq!(
        draw(&n, None).image.pixel(8, 8),
        q([0.25, 0.25, 0.25, 0.25])
    );
}

#[test]
fn sibling_groups_and_draw_order() {
    // root: red (root), group A (blue, 50%), then green in root again.
    let mut s = SceneBuilder::new(32, 32);
    s.fill(&rect(0.0, 0.0, 32.0, 32.0), NZ, solid(1.0, 0.0, 0.0), 1.0);
    s.begin(0.5, false);
    s.fill(&rect(0.0, 0.0, 16.0, 32.0), NZ, solid(0.0, 0.0, 1.0), 1.0);
    s.end();
    s.fill(&rect(8.0, 0.0, 24.0, 32.0), NZ, solid(0.0, 1.0, 0.0), 1.0);
    let img = draw(&s, None).image;
    assert_eq!(img.pixel(4, 4), q([0.5, 0.0, 0.5, 1.0]));
    assert_eq!(img.pixel(12, 4), [0, 255, 0, 255]);
    assert_eq!(img.pixel(28, 4), [255, 0, 0, 255]);
}

fn gray_at(img: &Image, x: u32) -> u8 {
    let p = img.pixel(x, 2);
    assert_eq!((p[0], p[1], p[3]), (p[2], p[2], 255));
    p[0]
}

#[test]
fn linear_gradient_spread_modes_at_known_points() {
    for (spread, name) in [
        (Spread::Pad, "pad"),
        (Spread::Repeat, "repeat"),
        (Spread::Reflect, "reflect"),
    ] {
        let mut s = SceneBuilder::new(48, 4);
        s.fill(
            &rect(0.0, 0.0, 48.0, 4.0),
            NZ,
            linear(8.0, 18.0, spread),
            1.0,
        );
        let img = draw(&s, None).image;
        // Pixel centres x + 0.5; t = (x + 0.5 - 8) / 10.
        let lvl = |t: f32| (t * 255.0 + 0.5).floor() as u8;
        // x = 13: t = 0.55 in every mode.
        assert_eq!(gray_at(&img, 13), lvl(0.55), "{name}");
        // x = 23: t = 1.55; x = 2: t = -0.55.
        let (right, left) = match spread {
            Spread::Pad => (255, 0),
            Spread::Repeat => (lvl(0.55), lvl(0.45)),
            Spread::Reflect => (lvl(0.45), lvl(0.55)),
        };
        assert_eq!(gray_at(&img, 23), right, "{name} t=1.55");
        assert_eq!(gray_at(&img, 2), left, "{name} t=-0.55");
        // x = 35: t = 2.75.
        let far = match spread {
            Spread::Pad => 255,
            Spread::Repeat => lvl(0.75),
            Spread::Reflect => lvl(0.75),
        };
        assert_eq!(gray_at(&img, 35), far, "{name} t=2.75");
    }
}

#[test]
fn radial_gradient_concentric_matches_distance() {
    use strokex_encode::{Gradient, GradientKind, Stop, Transform};
    let mut s = SceneBuilder::new(40, 40);
    let g = Paint::Gradient(Gradient {
        kind: GradientKind::Radial {
            cx: 20.0,
            cy: 20.0,
            r: 16.0,
            fx: 20.0,
            fy: 20.0,
            fr: 0.0,
        },
        // A scale: gradient space is pixels / 2 around the origin... keep the
        // transform non-trivial: translate by (0, 0) and scale 1.
        transform: Transform([1.0, 0.0, 0.0, 1.0, 0.0, 0.0]),
        spread: Spread::Pad,
        stops: vec![
            Stop {
                offset: 0.0,
                color: rgba(1.0, 1.0, 1.0, 1.0),
            },
            Stop {
                offset: 1.0,
                color: rgba(0.0, 0.0, 0.0, 1.0),
            },
        ],
    });
    s.fill(&rect(0.0, 0.0, 40.0, 40.0), NZ, g, 1.0);
    let img = draw(&s, None).image;
    for (x, y) in [(20, 20), (27, 21), (5, 33), (30, 9), (0, 0)] {
        let d = ((x as f32 + 0.5 - 20.0).powi(2) + (y as f32 + 0.5 - 20.0).powi(2)).sqrt();
        let t = (d / 16.0).min(1.0);
        let want = ((1.0 - t) * 255.0 + 0.5).floor() as i32;
        let got = img.pixel(x, y)[0] as i32;
        assert!((got - want).abs() <= 1, "({x},{y}) {got} vs {want}");
    }
}

#[test]
fn gradient_transform_is_inverted() {
    use strokex_encode::{Gradient, Transform};
    // Gradient from x = 0 to 10 in gradient space, transform scales x by 2
    // and shifts by 4: in pixels it runs from 4 to 24.
    let Paint::Gradient(base) = linear(0.0, 10.0, Spread::Pad) else {
        unreachable!()
    };
    let g = Paint::Gradient(Gradient {
        transform: Transform([2.0, 0.0, 0.0, 1.0, 4.0, 0.0]),
        ..base
    });
    let mut s = SceneBuilder::new(32, 4);
    s.fill(&rect(0.0, 0.0, 32.0, 4.0), NZ, g, 1.0);
    let img = draw(&s, None).image;
    let lvl = |t: f32| (t * 255.0 + 0.5).floor() as u8;
    assert_eq!(gray_at(&img, 13), lvl((13.5 - 4.0) / 20.0));
    assert_eq!(gray_at(&img, 2), 0);
    assert_eq!(gray_at(&img, 27), 255);
}

#[test]
fn clip_mask_restricts_drawing_and_clips_of_clips_intersect() {
    let left = rect(0.0, 0.0, 20.5, 40.0);
    let top = rect(0.0, 0.0, 40.0, 20.0);
    let black = || solid(0.0, 0.0, 0.0);
    // A group clipped to the left half.
    let mut s = SceneBuilder::new(40, 40);
    s.begin(1.0, true);
    s.fill(&rect(0.0, 0.0, 40.0, 40.0), NZ, solid(1.0, 0.0, 0.0), 1.0);
    s.begin_clip();
    s.fill(&left, NZ, black(), 1.0);
    s.end_clip();
    s.end();
    let img = draw(&s, None).image;
    assert_eq!(img.pixel(10, 30), [255, 0, 0, 255]);
    assert_eq!(img.pixel(30, 30), [0, 0, 0, 0]);
    // Column 20 is half inside the clip.
    assert_eq!(img.pixel(20, 30), [255, 0, 0, 128]);

    // The left-half clip, itself clipped to the top half: the intersection.
    let mut s2 = SceneBuilder::new(40, 40);
    s2.begin(1.0, true);
    s2.fill(&rect(0.0, 0.0, 40.0, 40.0), NZ, solid(1.0, 0.0, 0.0), 1.0);
    s2.begin_clip();
    s2.fill(&left, NZ, black(), 1.0);
    s2.begin_clip();
    s2.fill(&top, NZ, black(), 1.0);
    s2.end_clip();
    s2.end_clip();
    s2.end();
    let img = draw(&s2, None).image;
    assert_eq!(img.pixel(10, 10), [255, 0, 0, 255]);
    assert_eq!(img.pixel(10, 30), [0, 0, 0, 0]);
    assert_eq!(img.pixel(30, 10), [0, 0, 0, 0]);
}

#[test]
fn clip_children_union_and_clip_with_opacity() {
    let mut s = SceneBuilder::new(32, 32);
    s.begin(0.5, true);
    s.fill(&rect(0.0, 0.0, 32.0, 32.0), NZ, solid(1.0, 1.0, 1.0), 1.0);
    // Two clip children, each half covering pixel column 8: their union
    // covers 1 - (1 - 0.5)^2 = 0.75 of it.
    s.begin_clip();
    s.fill(&rect(0.0, 0.0, 8.5, 32.0), NZ, solid(0.0, 0.0, 0.0), 1.0);
    s.fill(&rect(0.0, 0.0, 8.5, 32.0), NZ, solid(0.0, 0.0, 0.0), 1.0);
    s.end_clip();
    s.end();
    let img = draw(&s, None).image;
    assert_eq!(img.pixel(2, 2), q([0.5, 0.5, 0.5, 0.5]));
    assert_eq!(img.pixel(8, 2), q([0.375, 0.375, 0.375, 0.375]));
    assert_eq!(img.pixel(20, 2), [0, 0, 0, 0]);
}

#[test]
fn a_group_clip_holds_groups_with_clips_of_their_own() {
    // The clip content is a group clipped to the top half, drawing the left
    // half: the clip is their intersection.
    let mut s = SceneBuilder::new(40, 40);
    s.begin(1.0, true);
    s.fill(&rect(0.0, 0.0, 40.0, 40.0), NZ, solid(0.0, 0.0, 1.0), 1.0);
    s.begin_clip();
    s.begin(1.0, true);
    s.fill(&rect(0.0, 0.0, 20.0, 40.0), NZ, solid(0.0, 0.0, 0.0), 1.0);
    s.begin_clip();
    s.fill(&rect(0.0, 0.0, 40.0, 20.0), NZ, solid(0.0, 0.0, 0.0), 1.0);
    s.end_clip();
    s.end();
    s.end_clip();
    s.end();
    let img = draw(&s, None).image;
    assert_eq!(img.pixel(10, 10), [0, 0, 255, 255]);
    assert_eq!(img.pixel(10, 30), [0, 0, 0, 0]);
    assert_eq!(img.pixel(30, 10), [0, 0, 0, 0]);
}

#[test]
fn unsupported_features_warn_once_and_draw_nothing() {
    let mut s = SceneBuilder::new(32, 32);
    s.fill(
        &rect(0.0, 0.0, 32.0, 32.0),
        NZ,
        Paint::Unsupported("pattern"),
        1.0,
    );
    s.fill(
        &rect(0.0, 0.0, 8.0, 8.0),
        NZ,
        Paint::Unsupported("pattern"),
        1.0,
    );
    let m = s.begin(1.0, false);
    s.enc.groups[m as usize].unsupported.push("filter");
    s.enc.unsupported.push("filter");
    s.fill(&rect(0.0, 0.0, 32.0, 32.0), NZ, solid(1.0, 0.0, 0.0), 1.0);
    s.end();
    let b = s.begin(1.0, false);
    s.enc.groups[b as usize].unsupported.push("blend-mode");
    s.fill(&rect(16.0, 16.0, 32.0, 32.0), NZ, solid(0.0, 1.0, 0.0), 1.0);
    s.end();
    let r = draw(&s, None);
    assert_eq!(r.warnings, vec!["blend-mode", "filter", "pattern"]);
    // Pattern and filtered group: nothing; a group marked with a feature
    // that does not stop drawing is drawn.
    assert_eq!(r.image.pixel(4, 4), [0, 0, 0, 0]);
    assert_eq!(r.image.pixel(20, 20), [0, 255, 0, 255]);
}

#[test]
fn rendering_is_deterministic() {
    let mut s = SceneBuilder::new(130, 97);
    for i in 0..40 {
        let cx = 10.0 + (i * 37 % 110) as f32 + 0.3;
        let cy = 8.0 + (i * 53 % 80) as f32 + 0.7;
        let r = 5.0 + (i % 7) as f32 * 3.1;
        let pts: Vec<[f32; 2]> = (0..64)
            .map(|k| {
                let a = std::f32::consts::TAU * k as f32 / 64.0;
                [cx + r * a.cos(), cy + r * a.sin()]
            })
            .collect();
        let paint = if i % 3 == 0 {
            linear(cx - r, cx + r, Spread::Reflect)
        } else {
            solid((i % 5) as f32 / 4.0, 0.3, 1.0 - (i % 4) as f32 / 3.0)
        };
        let rule = if i % 2 == 0 { NZ } else { FillRule::EvenOdd };
        // Every fourth shape goes in a group at 70 %.
        if i % 4 == 0 {
            s.begin(0.7, false);
        }
        s.fill(&pts, rule, paint, 0.6);
        if i % 4 == 0 {
            s.end();
        }
    }
    let a = draw(&s, Some([10, 20, 30, 255])).image;
    let b = draw(&s, Some([10, 20, 30, 255])).image;
    assert_eq!(a.rgba, b.rgba);
    assert!(a.rgba.chunks(4).any(|p| p != [10, 20, 30, 255]));
}

#[test]
fn malformed_encodings_are_errors() {
    let mut s = SceneBuilder::new(16, 16);
    s.fill(&rect(0.0, 0.0, 8.0, 8.0), NZ, solid(1.0, 0.0, 0.0), 1.0);
    let good = s.encoding();
    assert!(render(&good, &s.lines, None).is_ok());
    let malformed = |enc: &strokex_encode::Encoding| {
        matches!(render(enc, &s.lines, None), Err(RasterError::Malformed(_)))
    };
    use strokex_encode::SceneItem;
    // The scene stream: unbalanced, a path drawn twice or never, out of
    // order, a group index out of range, a clip on an unclipped group, a
    // draw outside every group.
    let streams: [&[SceneItem]; 8] = [
        &[SceneItem::Begin(0), SceneItem::Draw(0)],
        &[
            SceneItem::Begin(0),
            SceneItem::Draw(0),
            SceneItem::End,
            SceneItem::End,
        ],
        &[
            SceneItem::Begin(0),
            SceneItem::Draw(0),
            SceneItem::Draw(0),
            SceneItem::End,
        ],
        &[SceneItem::Begin(0), SceneItem::End],
        &[SceneItem::Begin(1), SceneItem::Draw(0), SceneItem::End],
        &[
            SceneItem::Begin(0),
            SceneItem::Draw(0),
            SceneItem::BeginClip,
            SceneItem::EndClip,
            SceneItem::End,
        ],
        &[SceneItem::Draw(0)],
        &[
            SceneItem::Begin(0),
            SceneItem::Draw(0),
            SceneItem::EndClip,
            SceneItem::End,
        ],
    ];
    for stream in streams {
        let mut bad = good.clone();
        bad.scene = stream.to_vec();
        assert!(malformed(&bad), "{stream:?}");
    }
    // A clipped group whose clip is missing.
    let mut bad = good.clone();
    bad.groups[0].clipped = true;
    assert!(malformed(&bad));
    let mut bad = good.clone();
    bad.groups[0].opacity = 2.0;
    assert!(malformed(&bad));
    let mut bad = good.clone();
    bad.styles.clear();
    assert!(render(&bad, &s.lines, None).is_err());
    // Non-finite line.
    let mut lines = s.lines.clone();
    lines[0][1].p0[1] = f32::NAN;
    assert!(matches!(
        render(&good, &lines, None),
        Err(RasterError::Path { path_ix: 0, .. })
    ));
}

#[test]
fn masks_multiply_the_group_by_alpha_or_luminance() {
    use strokex_encode::{MaskKind, SceneItem};
    // A white square group, masked by a rect of grey (0.5, 0.5, 0.5) at
    // alpha 0.5 over its left half: a luminance mask lets ⌈255 · 0.5 · 0.5⌉
    // / 255 through (the mask layer in bytes: 64/255 premultiplied grey,
    // alpha 128/255), an alpha mask 128/255; the right half is masked out.
    for (kind, want) in [(MaskKind::Luminance, 64u8), (MaskKind::Alpha, 128)] {
        let mut s = SceneBuilder::new(32, 16);
        let g = s.begin(1.0, false);
        s.enc.groups[g as usize].masked = true;
        s.fill(&rect(0.0, 0.0, 32.0, 16.0), NZ, solid(1.0, 1.0, 1.0), 1.0);
        s.enc.scene.push(SceneItem::BeginMask(kind));
        s.begin(1.0, false);
        s.fill(&rect(0.0, 0.0, 16.0, 16.0), NZ, solid(0.5, 0.5, 0.5), 0.5);
        s.end();
        s.enc.scene.push(SceneItem::EndMask);
        s.end();
        let img = draw(&s, None).image;
        let p = img.pixel(4, 4);
        assert_eq!(p, [255, 255, 255, want], "{kind:?}");
        assert_eq!(img.pixel(24, 4), [0, 0, 0, 0], "{kind:?}");
    }
}

#[test]
fn a_mask_with_no_content_hides_the_group_and_masks_chain() {
    use strokex_encode::{MaskKind, SceneItem};
    let mut s = SceneBuilder::new(16, 16);
    let g = s.begin(1.0, false);
    s.enc.groups[g as usize].masked = true;
    s.fill(&rect(0.0, 0.0, 16.0, 16.0), NZ, solid(1.0, 0.0, 0.0), 1.0);
    s.enc.scene.push(SceneItem::BeginMask(MaskKind::Alpha));
    s.enc.scene.push(SceneItem::EndMask);
    s.end();
    assert_eq!(draw(&s, None).image.pixel(8, 8), [0, 0, 0, 0]);
    // Two masks: their product (left half, then top half: top-left quarter).
    let mut s = SceneBuilder::new(16, 16);
    let g = s.begin(1.0, false);
    s.enc.groups[g as usize].masked = true;
    s.fill(&rect(0.0, 0.0, 16.0, 16.0), NZ, solid(1.0, 0.0, 0.0), 1.0);
    for r in [rect(0.0, 0.0, 8.0, 16.0), rect(0.0, 0.0, 16.0, 8.0)] {
        s.enc.scene.push(SceneItem::BeginMask(MaskKind::Alpha));
        s.fill(&r, NZ, solid(0.0, 0.0, 0.0), 1.0);
        s.enc.scene.push(SceneItem::EndMask);
    }
    s.end();
    let img = draw(&s, None).image;
    assert_eq!(img.pixel(4, 4), [255, 0, 0, 255]);
    for (x, y) in [(12, 4), (4, 12), (12, 12)] {
        assert_eq!(img.pixel(x, y), [0, 0, 0, 0], "({x}, {y})");
    }
}

#[test]
fn blend_modes_composite_the_group_onto_the_backdrop() {
    use strokex_encode::BlendMode;
    // Opaque grey 0.4 backdrop, an opaque group of 0.6 on top: the result
    // is B(0.6, 0.4) (rounded to a byte when the layer is composited).
    let want = |mode: BlendMode| -> f32 {
        match mode {
            BlendMode::Multiply => 0.24,
            BlendMode::Screen => 0.76,
            BlendMode::Darken => 0.4,
            BlendMode::Lighten => 0.6,
            BlendMode::Difference => 0.2,
            _ => unreachable!(),
        }
    };
    for mode in [
        BlendMode::Multiply,
        BlendMode::Screen,
        BlendMode::Darken,
        BlendMode::Lighten,
        BlendMode::Difference,
    ] {
        let mut s = SceneBuilder::new(16, 16);
        s.fill(&rect(0.0, 0.0, 16.0, 16.0), NZ, solid(0.4, 0.4, 0.4), 1.0);
        let g = s.begin(1.0, false);
        s.enc.groups[g as usize].blend = mode;
        s.fill(&rect(0.0, 0.0, 16.0, 16.0), NZ, solid(0.6, 0.6, 0.6), 1.0);
        s.end();
        let p = draw(&s, None).image.pixel(8, 8);
        let v = (want(mode) * 255.0 + 0.5).floor() as i32;
        assert!((i32::from(p[0]) - v).abs() <= 1, "{mode:?}: {p:?} vs {v}");
        assert_eq!((p[0], p[1], p[3]), (p[2], p[2], 255), "{mode:?}");
    }
}

#[test]
fn masks_and_blends_where_they_belong_or_malformed() {
    use strokex_encode::{MaskKind, SceneItem};
    let mut s = SceneBuilder::new(8, 8);
    s.fill(&rect(0.0, 0.0, 8.0, 8.0), NZ, solid(1.0, 0.0, 0.0), 1.0);
    let good = s.encoding();
    // A mask on a group that is not masked, and an EndMask alone.
    for stream in [
        vec![
            SceneItem::Begin(0),
            SceneItem::Draw(0),
            SceneItem::BeginMask(MaskKind::Alpha),
            SceneItem::EndMask,
            SceneItem::End,
        ],
        vec![
            SceneItem::Begin(0),
            SceneItem::Draw(0),
            SceneItem::EndMask,
            SceneItem::End,
        ],
    ] {
        let mut bad = good.clone();
        bad.scene = stream;
        assert!(matches!(
            render(&bad, &s.lines, None),
            Err(RasterError::Malformed(_))
        ));
    }
    // Declared masked without a mask.
    let mut bad = good.clone();
    bad.groups[0].masked = true;
    assert!(matches!(
        render(&bad, &s.lines, None),
        Err(RasterError::Malformed(_))
    ));
}
