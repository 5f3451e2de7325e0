//! The wgpu device: instance, adapter, device and queue.
//!
//! Adapters are enumerated (not requested) so that the choice is explicit:
//! hardware kinds (discrete, integrated, virtual) rank before CPU adapters
//! such as Mesa's lavapipe, and [`Preference::Hardware`] refuses CPU adapters
//! outright. The device is created with the adapter's own limits, since the
//! stroke kernels want the largest storage buffers the adapter allows, not
//! WebGPU's 128 MiB default.
//!
//! wgpu reports errors raised outside an error scope through a handler that
//! panics by default; [`Gpu::new`] installs one that prints instead, and GPU
//! work is wrapped in [`Gpu::scoped`] so its errors come back as values.

use std::sync::Arc;

use crate::GpuError;

/// Which adapters [`Gpu::new`] may take.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Preference {
    /// Any adapter, the best ranked first; CPU adapters (lavapipe) count.
    Any,
    /// Only a hardware GPU: discrete, integrated or virtual.
    Hardware,
}

/// True for adapter kinds that are a real (or virtualised) GPU.
pub fn is_hardware(t: wgpu::DeviceType) -> bool {
    matches!(
        t,
        wgpu::DeviceType::DiscreteGpu
            | wgpu::DeviceType::IntegratedGpu
            | wgpu::DeviceType::VirtualGpu
    )
}

/// Lower is better: discrete, integrated, virtual, CPU, other.
fn rank(t: wgpu::DeviceType) -> u8 {
    match t {
        wgpu::DeviceType::DiscreteGpu => 0,
        wgpu::DeviceType::IntegratedGpu => 1,
        wgpu::DeviceType::VirtualGpu => 2,
        wgpu::DeviceType::Cpu => 3,
        wgpu::DeviceType::Other => 4,
    }
}

/// What `-v` prints about the adapter in use.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct AdapterSummary {
    pub name: String,
    pub backend: wgpu::Backend,
    pub device_type: wgpu::DeviceType,
    pub driver: String,
    pub driver_info: String,
}

impl AdapterSummary {
    pub fn from_info(info: &wgpu::AdapterInfo) -> AdapterSummary {
        AdapterSummary {
            name: info.name.clone(),
            backend: info.backend,
            device_type: info.device_type,
            driver: info.driver.clone(),
            driver_info: info.driver_info.clone(),
        }
    }
}

impl std::fmt::Display for AdapterSummary {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{} ({:?}, {:?}",
            self.name, self.backend, self.device_type
        )?;
        if !self.driver.is_empty() {
            write!(f, ", driver {} {}", self.driver, self.driver_info)?;
        }
        write!(f, ")")
    }
}

/// A wgpu device ready for compute work.
pub struct Gpu {
    pub instance: wgpu::Instance,
    pub adapter: wgpu::Adapter,
    pub device: wgpu::Device,
    pub queue: wgpu::Queue,
    summary: AdapterSummary,
}

impl std::fmt::Debug for Gpu {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Gpu")
            .field("adapter", &self.summary)
            .finish()
    }
}

/// Every adapter the environment offers (`WGPU_BACKEND` narrows the
/// backends), best ranked first.
pub fn enumerate(instance: &wgpu::Instance, backends: wgpu::Backends) -> Vec<wgpu::Adapter> {
    let mut adapters = instance.enumerate_adapters(backends);
    adapters.sort_by_key(|a| rank(a.get_info().device_type));
    adapters
}

