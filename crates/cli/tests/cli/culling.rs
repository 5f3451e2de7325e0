//! Culling where it matters (issue 6): a generated "map" of 20,000 paths
//! (filled blocks and stroked roads, some dashed) over a 20000 × 20000 user
//! space, rendered zoomed into one corner so that 1% of the area is
//! visible. `encode` (culling) and `encode_all` (no culling) must give
//! byte-identical pixels, and `encode` must cull at least every path that
//! lies wholly outside the view.
//!
//! Also, "skip empty tiles": per-tile coverage work for a path happens only
//! in the tiles it touches (`strokex_raster::coverage::tile_of`, with the
//! counts of `PathTiles::stats`).
//!
//! The generator ([`map`]) is shared with `benches/culling.rs`, which
//! includes this file; so this file refers to the crates by full path inside
//! the tests and uses nothing of the test crate.

/// Side of the map's user space.
pub const MAP_SIZE: f32 = 20000.0;
/// Side of the visible corner `[0, VIEW]²`, user units: 1% of the area.
pub const VIEW: f32 = 2000.0;
/// Output side, pixels (the root transform scales by `OUT_PX / VIEW`).
pub const OUT_PX: u32 = 1000;

/// One generated path: its user-space bounds, stroke half-width included.
#[derive(Clone, Copy, Debug)]
pub struct Item {
    pub bounds: [f32; 4],
}

/// The generated map: the SVG text and each path's bounds, in draw order.
#[derive(Clone, Debug)]
pub struct Map {
    pub svg: String,
    pub items: Vec<Item>,
}

/// SplitMix64, so the map is the same on every run and machine (the
/// byte-mutation fuzzer in `fuzz.rs` uses it too).
pub struct Rng(pub u64);

impl Rng {
    pub fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// Uniform in `[lo, hi)`, rounded to 1/8 (exact in SVG text and f32).
    fn range(&mut self, lo: f32, hi: f32) -> f32 {
        let u = (self.next() >> 40) as f32 / (1u64 << 24) as f32;
        ((lo + u * (hi - lo)) * 8.0).round() / 8.0
    }
}

/// `blocks` filled rectangles (some rotated quadrilaterals) and `roads`
/// stroked polylines of 4–10 vertices (round joins and caps, every fifth
/// dashed), uniformly over the map.
pub fn map(blocks: usize, roads: usize) -> Map {
    let mut rng = Rng(0x0c0f_fee5);
    let mut svg = format!(
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{MAP_SIZE}" height="{MAP_SIZE}">"#
    );
    let mut items = Vec::with_capacity(blocks + roads);
    let colors = ["#d8d0c0", "#c8e0b0", "#e0c8c8", "#b0c8e0", "#f0e8a0"];
    for i in 0..blocks {
        let (x, y) = (rng.range(0.0, MAP_SIZE), rng.range(0.0, MAP_SIZE));
        let (w, h) = (rng.range(20.0, 300.0), rng.range(20.0, 300.0));
        let skew = rng.range(-30.0, 30.0);
        let pts = [[x, y], [x + w, y + skew], [x + w, y + h], [x - skew, y + h]];
        svg.push_str(&format!(
            r#"<path d="M{} {} L{} {} L{} {} L{} {} Z" fill="{}"/>"#,
            pts[0][0],
            pts[0][1],
            pts[1][0],
            pts[1][1],
            pts[2][0],
            pts[2][1],
            pts[3][0],
            pts[3][1],
            colors[i % colors.len()]
        ));
        items.push(Item {
            bounds: bounds(&pts, 0.0),
        });
    }
    for i in 0..roads {
        let n = 4 + (rng.next() % 7) as usize;
        let mut p = [rng.range(0.0, MAP_SIZE), rng.range(0.0, MAP_SIZE)];
        let mut pts = vec![p];
        for _ in 1..n {
            p = [
                p[0] + rng.range(-300.0, 300.0),
                p[1] + rng.range(-300.0, 300.0),
            ];
            pts.push(p);
        }
        let width = rng.range(2.0, 24.0);
        let d: Vec<String> = pts.iter().map(|q| format!("{} {}", q[0], q[1])).collect();
        let dash = if i % 5 == 0 {
            r#" stroke-dasharray="30 12""#
        } else {
            ""
        };
        svg.push_str(&format!(
            r##"<path d="M{}" fill="none" stroke="#{:06x}" stroke-width="{width}" stroke-linejoin="round" stroke-linecap="round"{dash}/>"##,
            d.join(" L"),
            rng.next() & 0x7f7f7f
        ));
        items.push(Item {
            bounds: bounds(&pts, 0.5 * width),
        });
    }
    svg.push_str("</svg>");
    Map { svg, items }
}

fn bounds(pts: &[[f32; 2]], grow: f32) -> [f32; 4] {
    let mut b = [
        f32::INFINITY,
        f32::INFINITY,
        f32::NEG_INFINITY,
        f32::NEG_INFINITY,
    ];
    for p in pts {
        b = [
            b[0].min(p[0]),
            b[1].min(p[1]),
            b[2].max(p[0]),
            b[3].max(p[1]),
        ];
    }
    [b[0] - grow, b[1] - grow, b[2] + grow, b[3] + grow]
}

/// The encode options of the zoomed view: `OUT_PX` square, showing
/// `[0, VIEW]²`.
pub fn view_options() -> strokex_encode::EncodeOptions {
    let s = OUT_PX as f32 / VIEW;
    strokex_encode::EncodeOptions {
        width: OUT_PX,
        height: OUT_PX,
        root_transform: strokex_encode::Transform([s, 0.0, 0.0, s, 0.0, 0.0]),
        anti_aliased: Default::default(),
    }
}

