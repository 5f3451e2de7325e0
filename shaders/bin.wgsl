// Binning: line soup to per-tile pieces and tile backdrops.
//
// The GPU twin of crates/raster/src/bin.rs (the derivation of the backdrop
// rule is there). One thread per line runs the same viewport clip and tile
// DDA as `clip_x` / `bin_line`, three times, in three modes:
//
//   bbox_main     mode 0: each path's tile bounding box (atomic min/max over
//                 the tiles its pieces land in) and the total piece count;
//   alloc_main    one workgroup: exclusive scan of the box areas, giving
//                 each path its first tile (the host reads the totals back
//                 and allocates the tile and piece buffers to size);
//   count_main    mode 1: pieces per tile, and backdrop deltas (+1 for a
//                 piece starting on a tile row's top edge, -1 for one
//                 ending there, at column ceil(x / 16) of the box);
//   starts_reduce_main, starts_partials_main, starts_main
//                 exclusive scan of the counts in blocks of 4,096 tiles
//                 (block sums, their scan in one workgroup, then each
//                 block's tiles): each tile's first piece;
//   scatter_main  mode 2: every piece written into its tile's range, at
//                 the slot an atomic hands out;
//   backdrop_main one thread per tile; the first tile of each box row runs
//                 the prefix sum of the deltas along the row.
//
// The order of pieces within a tile depends on thread timing; the fine
// stage accumulates in fixed point, so that order changes no bit of the
// output (crates/raster/src/fine.rs, "Fixed point").
//
// Shared structs (Rust: crates/raster/src/gpu/mod.rs):
//   Config   12 x u32, 48 bytes                             = gpu::BinConfig
//   Line     { p0: vec2<f32>, p1: vec2<f32>, path: u32, _pad: u32 }, 24 bytes = gpu::GpuLine
//   PathBin  { bbox: 4 x atomic<u32> [x0 y0 x1 y1), tile_offset, rule, paint, flags: u32 },
//            32 bytes, read by fine.wgsl as `Path`       = gpu::GpuPath
//   TileBin  { start: u32, count, backdrop: i32, fill }, 16 bytes = crate::TileEntry + fill
//   pieces   vec4<f32> (p0.xy, p1.xy), tile-local         = crate::Piece
//   Totals   { pieces: atomic<u32>, tiles: u32, _pad: 2 x u32, partials: array<u32> }
//
// twin: crates/raster/src/bin.rs

// rust: crate::gpu::BinConfig
struct Config {
    n_lines: u32,
    n_paths: u32,
    width: u32,
    height: u32,
    tiles_x: u32,
    tiles_y: u32,
    n_tiles: u32,
    // Workgroups along x of the 2-D grid of the per-line and per-tile passes.
    groups_x: u32,
    // The band of tile rows [row0, row1) binned in this run (bin.rs
    // bin_line_rows; the whole grid when the scene is one band).
    row0: u32,
    row1: u32,
    // Workgroups along x of the 2-D grids of the tile-start scan's blocks
    // (starts_reduce_main, starts_main) and of backdrop_main's tiles.
    scan_groups_x: u32,
    backdrop_groups_x: u32,
}

// rust: crate::gpu::GpuLine
struct Line {
    p0: vec2<f32>,
    p1: vec2<f32>,
    path: u32,
    _pad: u32,
}

// rust: crate::gpu::GpuPath
struct PathBin {
    // [x0, y0, x1, y1), in tiles.
    bbox: array<atomic<u32>, 4>,
    tile_offset: u32,
    rule: u32,
    paint: u32,
    // PATH_ALIASED (fine.wgsl's; not read here).
    flags: u32,
}

// rust-size: crate::gpu::TILE_BYTES
struct TileBin {
    start: u32,
    count: atomic<u32>,
    backdrop: atomic<i32>,
    fill: atomic<u32>,
}

