//! Twins that cannot drift: every `const` and every host-shared struct
//! layout of the WGSL shaders is checked against its Rust twin when the
//! crate that owns the Rust side is compiled, so a change on one side only
//! is a build error.
//!
//! # How
//!
//! `build.rs` parses every expanded kernel with naga (which evaluates the
//! `const` expressions and lays out the structs by the WGSL rules) and
//! states each fact the WGSL side relies on as a [`Fact`]: a key, the WGSL
//! value and the Rust expression that must have it. Per checking crate it
//! generates a macro arm of `strokex_gpu::wgsl_twins!`; the crate invokes
//! it once (`strokex_gpu::wgsl_twins!(strokex_stroke);`), which measures
//! the Rust side ([`Measured`]: the constant's value, `size_of`,
//! `offset_of!`, [`field_size`]) and compares the two lists in a `const`
//! item ([`assert_agree`]): a difference stops the build with the fact's
//! message, and an item that only one side has fails to resolve.
//!
//! # Annotations (WGSL comments)
//!
//! * Every shader file names its Rust twin: `// twin: crates/stroke/src/euler/cubic.rs`,
//!   a file of the same stem (checked), or `// twin: - (why none)`;
//!   `, checked in strokex-stroke` names the checking crate when it is not
//!   the twin's own (a crate below `strokex-gpu` cannot check).
//! * A module-scope `const NAME` is the twin of `NAME` in the twin file's
//!   module unless the comment on its line, or the comment lines right
//!   above it, say `rust: <expression>` (another name or crate) or
//!   `wgsl-only` (with the reason). Consts must be typed (`: u32`, `: f32`,
//!   arrays of them), so that WGSL's value is the one naga gives the GPU.
//! * A struct is checked when annotated `rust: <type>` (its size, and the
//!   offset and size of every field not named `_...`, which the Rust struct
//!   must have under the same name) or `rust-size: <expression>` (size
//!   only). A struct bound to the host (reachable from a uniform or storage
//!   binding) without either, or `wgsl-only`, is a build error.
//!
//! Everything naga-free here (the fact types and the `const fn` checks) is
//! what the checking crates use; [`extract`] and [`generate`] are the build
//! step, also run by the tests on altered copies of the shaders
//! (`crates/stroke/tests/wgsl_twins.rs`).
//!
//! A disagreement stops compilation:
//!
//! ```compile_fail
//! use strokex_gpu::twins::{assert_agree, Fact, Measured};
//! const WGSL: &[Fact] = &[Fact { key: "k.wgsl const N", value: 16.0, msg: "N differs" }];
//! const RUST: &[Measured] = &[Measured { key: "k.wgsl const N", value: 17.0 }];
//! const _: () = assert_agree(WGSL, RUST);
//! ```
//!
//! and agreement compiles:
//!
//! ```
//! use strokex_gpu::twins::{assert_agree, Fact, Measured};
//! const WGSL: &[Fact] = &[Fact { key: "k.wgsl const N", value: 16.0, msg: "N differs" }];
//! const RUST: &[Measured] = &[Measured { key: "k.wgsl const N", value: 16.0 }];
//! const _: () = assert_agree(WGSL, RUST);
//! ```

use std::collections::{BTreeMap, BTreeSet};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use crate::imports::{expand, Expanded, SourceFile};

/// A fact of the WGSL side: `key` names it (`"shared/euler/cubic.wgsl const
/// MAX_DEPTH"`, `"... struct Line size"`, `"... struct Line.p0 offset"`),
/// `value` is naga's value, `msg` the build error when the Rust twin
/// differs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Fact {
    pub key: &'static str,
    pub value: f64,
    pub msg: &'static str,
}

/// The Rust side of a [`Fact`] with the same key, measured in the checking
/// crate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Measured {
    pub key: &'static str,
    pub value: f64,
}

/// How the two sides disagree.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Disagreement {
    /// Both sides have the item, with different values.
    Differs { fact: Fact, rust: f64 },
    /// The WGSL side has an item the Rust side does not measure.
    NoRustTwin(Fact),
    /// The Rust side measures an item the WGSL side no longer has.
    NoWgslTwin(Measured),
}

/// `size_of` the field that `project` borrows: `field_size(|s: &Line| &s.p0)`.
pub const fn field_size<T, R>(_project: fn(&T) -> &R) -> usize {
    core::mem::size_of::<R>()
}

