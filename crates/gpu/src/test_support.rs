//! The skip-or-fail policy of GPU tests.
//!
//! A machine without any wgpu adapter cannot run GPU tests. By default such
//! a test prints why it is skipped and passes; with `STROKEX_REQUIRE_GPU=1`
//! (CI sets it) it fails, so a CI machine that lost its Vulkan driver cannot
//! go green by skipping. Only a missing adapter skips: an adapter whose
//! device cannot be created is a failure either way.

use crate::{Gpu, GpuError, Preference};

/// The environment variable that turns skips into failures.
pub const REQUIRE_GPU_ENV: &str = "STROKEX_REQUIRE_GPU";

/// What a test should do when device creation failed with `err`.
/// `Ok(message)`: skip with that message. `Err(message)`: fail with it.
pub fn skip_or_fail(err: &GpuError, require_gpu: bool) -> Result<String, String> {
    match err {
        GpuError::NoAdapter { .. } if !require_gpu => Ok(format!(
            "skipped: no wgpu adapter ({err}); set {REQUIRE_GPU_ENV}=1 to make this a failure"
        )),
        GpuError::NoAdapter { .. } => Err(format!(
            "no wgpu adapter ({err}) and {REQUIRE_GPU_ENV}=1 requires one"
        )),
        _ => Err(format!("GPU device creation failed: {err}")),
    }
}

/// True when `STROKEX_REQUIRE_GPU` is `1`.
pub fn require_gpu() -> bool {
    std::env::var(REQUIRE_GPU_ENV).is_ok_and(|v| v.trim() == "1")
}

/// A device on any adapter (lavapipe counts), or `None` after printing why
/// the calling test is skipped. Panics (failing the test) when the policy
/// says fail. For tests only.
pub fn gpu_or_skip() -> Option<Gpu> {
    match Gpu::new(Preference::Any) {
        Ok(gpu) => {
            eprintln!("GPU test runs on: {}", gpu.summary());
            Some(gpu)
        }
        Err(e) => match skip_or_fail(&e, require_gpu()) {
            Ok(msg) => {
                // stdout so `cargo test` shows it with --nocapture and in
                // failure output; stderr too, for runners that hide stdout.
                println!("{msg}");
                eprintln!("{msg}");
                None
            }
            Err(msg) => panic!("{msg}"),
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn no_adapter() -> GpuError {
        GpuError::NoAdapter {
            backends: "VULKAN".into(),
            hint: "no driver".into(),
        }
    }

    #[test]
    fn missing_adapter_skips_by_default() {
        let msg = skip_or_fail(&no_adapter(), false).unwrap();
        assert!(
            msg.starts_with("skipped: no wgpu adapter (no wgpu adapter found"),
            "{msg}"
        );
        assert!(
            msg.ends_with("set STROKEX_REQUIRE_GPU=1 to make this a failure"),
            "{msg}"
        );
    }

    #[test]
    fn missing_adapter_fails_when_required() {
        let msg = skip_or_fail(&no_adapter(), true).unwrap_err();
        assert!(msg.contains("STROKEX_REQUIRE_GPU=1"), "{msg}");
    }

    #[test]
    fn other_errors_always_fail() {
        let e = GpuError::NoHardwareAdapter {
            found: "llvmpipe".into(),
        };
        assert!(skip_or_fail(&e, false).is_err());
        assert!(skip_or_fail(&e, true).is_err());
    }
}
