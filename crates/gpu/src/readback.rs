//! Copy a GPU buffer back to the host.
//!
//! A storage buffer cannot be mapped directly (MAP_READ only combines with
//! COPY_DST), so the data goes through a staging buffer: copy, submit, map,
//! wait, read, unmap.

use std::sync::mpsc;

use crate::{Gpu, GpuError};

impl Gpu {
    /// Read `size` bytes from the start of `src` (which needs COPY_SRC
    /// usage). `size` must be a multiple of 4 (wgpu's copy alignment).
    pub fn read_bytes(
        &self,
        src: &wgpu::Buffer,
        size: u64,
        what: &str,
    ) -> Result<Vec<u8>, GpuError> {
        self.read_bytes_at(src, 0, size, what)
    }

    /// Read `size` bytes of `src` from byte `offset` (both multiples of 4).
    pub fn read_bytes_at(
        &self,
        src: &wgpu::Buffer,
        offset: u64,
        size: u64,
        what: &str,
    ) -> Result<Vec<u8>, GpuError> {
        if size == 0 {
            return Ok(Vec::new());
        }
        let aligned = size.is_multiple_of(wgpu::COPY_BUFFER_ALIGNMENT)
            && offset.is_multiple_of(wgpu::COPY_BUFFER_ALIGNMENT);
        if !aligned || offset.checked_add(size).is_none_or(|e| e > src.size()) {
            return Err(GpuError::Map {
                what: what.to_string(),
                message: format!(
                    "read of {size} bytes at {offset} from a {}-byte buffer (needs multiples of {})",
                    src.size(),
                    wgpu::COPY_BUFFER_ALIGNMENT
                ),
            });
        }
        let staging = self.scoped(&format!("submitting the copy of {what}"), |device| {
            let staging = device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("strokex readback staging"),
                size,
                usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            });
            let mut enc = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("strokex readback"),
            });
            enc.copy_buffer_to_buffer(src, offset, &staging, 0, size);
            self.queue.submit([enc.finish()]);
            staging
        })?;
        let (tx, rx) = mpsc::channel();
        staging.slice(..).map_async(wgpu::MapMode::Read, move |r| {
            // The receiver outlives this callback (we wait on it below).
            let _ = tx.send(r);
        });
        self.device
            .poll(wgpu::PollType::wait_indefinitely())
            .map_err(|e| GpuError::Poll(format!("{e:?}")))?;
        let mapped = rx
            .recv()
            .map_err(|e| GpuError::Map {
                what: what.to_string(),
                message: format!("map callback never ran: {e}"),
            })?
            .map_err(|e| GpuError::Map {
                what: what.to_string(),
                message: e.to_string(),
            });
        mapped?;
        let bytes = staging.slice(..).get_mapped_range().to_vec();
        staging.unmap();
        Ok(bytes)
    }

    /// Read `len` `u32`s from the start of `src`.
    pub fn read_u32s(
        &self,
        src: &wgpu::Buffer,
        len: usize,
        what: &str,
    ) -> Result<Vec<u32>, GpuError> {
        let bytes = self.read_bytes(src, (len as u64) * 4, what)?;
        Ok(bytemuck::pod_collect_to_vec(&bytes))
    }
}
