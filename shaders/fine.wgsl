// Fine rasterization and compositing: one workgroup per 16 x 16 tile, one
// invocation per pixel, each running the scene's command stream less the
// commands whose box misses the tile: draws, and groups and clips whole
// (the tile's list, `tile_cmds`, made on the host; no workgroup memory, no
// barrier).
//
// The GPU twin of crates/raster/src/composite.rs (`run_tile`, the command
// interpreter: groups, clips, masks), crates/raster/src/blend.rs (`blend`,
// the blend modes), crates/raster/src/fine.rs (`piece_pixel_area`, exact
// area coverage in fixed point), crates/raster/src/aliased.rs
// (`aliased_coverage`: 0 or 1 by the winding at the pixel centre, for a path
// whose flags hold PATH_ALIASED), crates/raster/src/sampled.rs
// (`sampled_coverage`: 4 x 4 samples as tiny-skia sums them, PATH_SAMPLED),
// crates/raster/src/paint.rs
// (`color_at`) and crates/raster/src/bytes.rs (`to_byte`, `from_byte`,
// `round_pixel`, `mask_value`, `masked`, `store`: layers and masks held as
// resvg's bytes, the steps that decide a rounding in shared/softfloat.wgsl).
// The invocations share nothing; the fixed-point sums
// make the result independent of the order of a tile's pieces, which
// bin.wgsl leaves to thread timing.
//
// Shared structs (Rust side in crates/raster/src/gpu/mod.rs and scene.rs):
//   Config  { width, height, tiles_x, tiles_y, n_cmds, groups_x, premultiplied, _pad: u32,
//             bg: vec4<f32> }, 48 bytes                       = gpu::FineConfig
//   Cmd     { tag, arg: u32, opacity: f32, flags: u32, bbox: vec4<u32> }, 32 bytes = scene::Cmd
//           (a DRAW's bbox is its path's tile box, a BEGIN's and its END's
//           the group's, a BEGIN_CLIP's or BEGIN_MASK's and its closer's
//           the clipped or masked group's; each cut to the clipped and
//           masked groups around it)
//   Path    { bbox: vec4<u32>, tile_offset, rule (0 nonzero, 1 even-odd), paint,
//           flags (PATH_ALIASED: coverage by the winding at pixel centres;
//           PATH_SAMPLED: by 4 x 4 samples as tiny-skia) },
//           32 bytes, written by bin.wgsl as `PathBin`       = gpu::GpuPath
//   Tile    { start, count: u32, backdrop: i32, fill: u32 }, 16 bytes
//   pieces  vec4<f32> (p0.xy, p1.xy), tile-local              = crate::Piece
//   Paint   6 x vec4, 96 bytes                                = paint::PaintRecord
//   stops   2 x vec4<f32> per stop: [offset, 0, 0, 0], straight colour
//   out     one u32 per pixel, RGBA8 little-endian, un-premultiplied
//   tile_cmds  u32: per band tile t, words t, t + 1 bound its command
//           indices, which follow     = scene::tile_command_lists
//
// twin: crates/raster/src/fine.rs

#import aliased
#import softfloat

// rust: crate::gpu::FineConfig
struct Config {
    width: u32,
    height: u32,
    tiles_x: u32,
    tiles_y: u32,
    n_cmds: u32,
    groups_x: u32,
    // 1: premultiplied output (an image the scene paints), 0: straight.
    premultiplied: u32,
    // The first tile row of the band drawn in this run; tiles_y is the
    // band's row count (the image's rows when the scene is one band).
    row0: u32,
    bg: vec4<f32>,
}

// rust: crate::scene::Cmd
struct Cmd {
    tag: u32,
    arg: u32,
    opacity: f32,
    flags: u32,
    bbox: vec4<u32>,
}

// rust: crate::gpu::GpuPath
struct Path {
    bbox: vec4<u32>,
    tile_offset: u32,
    rule: u32,
    paint: u32,
    flags: u32,
}

// rust-size: crate::gpu::TILE_BYTES
struct Tile {
    start: u32,
    count: u32,
    backdrop: i32,
    fill: u32,
}

// rust: crate::paint::PaintRecord
struct Paint {
    head: vec4<u32>,
    color: vec4<f32>,
    m0: vec4<f32>,
    m1: vec4<f32>,
    r0: vec4<f32>,
    r1: vec4<f32>,
}

@group(0) @binding(0) var<uniform> config: Config;
@group(0) @binding(1) var<storage, read> cmds: array<Cmd>;
@group(0) @binding(2) var<storage, read> paths: array<Path>;
@group(0) @binding(3) var<storage, read> tiles: array<Tile>;
@group(0) @binding(4) var<storage, read> pieces: array<vec4<f32>>;
@group(0) @binding(5) var<storage, read> paints: array<Paint>;
@group(0) @binding(6) var<storage, read> stops: array<vec4<f32>>;
@group(0) @binding(7) var<storage, read_write> out: array<u32>;
// The scene's images: a table of `[offset, width, height, 0]` per image
// (offset in u32 words from the start of this buffer; width 0: paints
// nothing), then the pixels, premultiplied RGBA8 one u32 each.
@group(0) @binding(8) var<storage, read> images: array<u32>;
// Per tile of the band, its commands (scene::tile_command_lists): words t
// and t + 1 bound tile t's indices into `cmds`, which follow the ranges.
@group(0) @binding(9) var<storage, read> tile_cmds: array<u32>;

const CMD_DRAW: u32 = 0u; // rust: crate::scene::CMD_DRAW
const CMD_BEGIN: u32 = 1u; // rust: crate::scene::CMD_BEGIN
const CMD_END: u32 = 2u; // rust: crate::scene::CMD_END
const CMD_BEGIN_CLIP: u32 = 3u; // rust: crate::scene::CMD_BEGIN_CLIP
const CMD_END_CLIP: u32 = 4u; // rust: crate::scene::CMD_END_CLIP
const CMD_BEGIN_MASK: u32 = 5u; // rust: crate::scene::CMD_BEGIN_MASK
const CMD_END_MASK: u32 = 6u; // rust: crate::scene::CMD_END_MASK
const FLAG_LAYER: u32 = 1u; // rust: crate::scene::FLAG_LAYER
const FLAG_NEVER: u32 = 2u; // rust: crate::scene::FLAG_NEVER
const MASK_ALPHA: u32 = 1u; // rust: crate::scene::MASK_ALPHA
const PATH_ALIASED: u32 = 1u; // rust: crate::gpu::PATH_ALIASED
const PATH_SAMPLED: u32 = 2u; // rust: crate::gpu::PATH_SAMPLED
// sampled.rs: INV_255, 1/255 rounded to f32 (0x3B808081), written out
// exactly.
const SAMPLED_INV_255: f32 = 0.0039215688593685627; // rust: crate::sampled::INV_255

// blend.rs: the blend modes an END carries.
const BLEND_NORMAL: u32 = 0u; // rust: crate::blend::BLEND_NORMAL
const BLEND_MULTIPLY: u32 = 1u; // rust: crate::blend::BLEND_MULTIPLY
const BLEND_SCREEN: u32 = 2u; // rust: crate::blend::BLEND_SCREEN
const BLEND_OVERLAY: u32 = 3u; // rust: crate::blend::BLEND_OVERLAY
const BLEND_DARKEN: u32 = 4u; // rust: crate::blend::BLEND_DARKEN
const BLEND_LIGHTEN: u32 = 5u; // rust: crate::blend::BLEND_LIGHTEN
const BLEND_COLOR_DODGE: u32 = 6u; // rust: crate::blend::BLEND_COLOR_DODGE
const BLEND_COLOR_BURN: u32 = 7u; // rust: crate::blend::BLEND_COLOR_BURN
const BLEND_HARD_LIGHT: u32 = 8u; // rust: crate::blend::BLEND_HARD_LIGHT
const BLEND_SOFT_LIGHT: u32 = 9u; // rust: crate::blend::BLEND_SOFT_LIGHT
const BLEND_DIFFERENCE: u32 = 10u; // rust: crate::blend::BLEND_DIFFERENCE
const BLEND_EXCLUSION: u32 = 11u; // rust: crate::blend::BLEND_EXCLUSION
const BLEND_HUE: u32 = 12u; // rust: crate::blend::BLEND_HUE
const BLEND_SATURATION: u32 = 13u; // rust: crate::blend::BLEND_SATURATION
const BLEND_COLOR: u32 = 14u; // rust: crate::blend::BLEND_COLOR
const BLEND_LUMINOSITY: u32 = 15u; // rust: crate::blend::BLEND_LUMINOSITY
const BLEND_PLUS_LIGHTER: u32 = 16u; // rust: crate::blend::BLEND_PLUS_LIGHTER

