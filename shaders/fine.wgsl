// Fine rasterization and compositing: one workgroup per 16 x 16 tile, one
// invocation per pixel, each running the scene's command stream less the
// commands whose box misses the tile: draws, and groups and clips whole
// (culled 256 commands at a time by the workgroup together).
//
// The GPU twin of crates/raster/src/composite.rs (`run_tile`, the command
// interpreter), crates/raster/src/fine.rs (`piece_pixel_area`, exact area
// coverage in fixed point) and crates/raster/src/paint.rs (`color_at`).
// The invocations share only the culled command list; the fixed-point sums
// make the result independent of the order of a tile's pieces, which
// bin.wgsl leaves to thread timing.
//
// Shared structs (Rust side in crates/raster/src/gpu/mod.rs and scene.rs):
//   Config  { width, height, tiles_x, tiles_y, n_cmds, groups_x, _pad x2: u32,
//             bg: vec4<f32> }, 48 bytes                       = gpu::FineConfig
//   Cmd     { tag, arg: u32, opacity: f32, flags: u32, bbox: vec4<u32> }, 32 bytes = scene::Cmd
//           (a DRAW's bbox is its path's tile box, a BEGIN's and its END's
//           the group's, a BEGIN_CLIP's and its END_CLIP's the clipped
//           group's; each cut to the clipped groups around it)
//   Path    { bbox: vec4<u32>, tile_offset, rule (0 nonzero, 1 even-odd), paint, _pad: u32 },
//           32 bytes, written by bin.wgsl as `PathBin`       = gpu::GpuPath
//   Tile    { start, count: u32, backdrop: i32, fill: u32 }, 16 bytes
//   pieces  vec4<f32> (p0.xy, p1.xy), tile-local              = crate::Piece
//   Paint   6 x vec4, 96 bytes                                = paint::PaintRecord
//   stops   2 x vec4<f32> per stop: [offset, 0, 0, 0], straight colour
//   out     one u32 per pixel, RGBA8 little-endian, un-premultiplied
//
// twin: crates/raster/src/fine.rs

// rust: crate::gpu::FineConfig
struct Config {
    width: u32,
    height: u32,
    tiles_x: u32,
    tiles_y: u32,
    n_cmds: u32,
    groups_x: u32,
    _pad0: u32,
    _pad1: u32,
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
    _pad: u32,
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

const CMD_DRAW: u32 = 0u; // rust: crate::scene::CMD_DRAW
const CMD_BEGIN: u32 = 1u; // rust: crate::scene::CMD_BEGIN
const CMD_END: u32 = 2u; // rust: crate::scene::CMD_END
const CMD_BEGIN_CLIP: u32 = 3u; // rust: crate::scene::CMD_BEGIN_CLIP
const CMD_END_CLIP: u32 = 4u; // rust: crate::scene::CMD_END_CLIP
const FLAG_LAYER: u32 = 1u; // rust: crate::scene::FLAG_LAYER
const FLAG_NEVER: u32 = 2u; // rust: crate::scene::FLAG_NEVER

const PAINT_NOTHING: u32 = 0u; // rust: crate::paint::PAINT_NOTHING
const PAINT_SOLID: u32 = 1u; // rust: crate::paint::PAINT_SOLID
const PAINT_LINEAR: u32 = 2u; // rust: crate::paint::PAINT_LINEAR
const PAINT_RADIAL: u32 = 3u; // rust: crate::paint::PAINT_RADIAL
const PAINT_RING: u32 = 4u; // rust: crate::paint::PAINT_RING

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
    for (var j = t.start; j < t.start + t.count; j += 1u) {
        acc += piece_pixel_area(pieces[j], c, r);
    }
    return fold(f32(t.backdrop) + f32(acc) * (1.0 / AREA_ONE), p.rule);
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
fn paint_at(p: Paint, x: f32, y: f32) -> vec4<f32> {
    let kind = p.head.x;
    if kind == PAINT_SOLID {
        return p.color;
    }
    if kind == PAINT_NOTHING {
        return vec4<f32>(0.0);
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

// The commands of one chunk that this tile needs (every command but the
// DRAWs whose box misses the tile), in stream order.
var<workgroup> wg_list: array<u32, 256>;
var<workgroup> wg_scan: array<u32, 256>;
var<workgroup> wg_total: u32;

@compute @workgroup_size(256)
fn main(@builtin(workgroup_id) wg: vec3<u32>, @builtin(local_invocation_index) lid: u32) {
    let tile_ix = wg.y * config.groups_x + wg.x;
    if tile_ix >= config.tiles_x * config.tiles_y {
        return;
    }
    let tx = tile_ix % config.tiles_x;
    let ty = tile_ix / config.tiles_x;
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
    for (var chunk = 0u; chunk < config.n_cmds; chunk += 256u) {
        // Cull: each invocation tests one command of the chunk; an ordered
        // compaction (exclusive scan of the keep flags) lists the kept ones,
        // so a DRAW whose path misses this tile costs its pixels nothing.
        // Every command has a box (scene::group_bboxes): a group's or clip's
        // closing command has its opener's, and its content lies inside
        // it, so a group that misses the tile goes whole.
        let ci = chunk + lid;
        var keep = 0u;
        if ci < config.n_cmds {
            let t = cmds[ci];
            let b = t.bbox;
            if tx >= b.x && tx < b.z && ty >= b.y && ty < b.w {
                keep = 1u;
            }
        }
        wg_scan[lid] = keep;
        workgroupBarrier();
        for (var o = 1u; o < 256u; o <<= 1u) {
            var x = wg_scan[lid];
            if lid >= o {
                x += wg_scan[lid - o];
            }
            workgroupBarrier();
            wg_scan[lid] = x;
            workgroupBarrier();
        }
        if keep == 1u {
            wg_list[wg_scan[lid] - 1u] = ci;
        }
        if lid == 255u {
            wg_total = wg_scan[255];
        }
        let total = workgroupUniformLoad(&wg_total);
        for (var j = 0u; j < total; j += 1u) {
            // A plain load: the barrier in the uniform load of `wg_total`
            // already orders it after the list was written. (A uniform load
            // here cost a barrier per command.)
            let cmd = cmds[wg_list[j]];
            switch cmd.tag {
                case CMD_DRAW: {
                    // Each of the path and its paint is loaded once.
                    let path = paths[cmd.arg];
                    let paint = paints[path.paint];
                    if skipping == 0u && paint.head.x != PAINT_NOTHING {
                        let k = coverage(path, tx, ty, c, r);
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
                case CMD_BEGIN_CLIP: {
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
                        let l = layers[depth] * cmd.opacity;
                        var d = base;
                        if depth > 0u {
                            d = layers[depth - 1u];
                        }
                        d = l + d * (1.0 - l.w);
                        if depth > 0u {
                            layers[depth - 1u] = d;
                        } else {
                            base = d;
                        }
                    }
                }
                case CMD_END_CLIP: {
                    if skipping > 0u {
                        skipping -= 1u;
                    } else {
                        depth -= 1u;
                        let m = layers[depth].w;
                        if depth > 0u {
                            layers[depth - 1u] = layers[depth - 1u] * m;
                        } else {
                            base = base * m;
                        }
                    }
                }
                default: {}
            }
        }
        workgroupBarrier();
    }
    if px < config.width && py < config.height {
        out[py * config.width + px] = pack(base);
    }
}
