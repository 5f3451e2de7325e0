//! strokex-gpu: the wgpu device and the WGSL shader registry shared by the
//! GPU stages of strokex.
//!
//! * [`Gpu`] wraps a wgpu 27 instance, adapter, device and queue, created
//!   with the adapter's own limits ([`device`]).
//! * [`select_backend`] turns the CLI's `--backend auto|gpu|cpu` into a
//!   device or the CPU twin ([`backend`]).
//! * [`shaders`] embeds every `shaders/*.wgsl`; `build.rs` validates each one
//!   with naga and fails the build on the first invalid shader.
//! * [`dispatch::grid`] lays a workgroup count out on the 2-D dispatch grid.
//! * [`smoke`] is a trivial compute kernel that proves a device works, and
//!   [`test_support::gpu_or_skip`] is the skip-or-fail policy of GPU tests.

pub mod backend;
pub mod bind;
pub mod device;
pub mod dispatch;
pub mod error;
pub mod readback;
pub mod shaders;
pub mod smoke;
pub mod test_support;
pub mod timer;

#[cfg(test)]
mod validate_wgsl;

pub use backend::{select_backend, BackendRequest, Selection};
pub use device::{AdapterSummary, Gpu, Preference};
pub use error::GpuError;
