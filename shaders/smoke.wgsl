// Smoke test kernel for strokex-gpu: out[i] = in[i] * 2 + 1.
//
// It checks that a device can compile a compute shader, bind two storage
// buffers, dispatch, and that the result reads back. The bounds check
// handles lengths that are not a multiple of the workgroup size (the last
// workgroup is partial).
//
// twin: crates/gpu/src/smoke.rs

const WORKGROUP_SIZE: u32 = 64u;

@group(0) @binding(0)
var<storage, read> input: array<u32>;

@group(0) @binding(1)
var<storage, read_write> output: array<u32>;

@compute @workgroup_size(WORKGROUP_SIZE)
fn main(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if i >= arrayLength(&input) {
        return;
    }
    output[i] = input[i] * 2u + 1u;
}
