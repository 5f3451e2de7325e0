//! GPU time of compute passes, from timestamp queries (benchmarks only).
//!
//! A [`PassTimer`] holds pairs of timestamps; a pass asks for
//! [`PassTimer::writes`] to record its start and end into the next pair,
//! and [`PassTimer::read_seconds`] resolves them, scaled by the queue's
//! timestamp period. Where the device has no `TIMESTAMP_QUERY` feature
//! there is no timer and callers time on the host instead.

use crate::{Gpu, GpuError};

/// Timestamp pairs for up to `capacity` passes.
#[derive(Debug)]
pub struct PassTimer {
    set: wgpu::QuerySet,
    resolve: wgpu::Buffer,
    capacity: u32,
    used: u32,
}

impl PassTimer {
    /// A timer for `capacity` passes, or `None` without timestamp support.
    pub fn new(gpu: &Gpu, capacity: u32) -> Option<PassTimer> {
        if !gpu.has_timestamps() || capacity == 0 {
            return None;
        }
        let set = gpu.device.create_query_set(&wgpu::QuerySetDescriptor {
            label: Some("strokex pass timer"),
            ty: wgpu::QueryType::Timestamp,
            count: capacity * 2,
        });
        let resolve = gpu.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("strokex pass timer resolve"),
            size: u64::from(capacity) * 16,
            usage: wgpu::BufferUsages::QUERY_RESOLVE | wgpu::BufferUsages::COPY_SRC,
            mapped_at_creation: false,
        });
        Some(PassTimer {
            set,
            resolve,
            capacity,
            used: 0,
        })
    }

    /// Timestamp writes for the next pass; `None` once every pair is used
    /// (that pass goes untimed).
    pub fn writes(&mut self) -> Option<wgpu::ComputePassTimestampWrites<'_>> {
        if self.used >= self.capacity {
            return None;
        }
        let i = self.used * 2;
        self.used += 1;
        Some(wgpu::ComputePassTimestampWrites {
            query_set: &self.set,
            beginning_of_pass_write_index: Some(i),
            end_of_pass_write_index: Some(i + 1),
        })
    }

    /// Seconds of each timed pass, in order.
    pub fn read_seconds(&self, gpu: &Gpu) -> Result<Vec<f64>, GpuError> {
        if self.used == 0 {
            return Ok(Vec::new());
        }
        let mut enc = gpu
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("strokex pass timer resolve"),
            });
        enc.resolve_query_set(&self.set, 0..self.used * 2, &self.resolve, 0);
        gpu.queue.submit([enc.finish()]);
        let bytes = gpu.read_bytes(&self.resolve, u64::from(self.used) * 16, "timestamps")?;
        let ticks: Vec<u64> = bytemuck::pod_collect_to_vec(&bytes);
        let period_ns = f64::from(gpu.queue.get_timestamp_period());
        Ok(ticks
            .chunks_exact(2)
            .map(|p| p[1].saturating_sub(p[0]) as f64 * period_ns * 1e-9)
            .collect())
    }
}