/// Expand and rasterize at tolerance 0.25 (the figures in BENCHMARKS.md
/// were measured at it; the CLI default is now 0.1).
pub fn render_pixels(enc: &strokex_encode::Encoding) -> Vec<u8> {
    let soup = strokex_stroke::expand_cpu(enc, 0.25).unwrap();
    strokex_raster::render(enc, &soup, None).unwrap().image.rgba
}

#[test]
fn culling_the_zoomed_map_changes_no_pixel_and_skips_most_paths() {
    let start = std::time::Instant::now();
    let m = map(10_000, 10_000);
    let tree = usvg::Tree::from_str(&m.svg, &usvg::Options::default()).unwrap();
    let opts = view_options();
    let culled = strokex_encode::encode(&tree, &opts).unwrap();
    let all = strokex_encode::encode_all(&tree, &opts).unwrap();
    assert_eq!(
        all.draws.len(),
        m.items.len(),
        "one draw per generated path"
    );
    assert_eq!(all.skipped, strokex_encode::Skipped::default());
    assert_eq!(culled.skipped.invisible, 0);
    assert_eq!(
        culled.draws.len() + culled.skipped.culled as usize,
        all.draws.len(),
        "every path is drawn or culled"
    );
    // Every path wholly outside the view (with 4 user units = 2 px to
    // spare beyond the stroke and the encoder's 1 px of anti-aliasing) must
    // be culled.
    let margin = 4.0;
    let outside = m
        .items
        .iter()
        .filter(|it| {
            let b = it.bounds;
            b[2] < -margin || b[3] < -margin || b[0] > VIEW + margin || b[1] > VIEW + margin
        })
        .count();
    assert!(
        outside * 100 >= m.items.len() * 95,
        "the map must be mostly outside the view ({outside} of {})",
        m.items.len()
    );
    assert!(
        culled.skipped.culled as usize >= outside,
        "culled {} paths, but {outside} lie wholly outside the view",
        culled.skipped.culled
    );
    let a = render_pixels(&culled);
    let b = render_pixels(&all);
    assert_eq!(a.len(), (OUT_PX * OUT_PX * 4) as usize);
    let differing = a.chunks(4).zip(b.chunks(4)).filter(|(p, q)| p != q).count();
    assert_eq!(differing, 0, "culling changed {differing} pixels");
    // The view is not empty: culling kept real work.
    let painted = a.chunks(4).filter(|p| p[3] > 0).count();
    assert!(
        painted * 10 > (OUT_PX * OUT_PX) as usize,
        "only {painted} painted pixels"
    );
    println!(
        "culling: {} of {} paths culled, {} drawn, {painted} painted pixels, identical; {:.1?}",
        culled.skipped.culled,
        all.draws.len(),
        culled.draws.len(),
        start.elapsed()
    );
}

/// A small shape in a large image: the binner gives it entries only in its
/// tile bounding box, and the per-tile coverage work (`tile_of`) runs only
/// for the tiles it touches (pieces, or a non-zero backdrop); every other
/// tile of the image is refused by a bounding-box test.
#[test]
fn a_small_path_costs_per_tile_work_only_in_its_tiles() {
    use strokex_encode::FillRule;
    use strokex_raster::{bin::bin_path, coverage::tile_of, polygon, Grid, TILE};

    // 64 × 64 tiles. A 40 × 40 px square from (100, 100) covers tiles
    // 6..=8 in x and y, the middle one wholly inside.
    let grid = Grid::new(1024, 1024);
    let square = polygon(&[
        [100.0, 100.0],
        [140.0, 100.0],
        [140.0, 140.0],
        [100.0, 140.0],
    ]);
    // A thin diagonal sliver: its bounding box is large, the tiles it
    // touches are few.
    let sliver = polygon(&[[0.5, 0.5], [1000.0, 1000.0], [1000.0, 1001.0]]);
    for (name, lines, want_touched) in [("square", &square, Some(9)), ("sliver", &sliver, None)] {
        let tiles = bin_path(lines, grid).unwrap();
        let s = tiles.stats();
        let [x0, y0, x1, y1] = tiles.bbox;
        assert_eq!(s.bbox_tiles, ((x1 - x0) * (y1 - y0)) as usize, "{name}");
        let mut touched = 0;
        let mut cov = [0.0f32; (TILE * TILE) as usize];
        for ty in 0..grid.tiles_y {
            for tx in 0..grid.tiles_x {
                let inside = tx >= x0 && tx < x1 && ty >= y0 && ty < y1;
                assert_eq!(tiles.tile(tx, ty).is_some(), inside, "{name} ({tx}, {ty})");
                if tile_of(&tiles, tx, ty, FillRule::NonZero, &mut cov) {
                    assert!(inside, "{name}: work in tile ({tx}, {ty}) outside its box");
                    touched += 1;
                }
            }
        }
        assert_eq!(touched, s.tiles_with_pieces + s.solid_tiles, "{name}");
        if let Some(n) = want_touched {
            assert_eq!(touched, n, "{name}: {s:?}");
            assert_eq!(s.solid_tiles, 1, "{name}: {s:?}");
        }
        let all = (grid.tiles_x * grid.tiles_y) as usize;
        assert!(
            touched * 20 < all,
            "{name}: {touched} of {all} tiles: {s:?}"
        );
        println!("{name}: {s:?}, tile_of worked in {touched} of {all} tiles");
    }
    // The sliver's box spans most of the image, but it touches a thin band.
    let s = bin_path(&sliver, grid).unwrap().stats();
    assert!(s.bbox_tiles > 3000, "{s:?}");
    assert!(s.tiles_with_pieces + s.solid_tiles < 200, "{s:?}");
}