const PAINT_NOTHING: u32 = 0u; // rust: crate::paint::PAINT_NOTHING
const PAINT_SOLID: u32 = 1u; // rust: crate::paint::PAINT_SOLID
const PAINT_LINEAR: u32 = 2u; // rust: crate::paint::PAINT_LINEAR
const PAINT_RADIAL: u32 = 3u; // rust: crate::paint::PAINT_RADIAL
const PAINT_RING: u32 = 4u; // rust: crate::paint::PAINT_RING
const PAINT_IMAGE: u32 = 5u; // rust: crate::paint::PAINT_IMAGE

// image.rs: sampling codes.
const QUALITY_NEAREST: u32 = 0u; // rust: crate::image::QUALITY_NEAREST
const QUALITY_BILINEAR: u32 = 1u; // rust: crate::image::QUALITY_BILINEAR
const EXTEND_REPEAT: u32 = 1u; // rust: crate::image::EXTEND_REPEAT

// Layers a pixel can stack (gpu::MAX_LAYERS; deeper scenes are drawn by the
// CPU twin).
const MAX_LAYERS: u32 = 8u; // rust: crate::gpu::MAX_LAYERS

// fine.rs: AREA_ONE, quantize, edge_term, fold, area_of.
const AREA_ONE: f32 = 1048576.0;

fn quantize(v: f32) -> i32 {
    return i32(floor(v * AREA_ONE + 0.5));
}

fn edge_term(s: f32, y: f32, r: u32) -> i32 {
    return quantize(s * clamp(f32(r + 1u) - y, 0.0, 1.0));
}

fn fold(a: f32, rule: u32) -> f32 {
    if rule == 0u {
        return min(abs(a), 1.0);
    }
    let t = abs(a) % 2.0;
    return 1.0 - abs(1.0 - t);
}

fn ramp_mean(t: f32, lo: f32, hi: f32, inv2w: f32) -> f32 {
    if t <= lo {
        return 0.0;
    } else if t >= hi {
        return t - 0.5 * (lo + hi);
    }
    let d = t - lo;
    return d * d * inv2w;
}

// fine.rs: piece_pixel_area, the fixed-point area piece p adds to pixel
// (c, r) of its tile.
fn piece_pixel_area(p: vec4<f32>, c: u32, r: u32) -> i32 {
    var a = 0i;
    if p.x == 0.0 {
        a += edge_term(-1.0, p.y, r);
    }
    if p.z == 0.0 {
        a += edge_term(1.0, p.w, r);
    }
    if p.y == p.w {
        return a;
    }
    var sign = -1.0;
    var top = p.zw;
    var bot = p.xy;
    if p.w > p.y {
        sign = 1.0;
        top = p.xy;
        bot = p.zw;
    }
    let r0 = min(u32(max(i32(floor(top.y)), 0)), 15u);
    let r1 = min(u32(max(-i32(floor(-bot.y)), 1)) - 1u, 15u);
    if r < r0 || r > r1 {
        return a;
    }
    let ya = max(top.y, f32(r));
    let yb = min(bot.y, f32(r + 1u));
    if yb <= ya {
        return a;
    }
    let slope = (bot.x - top.x) / (bot.y - top.y);
    let xa = x_at(top, bot, slope, ya);
    let xb = x_at(top, bot, slope, yb);
    let dy = sign * (yb - ya);
    let lo = min(xa, xb);
    let hi = max(xa, xb);
    let c0 = u32(max(i32(floor(lo)), 0));
    let c1 = min(u32(max(i32(floor(hi)) + 1, 0)), 15u);
    if c < c0 || c0 > c1 {
        return a;
    }
    let cc = min(c, c1);
    let inv2w = 1.0 / (2.0 * (hi - lo));
    a += quantize(dy * (ramp_mean(f32(cc + 1u), lo, hi, inv2w) - ramp_mean(f32(cc), lo, hi, inv2w)));
    return a;
}

fn x_at(top: vec2<f32>, bot: vec2<f32>, slope: f32, y: f32) -> f32 {
    if y <= top.y {
        return top.x;
    } else if y >= bot.y {
        return bot.x;
    }
    let x = top.x + (y - top.y) * slope;
    return min(max(x, min(top.x, bot.x)), max(top.x, bot.x));
}

// Coverage of path `p` at pixel (c, r) of tile (tx, ty); -1 where the path
// draws nothing in this tile (coverage.rs: tile_of returns false).
fn coverage(p: Path, tx: u32, ty: u32, c: u32, r: u32) -> f32 {
    if tx < p.bbox.x || tx >= p.bbox.z || ty < p.bbox.y || ty >= p.bbox.w {
        return -1.0;
    }
    let bw = p.bbox.z - p.bbox.x;
    let t = tiles[p.tile_offset + (ty - p.bbox.y) * bw + (tx - p.bbox.x)];
    if t.count == 0u {
        let k = fold(f32(t.backdrop), p.rule);
        if k == 0.0 {
            return -1.0;
        }
        return k;
    }
    var acc = 0i;
    var n = 0u;
    var touching: array<u32, 16>;
    for (var j = t.start; j < t.start + t.count; j += 1u) {
        acc += piece_pixel_area(pieces[j], c, r);
        if piece_touches(pieces[j], c, r) {
            if n < MAX_TOUCH {
                touching[n] = j;
            }
            n += 1u;
        }
    }
    if n >= 2u && n <= MAX_TOUCH && is_complex(touching, n, c, r) {
        let k = overlap_coverage(t.start, t.count, t.backdrop, c, r, p.rule);
        if k >= 0.0 {
            return k;
        }
    }
    return fold(f32(t.backdrop) + f32(acc) * (1.0 / AREA_ONE), p.rule);
}

// overlap.rs: exact coverage where a path's edges overlap inside a pixel.
// The same expressions as the Rust twin, in the same order; pieces are
// addressed in the global piece buffer (`start`, `count` of the tile).
const MAX_TOUCH: u32 = 16u; // rust: crate::overlap::MAX_TOUCH as u32
const MAX_SMALL: u32 = 6u; // rust: crate::overlap::MAX_SMALL as u32
const SAMPLE_OFFSET: f32 = 0.0009765625; // rust: crate::overlap::SAMPLE_OFFSET
const MAX_EXACT: u32 = 8u; // rust: crate::overlap::MAX_EXACT as u32
const MAX_RELEVANT: u32 = 16u; // rust: crate::overlap::MAX_RELEVANT as u32
const FALLBACK_SLABS: u32 = 16u; // rust: crate::overlap::FALLBACK_SLABS as u32
const MAX_CUTS: u32 = 80u; // rust: crate::overlap::MAX_CUTS as u32

struct RowSeg {
    ok: bool,
    sign: f32,
    top: vec2<f32>,
    bot: vec2<f32>,
    slope: f32,
    ya: f32,
    yb: f32,
    lo: f32,
    hi: f32,
}

fn row_seg(p: vec4<f32>, r: u32) -> RowSeg {
    var s: RowSeg;
    s.ok = false;
    if p.y == p.w {
        return s;
    }
    s.sign = -1.0;
    s.top = p.zw;
    s.bot = p.xy;
    if p.w > p.y {
        s.sign = 1.0;
        s.top = p.xy;
        s.bot = p.zw;
    }
    s.slope = (s.bot.x - s.top.x) / (s.bot.y - s.top.y);
    s.ya = max(s.top.y, f32(r));
    s.yb = min(s.bot.y, f32(r + 1u));
    if s.yb <= s.ya {
        return s;
    }
    let xa = x_at(s.top, s.bot, s.slope, s.ya);
    let xb = x_at(s.top, s.bot, s.slope, s.yb);
    s.lo = min(xa, xb);
    s.hi = max(xa, xb);
    s.ok = true;
    return s;
}