const fn str_eq(a: &str, b: &str) -> bool {
    let (a, b) = (a.as_bytes(), b.as_bytes());
    if a.len() != b.len() {
        return false;
    }
    let mut i = 0;
    while i < a.len() {
        if a[i] != b[i] {
            return false;
        }
        i += 1;
    }
    true
}

/// The Rust measurement with `key`: index `hint` first (the generated lists
/// are in the same order), then a search.
const fn find(rust: &[Measured], key: &str, hint: usize) -> Option<usize> {
    if hint < rust.len() && str_eq(rust[hint].key, key) {
        return Some(hint);
    }
    let mut j = 0;
    while j < rust.len() {
        if str_eq(rust[j].key, key) {
            return Some(j);
        }
        j += 1;
    }
    None
}

const fn find_fact(wgsl: &[Fact], key: &str, hint: usize) -> bool {
    if hint < wgsl.len() && str_eq(wgsl[hint].key, key) {
        return true;
    }
    let mut j = 0;
    while j < wgsl.len() {
        if str_eq(wgsl[j].key, key) {
            return true;
        }
        j += 1;
    }
    false
}

/// The first disagreement between the WGSL facts and the Rust
/// measurements, `None` when they agree (values compared exactly).
pub const fn disagreement(wgsl: &[Fact], rust: &[Measured]) -> Option<Disagreement> {
    let mut i = 0;
    while i < wgsl.len() {
        let f = wgsl[i];
        match find(rust, f.key, i) {
            None => return Some(Disagreement::NoRustTwin(f)),
            Some(j) => {
                // `!=` on f64 is exact; both sides are f64 images of f32,
                // u32 or usize values.
                if rust[j].value != f.value {
                    return Some(Disagreement::Differs {
                        fact: f,
                        rust: rust[j].value,
                    });
                }
            }
        }
        i += 1;
    }
    let mut j = 0;
    while j < rust.len() {
        if !find_fact(wgsl, rust[j].key, j) {
            return Some(Disagreement::NoWgslTwin(rust[j]));
        }
        j += 1;
    }
    None
}

/// Panics (a build error in a `const` item) at the first disagreement.
pub const fn assert_agree(wgsl: &[Fact], rust: &[Measured]) {
    match disagreement(wgsl, rust) {
        None => {}
        Some(Disagreement::Differs { fact, .. }) | Some(Disagreement::NoRustTwin(fact)) => {
            panic!("{}", fact.msg)
        }
        Some(Disagreement::NoWgslTwin(m)) => panic!("{}", m.key),
    }
}

// ---------------------------------------------------------------------------
// The build step (naga).

/// A [`Fact`] being built: its Rust measurement is the expression `measure`
/// (code in the checking crate, giving an `f64`).
#[derive(Clone, Debug, PartialEq)]
pub struct OwnedFact {
    pub key: String,
    pub value: f64,
    pub msg: String,
    pub measure: String,
}

impl OwnedFact {
    /// As a [`Fact`] (leaks the strings: for tests of altered shaders).
    pub fn leak(&self) -> Fact {
        Fact {
            key: Box::leak(self.key.clone().into_boxed_str()),
            value: self.value,
            msg: Box::leak(self.msg.clone().into_boxed_str()),
        }
    }
}

/// The shaders of one `shaders/` directory, expanded and checked.
#[derive(Clone, Debug, Default)]
pub struct ShaderSet {
    /// Kernel stems (`flatten`) with their expansions, sorted.
    pub kernels: Vec<(String, Expanded)>,
    /// Every shader file read (kernels and modules), for rerun-if-changed.
    pub files: Vec<PathBuf>,
    /// Directories read, for rerun-if-changed.
    pub dirs: Vec<PathBuf>,
    /// The facts, by checking crate (`strokex_stroke`).
    pub facts: BTreeMap<String, Vec<OwnedFact>>,
}

/// What a comment says about the declaration it belongs to.
#[derive(Clone, Debug, PartialEq, Eq)]
enum Annot {
    None,
    Rust(String),
    RustSize(String),
    WgslOnly,
}

fn annot_of_comment(text: &str) -> Annot {
    let t = text.trim();
    if let Some(r) = t.strip_prefix("rust-size:") {
        Annot::RustSize(r.trim().to_string())
    } else if let Some(r) = t.strip_prefix("rust:") {
        Annot::Rust(r.trim().to_string())
    } else if t.starts_with("wgsl-only") {
        Annot::WgslOnly
    } else {
        Annot::None
    }
}

