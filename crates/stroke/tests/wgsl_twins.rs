//! The WGSL kernels and their Rust twins cannot drift (issue 12): every
//! shared constant and host-shared struct layout is checked when this crate
//! is built (`strokex_gpu::wgsl_twins!(strokex_stroke)` in `lib.rs`). These
//! tests run the same check (`strokex_gpu::twins::disagreement`, which the
//! build evaluates in a `const` item) on deliberately altered copies of the
//! shaders, and on an altered copy of the Rust side, and show that each
//! one-sided change is caught.

use std::path::{Path, PathBuf};

use strokex_gpu::twin_facts::FACTS_STROKEX_STROKE;
use strokex_gpu::twins::{disagreement, extract, Disagreement, Fact, Measured};
use strokex_stroke::WGSL_TWINS;

fn root() -> PathBuf {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../..")).to_path_buf()
}

fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for e in std::fs::read_dir(from).unwrap() {
        let p = e.unwrap().path();
        let t = to.join(p.file_name().unwrap());
        if p.is_dir() {
            copy_dir(&p, &t);
        } else {
            std::fs::copy(&p, &t).unwrap();
        }
    }
}

/// A copy of `shaders/` with `file`'s text `from` replaced by `to` (which
/// must occur), extracted; the copy is removed afterwards.
fn altered(tag: &str, file: &str, from: &str, to: &str) -> Result<Vec<Fact>, Vec<String>> {
    let dir = std::env::temp_dir().join(format!("strokex-twins-{}-{tag}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    copy_dir(&root().join("shaders"), &dir);
    let path = dir.join(file);
    let text = std::fs::read_to_string(&path).unwrap();
    assert!(text.contains(from), "{file} has no {from:?}");
    std::fs::write(&path, text.replacen(from, to, 1)).unwrap();
    let set = extract(&dir, &root());
    let _ = std::fs::remove_dir_all(&dir);
    set.map(|s| s.facts["strokex_stroke"].iter().map(|f| f.leak()).collect())
}

#[test]
fn the_shaders_as_they_are_agree_with_the_rust_side() {
    let set = extract(&root().join("shaders"), &root()).unwrap_or_else(|e| panic!("{e:?}"));
    let now: Vec<Fact> = set.facts["strokex_stroke"]
        .iter()
        .map(|f| f.leak())
        .collect();
    // The build saw the same facts...
    assert_eq!(now.as_slice(), FACTS_STROKEX_STROKE);
    // ...and the Rust side agrees with them.
    assert_eq!(disagreement(&now, WGSL_TWINS), None);
    // The check covers the kernels' constants and layouts.
    for key in [
        "shared/euler/cubic.wgsl const MAX_DEPTH",
        "shared/euler/hermite.wgsl const K1_COEFFS[9]",
        "shared/euler/flatten.wgsl const FLATTEN_SAFETY",
        "shared/soup.wgsl struct Line.p1 offset",
        "shared/tag.wgsl struct TagMonoid size",
        "flatten.wgsl struct Config.tol offset",
        "pathtag_scan.wgsl const WG",
    ] {
        assert!(now.iter().any(|f| f.key == key), "no fact {key}");
    }
    assert!(now.len() > 80, "{} facts", now.len());
}

fn differs_at(r: Result<Vec<Fact>, Vec<String>>) -> String {
    let facts = r.unwrap_or_else(|e| panic!("{e:?}"));
    match disagreement(&facts, WGSL_TWINS) {
        Some(Disagreement::Differs { fact, .. }) => fact.key.to_string(),
        other => panic!("expected a difference, got {other:?}"),
    }
}

#[test]
fn a_constant_changed_in_wgsl_only_fails() {
    let r = altered(
        "depth",
        "shared/euler/cubic.wgsl",
        "const MAX_DEPTH: u32 = 16u;",
        "const MAX_DEPTH: u32 = 17u;",
    );
    assert_eq!(differs_at(r), "shared/euler/cubic.wgsl const MAX_DEPTH");
    // One ulp of an f32 is a difference too.
    let r = altered(
        "safety",
        "shared/euler/flatten.wgsl",
        "const FLATTEN_SAFETY: f32 = 1.2;",
        "const FLATTEN_SAFETY: f32 = 1.2000002;",
    );
    assert_eq!(
        differs_at(r),
        "shared/euler/flatten.wgsl const FLATTEN_SAFETY"
    );
    // An element of a coefficient table.
    let r = altered(
        "k1",
        "shared/euler/hermite.wgsl",
        "5.7427343e-7",
        "5.7427400e-7",
    );
    assert_eq!(
        differs_at(r),
        "shared/euler/hermite.wgsl const K1_COEFFS[9]"
    );
}

#[test]
fn a_struct_changed_in_wgsl_only_fails() {
    // Two fields swapped: still valid WGSL, but not Rust's layout.
    let r = altered(
        "swap",
        "shared/soup.wgsl",
        "    p0: array<f32, 2>,\n    p1: array<f32, 2>,",
        "    p1: array<f32, 2>,\n    p0: array<f32, 2>,",
    );
    assert_eq!(differs_at(r), "shared/soup.wgsl struct Line.p1 offset");
    // A field renamed: the Rust struct has no such field.
    let r = altered(
        "rename",
        "flatten.wgsl",
        "    reserved: u32,\n}",
        "    spare: u32,\n}",
    )
    .unwrap();
    assert!(matches!(
        disagreement(&r, WGSL_TWINS),
        Some(Disagreement::NoRustTwin(f)) if f.key == "flatten.wgsl struct Style.spare offset"
    ));
    // A host-bound struct without a twin is a build error by itself.
    let err = altered(
        "unannotated",
        "flatten.wgsl",
        "// rust: crate::gpu::flatten::Config\n",
        "",
    )
    .unwrap_err();
    assert!(
        err.iter()
            .any(|e| e.contains("struct Config is bound to the host")),
        "{err:?}"
    );
}

#[test]
fn a_new_constant_needs_a_twin() {
    let r = altered(
        "new",
        "shared/euler/density.wgsl",
        "const X3: f32 = 2.1;",
        "const X3: f32 = 2.1;\nconst X4: f32 = 3.0;",
    )
    .unwrap();
    assert!(matches!(
        disagreement(&r, WGSL_TWINS),
        Some(Disagreement::NoRustTwin(f)) if f.key == "shared/euler/density.wgsl const X4"
    ));
    // In a file without a Rust twin, it must say where its twin is.
    let err = altered("untwinned", "shared/math.wgsl", "// rust: f32::EPSILON", "").unwrap_err();
    assert!(
        err.iter()
            .any(|e| e.contains("const F32_EPSILON has no Rust twin")),
        "{err:?}"
    );
}

#[test]
fn a_constant_changed_in_rust_only_fails() {
    let facts = FACTS_STROKEX_STROKE;
    for key in [
        "shared/euler/cubic.wgsl const DERIV_EPS",
        "shared/soup.wgsl struct Line size",
    ] {
        let mut rust: Vec<Measured> = WGSL_TWINS.to_vec();
        let m = rust.iter_mut().find(|m| m.key == key).unwrap();
        m.value = if m.value.fract() == 0.0 {
            m.value + 1.0
        } else {
            f64::from(m.value as f32 * (1.0 + f32::EPSILON))
        };
        match disagreement(facts, &rust) {
            Some(Disagreement::Differs { fact, .. }) => assert_eq!(fact.key, key),
            other => panic!("{key}: {other:?}"),
        }
    }
}
