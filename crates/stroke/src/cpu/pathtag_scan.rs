//! CPU twin of `shaders/pathtag_scan.wgsl`: the exclusive prefix scan of the
//! tag monoid (paper §8.2), structured like the GPU version as a two-level
//! scan over workgroup-sized chunks:
//!
//! 1. reduce: every chunk of [`WG_SIZE`] tags is summed to one monoid value;
//! 2. the chunk sums are scanned (exclusive) to give each chunk's prefix;
//! 3. scan: inside each chunk, an exclusive scan seeded with the chunk prefix.
//!
//! The monoid is associative, so the result equals the sequential
//! `strokex_encode::exclusive_scan` (asserted by test).

use strokex_encode::{PathTag, TagMonoid};

/// Workgroup size of the GPU scan; tags per chunk.
pub const WG_SIZE: usize = 256;

/// Stage 1: one reduced monoid per chunk.
pub fn reduce(tags: &[PathTag]) -> Vec<TagMonoid> {
    tags.chunks(WG_SIZE)
        .map(|c| {
            c.iter().fold(TagMonoid::IDENTITY, |acc, &t| {
                acc.combine(TagMonoid::new(t))
            })
        })
        .collect()
}

/// Stages 2 and 3: exclusive scan of every tag.
pub fn pathtag_scan(tags: &[PathTag]) -> Vec<TagMonoid> {
    let sums = reduce(tags);
    let mut out = Vec::with_capacity(tags.len());
    let mut chunk_prefix = TagMonoid::IDENTITY;
    for (chunk, sum) in tags.chunks(WG_SIZE).zip(&sums) {
        let mut acc = chunk_prefix;
        for &t in chunk {
            out.push(acc);
            acc = acc.combine(TagMonoid::new(t));
        }
        chunk_prefix = chunk_prefix.combine(*sum);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use strokex_encode::bits;

    #[test]
    fn chunked_scan_equals_sequential_scan() {
        // A pseudo-random tag stream spanning several chunks.
        let mut x = 12345u32;
        let tags: Vec<PathTag> = (0..1000)
            .map(|_| {
                x = x.wrapping_mul(1664525).wrapping_add(1013904223);
                let count = 1 + (x >> 8) % 3;
                PathTag(count as u8 | bits::F32 | ((x >> 16) as u8 & 0b1111_0100))
            })
            .collect();
        for n in [0, 1, 255, 256, 257, 1000] {
            assert_eq!(
                pathtag_scan(&tags[..n]),
                strokex_encode::exclusive_scan(&tags[..n]),
                "n = {n}"
            );
        }
    }
}
