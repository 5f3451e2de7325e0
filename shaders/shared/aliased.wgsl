// Aliased coverage: the winding number at a pixel's centre, which decides
// whether a path drawn without anti-aliasing (shape-rendering crispEdges or
// optimizeSpeed, as resvg draws it with tiny-skia's non-AA scan converter)
// covers the pixel wholly or not at all. The rule, its derivation from
// tiny-skia and the left-edge terms are in the twin's module docs.
//
// The crossing test is two products and a compare (no division, no sum of
// products that a compiler could fuse), so the device rounds each step as
// the CPU does and the windings are the same integers; fine.wgsl sums
// `piece_centre_winding` over a tile's pieces, the CPU twin the same terms
// row by row.
//
// twin: crates/raster/src/aliased.rs

// aliased.rs: winding_inside (rule 0 nonzero, 1 even-odd).
fn winding_inside(w: i32, rule: u32) -> bool {
    if rule == 0u {
        return w != 0;
    }
    return (w & 1) != 0;
}

// aliased.rs: crosses_left. Whether the piece from `top` to `bot`
// (top.y < cy <= bot.y) crosses the line y = cy left of cx.
fn crosses_left(top: vec2<f32>, bot: vec2<f32>, cx: f32, cy: f32) -> bool {
    return (cy - top.y) * (bot.x - top.x) < (cx - top.x) * (bot.y - top.y);
}

// aliased.rs: piece_centre_winding. The winding piece p (p0.xy, p1.xy,
// tile-local) adds at the centre of pixel (c, r): its left-edge terms and
// its crossing.
fn piece_centre_winding(p: vec4<f32>, c: u32, r: u32) -> i32 {
    let cx = f32(c) + 0.5;
    let cy = f32(r) + 0.5;
    var w = 0i;
    if p.x == 0.0 && p.y < cy {
        w -= 1;
    }
    if p.z == 0.0 && p.w < cy {
        w += 1;
    }
    var s = -1i;
    var top = p.zw;
    var bot = p.xy;
    if p.w > p.y {
        s = 1;
        top = p.xy;
        bot = p.zw;
    }
    if top.y < cy && cy <= bot.y && crosses_left(top, bot, cx, cy) {
        w += s;
    }
    return w;
}
