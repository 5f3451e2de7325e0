//! Device smoke test: `shaders/smoke.wgsl` over 1000 elements (not a
//! multiple of the workgroup size 64, so the partial last workgroup and the
//! shader's bounds check are exercised), read back and compared with the CPU
//! oracle. Skips without an adapter unless STROKEX_REQUIRE_GPU=1.

use strokex_gpu::smoke::{expected, run_smoke};
use strokex_gpu::test_support::gpu_or_skip;

#[test]
fn smoke_kernel_doubles_plus_one() {
    let Some(gpu) = gpu_or_skip() else { return };
    // Values that exercise wrapping and vary per element, so a kernel that
    // wrote a constant or the wrong index would not pass.
    let input: Vec<u32> = (0..1000u32)
        .map(|i| i.wrapping_mul(2_654_435_761) ^ (i << 7))
        .collect();
    let got = run_smoke(&gpu, &input)
        .unwrap_or_else(|e| panic!("smoke kernel on {}: {e}", gpu.summary()));
    assert_eq!(got.len(), input.len());
    let want = expected(&input);
    let bad: Vec<usize> = (0..input.len()).filter(|&i| got[i] != want[i]).collect();
    assert!(
        bad.is_empty(),
        "{} wrong elements, first at {:?}",
        bad.len(),
        bad.first()
    );
}

#[test]
fn empty_input_dispatches_nothing() {
    let Some(gpu) = gpu_or_skip() else { return };
    assert_eq!(run_smoke(&gpu, &[]).unwrap(), Vec::<u32>::new());
}

#[test]
fn limits_are_the_adapters_own() {
    let Some(gpu) = gpu_or_skip() else { return };
    let adapter = gpu.adapter.limits();
    let device = gpu.limits();
    assert_eq!(
        device.max_storage_buffer_binding_size,
        adapter.max_storage_buffer_binding_size
    );
    assert_eq!(device.max_buffer_size, adapter.max_buffer_size);
}
