//! The GPU tag-monoid scan (`shaders/pathtag_scan.wgsl`) against its CPU
//! twin, on lavapipe in CI (skipped with a message where no adapter exists,
//! a failure under STROKEX_REQUIRE_GPU=1).

use strokex_encode::{bits, PathTag};
use strokex_gpu::test_support::gpu_or_skip;
use strokex_stroke::cpu::pathtag_scan::pathtag_scan;
use strokex_stroke::gpu::pathtag_scan::{max_chunk_tags, scan_on_gpu, PathtagScan};

/// A deterministic tag stream exercising every bit: counts 1-3, subpath
/// and path ends, transform and style changes, closed markers.
fn tags(n: usize, seed: u64) -> Vec<PathTag> {
    let mut s = seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1;
    (0..n)
        .map(|_| {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            let mut t = bits::F32 | ((s % 3) as u8 + 1);
            for (bit, one_in) in [
                (bits::SUBPATH_END, 5),
                (bits::PATH_END, 11),
                (bits::TRANSFORM, 13),
                (bits::STYLE, 17),
                (bits::CLOSED, 7),
            ] {
                if (s >> 20).is_multiple_of(one_in) {
                    t |= bit;
                }
                s = s.rotate_left(7);
            }
            PathTag(t)
        })
        .collect()
}

fn check(gpu: &strokex_gpu::Gpu, scan: &PathtagScan, n: usize, chunk: usize, max_dim: u32) {
    let t = tags(n, n as u64 + 1);
    let got = scan_on_gpu(gpu, scan, &t, chunk, max_dim).unwrap();
    let want = pathtag_scan(&t);
    assert_eq!(got.len(), want.len(), "n = {n}");
    if let Some(i) = (0..n).find(|&i| got[i] != want[i]) {
        panic!(
            "n = {n}, chunk = {chunk}, max_dim = {max_dim}: first difference at tag {i}: gpu {:?} cpu {:?}",
            got[i], want[i]
        );
    }
}

/// Sizes around every block boundary of one, two and three levels.
#[test]
fn gpu_scan_matches_cpu_at_level_boundaries() {
    let Some(gpu) = gpu_or_skip() else { return };
    let scan = PathtagScan::new(&gpu).unwrap();
    let max_dim = gpu.limits().max_compute_workgroups_per_dimension;
    let chunk = max_chunk_tags(&gpu);
    for n in [
        0, 1, 2, 255, 256, 257, 511, 4096, 65_535, 65_536, 65_537, 70_000,
    ] {
        check(&gpu, &scan, n, chunk, max_dim);
    }
}

/// A tiny per-dimension limit forces 2-D grids (and padding blocks in the
/// last row) at every level, the path that lets inputs exceed 65,535
/// workgroups.
#[test]
fn gpu_scan_matches_cpu_on_two_dimensional_grids() {
    let Some(gpu) = gpu_or_skip() else { return };
    let scan = PathtagScan::new(&gpu).unwrap();
    let chunk = max_chunk_tags(&gpu);
    for (n, max_dim) in [(1000, 1), (10_000, 3), (70_001, 7), (300_000, 5)] {
        check(&gpu, &scan, n, chunk, max_dim);
    }
}

/// Chunks carry their prefix to the next through the lookahead tag, at
/// chunk sizes that do and do not divide the input and the block size.
#[test]
fn gpu_scan_matches_cpu_across_chunks() {
    let Some(gpu) = gpu_or_skip() else { return };
    let scan = PathtagScan::new(&gpu).unwrap();
    let max_dim = gpu.limits().max_compute_workgroups_per_dimension;
    for (n, chunk) in [
        (1000, 1),
        (1000, 999),
        (5000, 256),
        (70_000, 3000),
        (65_537, 65_536),
    ] {
        check(&gpu, &scan, n, chunk, max_dim);
    }
}

/// More than 65,535 workgroups' worth of tags (16.8 M) with the device's
/// own limits: neither the dispatch limit nor the storage binding limit
/// (128 MiB on lavapipe, 6.7 M monoids) caps the input.
#[test]
fn gpu_scan_exceeds_the_workgroup_dimension_limit() {
    let Some(gpu) = gpu_or_skip() else { return };
    let scan = PathtagScan::new(&gpu).unwrap();
    let max_dim = gpu.limits().max_compute_workgroups_per_dimension;
    let n = (max_dim as usize + 2) * 256 + 17;
    check(&gpu, &scan, n, max_chunk_tags(&gpu), max_dim);
}