/// The annotation of the declaration on line `i`: its trailing comment,
/// else the comment lines right above it.
fn annotation(lines: &[&str], i: usize) -> Annot {
    if let Some(pos) = lines[i].find("//") {
        let a = annot_of_comment(&lines[i][pos + 2..]);
        if a != Annot::None {
            return a;
        }
    }
    let mut k = i;
    while k > 0 {
        k -= 1;
        let Some(c) = lines[k].trim().strip_prefix("//") else {
            break;
        };
        let a = annot_of_comment(c);
        if a != Annot::None {
            return a;
        }
    }
    Annot::None
}

/// A shader file's `// twin:` header.
#[derive(Clone, Debug, PartialEq, Eq)]
struct Twin {
    /// The Rust file, relative to the workspace root (`None` for `-`).
    file: Option<String>,
    /// The crate whose build checks this file's facts (`strokex_stroke`).
    checker: Option<String>,
}

fn twin_header(f: &SourceFile) -> Result<Twin, String> {
    let Some(line) = f
        .text
        .lines()
        .find_map(|l| l.trim().strip_prefix("// twin:"))
    else {
        return Err(format!(
            "{}: no `// twin: <Rust file>` (or `// twin: - (why)`) line",
            f.shown
        ));
    };
    let (left, checker) = match line.split_once(", checked in ") {
        Some((l, c)) => (l, Some(c.trim().replace('-', "_"))),
        None => (line, None),
    };
    let left = left.trim();
    let file = if left.starts_with('-') {
        None
    } else {
        left.split_whitespace().next().map(str::to_string)
    };
    Ok(Twin { file, checker })
}

/// Crate ident (`strokex_stroke`) and module path (`euler::cubic`) of a
/// Rust file `crates/<dir>/src/<path>.rs` of the workspace at `root`.
fn rust_module(root: &Path, file: &str) -> Result<(String, String), String> {
    let rest = file
        .strip_prefix("crates/")
        .ok_or_else(|| format!("twin {file}: not under crates/"))?;
    let (dir, path) = rest
        .split_once("/src/")
        .ok_or_else(|| format!("twin {file}: not under crates/<crate>/src/"))?;
    let manifest = root.join("crates").join(dir).join("Cargo.toml");
    let toml = std::fs::read_to_string(&manifest)
        .map_err(|e| format!("twin {file}: {}: {e}", manifest.display()))?;
    let name = toml
        .lines()
        .find_map(|l| {
            let l = l.trim();
            let v = l.strip_prefix("name")?.trim_start().strip_prefix('=')?;
            Some(v.trim().trim_matches('"').to_string())
        })
        .ok_or_else(|| format!("{}: no package name", manifest.display()))?;
    let path = path
        .strip_suffix(".rs")
        .ok_or_else(|| format!("twin {file}: not a .rs file"))?;
    let module = match path {
        "lib" => String::new(),
        p => p.strip_suffix("/mod").unwrap_or(p).replace('/', "::"),
    };
    Ok((name.replace('-', "_"), module))
}

/// The top-level names a file declares at column 0: (line, kind, name).
fn declarations(text: &str) -> Vec<(usize, &'static str, String)> {
    let mut out = Vec::new();
    for (i, l) in text.lines().enumerate() {
        for kind in ["const", "struct"] {
            if let Some(rest) = l.strip_prefix(kind).and_then(|r| r.strip_prefix(' ')) {
                let name: String = rest
                    .chars()
                    .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
                    .collect();
                if !name.is_empty() {
                    out.push((i, kind, name));
                }
            }
        }
    }
    out
}

/// The scalar values of a const-evaluated expression (arrays flattened).
fn values(module: &naga::Module, e: naga::Handle<naga::Expression>) -> Result<Vec<f64>, String> {
    use naga::{Expression as E, Literal as L};
    match &module.global_expressions[e] {
        E::Literal(l) => Ok(vec![match *l {
            L::F32(v) => f64::from(v),
            L::F64(v) => v,
            L::U32(v) => f64::from(v),
            L::I32(v) => f64::from(v),
            L::Bool(b) => f64::from(u8::from(b)),
            L::AbstractInt(_) | L::AbstractFloat(_) => {
                return Err("untyped (abstract) value: give the const a type".into())
            }
            ref other => return Err(format!("unsupported literal {other:?}")),
        }]),
        E::Compose { components, .. } => {
            let mut v = Vec::new();
            for &c in components {
                v.extend(values(module, c)?);
            }
            Ok(v)
        }
        E::Constant(c) => values(module, module.constants[*c].init),
        other => Err(format!("not a constant value: {other:?}")),
    }
}