// wgsl-only: the host reads it back as four u32 (crates/raster/src/gpu/mod.rs).
struct Totals {
    pieces: atomic<u32>,
    tiles: u32,
    _pad0: u32,
    _pad1: u32,
    // The tile-start scan's block sums, then their exclusive scan (a
    // buffer of their size is bound in pass 3; pass 2's has room for one).
    partials: array<u32>,
}

@group(0) @binding(0) var<uniform> config: Config;
@group(0) @binding(1) var<storage, read> lines: array<Line>;
@group(0) @binding(2) var<storage, read_write> paths: array<PathBin>;
@group(0) @binding(3) var<storage, read_write> tiles: array<TileBin>;
@group(0) @binding(4) var<storage, read_write> pieces: array<vec4<f32>>;
@group(0) @binding(5) var<storage, read_write> totals: Totals;

const TILE: f32 = 16.0; // rust: crate::tile::TILE
// The per-line pass's modes (see the header). wgsl-only: the host picks
// the entry point, not the mode.
const MODE_BBOX: u32 = 0u; // wgsl-only
const MODE_COUNT: u32 = 1u; // wgsl-only
const MODE_SCATTER: u32 = 2u; // wgsl-only

// Per-thread state of the DDA's current line.
var<private> mode: u32;
var<private> cur_path: u32;
var<private> box_min: vec2<u32>;
var<private> box_max: vec2<u32>;
var<private> n_pieces: u32;
// The path's box and first tile (modes 1 and 2).
var<private> pb: vec4<u32>;
var<private> p_offset: u32;

// point_at in bin.rs: the point of a-b whose coordinate `axis` is v (v
// strictly between the end points' coordinates). Halved differences cannot
// overflow; the other coordinate is clamped to the segment's range.
fn point_at(a: vec2<f32>, b: vec2<f32>, axis: u32, v: f32) -> vec2<f32> {
    var aa = a.x;
    var ba = b.x;
    var ao = a.y;
    var bo = b.y;
    if axis == 1u {
        aa = a.y;
        ba = b.y;
        ao = a.x;
        bo = b.x;
    }
    let t = (v * 0.5 - aa * 0.5) / (ba * 0.5 - aa * 0.5);
    let other = ao + (t * (bo * 0.5 - ao * 0.5)) * 2.0;
    let o = min(max(other, min(ao, bo)), max(ao, bo));
    if axis == 0u {
        return vec2<f32>(v, o);
    }
    return vec2<f32>(o, v);
}

// tile_range in bin.rs: tiles whose open interior meets (lo, hi), or the
// tile holding lo when lo == hi, clamped to 0..n. Empty when x > y.
fn tile_range(lo_in: f32, hi_in: f32, n: u32) -> vec2<i32> {
    let lim = TILE * f32(n) + 2.0 * TILE;
    let lo = min(max(lo_in, -2.0 * TILE), lim);
    let hi = min(max(hi_in, -2.0 * TILE), lim);
    var k0 = i32(floor(lo / TILE));
    var k1 = k0;
    if lo != hi {
        k1 = -i32(floor(-hi / TILE)) - 1;
    }
    return vec2<i32>(max(k0, 0), min(k1, i32(n) - 1));
}

fn emit(m: u32, k: u32, piece: vec4<f32>) {
    if mode == MODE_BBOX {
        box_min = min(box_min, vec2<u32>(m, k));
        box_max = max(box_max, vec2<u32>(m + 1u, k + 1u));
        n_pieces += 1u;
        return;
    }
    let bw = pb.z - pb.x;
    let col = m - pb.x;
    let row = k - pb.y;
    let ix = p_offset + row * bw + col;
    if mode == MODE_COUNT {
        atomicAdd(&tiles[ix].count, 1u);
        // Backdrop deltas of end points on the tile row's top edge.
        if piece.y == 0.0 {
            var c = col + 1u;
            if piece.x == 0.0 {
                c = col;
            }
            if c < bw {
                atomicAdd(&tiles[p_offset + row * bw + c].backdrop, 1);
            }
        }
        if piece.w == 0.0 {
            var c = col + 1u;
            if piece.z == 0.0 {
                c = col;
            }
            if c < bw {
                atomicAdd(&tiles[p_offset + row * bw + c].backdrop, -1);
            }
        }
        return;
    }
    let slot = tiles[ix].start + atomicAdd(&tiles[ix].fill, 1u);
    pieces[slot] = piece;
}

