//! Errors of device creation and GPU work, with enough context to print.

/// Why GPU work could not run.
#[derive(Debug, thiserror::Error)]
pub enum GpuError {
    /// No wgpu adapter at all (no driver; e.g. install mesa-vulkan-drivers).
    #[error("no wgpu adapter found for backends {backends}: {hint}")]
    NoAdapter { backends: String, hint: String },
    /// Adapters exist but none is a hardware GPU (only e.g. lavapipe).
    #[error("no hardware GPU adapter; found only: {found}")]
    NoHardwareAdapter { found: String },
    #[error("requesting a device from adapter {adapter}: {source}")]
    RequestDevice {
        adapter: String,
        source: wgpu::RequestDeviceError,
    },
    /// A wgpu validation, out-of-memory or internal error caught by an error
    /// scope around `what`.
    #[error("{what}: {message}")]
    Wgpu { what: String, message: String },
    #[error("{what}: {size} bytes exceeds the device limit of {limit} bytes")]
    TooLarge { what: String, size: u64, limit: u64 },
    #[error("mapping buffer {what} for reading: {message}")]
    Map { what: String, message: String },
    /// wgpu's PollError has no Display impl in this build, so its Debug
    /// text is kept.
    #[error("waiting for the device: {0}")]
    Poll(String),
}