/// A value as a message shows it: an integer, or the shortest f32 (or f64)
/// that reads back exactly.
fn show(v: f64) -> String {
    if v.fract() == 0.0 && v.abs() < 1e15 {
        format!("{}", v as i64)
    } else if f64::from(v as f32) == v {
        format!("{:?}", v as f32)
    } else {
        format!("{v:?}")
    }
}

/// Struct types reachable from uniform and storage bindings.
fn host_structs(module: &naga::Module) -> BTreeSet<String> {
    fn walk(m: &naga::Module, ty: naga::Handle<naga::Type>, out: &mut BTreeSet<String>) {
        match &m.types[ty].inner {
            naga::TypeInner::Array { base, .. } | naga::TypeInner::BindingArray { base, .. } => {
                walk(m, *base, out)
            }
            naga::TypeInner::Struct { members, .. } => {
                if let Some(n) = &m.types[ty].name {
                    out.insert(n.clone());
                }
                for mem in members {
                    walk(m, mem.ty, out);
                }
            }
            _ => {}
        }
    }
    let mut out = BTreeSet::new();
    for (_, g) in module.global_variables.iter() {
        if matches!(
            g.space,
            naga::AddressSpace::Uniform | naga::AddressSpace::Storage { .. }
        ) {
            walk(module, g.ty, &mut out);
        }
    }
    out
}

/// Everything about the shaders in `shaders_dir` (kernels `*.wgsl`, modules
/// `shared/**/*.wgsl`), with twin files looked up under the workspace
/// `root`: expanded kernels, validated with naga, and the facts. Errors:
/// every problem found, each naming its file.
pub fn extract(shaders_dir: &Path, root: &Path) -> Result<ShaderSet, Vec<String>> {
    let mut set = ShaderSet::default();
    let mut errors = Vec::new();
    let mut kernels = BTreeMap::new();
    let mut modules = BTreeMap::new();
    if let Err(e) = read_dir(
        shaders_dir,
        shaders_dir,
        &mut set,
        &mut kernels,
        &mut modules,
    ) {
        return Err(vec![e]);
    }
    // Expand and validate every kernel; remember one naga module per file.
    let mut used = BTreeSet::new();
    let mut naga_of: BTreeMap<String, usize> = BTreeMap::new();
    let mut parsed: Vec<naga::Module> = Vec::new();
    for (stem, k) in &kernels {
        let e = match expand(k, &modules) {
            Ok(e) => e,
            Err(err) => {
                errors.push(err);
                continue;
            }
        };
        match crate::validate_wgsl::parse_and_validate(&e, &k.shown) {
            Ok(m) => {
                parsed.push(m);
                let ix = parsed.len() - 1;
                naga_of.entry(k.shown.clone()).or_insert(ix);
                for name in &e.modules {
                    naga_of.entry(modules[name].shown.clone()).or_insert(ix);
                    used.insert(name.clone());
                }
            }
            Err(err) => errors.push(err),
        }
        set.kernels.push((stem.clone(), e));
    }
    for (name, m) in &modules {
        if !used.contains(name) && errors.is_empty() {
            errors.push(format!("{}: imported by no kernel", m.shown));
        }
    }
    // Facts, file by file.
    let files: Vec<&SourceFile> = kernels.values().chain(modules.values()).collect();
    for f in files {
        let Some(&ix) = naga_of.get(&f.shown) else {
            continue;
        };
        if let Err(e) = file_facts(f, &parsed[ix], root, &mut set.facts) {
            errors.extend(e);
        }
    }
    if errors.is_empty() {
        Ok(set)
    } else {
        Err(errors)
    }
}