// overlap.rs: touch_range and piece_touches, for one cell.
fn piece_touches(p: vec4<f32>, c: u32, r: u32) -> bool {
    if p.y == p.w {
        // overlap.rs: flat_touches.
        if !(p.y > f32(r) && p.y < f32(r + 1u)) {
            return false;
        }
        let lo = min(p.x, p.z);
        let hi = max(p.x, p.z);
        let first = i32(floor(lo));
        var last = first;
        if hi > lo {
            last = -i32(floor(-hi)) - 1;
        }
        let f = max(first, 0);
        let l = min(last, 15);
        return f <= l && i32(c) >= f && i32(c) <= l;
    }
    let s = row_seg(p, r);
    if !s.ok {
        return false;
    }
    let full = s.ya == f32(r) && s.yb == f32(r + 1u);
    let first = i32(floor(s.lo));
    var last = first;
    if s.hi > s.lo {
        last = -i32(floor(-s.hi)) - 1;
    } else if full && s.lo == f32(first) {
        return false;
    }
    let f = max(first, 0);
    let l = min(last, 15);
    return f <= l && i32(c) >= f && i32(c) <= l;
}

fn in_box(q: vec2<f32>, c: u32, r: u32) -> bool {
    let cf = f32(c);
    let rf = f32(r);
    return q.x >= cf && q.x <= cf + 1.0 && q.y >= rf && q.y <= rf + 1.0;
}

fn cross3(o: vec2<f32>, a: vec2<f32>, b: vec2<f32>) -> f32 {
    return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
}

fn segments_meet(a: vec4<f32>, b: vec4<f32>) -> bool {
    let d1 = cross3(b.xy, b.zw, a.xy);
    let d2 = cross3(b.xy, b.zw, a.zw);
    let d3 = cross3(a.xy, a.zw, b.xy);
    let d4 = cross3(a.xy, a.zw, b.zw);
    return d1 * d2 <= 0.0 && d3 * d4 <= 0.0;
}

// overlap.rs: clip_params: (t0, e0, t1, e1), e = 4 where the piece's own
// end lies inside; t0 = -1 where the piece misses the pixel.
fn clip_params(p: vec4<f32>, c: u32, r: u32) -> vec4<f32> {
    let d = p.zw - p.xy;
    var t0 = 0.0;
    var t1 = 1.0;
    var e0 = 4u;
    var e1 = 4u;
    let dens = array<f32, 4>(-d.x, d.x, -d.y, d.y);
    let nums = array<f32, 4>(p.x - f32(c), f32(c) + 1.0 - p.x, p.y - f32(r), f32(r) + 1.0 - p.y);
    for (var e = 0u; e < 4u; e += 1u) {
        let den = dens[e];
        let num = nums[e];
        if den == 0.0 {
            if num < 0.0 {
                return vec4<f32>(-1.0, 4.0, -1.0, 4.0);
            }
        } else {
            let t = num / den;
            if den < 0.0 {
                if t > t0 {
                    t0 = t;
                    e0 = e;
                }
            } else if t < t1 {
                t1 = t;
                e1 = e;
            }
        }
    }
    if t0 > t1 {
        return vec4<f32>(-1.0, 4.0, -1.0, 4.0);
    }
    return vec4<f32>(t0, f32(e0), t1, f32(e1));
}

// overlap.rs: mid_in_pixel; z = -1 where the piece misses the pixel.
fn mid_in_pixel(p: vec4<f32>, c: u32, r: u32) -> vec3<f32> {
    let k = clip_params(p, c, r);
    if k.x < 0.0 {
        return vec3<f32>(0.0, 0.0, -1.0);
    }
    let t = 0.5 * (k.x + k.z);
    return vec3<f32>(p.x + t * (p.z - p.x), p.y + t * (p.w - p.y), 1.0);
}

fn is_chain(ix: array<u32, 16>, n: u32, c: u32, r: u32) -> bool {
    var links = 0u;
    for (var a = 0u; a < n; a += 1u) {
        let pa = pieces[ix[a]];
        for (var b = 0u; b < n; b += 1u) {
            if a == b {
                continue;
            }
            let pb = pieces[ix[b]];
            if all(pa.xy == pb.xy) || all(pa.zw == pb.zw) {
                return false;
            }
            if all(pa.zw == pb.xy) {
                if !in_box(pa.zw, c, r) {
                    return false;
                }
                links += 1u;
            }
        }
    }
    if links + 1u < n {
        return false;
    }
    for (var a = 0u; a < n; a += 1u) {
        let pa = pieces[ix[a]];
        for (var b = a + 1u; b < n; b += 1u) {
            let pb = pieces[ix[b]];
            if !linked(pa, pb) && segments_meet(pa, pb) {
                return false;
            }
        }
    }
    return true;
}

fn linked(a: vec4<f32>, b: vec4<f32>) -> bool {
    return all(a.zw == b.xy) || all(b.zw == a.xy);
}

// overlap.rs: windings_adjacent.
fn windings_adjacent(ix: array<u32, 16>, n: u32, c: u32, r: u32) -> bool {
    for (var a = 0u; a < n; a += 1u) {
        for (var b = a + 1u; b < n; b += 1u) {
            let pa = pieces[ix[a]];
            let pb = pieces[ix[b]];
            if !linked(pa, pb) && segments_meet(pa, pb) {
                return false;
            }
        }
    }
    var samples: array<vec2<f32>, 12>;
    for (var j = 0u; j < n; j += 1u) {
        let p = pieces[ix[j]];
        let m = mid_in_pixel(p, c, r);
        if m.z < 0.0 {
            return false;
        }
        let d = p.zw - p.xy;
        let k = SAMPLE_OFFSET / max(abs(d.x), abs(d.y));
        let off = vec2<f32>(-d.y * k, d.x * k);
        samples[2u * j] = vec2<f32>(m.x + off.x, m.y + off.y);
        samples[2u * j + 1u] = vec2<f32>(m.x - off.x, m.y - off.y);
    }
    let q = samples[0];
    var lo = 0i;
    var hi = 0i;
    for (var i = 1u; i < 2u * n; i += 1u) {
        let p = samples[i];
        var w = 0i;
        for (var j = 0u; j < n; j += 1u) {
            let pc = pieces[ix[j]];
            let o1 = cross3(pc.xy, pc.zw, q);
            let o2 = cross3(pc.xy, pc.zw, p);
            let o3 = cross3(q, p, pc.xy);
            let o4 = cross3(q, p, pc.zw);
            if o1 == 0.0 || o2 == 0.0 || o3 == 0.0 || o4 == 0.0 {
                return false;
            }
            if (o1 > 0.0) != (o2 > 0.0) && (o3 > 0.0) != (o4 > 0.0) {
                w += select(-1, 1, o2 > 0.0);
            }
        }
        lo = min(lo, w);
        hi = max(hi, w);
    }
    return hi - lo <= 1;
}

// overlap.rs: spanning_segs (from the pieces): 1 complex, 0 simple, -1 not decided (a
// horizontal piece, an end inside the row, two pieces meeting in it).
fn spanning_strips(ix: array<u32, 16>, n: u32, r: u32) -> i32 {
    let top = f32(r);
    let bot = f32(r + 1u);
    var xs: array<vec3<f32>, 16>;
    for (var j = 0u; j < n; j += 1u) {
        let s = row_seg(pieces[ix[j]], r);
        if !s.ok || s.top.y > top || s.bot.y < bot {
            return -1;
        }
        xs[j] = vec3<f32>(x_at(s.top, s.bot, s.slope, top), x_at(s.top, s.bot, s.slope, bot), s.sign);
    }
    return strips_order(&xs, n);
}

// overlap.rs: strips_order, on (position at one edge, at the other, sign):
// sorted by the first, strictly ordered at both edges, complex where two
// neighbours share a sign; 1 complex, 0 simple, -1 not ordered.
fn strips_order(xs: ptr<function, array<vec3<f32>, 16>>, n: u32) -> i32 {
    for (var i = 1u; i < n; i += 1u) {
        var j = i;
        while j > 0u && (*xs)[j - 1u].x > (*xs)[j].x {
            let t = (*xs)[j - 1u];
            (*xs)[j - 1u] = (*xs)[j];
            (*xs)[j] = t;
            j -= 1u;
        }
    }
    var complex = 0;
    for (var j = 1u; j < n; j += 1u) {
        if !((*xs)[j - 1u].x < (*xs)[j].x && (*xs)[j - 1u].y < (*xs)[j].y) {
            return -1;
        }
        if (*xs)[j - 1u].z == (*xs)[j].z {
            complex = 1;
        }
    }
    return complex;
}

