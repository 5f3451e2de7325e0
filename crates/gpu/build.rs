//! The shader build step:
//!
//! 1. every kernel `shaders/*.wgsl` has its `#import`s of the shared
//!    modules `shaders/shared/**/*.wgsl` expanded (`src/imports.rs`);
//! 2. each expansion is parsed and validated by naga (`src/validate_wgsl.rs`)
//!    and written to `$OUT_DIR/shaders/<stem>.wgsl`, which the shader
//!    registry serves (`$OUT_DIR/shaders.rs`, included by `src/shaders.rs`);
//! 3. the constants and host-shared struct layouts are stated as facts for
//!    the crates that own their Rust twins (`src/twins.rs`), generated into
//!    `$OUT_DIR/twin_facts.rs` with the `wgsl_twins!` macro that checks them.
//!
//! Any failure (invalid WGSL, a missing module, a shader without a twin
//! header, an unannotated host-shared struct) fails the build, naming the
//! file and line. A new shader file is picked up automatically: cargo reruns
//! this script when a shader directory or any shader in it changes.

#[path = "src/imports.rs"]
#[allow(dead_code)]
mod imports;
#[path = "src/twins.rs"]
#[allow(dead_code)]
mod twins;
#[path = "src/validate_wgsl.rs"]
#[allow(dead_code)]
mod validate_wgsl;

use std::fmt::Write as _;
use std::path::Path;

fn main() {
    if let Err(msg) = run() {
        eprintln!("error: {msg}");
        std::process::exit(1);
    }
}

fn run() -> Result<(), String> {
    let manifest = std::env::var("CARGO_MANIFEST_DIR").map_err(|e| e.to_string())?;
    let root = Path::new(&manifest).join("../..");
    let root = root
        .canonicalize()
        .map_err(|e| format!("workspace root {}: {e}", root.display()))?;
    let dir = root.join("shaders");
    for f in ["imports", "twins", "validate_wgsl"] {
        println!("cargo:rerun-if-changed=src/{f}.rs");
    }
    println!("cargo:rerun-if-changed={}", dir.display());
    let set = match twins::extract(&dir, &root) {
        Ok(set) => set,
        Err(errors) => {
            // Rerun when any shader changes, even after a failure.
            rerun_on_all(&dir);
            return Err(format!(
                "{} problem(s) in {}:\n{}",
                errors.len(),
                dir.display(),
                errors.join("\n")
            ));
        }
    };
    for d in &set.dirs {
        println!("cargo:rerun-if-changed={}", d.display());
    }
    for f in &set.files {
        println!("cargo:rerun-if-changed={}", f.display());
    }

    let out_dir = std::env::var("OUT_DIR").map_err(|e| e.to_string())?;
    let out_dir = Path::new(&out_dir);
    let expanded_dir = out_dir.join("shaders");
    std::fs::create_dir_all(&expanded_dir)
        .map_err(|e| format!("{}: {e}", expanded_dir.display()))?;
    let mut out = String::new();
    let mut all = String::from(
        "/// Every kernel in `shaders/`, sorted by file name.\npub const ALL: &[Shader] = &[\n",
    );
    let mut names = std::collections::BTreeSet::new();
    for (stem, e) in &set.kernels {
        let name = validate_wgsl::const_name(stem).ok_or_else(|| {
            format!(
                "shaders/{stem}.wgsl: shader file names may only hold ASCII letters, digits, '_' \
                 and '-'"
            )
        })?;
        if !names.insert(name.clone()) {
            return Err(format!(
                "shaders/{stem}.wgsl: two shader files map to the constant {name}"
            ));
        }
        let target = expanded_dir.join(format!("{stem}.wgsl"));
        std::fs::write(&target, &e.source).map_err(|err| format!("{}: {err}", target.display()))?;
        let imports = if e.modules.is_empty() {
            String::new()
        } else {
            format!(" with its imports ({})", e.modules.join(", "))
        };
        writeln!(
            out,
            "/// `shaders/{stem}.wgsl`{imports}, validated by naga at build time."
        )
        .unwrap();
        writeln!(
            out,
            "pub const {name}: &str = include_str!({:?});",
            target.display().to_string()
        )
        .unwrap();
        writeln!(all, "    Shader {{ name: {stem:?}, source: {name} }},").unwrap();
    }
    all.push_str("];\n");
    out.push_str(&all);
    let target = out_dir.join("shaders.rs");
    std::fs::write(&target, out).map_err(|e| format!("{}: {e}", target.display()))?;
    let target = out_dir.join("twin_facts.rs");
    std::fs::write(&target, twins::generate(&set))
        .map_err(|e| format!("{}: {e}", target.display()))?;
    Ok(())
}

/// rerun-if-changed for every directory and file under `dir`.
fn rerun_on_all(dir: &Path) {
    let Ok(rd) = std::fs::read_dir(dir) else {
        return;
    };
    for e in rd.flatten() {
        let p = e.path();
        println!("cargo:rerun-if-changed={}", p.display());
        if p.is_dir() {
            rerun_on_all(&p);
        }
    }
}
