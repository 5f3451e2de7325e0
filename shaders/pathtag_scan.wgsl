// Tag-monoid prefix scan (paper §8.2): every path tag gets the exclusive
// prefix of the tag monoid, i.e. its offsets into the path data, transform
// and style streams and its path index. CPU twin:
// `strokex_stroke::cpu::pathtag_scan` (and `strokex_encode::tag`).
//
// The scan is a tree of levels of 256-element blocks (workgroup size 256):
//
//   reduce_tags     level 0: tags -> one monoid per block of 256 tags
//   reduce_monoids  level k: monoids -> one monoid per block of 256
//   ... until a level has at most 256 elements, then downwards:
//   scan_monoids    level k: exclusive scan of each block, plus the block's
//                   prefix from level k+1 (the top level's prefix is the
//                   identity, one element)
//   scan_tags       level 0: the exclusive monoid of every tag
//
// so the input size is bounded only by memory. Workgroups are laid out in
// two dimensions (x at most the device's per-dimension limit), so the
// 65,535-workgroups-per-dimension limit does not cap the input either: the
// block index is wid.x + wid.y * nwg.x.
//
// Layouts, shared with the Rust host (crates/stroke/src/gpu/pathtag_scan.rs):
//
// | binding | variable  | content |
// |---------|-----------|---------|
// | 0 | params      | `Params { n: u32, _pad: 3 × u32 }`, 16 bytes: elements at this level |
// | 1 | tags        | `array<u32>`, one path tag per u32 (the u8 tag zero-extended) |
// | 2 | monoids_in  | `array<TagMonoid>`, the level being reduced or scanned |
// | 3 | prefix      | `array<TagMonoid>`, one exclusive prefix per block |
// | 4 | out         | `array<TagMonoid>`, block totals (reduce) or exclusive prefixes (scan) |
//
// `TagMonoid` (shaders/shared/tag.wgsl) is five u32, 20 bytes, the field
// order of `strokex_encode::TagMonoid`.
//
// twin: crates/stroke/src/cpu/pathtag_scan.rs

#import tag

// rust: crate::gpu::pathtag_scan::Params
struct Params {
    n: u32,
    _pad0: u32,
    _pad1: u32,
    _pad2: u32,
}

@group(0) @binding(0) var<uniform> params: Params;
@group(0) @binding(1) var<storage, read> tags: array<u32>;
@group(0) @binding(2) var<storage, read> monoids_in: array<TagMonoid>;
@group(0) @binding(3) var<storage, read> prefix: array<TagMonoid>;
@group(0) @binding(4) var<storage, read_write> out: array<TagMonoid>;

// Workgroup size: tags per block.
const WG: u32 = 256u; // rust: crate::gpu::pathtag_scan::WG

var<workgroup> sh: array<TagMonoid, WG>;

fn block_index(wid: vec3<u32>, nwg: vec3<u32>) -> u32 {
    return wid.x + wid.y * nwg.x;
}

// Inclusive Hillis-Steele scan of `sh` within the workgroup; returns the
// inclusive value of this invocation. Called in uniform control flow.
fn scan_shared(lid: u32, value: TagMonoid) -> TagMonoid {
    var agg = value;
    sh[lid] = agg;
    for (var stride = 1u; stride < WG; stride = stride << 1u) {
        workgroupBarrier();
        if lid >= stride {
            agg = monoid_combine(sh[lid - stride], agg);
        }
        workgroupBarrier();
        sh[lid] = agg;
    }
    workgroupBarrier();
    return agg;
}

fn load_tag(ix: u32) -> TagMonoid {
    if ix < params.n {
        return tag_monoid(tags[ix]);
    }
    return monoid_identity();
}

fn load_monoid(ix: u32) -> TagMonoid {
    if ix < params.n {
        return monoids_in[ix];
    }
    return monoid_identity();
}

// Block totals: the last invocation's inclusive value. Blocks past the end
// (the padding of the 2-D grid) compute identities and write nothing.
fn write_total(block: u32, lid: u32) {
    if lid == WG - 1u && block * WG < params.n {
        out[block] = sh[WG - 1u];
    }
}

@compute @workgroup_size(WG)
fn reduce_tags(
    @builtin(local_invocation_index) lid: u32,
    @builtin(workgroup_id) wid: vec3<u32>,
    @builtin(num_workgroups) nwg: vec3<u32>,
) {
    let block = block_index(wid, nwg);
    scan_shared(lid, load_tag(block * WG + lid));
    write_total(block, lid);
}

@compute @workgroup_size(WG)
fn reduce_monoids(
    @builtin(local_invocation_index) lid: u32,
    @builtin(workgroup_id) wid: vec3<u32>,
    @builtin(num_workgroups) nwg: vec3<u32>,
) {
    let block = block_index(wid, nwg);
    scan_shared(lid, load_monoid(block * WG + lid));
    write_total(block, lid);
}

// Exclusive value of this invocation: the block's prefix, then the
// inclusive value of the previous invocation.
fn write_exclusive(block: u32, lid: u32) {
    let ix = block * WG + lid;
    if ix < params.n {
        var excl = prefix[block];
        if lid > 0u {
            excl = monoid_combine(excl, sh[lid - 1u]);
        }
        out[ix] = excl;
    }
}

@compute @workgroup_size(WG)
fn scan_tags(
    @builtin(local_invocation_index) lid: u32,
    @builtin(workgroup_id) wid: vec3<u32>,
    @builtin(num_workgroups) nwg: vec3<u32>,
) {
    let block = block_index(wid, nwg);
    scan_shared(lid, load_tag(block * WG + lid));
    write_exclusive(block, lid);
}

@compute @workgroup_size(WG)
fn scan_monoids(
    @builtin(local_invocation_index) lid: u32,
    @builtin(workgroup_id) wid: vec3<u32>,
    @builtin(num_workgroups) nwg: vec3<u32>,
) {
    let block = block_index(wid, nwg);
    scan_shared(lid, load_monoid(block * WG + lid));
    write_exclusive(block, lid);
}