// overlap.rs: across_segs, the strips test turned a quarter: every piece's
// part in the row runs from left of column c to right of it, ordered by
// height at both column lines; 1 complex, 0 simple, -1 not decided.
fn across_strips(ix: array<u32, 16>, n: u32, c: u32, r: u32) -> i32 {
    let left = f32(c);
    let right = f32(c + 1u);
    var ys: array<vec3<f32>, 16>;
    for (var j = 0u; j < n; j += 1u) {
        let s = row_seg(pieces[ix[j]], r);
        if !s.ok || !(s.lo < left && s.hi > right) {
            return -1;
        }
        var dir = -s.sign;
        if s.bot.x > s.top.x {
            dir = s.sign;
        }
        ys[j] = vec3<f32>(s.top.y + (left - s.top.x) / s.slope, s.top.y + (right - s.top.x) / s.slope, dir);
    }
    return strips_order(&ys, n);
}

fn is_complex(ix: array<u32, 16>, n: u32, c: u32, r: u32) -> bool {
    if n <= 1u {
        return false;
    }
    if n > MAX_TOUCH {
        return true;
    }
    let strips = spanning_strips(ix, n, r);
    if strips >= 0 {
        return strips == 1;
    }
    let across = across_strips(ix, n, c, r);
    if across >= 0 {
        return across == 1;
    }
    if n <= MAX_SMALL && is_chain(ix, n, c, r) {
        return false;
    }
    let chords = nested_chords(ix, n, c, r);
    if chords >= 0 {
        return chords == 0;
    }
    return !(n <= MAX_SMALL && windings_adjacent(ix, n, c, r));
}

// overlap.rs: boundary_point; z = 0 where the walk runs along the chord.
fn boundary_point(q: vec2<f32>, edge: u32, d: vec2<f32>, c: u32, r: u32) -> vec2<f32> {
    let cf = f32(c);
    let rf = f32(r);
    var u: f32;
    var t: vec2<f32>;
    switch edge {
        case 0u: {
            u = 3.0 + clamp(rf + 1.0 - q.y, 0.0, 1.0);
            t = vec2<f32>(0.0, -1.0);
        }
        case 1u: {
            u = 1.0 + clamp(q.y - rf, 0.0, 1.0);
            t = vec2<f32>(0.0, 1.0);
        }
        case 2u: {
            u = clamp(q.x - cf, 0.0, 1.0);
            t = vec2<f32>(1.0, 0.0);
        }
        default: {
            u = 2.0 + clamp(cf + 1.0 - q.x, 0.0, 1.0);
            t = vec2<f32>(-1.0, 0.0);
        }
    }
    let k = d.x * t.y - d.y * t.x;
    return vec2<f32>(u, sign(k));
}

// overlap.rs: edge_of; 4 where none.
fn edge_of(q: vec2<f32>, c: u32, r: u32) -> u32 {
    let cf = f32(c);
    let rf = f32(r);
    if q.x == cf {
        return 0u;
    } else if q.x == cf + 1.0 {
        return 1u;
    } else if q.y == rf {
        return 2u;
    } else if q.y == rf + 1.0 {
        return 3u;
    }
    return 4u;
}

struct Chord {
    ok: bool,
    q0: vec2<f32>,
    e0: u32,
    q1: vec2<f32>,
    e1: u32,
}

// overlap.rs: clip_to_pixel.
fn clip_to_pixel(p: vec4<f32>, c: u32, r: u32) -> Chord {
    var out: Chord;
    out.ok = false;
    let k = clip_params(p, c, r);
    let t0 = k.x;
    let t1 = k.z;
    if t0 < 0.0 || t0 >= t1 {
        return out;
    }
    let d = p.zw - p.xy;
    out.q0 = vec2<f32>(p.x + t0 * d.x, p.y + t0 * d.y);
    out.q1 = vec2<f32>(p.x + t1 * d.x, p.y + t1 * d.y);
    var e0 = u32(k.y);
    var e1 = u32(k.w);
    if e0 == 4u {
        e0 = edge_of(p.xy, c, r);
    }
    if e1 == 4u {
        e1 = edge_of(p.zw, c, r);
    }
    if e0 == 4u || e1 == 4u {
        return out;
    }
    out.e0 = e0;
    out.e1 = e1;
    out.ok = true;
    return out;
}

// overlap.rs: nested_chords: 1 simple, 0 complex, -1 unknown.
fn nested_chords(ix: array<u32, 16>, n: u32, c: u32, r: u32) -> i32 {
    var u: array<f32, 32>;
    var step: array<i32, 32>;
    var id: array<u32, 32>;
    for (var j = 0u; j < n; j += 1u) {
        let p = pieces[ix[j]];
        let ch = clip_to_pixel(p, c, r);
        if !ch.ok {
            return -1;
        }
        let d = p.zw - p.xy;
        let a = boundary_point(ch.q0, ch.e0, d, c, r);
        let b = boundary_point(ch.q1, ch.e1, d, c, r);
        if a.y == 0.0 || b.y == 0.0 {
            return -1;
        }
        u[2u * j] = a.x;
        step[2u * j] = i32(a.y);
        id[2u * j] = j;
        u[2u * j + 1u] = b.x;
        step[2u * j + 1u] = i32(b.y);
        id[2u * j + 1u] = j;
    }
    let m = 2u * n;
    for (var i = 1u; i < m; i += 1u) {
        var j = i;
        while j > 0u && u[j - 1u] > u[j] {
            let tu = u[j - 1u];
            u[j - 1u] = u[j];
            u[j] = tu;
            let ts = step[j - 1u];
            step[j - 1u] = step[j];
            step[j] = ts;
            let ti = id[j - 1u];
            id[j - 1u] = id[j];
            id[j] = ti;
            j -= 1u;
        }
    }
    var stack: array<u32, 16>;
    var depth = 0u;
    var open: array<bool, 16>;
    var w = 0i;
    var lo = 0i;
    var hi = 0i;
    for (var i = 0u; i < m; i += 1u) {
        if i > 0u && u[i] == u[i - 1u] {
            return -1;
        }
        let j = id[i];
        if open[j] {
            if depth == 0u || stack[depth - 1u] != j {
                return 0;
            }
            depth -= 1u;
        } else {
            open[j] = true;
            stack[depth] = j;
            depth += 1u;
        }
        w += step[i];
        lo = min(lo, w);
        hi = max(hi, w);
    }
    return select(0, 1, hi - lo <= 1);
}

fn fills(w: i32, rule: u32) -> f32 {
    var on = w != 0;
    if rule != 0u {
        on = (w & 1) != 0;
    }
    return select(0.0, 1.0, on);
}

fn column_integral(s: RowSeg, y0: f32, y1: f32, c: f32) -> f32 {
    let xa = x_at(s.top, s.bot, s.slope, y0);
    let xb = x_at(s.top, s.bot, s.slope, y1);
    let lo = min(xa, xb);
    let hi = max(xa, xb);
    let inv2w = 1.0 / (2.0 * (hi - lo));
    let h = y1 - y0;
    return h - h * (ramp_mean(c + 1.0, lo, hi, inv2w) - ramp_mean(c, lo, hi, inv2w));
}

// overlap.rs: key_order; -1, 0, 1.
fn key_order(a: RowSeg, b: RowSeg) -> i32 {
    let ka = array<f32, 6>(a.slope, a.top.x, a.top.y, a.bot.x, a.bot.y, a.sign);
    let kb = array<f32, 6>(b.slope, b.top.x, b.top.y, b.bot.x, b.bot.y, b.sign);
    for (var i = 0u; i < 6u; i += 1u) {
        if ka[i] < kb[i] {
            return -1;
        }
        if ka[i] > kb[i] {
            return 1;
        }
    }
    return 0;
}

fn before(a: RowSeg, xa: f32, ia: u32, b: RowSeg, xb: f32, ib: u32) -> bool {
    if xa != xb {
        return xa < xb;
    }
    let o = key_order(a, b);
    if o != 0 {
        return o < 0;
    }
    return ia < ib;
}