// End point p of segment a-b moved onto [lo, hi] along `axis` (the `cut`
// closures of bin_line in bin.rs): unchanged inside, else the segment's
// point at that boundary.
fn cut_to(p: vec2<f32>, a: vec2<f32>, b: vec2<f32>, axis: u32, lo: f32, hi: f32) -> vec2<f32> {
    if p[axis] < lo {
        return point_at(a, b, axis, lo);
    } else if p[axis] > hi {
        return point_at(a, b, axis, hi);
    }
    return p;
}

// bin_line_rows in bin.rs: the tile DDA for one clipped line (x in
// 0..=width), in the band's rows.
fn bin_line(a: vec2<f32>, b: vec2<f32>) {
    if config.tiles_x == 0u {
        return;
    }
    let kr = tile_range(min(a.y, b.y), max(a.y, b.y), config.tiles_y);
    let k0 = max(kr.x, i32(config.row0));
    let k1 = min(kr.y, i32(config.row1) - 1);
    if k0 > k1 {
        return;
    }
    let last_col = config.tiles_x - 1u;
    for (var k = u32(k0); k <= u32(k1); k += 1u) {
        let y0 = f32(k * 16u);
        let y1 = y0 + TILE;
        let s = cut_to(a, a, b, 1u, y0, y1);
        let e = cut_to(b, a, b, 1u, y0, y1);
        let mr = tile_range(min(s.x, e.x), max(s.x, e.x), config.tiles_x + 1u);
        if mr.x > mr.y {
            continue;
        }
        let m0 = min(u32(mr.x), last_col);
        let m1 = min(u32(mr.y), last_col);
        for (var m = m0; m <= m1; m += 1u) {
            let x0 = f32(m * 16u);
            let x1 = x0 + TILE;
            let ps = cut_to(s, s, e, 0u, x0, x1);
            let pe = cut_to(e, s, e, 0u, x0, x1);
            let origin = vec2<f32>(x0, y0);
            let l0 = clamp(ps - origin, vec2<f32>(0.0), vec2<f32>(TILE));
            let l1 = clamp(pe - origin, vec2<f32>(0.0), vec2<f32>(TILE));
            emit(m, k, vec4<f32>(l0, l1));
        }
    }
}

// clip_x in bin.rs: cut at x = 0 and x = width, project the parts outside
// onto those lines, and bin each part.
fn bin_clipped(a: vec2<f32>, b: vec2<f32>) {
    let w = f32(config.width);
    var pts: array<vec2<f32>, 4>;
    pts[0] = a;
    var n = 1u;
    var c0 = 0.0;
    var c1 = w;
    if !(a.x <= b.x) {
        c0 = w;
        c1 = 0.0;
    }
    let lo = min(a.x, b.x);
    let hi = max(a.x, b.x);
    if lo < c0 && c0 < hi {
        pts[n] = point_at(a, b, 0u, c0);
        n += 1u;
    }
    if lo < c1 && c1 < hi {
        pts[n] = point_at(a, b, 0u, c1);
        n += 1u;
    }
    pts[n] = b;
    n += 1u;
    for (var i = 0u; i + 1u < n; i += 1u) {
        var s = pts[i];
        var e = pts[i + 1u];
        let mid = 0.5 * (s.x + e.x);
        if mid < 0.0 {
            s.x = 0.0;
            e.x = 0.0;
        } else if mid > w {
            s.x = w;
            e.x = w;
        } else {
            s.x = clamp(s.x, 0.0, w);
            e.x = clamp(e.x, 0.0, w);
        }
        bin_line(s, e);
    }
}

// The workgroup's index in a 2-D grid `groups_x` wide.
fn grid_index(wg: vec3<u32>, groups_x: u32) -> u32 {
    return wg.y * groups_x + wg.x;
}