fn read_dir(
    base: &Path,
    dir: &Path,
    set: &mut ShaderSet,
    kernels: &mut BTreeMap<String, SourceFile>,
    modules: &mut BTreeMap<String, SourceFile>,
) -> Result<(), String> {
    set.dirs.push(dir.to_path_buf());
    let mut entries: Vec<PathBuf> = std::fs::read_dir(dir)
        .map_err(|e| format!("{}: {e}", dir.display()))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .collect();
    entries.sort();
    let shared = base.join("shared");
    for p in entries {
        if p.is_dir() {
            if p.starts_with(&shared) {
                read_dir(base, &p, set, kernels, modules)?;
            }
            continue;
        }
        if p.extension().is_none_or(|x| x != "wgsl") {
            continue;
        }
        let text = std::fs::read_to_string(&p).map_err(|e| format!("{}: {e}", p.display()))?;
        let rel = p
            .strip_prefix(base)
            .map_err(|e| e.to_string())?
            .to_string_lossy()
            .replace('\\', "/");
        let file = SourceFile {
            shown: format!("shaders/{rel}"),
            text,
        };
        set.files.push(p.clone());
        if let Some(name) = rel.strip_prefix("shared/") {
            let name = name.strip_suffix(".wgsl").unwrap_or(name).to_string();
            modules.insert(name, file);
        } else {
            let stem = rel.strip_suffix(".wgsl").unwrap_or(&rel).to_string();
            kernels.insert(stem, file);
        }
    }
    Ok(())
}