// overlap.rs: crossing; -1 where none (heights in a tile are >= 0).
fn crossing(a0: RowSeg, b0: RowSeg) -> f32 {
    var a = a0;
    var b = b0;
    if key_order(a0, b0) > 0 {
        a = b0;
        b = a0;
    }
    let den = a.slope - b.slope;
    if den == 0.0 {
        return -1.0;
    }
    let y = (b.top.x - a.top.x + a.top.y * a.slope - b.top.y * b.slope) / den;
    let lo = max(a.ya, b.ya);
    let hi = min(a.yb, b.yb);
    if y > lo && y < hi {
        return y;
    }
    return -1.0;
}

// The first slab k (of the m - 1 between sorted cuts) whose midpoint
// 0.5 * (cuts[k] + cuts[k + 1]) exceeds v (reaches v when `reach`), m - 1
// where none does. The midpoints do not decrease with k (rounding is
// monotone), so a binary search finds it.
fn first_slab(cuts: ptr<function, array<f32, 80>>, m: u32, v: f32, reach: bool) -> u32 {
    var lo = 0u;
    var hi = m - 1u;
    while lo < hi {
        let mid = (lo + hi) / 2u;
        let ym = 0.5 * ((*cuts)[mid] + (*cuts)[mid + 1u]);
        if ym > v || (reach && ym == v) {
            hi = mid;
        } else {
            lo = mid + 1u;
        }
    }
    return lo;
}

// A term of the winding left of the column that counts `d` at the slabs
// whose midpoint ym has lo <= ym < hi (its value just past ym, as
// overlap.rs's left_windings: ym can be the height where two left pieces
// meet): added to `dw` as a step up at the first such slab and down after
// the last; a term with lo at or below every slab's midpoint and hi above
// all of them goes to `base` instead. `ends` holds the first and the last
// slab's midpoints.
fn add_left_term(cuts: ptr<function, array<f32, 80>>, m: u32, ends: vec2<f32>,
                 dw: ptr<function, array<i32, 80>>, base: ptr<function, i32>, lo: f32, hi: f32,
                 d: i32) {
    if !(lo <= ends.y && hi > ends.x) {
        return;
    }
    if lo <= ends.x && hi > ends.y {
        *base += d;
        return;
    }
    let k0 = first_slab(cuts, m, lo, true);
    let k1 = first_slab(cuts, m, hi, true);
    if k0 < k1 {
        (*dw)[k0] += d;
        (*dw)[k1] -= d;
    }
}

// overlap.rs: left_windings. The winding just left of column c at every
// slab's midpoint (`base` plus the running sum of `dw` up to the slab):
// the tile's backdrop, its left-edge ends at or above the midpoint, and
// the pieces wholly left of the column in the row that span it (half-open,
// see add_left_term). One pass over
// the tile's pieces for all slabs; counting every term at every slab's
// midpoint gives the same integers, but costs a pass per slab, and
// lavapipe ends every loop of an invocation once all of them together
// have run 65,535 iterations (Mesa's LP_MAX_TGSI_LOOP_ITERATIONS): a
// dense tile's pixels then lost the slabs after the budget (gpu/mod.rs,
// "lavapipe's loop budget").
fn left_windings(start: u32, count: u32, backdrop: i32, c: f32, r: u32,
                 cuts: ptr<function, array<f32, 80>>, m: u32, dw: ptr<function, array<i32, 80>>) -> i32 {
    var base = backdrop;
    // `never` is past every midpoint: an end counts at each slab with y <= ym.
    let never = 3.0e38;
    let ends = vec2<f32>(0.5 * ((*cuts)[0] + (*cuts)[1]), 0.5 * ((*cuts)[m - 2u] + (*cuts)[m - 1u]));
    for (var j = start; j < start + count; j += 1u) {
        let p = pieces[j];
        if p.x == 0.0 {
            add_left_term(cuts, m, ends, dw, &base, p.y, never, -1);
        }
        if p.z == 0.0 {
            add_left_term(cuts, m, ends, dw, &base, p.w, never, 1);
        }
        let s = row_seg(p, r);
        if s.ok && s.hi < c {
            add_left_term(cuts, m, ends, dw, &base, s.top.y, s.bot.y, i32(s.sign));
        }
    }
    return base;
}

// overlap.rs: overlap_coverage; -1 where more than MAX_RELEVANT pieces
// reach the column (the accumulated value stands).
fn overlap_coverage(start: u32, count: u32, backdrop: i32, c: u32, r: u32, rule: u32) -> f32 {
    let cf = f32(c);
    var segs: array<RowSeg, 16>;
    var rel: array<u32, 16>;
    var n = 0u;
    for (var j = start; j < start + count; j += 1u) {
        let s = row_seg(pieces[j], r);
        if s.ok && s.hi >= cf && s.lo < cf + 1.0 {
            if n == MAX_RELEVANT {
                return -1.0;
            }
            rel[n] = j - start;
            segs[n] = s;
            n += 1u;
        }
    }
    var cuts: array<f32, 80>;
    var m = 0u;
    cuts[m] = f32(r);
    m += 1u;
    cuts[m] = f32(r + 1u);
    m += 1u;
    for (var a = 0u; a < n; a += 1u) {
        cuts[m] = segs[a].ya;
        m += 1u;
        cuts[m] = segs[a].yb;
        m += 1u;
    }
    let room = MAX_CUTS - 2u - 2u * MAX_RELEVANT - max(MAX_EXACT * (MAX_EXACT - 1u) / 2u, FALLBACK_SLABS);
    var flat = 0u;
    for (var j = start; j < start + count; j += 1u) {
        let p = pieces[j];
        if p.w == p.y && p.y > f32(r) && p.y < f32(r + 1u) && max(p.x, p.z) >= cf
            && min(p.x, p.z) < cf + 1.0 {
            if flat == room {
                return -1.0;
            }
            cuts[m] = p.y;
            m += 1u;
            flat += 1u;
        }
    }
    if n <= MAX_EXACT {
        for (var a = 0u; a < n; a += 1u) {
            for (var b = a + 1u; b < n; b += 1u) {
                let y = crossing(segs[a], segs[b]);
                if y >= 0.0 {
                    cuts[m] = y;
                    m += 1u;
                }
            }
        }
    } else {
        for (var k = 1u; k < FALLBACK_SLABS; k += 1u) {
            cuts[m] = f32(r) + f32(k) / f32(FALLBACK_SLABS);
            m += 1u;
        }
    }
    for (var i = 1u; i < m; i += 1u) {
        var j = i;
        while j > 0u && cuts[j - 1u] > cuts[j] {
            let t = cuts[j - 1u];
            cuts[j - 1u] = cuts[j];
            cuts[j] = t;
            j -= 1u;
        }
    }
    var acc = 0i;
    var dw: array<i32, 80>;
    var w_left = left_windings(start, count, backdrop, cf, r, &cuts, m, &dw);
    for (var k = 0u; k + 1u < m; k += 1u) {
        w_left += dw[k];
        let y0 = cuts[k];
        let y1 = cuts[k + 1u];
        if y1 <= y0 {
            continue;
        }
        let ym = 0.5 * (y0 + y1);
        var w_end = w_left;
        var xm: array<f32, 16>;
        for (var a = 0u; a < n; a += 1u) {
            xm[a] = x_at(segs[a].top, segs[a].bot, segs[a].slope, ym);
            if segs[a].top.y < ym && segs[a].bot.y > ym {
                w_end += i32(segs[a].sign);
            }
        }
        acc += quantize((y1 - y0) * fills(w_end, rule));
        for (var a = 0u; a < n; a += 1u) {
            let sa = segs[a];
            if !(sa.top.y < ym && sa.bot.y > ym) {
                continue;
            }
            var w_before = w_left;
            for (var b = 0u; b < n; b += 1u) {
                let sb = segs[b];
                if b != a && sb.top.y < ym && sb.bot.y > ym
                    && before(sb, xm[b], rel[b], sa, xm[a], rel[a]) {
                    w_before += i32(sb.sign);
                }
            }
            let df = fills(w_before + i32(sa.sign), rule) - fills(w_before, rule);
            if df != 0.0 {
                let jj = column_integral(sa, y0, y1, cf);
                acc -= quantize(jj * df);
            }
        }
    }
    return clamp(f32(acc) * (1.0 / AREA_ONE), 0.0, 1.0);
}

