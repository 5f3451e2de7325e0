// The path tag and its monoid (paper §8.2, Table 1): the tag bits, and the
// monoid whose exclusive prefix gives each tag its offsets into the path
// data, transform and style streams and its path and subpath index.
// Addition wraps, as in the CPU twin.
//
// twin: crates/encode/src/tag.rs, checked in strokex-stroke

// Tag bits (strokex_encode::bits).
const TAG_COUNT_MASK: u32 = 3u; // rust: strokex_encode::bits::COUNT_MASK
const TAG_SUBPATH_END: u32 = 4u; // rust: strokex_encode::bits::SUBPATH_END
const TAG_PATH_END: u32 = 16u; // rust: strokex_encode::bits::PATH_END
const TAG_TRANSFORM: u32 = 32u; // rust: strokex_encode::bits::TRANSFORM
const TAG_STYLE: u32 = 64u; // rust: strokex_encode::bits::STYLE
const TAG_CLOSED: u32 = 128u; // rust: strokex_encode::bits::CLOSED

// Five u32, 20 bytes, align 4, no padding.
// rust: strokex_encode::TagMonoid
struct TagMonoid {
    trans_ix: u32,
    pathseg_offset: u32,
    style_ix: u32,
    path_ix: u32,
    subpath_ix: u32,
}

// TagMonoid::IDENTITY.
fn monoid_identity() -> TagMonoid {
    return TagMonoid(0u, 0u, 0u, 0u, 0u);
}

// TagMonoid::combine.
fn monoid_combine(a: TagMonoid, b: TagMonoid) -> TagMonoid {
    return TagMonoid(
        a.trans_ix + b.trans_ix,
        a.pathseg_offset + b.pathseg_offset,
        a.style_ix + b.style_ix,
        a.path_ix + b.path_ix,
        a.subpath_ix + b.subpath_ix,
    );
}

// TagMonoid::new: bits 0-1 count, 2 subpath end, 4 path end, 5 transform,
// 6 style. A subpath end adds one point: the next subpath's first point
// belongs to no segment of this one.
fn tag_monoid(tag: u32) -> TagMonoid {
    let end = (tag >> 2u) & 1u;
    return TagMonoid((tag >> 5u) & 1u, (tag & 3u) + end, (tag >> 6u) & 1u, (tag >> 4u) & 1u, end);
}
