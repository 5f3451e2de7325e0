//! WGSL validation shared by `build.rs` (which fails the build on any invalid
//! shader in `shaders/`, after the `#import` step of [`crate::imports`]) and
//! this crate's tests (which check that an invalid shader really is
//! rejected).
//!
//! Shaders are validated with naga's WGSL front end and its full validator
//! (`ValidationFlags::all()`) against `Capabilities::default()`, the baseline
//! every WebGPU device has. A shader that needs more (subgroups, f16, ...)
//! must add the capability here *and* request the matching `wgpu::Features`
//! in `Gpu::new`, so that build-time validation never accepts a shader the
//! device would reject.

use std::path::Path;

use crate::imports::Expanded;

/// The naga capabilities shaders may use. See the module docs.
pub fn capabilities() -> naga::valid::Capabilities {
    naga::valid::Capabilities::default()
}

/// Parse and validate one WGSL source. The error is naga's own diagnostic,
/// rendered against the source with the file name, ready to print.
pub fn validate_wgsl(path: &Path, source: &str) -> Result<(), String> {
    let shown = path.display().to_string();
    let module = naga::front::wgsl::parse_str(source)
        .map_err(|e| e.emit_to_string_with_path(source, &shown))?;
    naga::valid::Validator::new(naga::valid::ValidationFlags::all(), capabilities())
        .validate(&module)
        .map_err(|e| e.emit_to_string_with_path(source, &shown))?;
    Ok(())
}

/// Parse and validate an expanded kernel, returning naga's module (for
/// [`crate::twins`]). A diagnostic is rendered against the expansion and
/// names the file and line its first span comes from.
pub fn parse_and_validate(e: &Expanded, shown: &str) -> Result<naga::Module, String> {
    let label = format!("{shown} (imports expanded)");
    let source = &e.source;
    let at = |loc: Option<naga::SourceLocation>| {
        loc.and_then(|l| e.locate(l.line_number as usize))
            .map(|(f, n)| format!("\n  (the expanded line is {f}:{n})"))
            .unwrap_or_default()
    };
    let module = naga::front::wgsl::parse_str(source).map_err(|err| {
        format!(
            "{}{}",
            err.emit_to_string_with_path(source, &label),
            at(err.location(source))
        )
    })?;
    naga::valid::Validator::new(naga::valid::ValidationFlags::all(), capabilities())
        .validate(&module)
        .map_err(|err| {
            format!(
                "{}{}",
                err.emit_to_string_with_path(source, &label),
                at(err.location(source))
            )
        })?;
    Ok(module)
}

/// The Rust constant name for a shader file stem: `pathtag_scan` ->
/// `PATHTAG_SCAN`. `None` when the stem cannot make an identifier (empty, or
/// characters other than ASCII letters, digits, `_` and `-`).
pub fn const_name(stem: &str) -> Option<String> {
    if stem.is_empty()
        || !stem
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
    {
        return None;
    }
    let mut name: String = stem
        .chars()
        .map(|c| {
            if c == '-' {
                '_'
            } else {
                c.to_ascii_uppercase()
            }
        })
        .collect();
    if name.starts_with(|c: char| c.is_ascii_digit()) {
        name.insert(0, '_');
    }
    Some(name)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn syntax_error_is_reported_with_file_name() {
        let err = validate_wgsl(Path::new("broken.wgsl"), "fn main( {").unwrap_err();
        assert!(err.contains("broken.wgsl"), "{err}");
    }

    /// Parses but fails validation: a u32 is returned from an f32 function.
    #[test]
    fn type_error_is_rejected_by_the_validator() {
        let src = "fn f() -> f32 { return 1u; }";
        let err = validate_wgsl(Path::new("types.wgsl"), src).unwrap_err();
        assert!(err.contains("types.wgsl"), "{err}");
    }

    /// f16 needs a capability the baseline does not grant.
    #[test]
    fn capabilities_beyond_baseline_are_rejected() {
        let src = "enable f16;\nfn f() -> f16 { return 1.0h; }";
        assert!(validate_wgsl(Path::new("f16.wgsl"), src).is_err());
    }

    #[test]
    fn valid_compute_shader_passes() {
        let src =
            "@compute @workgroup_size(64) fn main(@builtin(global_invocation_id) g: vec3<u32>) {}";
        validate_wgsl(Path::new("ok.wgsl"), src).unwrap();
    }

    #[test]
    fn const_names() {
        assert_eq!(const_name("smoke").as_deref(), Some("SMOKE"));
        assert_eq!(const_name("pathtag-scan").as_deref(), Some("PATHTAG_SCAN"));
        assert_eq!(const_name("2d").as_deref(), Some("_2D"));
        assert_eq!(const_name(""), None);
        assert_eq!(const_name("a b"), None);
        assert_eq!(const_name("é"), None);
    }
}