// gradient.rs: spread.
fn spread(t: f32, s: u32) -> f32 {
    if s == 1u {
        return t - floor(t);
    } else if s == 2u {
        var u = t % 2.0;
        if u < 0.0 {
            u += 2.0;
        }
        return 1.0 - abs(1.0 - u);
    }
    return clamp(t, 0.0, 1.0);
}

// paint.rs: stop_color.
fn stop_color(first: u32, count: u32, t: f32) -> vec4<f32> {
    if t <= stops[2u * first].x {
        return stops[2u * first + 1u];
    }
    let last = first + count - 1u;
    if t >= stops[2u * last].x {
        return stops[2u * last + 1u];
    }
    var i = 0u;
    while i + 1u < count && stops[2u * (first + i + 1u)].x <= t {
        i += 1u;
    }
    let oa = stops[2u * (first + i)].x;
    let ob = stops[2u * (first + i + 1u)].x;
    let a = stops[2u * (first + i) + 1u];
    let b = stops[2u * (first + i + 1u) + 1u];
    let span = ob - oa;
    var u = 1.0;
    if span > 0.0 {
        u = (t - oa) / span;
    }
    return a + (b - a) * u;
}

fn premultiply(c: vec4<f32>, opacity: f32) -> vec4<f32> {
    let a = clamp(c.w * opacity, 0.0, 1.0);
    return vec4<f32>(clamp(c.xyz, vec3<f32>(0.0), vec3<f32>(1.0)) * a, a);
}

// paint.rs: t_at. The second component is 0 where the paint paints nothing.
fn t_at(p: Paint, x: f32, y: f32) -> vec2<f32> {
    let u = vec2<f32>(p.m0.x * x + p.m0.z * y + p.m1.x, p.m0.y * x + p.m0.w * y + p.m1.y);
    let kind = p.head.x;
    if kind == PAINT_LINEAR {
        return vec2<f32>(u.x, 1.0);
    }
    if kind == PAINT_RING {
        let d = sqrt(u.x * u.x + u.y * u.y);
        if d < p.r1.x {
            return vec2<f32>(0.0, 1.0);
        }
        return vec2<f32>(1.0, 1.0);
    }
    if kind != PAINT_RADIAL {
        return vec2<f32>(0.0, 1.0);
    }
    let fr = p.r0.x;
    let dr = p.r0.y;
    let a = p.r1.x;
    let b = u.x * p.r0.z + u.y * p.r0.w + fr * dr;
    let c = u.x * u.x + u.y * u.y - fr * fr;
    if p.m1.w != 0.0 {
        if b == 0.0 {
            return vec2<f32>(0.0, 0.0);
        }
        let t = c / (2.0 * b);
        if fr + t * dr >= 0.0 {
            return vec2<f32>(t, 1.0);
        }
        return vec2<f32>(0.0, 0.0);
    }
    let disc = b * b - a * c;
    if disc < 0.0 {
        return vec2<f32>(0.0, 0.0);
    }
    let sq = sqrt(disc);
    let t1 = (b + sq) / a;
    let t2 = (b - sq) / a;
    let hi = max(t1, t2);
    let lo = min(t1, t2);
    if fr + hi * dr >= 0.0 {
        return vec2<f32>(hi, 1.0);
    }
    if fr + lo * dr >= 0.0 {
        return vec2<f32>(lo, 1.0);
    }
    return vec2<f32>(0.0, 0.0);
}

// paint.rs: color_at, premultiplied.
// image.rs: texel, bicubic_near, bicubic_far, sample_image.
fn texel(img: u32, extend: u32, x: f32, y: f32) -> vec4<f32> {
    let off = images[img * 4u];
    let wi = images[img * 4u + 1u];
    let hi = images[img * 4u + 2u];
    let w = f32(wi);
    let h = f32(hi);
    var xx = x;
    var yy = y;
    if extend == EXTEND_REPEAT {
        xx = xx - floor(xx / w) * w;
        yy = yy - floor(yy / h) * h;
    }
    let ix = u32(clamp(floor(xx), 0.0, w - 1.0));
    let iy = u32(clamp(floor(yy), 0.0, h - 1.0));
    let q = images[off + iy * wi + ix];
    return vec4<f32>(
        f32(q & 255u) / 255.0,
        f32((q >> 8u) & 255u) / 255.0,
        f32((q >> 16u) & 255u) / 255.0,
        f32(q >> 24u) / 255.0,
    );
}

fn bicubic_near(t: f32) -> f32 {
    return ((-21.0 / 18.0 * t + 27.0 / 18.0) * t + 9.0 / 18.0) * t + 1.0 / 18.0;
}

fn bicubic_far(t: f32) -> f32 {
    return (t * t) * (7.0 / 18.0 * t - 6.0 / 18.0);
}

fn sample_image(img: u32, quality: u32, extend: u32, u: f32, v: f32) -> vec4<f32> {
    let finite = (bitcast<u32>(u) & 0x7f800000u) != 0x7f800000u
        && (bitcast<u32>(v) & 0x7f800000u) != 0x7f800000u;
    if images[img * 4u + 1u] == 0u || images[img * 4u + 2u] == 0u || !finite {
        return vec4<f32>(0.0);
    }
    if quality == QUALITY_NEAREST {
        return texel(img, extend, u, v);
    }
    let fx = (u + 0.5) - floor(u + 0.5);
    let fy = (v + 0.5) - floor(v + 0.5);
    var out = vec4<f32>(0.0);
    if quality == QUALITY_BILINEAR {
        let wx = array<f32, 2>(1.0 - fx, fx);
        let wy = array<f32, 2>(1.0 - fy, fy);
        for (var j = 0u; j < 2u; j += 1u) {
            for (var i = 0u; i < 2u; i += 1u) {
                let t = texel(img, extend, u - 0.5 + f32(i), v - 0.5 + f32(j));
                let w = wx[i] * wy[j];
                out = vec4<f32>(out.x + w * t.x, out.y + w * t.y, out.z + w * t.z, out.w + w * t.w);
            }
        }
        return out;
    }
    let wx = array<f32, 4>(bicubic_far(1.0 - fx), bicubic_near(1.0 - fx), bicubic_near(fx), bicubic_far(fx));
    let wy = array<f32, 4>(bicubic_far(1.0 - fy), bicubic_near(1.0 - fy), bicubic_near(fy), bicubic_far(fy));
    for (var j = 0u; j < 4u; j += 1u) {
        for (var i = 0u; i < 4u; i += 1u) {
            let t = texel(img, extend, u - 1.5 + f32(i), v - 1.5 + f32(j));
            let w = wx[i] * wy[j];
            out = vec4<f32>(out.x + w * t.x, out.y + w * t.y, out.z + w * t.z, out.w + w * t.w);
        }
    }
    let a = clamp(out.w, 0.0, 1.0);
    return vec4<f32>(clamp(out.x, 0.0, a), clamp(out.y, 0.0, a), clamp(out.z, 0.0, a), a);
}

fn paint_at(p: Paint, x: f32, y: f32) -> vec4<f32> {
    let kind = p.head.x;
    if kind == PAINT_SOLID {
        return p.color;
    }
    if kind == PAINT_NOTHING {
        return vec4<f32>(0.0);
    }
    if kind == PAINT_IMAGE {
        let u = p.m0.x * x + p.m0.z * y + p.m1.x;
        let v = p.m0.y * x + p.m0.w * y + p.m1.y;
        return sample_image(p.head.z, p.head.y & 15u, p.head.y >> 4u, u, v) * p.m1.z;
    }
    let t = t_at(p, x, y);
    // A non-finite t (the f32 quadratic at its limits) paints nothing, as
    // on the CPU; tested on the bits, which no compiler folds away.
    if t.y == 0.0 || (bitcast<u32>(t.x) & 0x7f800000u) == 0x7f800000u {
        return vec4<f32>(0.0);
    }
    let s = spread(t.x, p.head.y);
    return premultiply(stop_color(p.head.z, p.head.w, s), p.m1.z);
}

