//! Validates every `shaders/*.wgsl` with naga at build time and generates the
//! shader registry (`$OUT_DIR/shaders.rs`, included by `src/shaders.rs`).
//!
//! A new shader file is picked up automatically: cargo reruns this script
//! when the `shaders/` directory or any shader in it changes.

#[path = "src/validate_wgsl.rs"]
mod validate_wgsl;

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

fn main() {
    if let Err(msg) = run() {
        eprintln!("error: {msg}");
        std::process::exit(1);
    }
}

fn run() -> Result<(), String> {
    let manifest = std::env::var("CARGO_MANIFEST_DIR").map_err(|e| e.to_string())?;
    let dir = Path::new(&manifest).join("../../shaders");
    let dir = dir
        .canonicalize()
        .map_err(|e| format!("shader directory {}: {e}", dir.display()))?;
    println!("cargo:rerun-if-changed={}", dir.display());
    println!("cargo:rerun-if-changed=src/validate_wgsl.rs");

    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .map_err(|e| format!("{}: {e}", dir.display()))?
        .filter_map(|entry| entry.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "wgsl"))
        .collect();
    files.sort();

    let mut out = String::new();
    let mut all = String::from(
        "/// Every shader in `shaders/`, sorted by file name.\npub const ALL: &[Shader] = &[\n",
    );
    let mut failures = Vec::new();
    let mut names = std::collections::BTreeSet::new();
    for path in &files {
        println!("cargo:rerun-if-changed={}", path.display());
        let stem = path
            .file_stem()
            .and_then(|s| s.to_str())
            .ok_or_else(|| format!("{}: file name is not UTF-8", path.display()))?;
        let name = validate_wgsl::const_name(stem).ok_or_else(|| {
            format!(
                "{}: shader file names may only hold ASCII letters, digits, '_' and '-'",
                path.display()
            )
        })?;
        if !names.insert(name.clone()) {
            return Err(format!(
                "{}: two shader files map to the constant {name}",
                path.display()
            ));
        }
        let source =
            std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
        if let Err(diag) = validate_wgsl::validate_wgsl(path, &source) {
            failures.push(diag);
            continue;
        }
        let abs = path.display().to_string();
        writeln!(
            out,
            "/// `shaders/{stem}.wgsl`, validated by naga at build time."
        )
        .unwrap();
        writeln!(out, "pub const {name}: &str = include_str!({abs:?});").unwrap();
        writeln!(all, "    Shader {{ name: {stem:?}, source: {name} }},").unwrap();
    }
    all.push_str("];\n");
    if !failures.is_empty() {
        return Err(format!(
            "{} invalid WGSL shader(s) in {}:\n{}",
            failures.len(),
            dir.display(),
            failures.join("\n")
        ));
    }
    out.push_str(&all);
    let out_dir = std::env::var("OUT_DIR").map_err(|e| e.to_string())?;
    let target = Path::new(&out_dir).join("shaders.rs");
    std::fs::write(&target, out).map_err(|e| format!("{}: {e}", target.display()))?;
    Ok(())
}