fn thread_index(wg: vec3<u32>, lid: u32) -> u32 {
    return grid_index(wg, config.groups_x) * 256u + lid;
}

fn load_path(p: u32) {
    pb = vec4<u32>(
        atomicLoad(&paths[p].bbox[0]),
        atomicLoad(&paths[p].bbox[1]),
        atomicLoad(&paths[p].bbox[2]),
        atomicLoad(&paths[p].bbox[3])
    );
    p_offset = paths[p].tile_offset;
}

@compute @workgroup_size(256)
fn bbox_main(@builtin(workgroup_id) wg: vec3<u32>, @builtin(local_invocation_index) lid: u32) {
    let i = thread_index(wg, lid);
    if i >= config.n_lines {
        return;
    }
    let l = lines[i];
    mode = MODE_BBOX;
    box_min = vec2<u32>(0xffffffffu);
    box_max = vec2<u32>(0u);
    n_pieces = 0u;
    bin_clipped(l.p0, l.p1);
    if n_pieces > 0u {
        atomicMin(&paths[l.path].bbox[0], box_min.x);
        atomicMin(&paths[l.path].bbox[1], box_min.y);
        atomicMax(&paths[l.path].bbox[2], box_max.x);
        atomicMax(&paths[l.path].bbox[3], box_max.y);
        atomicAdd(&totals.pieces, n_pieces);
    }
}

// Modes 1 and 2: line `i` into the tiles of its path's box.
fn bin_into_tiles(i: u32, m: u32) {
    if i >= config.n_lines {
        return;
    }
    let l = lines[i];
    mode = m;
    load_path(l.path);
    bin_clipped(l.p0, l.p1);
}

@compute @workgroup_size(256)
fn count_main(@builtin(workgroup_id) wg: vec3<u32>, @builtin(local_invocation_index) lid: u32) {
    bin_into_tiles(thread_index(wg, lid), MODE_COUNT);
}

@compute @workgroup_size(256)
fn scatter_main(@builtin(workgroup_id) wg: vec3<u32>, @builtin(local_invocation_index) lid: u32) {
    bin_into_tiles(thread_index(wg, lid), MODE_SCATTER);
}

// Saturating add: a total past 2^32 - 1 stays there, and the host rejects
// it before allocating.
fn sat_add(a: u32, b: u32) -> u32 {
    let s = a + b;
    if s < a {
        return 0xffffffffu;
    }
    return s;
}

var<workgroup> sh: array<u32, 256>;

// Inclusive scan of one value per invocation (Hillis-Steele).
fn wg_scan(lid: u32, v: u32) -> u32 {
    sh[lid] = v;
    workgroupBarrier();
    for (var o = 1u; o < 256u; o <<= 1u) {
        var x = sh[lid];
        if lid >= o {
            x = sat_add(x, sh[lid - o]);
        }
        workgroupBarrier();
        sh[lid] = x;
        workgroupBarrier();
    }
    return sh[lid];
}

@compute @workgroup_size(256)
fn alloc_main(@builtin(local_invocation_index) lid: u32) {
    var carry = 0u;
    let n = config.n_paths;
    for (var base = 0u; base < n; base += 256u) {
        let i = base + lid;
        var area = 0u;
        if i < n {
            let x0 = atomicLoad(&paths[i].bbox[0]);
            let y0 = atomicLoad(&paths[i].bbox[1]);
            let x1 = atomicLoad(&paths[i].bbox[2]);
            let y1 = atomicLoad(&paths[i].bbox[3]);
            if x1 > x0 && y1 > y0 {
                area = (x1 - x0) * (y1 - y0);
            }
        }
        let inc = wg_scan(lid, area);
        if i < n {
            paths[i].tile_offset = sat_add(carry, inc - area);
        }
        carry = sat_add(carry, sh[255]);
        workgroupBarrier();
    }
    if lid == 0u {
        totals.tiles = carry;
    }
}