// render.rs: to_premultiplied_rgba8. Colour bytes at most the alpha byte.
fn pack_premultiplied(p: vec4<f32>) -> u32 {
    let a = u32(clamp(p.w, 0.0, 1.0) * 255.0 + 0.5);
    let r = min(u32(clamp(p.x, 0.0, 1.0) * 255.0 + 0.5), a);
    let g = min(u32(clamp(p.y, 0.0, 1.0) * 255.0 + 0.5), a);
    let b = min(u32(clamp(p.z, 0.0, 1.0) * 255.0 + 0.5), a);
    return r | (g << 8u) | (b << 16u) | (a << 24u);
}

fn pack(p: vec4<f32>) -> u32 {
    let a = u32(clamp(p.w, 0.0, 1.0) * 255.0 + 0.5);
    if a == 0u {
        return 0u;
    }
    let inv = 1.0 / p.w;
    let r = u32(clamp(min(p.x * inv, 1.0), 0.0, 1.0) * 255.0 + 0.5);
    let g = u32(clamp(min(p.y * inv, 1.0), 0.0, 1.0) * 255.0 + 0.5);
    let b = u32(clamp(min(p.z * inv, 1.0), 0.0, 1.0) * 255.0 + 0.5);
    return r | (g << 8u) | (b << 16u) | (a << 24u);
}

// blend.rs: hard_light, separable, lum, clip_color, set_lum, sat, set_sat,
// non_separable, blend.
fn hard_light(s: f32, b: f32) -> f32 {
    if s <= 0.5 {
        return b * (2.0 * s);
    }
    let t = 2.0 * s - 1.0;
    return b + t - b * t;
}

fn separable(mode: u32, s: f32, b: f32) -> f32 {
    switch mode {
        case BLEND_MULTIPLY: {
            return s * b;
        }
        case BLEND_SCREEN: {
            return s + b - s * b;
        }
        case BLEND_OVERLAY: {
            return hard_light(b, s);
        }
        case BLEND_DARKEN: {
            return min(s, b);
        }
        case BLEND_LIGHTEN: {
            return max(s, b);
        }
        case BLEND_COLOR_DODGE: {
            if b <= 0.0 {
                return 0.0;
            } else if s >= 1.0 {
                return 1.0;
            }
            return min(b / (1.0 - s), 1.0);
        }
        case BLEND_COLOR_BURN: {
            if b >= 1.0 {
                return 1.0;
            } else if s <= 0.0 {
                return 0.0;
            }
            return 1.0 - min((1.0 - b) / s, 1.0);
        }
        case BLEND_HARD_LIGHT: {
            return hard_light(s, b);
        }
        case BLEND_SOFT_LIGHT: {
            if s <= 0.5 {
                return b - (1.0 - 2.0 * s) * b * (1.0 - b);
            }
            var d = sqrt(b);
            if b <= 0.25 {
                d = ((16.0 * b - 12.0) * b + 4.0) * b;
            }
            return b + (2.0 * s - 1.0) * (d - b);
        }
        case BLEND_DIFFERENCE: {
            return abs(s - b);
        }
        case BLEND_EXCLUSION: {
            return s + b - 2.0 * s * b;
        }
        default: {
            return s;
        }
    }
}

fn lum(c: vec3<f32>) -> f32 {
    return 0.3 * c.x + 0.59 * c.y + 0.11 * c.z;
}

fn clip_color(c: vec3<f32>) -> vec3<f32> {
    let l = lum(c);
    let x = max(max(c.x, c.y), c.z);
    var out = c;
    if x > 1.0 {
        let k = (1.0 - l) / (x - l);
        out = vec3<f32>(l + (out.x - l) * k, l + (out.y - l) * k, l + (out.z - l) * k);
    }
    return max(out, vec3<f32>(0.0));
}

fn set_lum(c: vec3<f32>, l: f32) -> vec3<f32> {
    let d = l - lum(c);
    return clip_color(vec3<f32>(c.x + d, c.y + d, c.z + d));
}

fn sat(c: vec3<f32>) -> f32 {
    return max(max(c.x, c.y), c.z) - min(min(c.x, c.y), c.z);
}

fn set_sat(c: vec3<f32>, s: f32) -> vec3<f32> {
    let x = max(max(c.x, c.y), c.z);
    let n = min(min(c.x, c.y), c.z);
    let range = x - n;
    if range > 0.0 {
        return vec3<f32>((c.x - n) * s / range, (c.y - n) * s / range, (c.z - n) * s / range);
    }
    return vec3<f32>(0.0);
}

fn non_separable(mode: u32, s: vec3<f32>, b: vec3<f32>) -> vec3<f32> {
    switch mode {
        case BLEND_HUE: {
            return set_lum(set_sat(s, sat(b)), lum(b));
        }
        case BLEND_SATURATION: {
            return set_lum(set_sat(b, sat(s)), lum(b));
        }
        case BLEND_COLOR: {
            return set_lum(s, lum(b));
        }
        default: {
            return set_lum(b, lum(s));
        }
    }
}

fn blend(mode: u32, s: vec4<f32>, d: vec4<f32>) -> vec4<f32> {
    let sa = s.w;
    let da = d.w;
    if mode == BLEND_NORMAL {
        let inv = 1.0 - sa;
        return vec4<f32>(s.x + d.x * inv, s.y + d.y * inv, s.z + d.z * inv, sa + da * inv);
    }
    if mode == BLEND_PLUS_LIGHTER {
        return min(s + d, vec4<f32>(1.0));
    }
    var out = vec4<f32>(
        s.x * (1.0 - da) + d.x * (1.0 - sa),
        s.y * (1.0 - da) + d.y * (1.0 - sa),
        s.z * (1.0 - da) + d.z * (1.0 - sa),
        sa + da - sa * da,
    );
    if sa > 0.0 && da > 0.0 {
        let isa = 1.0 / sa;
        let ida = 1.0 / da;
        let su = clamp(vec3<f32>(s.x * isa, s.y * isa, s.z * isa), vec3<f32>(0.0), vec3<f32>(1.0));
        let bu = clamp(vec3<f32>(d.x * ida, d.y * ida, d.z * ida), vec3<f32>(0.0), vec3<f32>(1.0));
        var f: vec3<f32>;
        if mode >= BLEND_HUE {
            f = non_separable(mode, su, bu);
        } else {
            f = vec3<f32>(separable(mode, su.x, bu.x), separable(mode, su.y, bu.y), separable(mode, su.z, bu.z));
        }
        let k = sa * da;
        out = vec4<f32>(out.x + k * f.x, out.y + k * f.y, out.z + k * f.z, out.w);
    }
    return out;
}

// bytes.rs: to_byte, from_byte, round_pixel, mask_value, masked, store:
// layers held as bytes where resvg's tiny-skia holds them (that module's
// docs say which step is whose). `round` is ties to even, as tiny-skia's
// store; the sums and quotients that decide a rounding go through
// shared/softfloat.wgsl, so they are the CPU's f32 steps to the bit.
const INV_255_BITS: u32 = 0x3b808081u; // rust: crate::bytes::INV_255.to_bits()

fn to_byte(v: f32) -> f32 {
    return round(clamp(v, 0.0, 1.0) * 255.0);
}

fn from_byte(k: f32) -> f32 {
    return k * bitcast<f32>(INV_255_BITS);
}

fn round_pixel(p: vec4<f32>) -> vec4<f32> {
    return vec4<f32>(from_byte(to_byte(p.x)), from_byte(to_byte(p.y)), from_byte(to_byte(p.z)), from_byte(to_byte(p.w)));
}

fn mask_value(kind: u32, m: vec4<f32>) -> f32 {
    let a8 = to_byte(m.w);
    if kind == MASK_ALPHA {
        return a8;
    }
    let a = fdiv(a8, 255.0);
    var r = fdiv(to_byte(m.x), 255.0);
    var g = fdiv(to_byte(m.y), 255.0);
    var b = fdiv(to_byte(m.z), 255.0);
    if a8 != 0.0 {
        r = fdiv(r, a);
        g = fdiv(g, a);
        b = fdiv(b, a);
    }
    let luma = fadd(fadd(fmul(r, 0.2126f), fmul(g, 0.7152f)), fmul(b, 0.0722f));
    return ceil(clamp(fmul(fmul(luma, a), 255.0), 0.0, 255.0));
}