impl Gpu {
    /// Create a device on the best adapter `pref` allows.
    pub fn new(pref: Preference) -> Result<Gpu, GpuError> {
        let desc = wgpu::InstanceDescriptor::from_env_or_default();
        // Only the backends compiled in: the instance's own list also names
        // ones this build cannot use (GL, noop), which would mislead.
        let backends = desc.backends & wgpu::Instance::enabled_backend_features();
        let instance = wgpu::Instance::new(&desc);
        let adapters = enumerate(&instance, backends);
        if adapters.is_empty() {
            return Err(GpuError::NoAdapter {
                backends: format!("{backends:?}"),
                hint: "no GPU driver is installed or visible (for a CPU Vulkan driver: \
                       apt-get install -y mesa-vulkan-drivers)"
                    .into(),
            });
        }
        let adapter = match pref {
            Preference::Any => adapters.into_iter().next(),
            Preference::Hardware => {
                let found: Vec<String> = adapters
                    .iter()
                    .map(|a| AdapterSummary::from_info(&a.get_info()).to_string())
                    .collect();
                match adapters
                    .into_iter()
                    .find(|a| is_hardware(a.get_info().device_type))
                {
                    Some(a) => Some(a),
                    None => {
                        return Err(GpuError::NoHardwareAdapter {
                            found: found.join("; "),
                        })
                    }
                }
            }
        };
        // Not empty (checked above) and Hardware returned early when absent.
        let Some(adapter) = adapter else {
            return Err(GpuError::NoAdapter {
                backends: format!("{backends:?}"),
                hint: "adapter list changed while choosing".into(),
            });
        };
        let summary = AdapterSummary::from_info(&adapter.get_info());
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("strokex"),
            // Timestamps time the kernels in benchmarks; optional.
            required_features: adapter.features() & wgpu::Features::TIMESTAMP_QUERY,
            required_limits: adapter.limits(),
            experimental_features: wgpu::ExperimentalFeatures::disabled(),
            memory_hints: wgpu::MemoryHints::Performance,
            trace: wgpu::Trace::Off,
        }))
        .map_err(|source| GpuError::RequestDevice {
            adapter: summary.to_string(),
            source,
        })?;
        device.on_uncaptured_error(Arc::new(|e: wgpu::Error| {
            eprintln!("strokex-gpu: uncaptured wgpu error: {e}");
        }));
        device.set_device_lost_callback(|reason, msg| {
            if reason != wgpu::DeviceLostReason::Destroyed {
                eprintln!("strokex-gpu: device lost ({reason:?}): {msg}");
            }
        });
        Ok(Gpu {
            instance,
            adapter,
            device,
            queue,
            summary,
        })
    }

    /// The adapter in use, for `-v`.
    pub fn summary(&self) -> &AdapterSummary {
        &self.summary
    }

    /// True when the device can write timestamps in compute passes.
    pub fn has_timestamps(&self) -> bool {
        self.device
            .features()
            .contains(wgpu::Features::TIMESTAMP_QUERY)
    }

    /// The device's limits (the adapter's own).
    pub fn limits(&self) -> wgpu::Limits {
        self.device.limits()
    }

    /// Run `f` inside validation, out-of-memory and internal error scopes;
    /// the first error caught becomes `GpuError::Wgpu` naming `what`.
    pub fn scoped<T>(&self, what: &str, f: impl FnOnce(&wgpu::Device) -> T) -> Result<T, GpuError> {
        self.device.push_error_scope(wgpu::ErrorFilter::Internal);
        self.device.push_error_scope(wgpu::ErrorFilter::OutOfMemory);
        self.device.push_error_scope(wgpu::ErrorFilter::Validation);
        let value = f(&self.device);
        let mut first = None;
        for _ in 0..3 {
            if let Some(e) = pollster::block_on(self.device.pop_error_scope()) {
                first.get_or_insert(e);
            }
        }
        match first {
            None => Ok(value),
            Some(e) => Err(GpuError::Wgpu {
                what: what.to_string(),
                message: e.to_string(),
            }),
        }
    }

    /// Check that a storage binding of `size` bytes fits the device limits.
    pub fn check_storage_size(&self, what: &str, size: u64) -> Result<(), GpuError> {
        let l = self.limits();
        let limit = u64::from(l.max_storage_buffer_binding_size).min(l.max_buffer_size);
        if size > limit {
            return Err(GpuError::TooLarge {
                what: what.to_string(),
                size,
                limit,
            });
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hardware_kinds() {
        assert!(is_hardware(wgpu::DeviceType::DiscreteGpu));
        assert!(is_hardware(wgpu::DeviceType::IntegratedGpu));
        assert!(is_hardware(wgpu::DeviceType::VirtualGpu));
        assert!(!is_hardware(wgpu::DeviceType::Cpu));
        assert!(!is_hardware(wgpu::DeviceType::Other));
    }

    #[test]
    fn ranking_puts_hardware_before_cpu() {
        use wgpu::DeviceType::*;
        let mut kinds = vec![Other, Cpu, VirtualGpu, IntegratedGpu, DiscreteGpu];
        kinds.sort_by_key(|&t| rank(t));
        assert_eq!(
            kinds,
            vec![DiscreteGpu, IntegratedGpu, VirtualGpu, Cpu, Other]
        );
    }

    #[test]
    fn summary_display_names_backend_and_kind() {
        let s = AdapterSummary {
            name: "llvmpipe".into(),
            backend: wgpu::Backend::Vulkan,
            device_type: wgpu::DeviceType::Cpu,
            driver: "llvmpipe".into(),
            driver_info: "Mesa 1".into(),
        };
        let text = s.to_string();
        assert!(text.contains("llvmpipe (Vulkan, Cpu"), "{text}");
        assert!(text.contains("Mesa 1"), "{text}");
    }
}
