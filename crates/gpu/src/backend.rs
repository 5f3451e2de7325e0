//! `--backend auto|gpu|cpu`: which implementation runs the pipeline.
//!
//! * `cpu`: the CPU twin, no device is created.
//! * `gpu`: any wgpu adapter, CPU adapters such as lavapipe included; no
//!   adapter is an error.
//! * `auto`: a hardware GPU when there is one, else the CPU twin. Running a
//!   software Vulkan driver is slower than the CPU twin, so `auto` never
//!   picks lavapipe. If a hardware adapter exists but its device cannot be
//!   created, `auto` also uses the CPU twin and says why in
//!   [`Selection::Cpu::reason`].

use crate::{Gpu, GpuError, Preference};

/// What the user asked for.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum BackendRequest {
    #[default]
    Auto,
    Gpu,
    Cpu,
}

/// What will run.
#[derive(Debug)]
pub enum Selection {
    Gpu(Box<Gpu>),
    /// The CPU twin, and why (for `-v`).
    Cpu {
        reason: String,
    },
}

/// The decision, separated from device creation so it can be tested: given
/// the request and the outcome of trying for a device with the preference
/// [`preference_for`] names, what runs.
pub fn decide(
    request: BackendRequest,
    attempt: Option<Result<Gpu, GpuError>>,
) -> Result<Selection, GpuError> {
    match (request, attempt) {
        (BackendRequest::Cpu, _) | (_, None) => Ok(Selection::Cpu {
            reason: "--backend cpu".into(),
        }),
        (_, Some(Ok(gpu))) => Ok(Selection::Gpu(Box::new(gpu))),
        (BackendRequest::Gpu, Some(Err(e))) => Err(e),
        (BackendRequest::Auto, Some(Err(e))) => Ok(Selection::Cpu {
            reason: format!("--backend auto: {e}"),
        }),
    }
}

/// The device preference a request tries, or `None` when it needs no device.
pub fn preference_for(request: BackendRequest) -> Option<Preference> {
    match request {
        BackendRequest::Auto => Some(Preference::Hardware),
        BackendRequest::Gpu => Some(Preference::Any),
        BackendRequest::Cpu => None,
    }
}

/// Create the device a request needs (if any) and decide what runs.
pub fn select_backend(request: BackendRequest) -> Result<Selection, GpuError> {
    let attempt = preference_for(request).map(Gpu::new);
    decide(request, attempt)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn no_adapter() -> GpuError {
        GpuError::NoAdapter {
            backends: "VULKAN".into(),
            hint: "none".into(),
        }
    }

    #[test]
    fn cpu_needs_no_device() {
        assert_eq!(preference_for(BackendRequest::Cpu), None);
        assert!(matches!(
            decide(BackendRequest::Cpu, None),
            Ok(Selection::Cpu { .. })
        ));
    }

    #[test]
    fn auto_wants_hardware_and_falls_back_to_cpu() {
        assert_eq!(
            preference_for(BackendRequest::Auto),
            Some(Preference::Hardware)
        );
        let only_cpu = GpuError::NoHardwareAdapter {
            found: "llvmpipe".into(),
        };
        match decide(BackendRequest::Auto, Some(Err(only_cpu))) {
            Ok(Selection::Cpu { reason }) => assert!(reason.contains("llvmpipe"), "{reason}"),
            other => panic!("expected CPU fallback, got {other:?}"),
        }
    }

    #[test]
    fn gpu_takes_any_adapter_and_errors_without_one() {
        assert_eq!(preference_for(BackendRequest::Gpu), Some(Preference::Any));
        let err = decide(BackendRequest::Gpu, Some(Err(no_adapter()))).unwrap_err();
        assert!(matches!(err, GpuError::NoAdapter { .. }));
    }
}