// Exact in f32 (integers below 2^17, a power-of-two scale), so no step
// here can round differently.
fn masked(c: vec4<f32>, m8: f32) -> vec4<f32> {
    let k = vec4<f32>(to_byte(c.x), to_byte(c.y), to_byte(c.z), to_byte(c.w));
    let v = floor((k * m8 + vec4<f32>(255.0)) * (1.0 / 256.0));
    return vec4<f32>(from_byte(v.x), from_byte(v.y), from_byte(v.z), from_byte(v.w));
}

// Normal source-over `s + d (1 − s_a)` through fmul and fadd, so it is
// not fused into one rounding (the other modes are blend's own steps).
fn store(mode: u32, l: vec4<f32>, opacity: f32, dst: vec4<f32>) -> vec4<f32> {
    let s = round_pixel(l) * opacity;
    let d = round_pixel(dst);
    if mode == BLEND_NORMAL {
        let inv = 1.0 - s.w;
        return round_pixel(vec4<f32>(
            fadd(s.x, fmul(d.x, inv)),
            fadd(s.y, fmul(d.y, inv)),
            fadd(s.z, fmul(d.z, inv)),
            fadd(s.w, fmul(d.w, inv)),
        ));
    }
    return round_pixel(blend(mode, s, d));
}

// aliased.rs: tile_of_spans per pixel. Coverage 0 or 1 of path `p` at
// pixel (c, r) of tile (tx, ty) by the winding at the pixel's centre
// (shared/aliased.wgsl); -1 where the path covers nothing in this tile.
fn aliased_coverage(p: Path, tx: u32, ty: u32, c: u32, r: u32) -> f32 {
    if tx < p.bbox.x || tx >= p.bbox.z || ty < p.bbox.y || ty >= p.bbox.w {
        return -1.0;
    }
    let bw = p.bbox.z - p.bbox.x;
    let t = tiles[p.tile_offset + (ty - p.bbox.y) * bw + (tx - p.bbox.x)];
    var w = t.backdrop;
    for (var j = t.start; j < t.start + t.count; j += 1u) {
        w += piece_centre_winding(pieces[j], c, r);
    }
    return select(0.0, 1.0, winding_inside(w, p.rule));
}

// sampled.rs: tile_of_spans per pixel. Coverage of path `p` at pixel
// (c, r) of tile (tx, ty) by 4 x 4 samples summed as tiny-skia sums them:
// the 16 sample windings are piece_centre_winding (shared/aliased.wgsl) on
// the tile's pieces scaled by 4 (exact), at the sub-pixel (4c + i, 4r + j);
// -1 where the path covers nothing in this tile.
fn sampled_coverage(p: Path, tx: u32, ty: u32, c: u32, r: u32) -> f32 {
    if tx < p.bbox.x || tx >= p.bbox.z || ty < p.bbox.y || ty >= p.bbox.w {
        return -1.0;
    }
    let bw = p.bbox.z - p.bbox.x;
    let t = tiles[p.tile_offset + (ty - p.bbox.y) * bw + (tx - p.bbox.x)];
    var w: array<i32, 16>;
    for (var k = 0u; k < 16u; k += 1u) {
        w[k] = t.backdrop;
    }
    for (var j = t.start; j < t.start + t.count; j += 1u) {
        let q = pieces[j] * 4.0;
        for (var sj = 0u; sj < 4u; sj += 1u) {
            for (var si = 0u; si < 4u; si += 1u) {
                w[sj * 4u + si] += piece_centre_winding(q, c * 4u + si, r * 4u + sj);
            }
        }
    }
    // sampled.rs: pixel_value.
    var v = 0u;
    for (var sj = 0u; sj < 4u; sj += 1u) {
        var n = 0u;
        for (var si = 0u; si < 4u; si += 1u) {
            n += select(0u, 1u, winding_inside(w[sj * 4u + si], p.rule));
        }
        if n == 4u {
            v += select(64u, 63u, sj == 3u);
        } else {
            v += 16u * n;
        }
    }
    return f32(v) * SAMPLED_INV_255;
}

@compute @workgroup_size(256)
fn main(@builtin(workgroup_id) wg: vec3<u32>, @builtin(local_invocation_index) lid: u32) {
    let tile_ix = wg.y * config.groups_x + wg.x;
    if tile_ix >= config.tiles_x * config.tiles_y {
        return;
    }
    let tx = tile_ix % config.tiles_x;
    let ty = config.row0 + tile_ix / config.tiles_x;
    let c = lid % 16u;
    let r = lid / 16u;
    let px = tx * 16u + c;
    let py = ty * 16u + r;
    let pos = vec2<f32>(f32(px) + 0.5, f32(py) + 0.5);

    var base = config.bg;
    var layers: array<vec4<f32>, MAX_LAYERS>;
    var depth = 0u;
    // Nesting depth inside a group this tile skips (0: not skipping). The
    // CPU twin jumps over such a group (`i += skip`); counting BEGINs and
    // ENDs reaches the same command, and works on the culled list.
    var skipping = 0u;
    // This tile's commands: every one whose box holds the tile, in stream
    // order (scene.rs tile_command_lists, made on the host from the path
    // boxes). No barrier: on lavapipe a workgroup that culled together in
    // workgroup memory lost invocations (gpu/mod.rs, "lavapipe's loop
    // budget").
    let j1 = tile_cmds[tile_ix + 1u];
    for (var j = tile_cmds[tile_ix]; j < j1; j += 1u) {
        let cmd = cmds[tile_cmds[j]];
        switch cmd.tag {
            case CMD_DRAW: {
                // Each of the path and its paint is loaded once.
                let path = paths[cmd.arg];
                let paint = paints[path.paint];
                if skipping == 0u && paint.head.x != PAINT_NOTHING {
                    var k: f32;
                    if (path.flags & PATH_ALIASED) != 0u {
                        k = aliased_coverage(path, tx, ty, c, r);
                    } else if (path.flags & PATH_SAMPLED) != 0u {
                        k = sampled_coverage(path, tx, ty, c, r);
                    } else {
                        k = coverage(path, tx, ty, c, r);
                    }
                    if k > 0.0 {
                        let s = paint_at(paint, pos.x, pos.y);
                        var d = base;
                        if depth > 0u {
                            d = layers[depth - 1u];
                        }
                        let inv = 1.0 - s.w * k;
                        d = s * k + d * inv;
                        if depth > 0u {
                            layers[depth - 1u] = d;
                        } else {
                            base = d;
                        }
                    }
                }
            }
            case CMD_BEGIN: {
                let b = cmd.bbox;
                if skipping > 0u {
                    skipping += 1u;
                } else if (cmd.flags & FLAG_NEVER) != 0u || tx < b.x || tx >= b.z || ty < b.y || ty >= b.w {
                    skipping = 1u;
                } else if (cmd.flags & FLAG_LAYER) != 0u {
                    layers[depth] = vec4<f32>(0.0);
                    depth += 1u;
                }
            }
            case CMD_BEGIN_CLIP, CMD_BEGIN_MASK: {
                if skipping > 0u {
                    skipping += 1u;
                } else {
                    layers[depth] = vec4<f32>(0.0);
                    depth += 1u;
                }
            }
            case CMD_END: {
                if skipping > 0u {
                    skipping -= 1u;
                } else if (cmd.flags & FLAG_LAYER) != 0u {
                    depth -= 1u;
                    var d = base;
                    if depth > 0u {
                        d = layers[depth - 1u];
                    }
                    d = store(cmd.arg, layers[depth], cmd.opacity, d);
                    if depth > 0u {
                        layers[depth - 1u] = d;
                    } else {
                        base = d;
                    }
                }
            }
            case CMD_END_CLIP, CMD_END_MASK: {
                if skipping > 0u {
                    skipping -= 1u;
                } else {
                    depth -= 1u;
                    var d = base;
                    if depth > 0u {
                        d = layers[depth - 1u];
                    }
                    if cmd.tag == CMD_END_MASK {
                        d = masked(d, mask_value(cmd.arg, layers[depth]));
                    } else {
                        d = d * layers[depth].w;
                    }
                    if depth > 0u {
                        layers[depth - 1u] = d;
                    } else {
                        base = d;
                    }
                }
            }
            default: {}
        }
    }
    if px < config.width && py < config.height {
        if config.premultiplied != 0u {
            out[py * config.width + px] = pack_premultiplied(base);
        } else {
            out[py * config.width + px] = pack(base);
        }
    }
}