fn file_facts(
    f: &SourceFile,
    module: &naga::Module,
    root: &Path,
    out: &mut BTreeMap<String, Vec<OwnedFact>>,
) -> Result<(), Vec<String>> {
    let mut errors = Vec::new();
    let twin = twin_header(f).map_err(|e| vec![e])?;
    let stem = f
        .shown
        .rsplit('/')
        .next()
        .and_then(|n| n.strip_suffix(".wgsl"))
        .unwrap_or("");
    // The twin file exists and has the shader's stem; its module is the
    // default home of the consts.
    let mut default_mod = None;
    let mut checker = twin.checker.clone();
    if let Some(file) = &twin.file {
        if !root.join(file).is_file() {
            errors.push(format!("{}: twin {file} does not exist", f.shown));
        }
        let rust_stem = file
            .rsplit('/')
            .next()
            .and_then(|n| n.strip_suffix(".rs"))
            .unwrap_or("");
        if rust_stem != stem {
            errors.push(format!(
                "{}: its twin {file} must have the same name ({stem}.rs)",
                f.shown
            ));
        }
        match rust_module(root, file) {
            Ok((krate, module_path)) => {
                checker.get_or_insert(krate.clone());
                default_mod = Some((krate, module_path));
            }
            Err(e) => errors.push(format!("{}: {e}", f.shown)),
        }
    }
    let lines: Vec<&str> = f.text.lines().collect();
    let host = host_structs(module);
    let mut layouter = naga::proc::Layouter::default();
    if let Err(e) = layouter.update(module.to_ctx()) {
        return Err(vec![format!("{}: layout: {e}", f.shown)]);
    }
    let short = f.shown.strip_prefix("shaders/").unwrap_or(&f.shown);
    let mut facts = Vec::new();
    for (line, kind, name) in declarations(&f.text) {
        let at = format!("{}:{}", f.shown, line + 1);
        let annot = annotation(&lines, line);
        if kind == "const" {
            let rust = match annot {
                Annot::WgslOnly => continue,
                Annot::Rust(e) => e,
                Annot::RustSize(_) => {
                    errors.push(format!("{at}: rust-size: is for structs"));
                    continue;
                }
                Annot::None => match (&default_mod, &checker) {
                    (Some((krate, m)), Some(chk)) => {
                        let head = if krate == chk {
                            "crate".to_string()
                        } else {
                            krate.clone()
                        };
                        if m.is_empty() {
                            format!("{head}::{name}")
                        } else {
                            format!("{head}::{m}::{name}")
                        }
                    }
                    _ => {
                        errors.push(format!(
                            "{at}: const {name} has no Rust twin: annotate `rust: <expr>` or \
                             `wgsl-only`"
                        ));
                        continue;
                    }
                },
            };
            let Some(c) = module
                .constants
                .iter()
                .find(|(_, c)| c.name.as_deref() == Some(&name))
            else {
                errors.push(format!("{at}: naga has no const {name}"));
                continue;
            };
            let vals = match values(module, c.1.init) {
                Ok(v) => v,
                Err(e) => {
                    errors.push(format!("{at}: const {name}: {e}"));
                    continue;
                }
            };
            let array = matches!(module.types[c.1.ty].inner, naga::TypeInner::Array { .. });
            for (i, v) in vals.iter().enumerate() {
                let (key_name, expr) = if array {
                    (format!("{name}[{i}]"), format!("({rust})[{i}]"))
                } else {
                    (name.clone(), rust.clone())
                };
                facts.push(OwnedFact {
                    key: format!("{short} const {key_name}"),
                    value: *v,
                    msg: format!(
                        "WGSL const {key_name} = {} ({at}) differs from its Rust twin {expr}",
                        show(*v)
                    ),
                    measure: format!("({expr}) as f64"),
                });
            }
        } else {
            let Some((_, ty)) = module
                .types
                .iter()
                .find(|(_, t)| t.name.as_deref() == Some(&name))
            else {
                // Declared but never used: naga keeps no type for it.
                continue;
            };
            let naga::TypeInner::Struct { members, span } = &ty.inner else {
                continue;
            };
            match annot {
                Annot::WgslOnly => {}
                Annot::None => {
                    if host.contains(&name) {
                        errors.push(format!(
                            "{at}: struct {name} is bound to the host but names no Rust twin \
                             (`rust: <type>`, `rust-size: <expr>` or `wgsl-only`)"
                        ));
                    }
                }
                Annot::RustSize(e) => facts.push(OwnedFact {
                    key: format!("{short} struct {name} size"),
                    value: f64::from(*span),
                    msg: format!(
                        "WGSL struct {name} ({at}) is {span} bytes; its Rust twin {e} differs"
                    ),
                    measure: format!("({e}) as f64"),
                }),
                Annot::Rust(t) => {
                    facts.push(OwnedFact {
                        key: format!("{short} struct {name} size"),
                        value: f64::from(*span),
                        msg: format!(
                            "WGSL struct {name} ({at}) is {span} bytes; size_of::<{t}>() differs"
                        ),
                        measure: format!("::core::mem::size_of::<{t}>() as f64"),
                    });
                    for m in members {
                        let Some(field) = &m.name else { continue };
                        if field.starts_with('_') {
                            continue;
                        }
                        let size = layouter[m.ty].size;
                        facts.push(OwnedFact {
                            key: format!("{short} struct {name}.{field} offset"),
                            value: f64::from(m.offset),
                            msg: format!(
                                "WGSL struct {name} ({at}) has {field} at byte {}; {t}::{field} \
                                 is elsewhere",
                                m.offset
                            ),
                            measure: format!("::core::mem::offset_of!({t}, {field}) as f64"),
                        });
                        facts.push(OwnedFact {
                            key: format!("{short} struct {name}.{field} size"),
                            value: f64::from(size),
                            msg: format!(
                                "WGSL struct {name} ({at}) has a {size}-byte {field}; \
                                 {t}::{field} differs"
                            ),
                            measure: format!(
                                "$crate::twins::field_size::<{t}, _>(|s| &s.{field}) as f64"
                            ),
                        });
                    }
                }
            }
        }
    }
    if !facts.is_empty() {
        match checker {
            Some(c) => out.entry(c).or_default().extend(facts),
            None => errors.push(format!(
                "{}: annotated twins but no checking crate (`, checked in <crate>`)",
                f.shown
            )),
        }
    }
    if errors.is_empty() {
        Ok(())
    } else {
        Err(errors)
    }
}

