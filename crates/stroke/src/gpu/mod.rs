//! The GPU twin of [`crate::cpu`]: the same stages as WGSL compute shaders on
//! wgpu, one kernel per stage in `shaders/` beside the Rust host code here.
//! The kernels' helpers are WGSL modules in `shaders/shared/`, each the twin
//! of the Rust file of the same name (`shaders/shared/euler/cubic.wgsl` of
//! [`crate::euler::cubic`], `shaders/shared/stroke/join.wgsl` of
//! [`crate::cpu::join`]); their constants and host-shared layouts are
//! checked against the Rust side by the build (`strokex_gpu::twins`).
//!
//! * [`streams`]: the encoding's streams uploaded as storage buffers;
//! * [`pathtag_scan`]: `shaders/pathtag_scan.wgsl`, the tag-monoid reduce and
//!   scan (§8.2), as many levels as the input needs;
//! * [`flatten`]: `shaders/flatten.wgsl`, one thread per path tag (§8.1),
//!   writing the line soup through an atomic bump counter;
//! * [`expand`]: the whole stroke stage, [`expand::GpuStroker`], the GPU
//!   counterpart of [`crate::expand_cpu_with`].
//!
//! Dashing stays on the CPU ([`crate::cpu::dash`]); its output goes through
//! the same kernels as a plain stroke.

pub mod expand;
pub mod flatten;
pub mod pathtag_scan;
pub mod streams;