// The tile-start scan, in three dispatches so that no invocation loops
// over more than a block: lavapipe ends every loop of an invocation after
// 65,535 iterations in all (crates/raster/src/gpu/mod.rs, "lavapipe's loop
// budget"), which one workgroup walking every tile in steps of 256 passed
// at 1.9 million tiles. A block is SCAN_BLOCK tiles, SCAN_PER_THREAD per
// invocation.
const SCAN_PER_THREAD: u32 = 16u; // rust: crate::gpu::SCAN_PER_THREAD
const SCAN_BLOCK: u32 = 4096u; // rust: crate::gpu::SCAN_BLOCK

fn tile_count(i: u32) -> u32 {
    if i < config.n_tiles {
        return atomicLoad(&tiles[i].count);
    }
    return 0u;
}

// The counts of the SCAN_PER_THREAD tiles from `first`, summed.
fn counts_from(first: u32) -> u32 {
    var sum = 0u;
    for (var k = 0u; k < SCAN_PER_THREAD; k += 1u) {
        sum = sat_add(sum, tile_count(first + k));
    }
    return sum;
}

// Each block's sum of counts.
@compute @workgroup_size(256)
fn starts_reduce_main(@builtin(workgroup_id) wg: vec3<u32>, @builtin(local_invocation_index) lid: u32) {
    let block = grid_index(wg, config.scan_groups_x);
    let first = block * SCAN_BLOCK + lid * SCAN_PER_THREAD;
    let sum = counts_from(first);
    let inc = wg_scan(lid, sum);
    if lid == 255u && block * SCAN_BLOCK < config.n_tiles {
        totals.partials[block] = inc;
    }
}

// One workgroup: the block sums to each block's first piece (exclusive
// scan, in place).
@compute @workgroup_size(256)
fn starts_partials_main(@builtin(local_invocation_index) lid: u32) {
    var carry = 0u;
    let n = (config.n_tiles + SCAN_BLOCK - 1u) / SCAN_BLOCK;
    for (var base = 0u; base < n; base += 256u) {
        let i = base + lid;
        var v = 0u;
        if i < n {
            v = totals.partials[i];
        }
        let inc = wg_scan(lid, v);
        if i < n {
            totals.partials[i] = sat_add(carry, inc - v);
        }
        carry = sat_add(carry, sh[255]);
        workgroupBarrier();
    }
}

// Each tile's first piece: its block's, plus the counts before it in the
// block.
@compute @workgroup_size(256)
fn starts_main(@builtin(workgroup_id) wg: vec3<u32>, @builtin(local_invocation_index) lid: u32) {
    let block = grid_index(wg, config.scan_groups_x);
    let first = block * SCAN_BLOCK + lid * SCAN_PER_THREAD;
    let sum = counts_from(first);
    let inc = wg_scan(lid, sum);
    if block * SCAN_BLOCK >= config.n_tiles {
        return;
    }
    var at = totals.partials[block] + inc - sum;
    for (var k = 0u; k < SCAN_PER_THREAD; k += 1u) {
        let i = first + k;
        if i < config.n_tiles {
            tiles[i].start = at;
            at += tile_count(i);
        }
    }
}

@compute @workgroup_size(256)
fn backdrop_main(@builtin(workgroup_id) wg: vec3<u32>, @builtin(local_invocation_index) lid: u32) {
    let i = grid_index(wg, config.backdrop_groups_x) * 256u + lid;
    if i >= config.n_tiles {
        return;
    }
    // The path owning tile i: the last path whose first tile is <= i.
    var lo = 0u;
    var hi = config.n_paths;
    while hi - lo > 1u {
        let mid = (lo + hi) / 2u;
        if paths[mid].tile_offset <= i {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    load_path(lo);
    let bw = pb.z - pb.x;
    if bw == 0u || (i - p_offset) % bw != 0u {
        return;
    }
    var w = 0;
    for (var c = 0u; c < bw; c += 1u) {
        w += atomicLoad(&tiles[i + c].backdrop);
        atomicStore(&tiles[i + c].backdrop, w);
    }
}