/// The generated Rust of [`ShaderSet::facts`]: per checking crate a
/// `FACTS_<CRATE>` list and an arm of the `wgsl_twins!` macro.
pub fn generate(set: &ShaderSet) -> String {
    let mut out = String::new();
    let mut arms = String::new();
    for (krate, facts) in &set.facts {
        let list = format!("FACTS_{}", krate.to_ascii_uppercase());
        writeln!(
            out,
            "/// The WGSL facts that `{krate}` checks (`wgsl_twins!({krate})`)."
        )
        .unwrap();
        writeln!(out, "pub const {list}: &[crate::twins::Fact] = &[").unwrap();
        for f in facts {
            writeln!(
                out,
                "    crate::twins::Fact {{ key: {:?}, value: {:?}, msg: {:?} }},",
                f.key, f.value, f.msg
            )
            .unwrap();
        }
        writeln!(out, "];").unwrap();
        writeln!(arms, "    ({krate}) => {{").unwrap();
        writeln!(
            arms,
            "        /// The Rust side of this crate's WGSL twins, measured here \
             (generated by strokex-gpu's build.rs)."
        )
        .unwrap();
        writeln!(
            arms,
            "        pub const WGSL_TWINS: &[$crate::twins::Measured] = &["
        )
        .unwrap();
        for f in facts {
            writeln!(
                arms,
                "            $crate::twins::Measured {{ key: {:?}, value: {} }},",
                f.key, f.measure
            )
            .unwrap();
        }
        writeln!(arms, "        ];").unwrap();
        writeln!(
            arms,
            "        const _: () = $crate::twins::assert_agree($crate::twin_facts::{list}, WGSL_TWINS);"
        )
        .unwrap();
        writeln!(arms, "    }};").unwrap();
    }
    writeln!(
        out,
        "/// Checks this crate's WGSL twins at build time (see `strokex_gpu::twins`)."
    )
    .unwrap();
    // `crate::` in the arms is the checking crate's (the call site's), on
    // purpose: the Rust twins live there.
    writeln!(
        out,
        "#[macro_export]\n#[allow(clippy::crate_in_macro_def)]\nmacro_rules! wgsl_twins {{\n{arms}}}"
    )
    .unwrap();
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fact(key: &'static str, value: f64) -> Fact {
        Fact {
            key,
            value,
            msg: "differs",
        }
    }

    #[test]
    fn agreement_is_by_key_and_exact_value() {
        let w = [fact("a", 1.0), fact("b", 0.1f32 as f64)];
        let r = [
            Measured {
                key: "b",
                value: 0.1f32 as f64,
            },
            Measured {
                key: "a",
                value: 1.0,
            },
        ];
        assert_eq!(disagreement(&w, &r), None);
        let r2 = [
            r[0],
            Measured {
                key: "a",
                value: 2.0,
            },
        ];
        assert_eq!(
            disagreement(&w, &r2),
            Some(Disagreement::Differs {
                fact: w[0],
                rust: 2.0
            })
        );
        // An f64 0.1 is not the f32 0.1 the GPU uses.
        let r3 = [
            Measured {
                key: "b",
                value: 0.1,
            },
            r[1],
        ];
        assert!(matches!(
            disagreement(&w, &r3),
            Some(Disagreement::Differs { .. })
        ));
        assert_eq!(
            disagreement(&w, &r[..1]),
            Some(Disagreement::NoRustTwin(w[0]))
        );
        assert_eq!(
            disagreement(&w[..1], &r),
            Some(Disagreement::NoWgslTwin(r[0]))
        );
    }

    #[test]
    fn annotations_are_read_from_the_line_or_the_comment_above() {
        let text = "// twin: crates/x/src/y.rs\n\
                    const A: u32 = 1u; // rust: crate::B\n\
                    // Why.\n\
                    // wgsl-only: internal\n\
                    const C: u32 = 2u;\n\
                    \n\
                    const D: u32 = 3u;\n\
                    // rust-size: 16\n\
                    struct S { a: u32 }\n";
        let lines: Vec<&str> = text.lines().collect();
        let d = declarations(text);
        let names: Vec<&str> = d.iter().map(|(_, _, n)| n.as_str()).collect();
        assert_eq!(names, ["A", "C", "D", "S"]);
        assert_eq!(annotation(&lines, d[0].0), Annot::Rust("crate::B".into()));
        assert_eq!(annotation(&lines, d[1].0), Annot::WgslOnly);
        assert_eq!(annotation(&lines, d[2].0), Annot::None);
        assert_eq!(annotation(&lines, d[3].0), Annot::RustSize("16".into()));
        let f = SourceFile {
            shown: "shaders/y.wgsl".into(),
            text: text.into(),
        };
        assert_eq!(
            twin_header(&f).unwrap(),
            Twin {
                file: Some("crates/x/src/y.rs".into()),
                checker: None
            }
        );
        let g = SourceFile {
            shown: "shaders/m.wgsl".into(),
            text: "// twin: - (none), checked in strokex-stroke\n".into(),
        };
        assert_eq!(
            twin_header(&g).unwrap(),
            Twin {
                file: None,
                checker: Some("strokex_stroke".into())
            }
        );
    }
}
