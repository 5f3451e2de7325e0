// Smoke test kernel for strokex-gpu: out[i] = in[i] * 2 + 1.
//
// It checks that a device can compile a compute shader, bind two storage
// buffers, dispatch, and that the result reads back. Workgroup size 64 matches
// `strokex_gpu::smoke::WORKGROUP_SIZE`; the bounds check handles lengths that
// are not a multiple of 64 (the last workgroup is partial).

@group(0) @binding(0)
var<storage, read> input: array<u32>;

@group(0) @binding(1)
var<storage, read_write> output: array<u32>;

@compute @workgroup_size(64)
fn main(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if i >= arrayLength(&input) {
        return;
    }
    output[i] = input[i] * 2u + 1u;
}
