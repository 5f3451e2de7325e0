//! The shader registry: every kernel `shaders/*.wgsl`, with the shared
//! modules it `#import`s from `shaders/shared/` expanded in
//! ([`crate::imports`]), embedded with `include_str!`.
//!
//! `build.rs` generates one constant per kernel (`shaders/smoke.wgsl` becomes
//! [`SMOKE`], `shaders/pathtag-scan.wgsl` would become `PATHTAG_SCAN`) and the
//! list [`ALL`]. Each expanded source was parsed and validated by naga when
//! this crate was built (see `src/validate_wgsl.rs` for the capabilities
//! allowed), so a shader that reaches the device is at least valid WGSL.

/// One embedded shader.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shader {
    /// File stem, e.g. `"smoke"`.
    pub name: &'static str,
    /// WGSL source.
    pub source: &'static str,
}

include!(concat!(env!("OUT_DIR"), "/shaders.rs"));

/// Compiles an embedded WGSL source (one of this module's constants) on
/// `device`, labelled `label`. Every GPU stage compiles its shaders here.
pub fn module(device: &wgpu::Device, label: &str, source: &str) -> wgpu::ShaderModule {
    device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some(label),
        source: wgpu::ShaderSource::Wgsl(source.into()),
    })
}

/// Look a shader up by file stem.
pub fn get(name: &str) -> Option<&'static Shader> {
    ALL.iter().find(|s| s.name == name)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn smoke_is_registered() {
        let s = get("smoke").expect("smoke shader registered");
        assert_eq!(s.source, SMOKE);
        assert!(SMOKE.contains("@compute"));
        assert!(get("no-such-shader").is_none());
    }

    /// The registry holds exactly the kernels now in `shaders/` (not the
    /// modules of `shaders/shared/`): a shader added after the last build
    /// would be missing until cargo reruns build.rs, which the
    /// rerun-if-changed on the directory guarantees.
    #[test]
    fn registry_matches_directory() {
        let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../shaders");
        let mut on_disk: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .filter_map(|e| e.ok())
            .map(|e| e.path())
            .filter(|p| p.extension().is_some_and(|x| x == "wgsl"))
            .map(|p| p.file_stem().unwrap().to_string_lossy().into_owned())
            .collect();
        on_disk.sort();
        let registered: Vec<String> = ALL.iter().map(|s| s.name.to_string()).collect();
        assert_eq!(registered, on_disk);
    }

    /// Every registered shader validates again here (the same check build.rs
    /// ran), and the sources are the expansions of the files' current
    /// contents, without an `#import` line left.
    #[test]
    fn every_shader_validates() {
        let root = std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."));
        let set = crate::twins::extract(&root.join("shaders"), root)
            .unwrap_or_else(|e| panic!("{}", e.join("\n")));
        assert_eq!(set.kernels.len(), ALL.len());
        for (s, (stem, e)) in ALL.iter().zip(&set.kernels) {
            assert_eq!(s.name, stem);
            assert_eq!(
                e.source, s.source,
                "shaders/{stem}.wgsl changed since the build"
            );
            assert!(!s
                .source
                .lines()
                .any(|l| crate::imports::import_of(l).is_some()));
            crate::validate_wgsl::validate_wgsl(std::path::Path::new(stem), s.source)
                .unwrap_or_else(|e| panic!("{e}"));
        }
    }
}
