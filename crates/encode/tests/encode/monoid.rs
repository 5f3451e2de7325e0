//! The tag monoid (paper §8.2): associativity, identity, and the chunked
//! scan the GPU performs (reduce chunks, scan the reductions, scan within
//! each chunk from its prefix) equals the sequential exclusive scan.

use proptest::prelude::*;
use strokex_encode::{exclusive_scan, PathTag, TagMonoid};

fn any_monoid() -> impl Strategy<Value = TagMonoid> {
    (
        any::<u32>(),
        any::<u32>(),
        any::<u32>(),
        any::<u32>(),
        any::<u32>(),
    )
        .prop_map(|(a, b, c, d, e)| TagMonoid {
            trans_ix: a,
            pathseg_offset: b,
            style_ix: c,
            path_ix: d,
            subpath_ix: e,
        })
}

fn reduce(tags: &[PathTag]) -> TagMonoid {
    tags.iter()
        .fold(TagMonoid::IDENTITY, |a, &t| a.combine(TagMonoid::new(t)))
}

fn chunked_scan(tags: &[PathTag], chunk: usize) -> Vec<TagMonoid> {
    let reductions: Vec<TagMonoid> = tags.chunks(chunk).map(reduce).collect();
    let mut prefix = TagMonoid::IDENTITY;
    let mut chunk_prefix = Vec::new();
    for r in &reductions {
        chunk_prefix.push(prefix);
        prefix = prefix.combine(*r);
    }
    let mut out = Vec::new();
    for (c, p) in tags.chunks(chunk).zip(chunk_prefix) {
        let mut acc = p;
        for &t in c {
            out.push(acc);
            acc = acc.combine(TagMonoid::new(t));
        }
    }
    out
}

proptest! {
    #[test]
    fn combine_is_associative(a in any_monoid(), b in any_monoid(), c in any_monoid()) {
        prop_assert_eq!(a.combine(b).combine(c), a.combine(b.combine(c)));
    }

    #[test]
    fn tag_values_associate(tags in prop::collection::vec(any::<u8>(), 3)) {
        let [a, b, c] = [0, 1, 2].map(|i| TagMonoid::new(PathTag(tags[i])));
        prop_assert_eq!(a.combine(b).combine(c), a.combine(b.combine(c)));
    }

    #[test]
    fn identity_is_neutral(a in any_monoid(), t in any::<u8>()) {
        prop_assert_eq!(TagMonoid::IDENTITY.combine(a), a);
        prop_assert_eq!(a.combine(TagMonoid::IDENTITY), a);
        let v = TagMonoid::new(PathTag(t));
        prop_assert_eq!(TagMonoid::IDENTITY.combine(v), v);
    }

    #[test]
    fn chunked_scan_equals_sequential(
        raw in prop::collection::vec(any::<u8>(), 0..600),
        chunk in 1usize..70,
    ) {
        let tags: Vec<PathTag> = raw.into_iter().map(PathTag).collect();
        prop_assert_eq!(chunked_scan(&tags, chunk), exclusive_scan(&tags));
    }

    /// Split a sequence anywhere: reduce(left) * reduce(right) = reduce(all).
    #[test]
    fn reduction_splits(raw in prop::collection::vec(any::<u8>(), 0..200), cut in 0usize..200) {
        let tags: Vec<PathTag> = raw.into_iter().map(PathTag).collect();
        let cut = cut.min(tags.len());
        prop_assert_eq!(reduce(&tags[..cut]).combine(reduce(&tags[cut..])), reduce(&tags));
    }
}

/// The single-tag increments follow Table 1: count points, plus one at a
/// subpath end, and one per transform/style/path-end/subpath-end bit.
#[test]
fn single_tag_increments() {
    use strokex_encode::bits;
    let m = TagMonoid::new(PathTag(
        bits::CUBIC | bits::SUBPATH_END | bits::F32 | bits::PATH_END | bits::STYLE,
    ));
    assert_eq!(
        m,
        TagMonoid {
            trans_ix: 0,
            pathseg_offset: 4,
            style_ix: 1,
            path_ix: 1,
            subpath_ix: 1
        }
    );
    let m = TagMonoid::new(PathTag(
        bits::LINE | bits::F32 | bits::TRANSFORM | bits::CLOSED,
    ));
    assert_eq!(
        m,
        TagMonoid {
            trans_ix: 1,
            pathseg_offset: 1,
            style_ix: 0,
            path_ix: 0,
            subpath_ix: 0
        }
    );
}
