//! strokex-gpu: the wgpu device and the WGSL shader registry shared by the
//! GPU stages of strokex.
//!
//! * [`Gpu`] wraps a wgpu 27 instance, adapter, device and queue, created
//!   with the adapter's own limits ([`device`]).
//! * [`select_backend`] turns the CLI's `--backend auto|gpu|cpu` into a
//!   device or the CPU twin ([`backend`]).
//! * [`shaders`] embeds every kernel `shaders/*.wgsl` with its `#import`s of
//!   `shaders/shared/` expanded ([`imports`]); `build.rs` validates each
//!   expansion with naga ([`validate_wgsl`]) and fails the build on any
//!   invalid shader.
//! * [`twins`]: the constants and struct layouts the shaders share with
//!   Rust, checked against their Rust twins when the crate that owns them is
//!   compiled (`strokex_gpu::wgsl_twins!(crate_name)`), so a change on one
//!   side only is a build error; [`twin_facts`] holds the generated facts.
//! * [`dispatch::grid`] lays a workgroup count out on the 2-D dispatch grid.
//! * [`smoke`] is a trivial compute kernel that proves a device works, and
//!   [`test_support::gpu_or_skip`] is the skip-or-fail policy of GPU tests.

/// What `build.rs` found in the shaders: per checking crate its list of
/// [`twins::Fact`]s and the arm of [`wgsl_twins!`] that measures and
/// checks the Rust side.
#[macro_use]
pub mod twin_facts {
    include!(concat!(env!("OUT_DIR"), "/twin_facts.rs"));
}

pub mod backend;
pub mod bind;
pub mod device;
pub mod dispatch;
pub mod error;
pub mod imports;
pub mod readback;
pub mod shaders;
pub mod smoke;
pub mod test_support;
pub mod timer;
pub mod twins;
pub mod validate_wgsl;

// The smoke kernel's twin constants (`src/smoke.rs`).
wgsl_twins!(strokex_gpu);

pub use backend::{select_backend, BackendRequest, Selection};
pub use device::{AdapterSummary, Gpu, Preference};
pub use error::GpuError;
