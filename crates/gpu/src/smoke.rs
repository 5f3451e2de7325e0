//! A trivial compute kernel (`shaders/smoke.wgsl`: `out[i] = in[i] * 2 + 1`)
//! that proves a device compiles WGSL, binds storage buffers, dispatches and
//! reads back. Used by `tests/smoke.rs`.

use wgpu::util::DeviceExt;

use crate::{Gpu, GpuError};

/// `@workgroup_size` of `shaders/smoke.wgsl`.
pub const WORKGROUP_SIZE: u32 = 64;

/// What the kernel computes, on the CPU: the oracle for the GPU result.
/// Wrapping arithmetic, as WGSL's u32 operations are.
pub fn expected(input: &[u32]) -> Vec<u32> {
    input
        .iter()
        .map(|&x| x.wrapping_mul(2).wrapping_add(1))
        .collect()
}

/// Run the smoke kernel over `input` on `gpu`.
pub fn run_smoke(gpu: &Gpu, input: &[u32]) -> Result<Vec<u32>, GpuError> {
    if input.is_empty() {
        return Ok(Vec::new());
    }
    let bytes = (input.len() as u64) * 4;
    gpu.check_storage_size("smoke input", bytes)?;
    let groups = input.len().div_ceil(WORKGROUP_SIZE as usize);
    let max_groups = gpu.limits().max_compute_workgroups_per_dimension;
    let groups = u32::try_from(groups)
        .ok()
        .filter(|&g| g <= max_groups)
        .ok_or_else(|| GpuError::TooLarge {
            what: "smoke dispatch (workgroups)".into(),
            size: groups as u64,
            limit: max_groups.into(),
        })?;

    let output = gpu.scoped("smoke kernel", |device| {
        let module = crate::shaders::module(device, "smoke.wgsl", crate::shaders::SMOKE);
        let pipeline = device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
            label: Some("smoke"),
            layout: None,
            module: &module,
            entry_point: Some("main"),
            compilation_options: Default::default(),
            cache: None,
        });
        let input_buf = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("smoke input"),
            contents: bytemuck::cast_slice(input),
            usage: wgpu::BufferUsages::STORAGE,
        });
        let output = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("smoke output"),
            size: bytes,
            usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
            mapped_at_creation: false,
        });
        let bind = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("smoke bindings"),
            layout: &pipeline.get_bind_group_layout(0),
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: input_buf.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: output.as_entire_binding(),
                },
            ],
        });
        let mut enc = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("smoke"),
        });
        {
            let mut pass = enc.begin_compute_pass(&wgpu::ComputePassDescriptor {
                label: Some("smoke"),
                timestamp_writes: None,
            });
            pass.set_pipeline(&pipeline);
            pass.set_bind_group(0, &bind, &[]);
            pass.dispatch_workgroups(groups, 1, 1);
        }
        gpu.queue.submit([enc.finish()]);
        output
    })?;
    gpu.read_u32s(&output, input.len(), "smoke output")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn oracle_wraps_like_wgsl() {
        assert_eq!(expected(&[0, 1, 5, u32::MAX]), vec![1, 3, 11, u32::MAX]);
    }

    /// The entry point runs workgroups of the shader's `WORKGROUP_SIZE`,
    /// whose value the build checks against the host's (`crate::twins`).
    #[test]
    fn workgroup_size_matches_shader() {
        assert!(crate::shaders::SMOKE.contains("@workgroup_size(WORKGROUP_SIZE)"));
        assert!(crate::WGSL_TWINS
            .iter()
            .any(|m| m.key == "smoke.wgsl const WORKGROUP_SIZE"
                && m.value == f64::from(WORKGROUP_SIZE)));
    }
}
