//! The `#import` step of the shader build: WGSL has no modules, so a kernel
//! (`shaders/*.wgsl`) names the shared modules it uses (`shaders/shared/`)
//! on lines of their own,
//!
//! ```text
//! #import euler/cubic
//! ```
//!
//! and `build.rs` replaces each kernel by its expansion: every module it
//! needs, directly or through other modules, once, dependencies before
//! dependants, then the kernel's own text. That expansion is what naga
//! validates and what the shader registry serves. WGSL declarations are
//! order independent at module scope, so the order only matters to readers
//! (and to the line map). Shared by `build.rs` (through `#[path]`) and the
//! crate's tests; pure text, no naga.

use std::collections::BTreeMap;

/// One source file: its name as shown to readers (`shaders/shared/euler/cubic.wgsl`)
/// and its text.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SourceFile {
    pub shown: String,
    pub text: String,
}

/// Where a line of an expansion comes from.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Origin {
    /// First line (1-based) of this piece in the expansion.
    pub first_line: usize,
    /// Its file, and the file's line number at `first_line`.
    pub file: String,
    pub file_line: usize,
}

/// A kernel with its imports expanded.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Expanded {
    pub source: String,
    /// Pieces in order, for [`Expanded::locate`].
    pub origins: Vec<Origin>,
    /// The modules it pulled in, in expansion order.
    pub modules: Vec<String>,
}

impl Expanded {
    /// The file and line of line `line` (1-based) of the expansion.
    pub fn locate(&self, line: usize) -> Option<(String, usize)> {
        let o = self.origins.iter().rev().find(|o| o.first_line <= line)?;
        Some((o.file.clone(), o.file_line + (line - o.first_line)))
    }
}

/// The module name an `#import` line names, if `line` is one.
pub fn import_of(line: &str) -> Option<&str> {
    line.trim().strip_prefix("#import ").map(str::trim)
}

/// Expand the imports of `kernel`; `modules` maps module names
/// (`euler/cubic`) to their files. Errors name the file and line of a
/// missing module, and the chain of an import cycle.
pub fn expand(
    kernel: &SourceFile,
    modules: &BTreeMap<String, SourceFile>,
) -> Result<Expanded, String> {
    let mut order = Vec::new();
    let mut stack = Vec::new();
    for (i, line) in kernel.text.lines().enumerate() {
        if let Some(name) = import_of(line) {
            visit(
                name,
                (&kernel.shown, i + 1),
                modules,
                &mut stack,
                &mut order,
            )?;
        }
    }
    let mut out = Expanded {
        source: String::new(),
        origins: Vec::new(),
        modules: order.clone(),
    };
    let mut line = 1;
    for name in &order {
        let m = &modules[name];
        let banner = format!("// ---- {} ----\n", m.shown);
        out.source.push_str(&banner);
        line += 1;
        append(&mut out, &mut line, m);
    }
    if !order.is_empty() {
        out.source
            .push_str(&format!("// ---- {} ----\n", kernel.shown));
        line += 1;
    }
    append(&mut out, &mut line, kernel);
    Ok(out)
}

/// Append `f` with its `#import` lines turned into comments (they are
/// already expanded above), keeping one line per line for the line map.
fn append(out: &mut Expanded, line: &mut usize, f: &SourceFile) {
    out.origins.push(Origin {
        first_line: *line,
        file: f.shown.clone(),
        file_line: 1,
    });
    for l in f.text.lines() {
        if let Some(name) = import_of(l) {
            out.source
                .push_str(&format!("// #import {name} (expanded above)\n"));
        } else {
            out.source.push_str(l);
            out.source.push('\n');
        }
        *line += 1;
    }
}

/// Depth-first: the imports of `name`, then `name` itself, each once.
fn visit(
    name: &str,
    at: (&str, usize),
    modules: &BTreeMap<String, SourceFile>,
    stack: &mut Vec<String>,
    order: &mut Vec<String>,
) -> Result<(), String> {
    if order.iter().any(|m| m == name) {
        return Ok(());
    }
    if let Some(i) = stack.iter().position(|m| m == name) {
        let mut chain = stack[i..].to_vec();
        chain.push(name.to_string());
        return Err(format!(
            "{}:{}: import cycle: {}",
            at.0,
            at.1,
            chain.join(" -> ")
        ));
    }
    let Some(m) = modules.get(name) else {
        return Err(format!(
            "{}:{}: #import {name}: no shaders/shared/{name}.wgsl",
            at.0, at.1
        ));
    };
    stack.push(name.to_string());
    for (i, line) in m.text.lines().enumerate() {
        if let Some(dep) = import_of(line) {
            visit(dep, (&m.shown, i + 1), modules, stack, order)?;
        }
    }
    stack.pop();
    order.push(name.to_string());
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn file(shown: &str, text: &str) -> SourceFile {
        SourceFile {
            shown: shown.into(),
            text: text.into(),
        }
    }

    fn mods(list: &[(&str, &str)]) -> BTreeMap<String, SourceFile> {
        list.iter()
            .map(|(n, t)| (n.to_string(), file(&format!("shared/{n}.wgsl"), t)))
            .collect()
    }

    #[test]
    fn dependencies_come_first_and_once() {
        let m = mods(&[
            ("a", "#import b\nconst A = 1;"),
            ("b", "const B = 2;"),
            ("c", "#import b\n#import a\nconst C = 3;"),
        ]);
        let k = file("k.wgsl", "#import c\n#import a\nfn main() {}");
        let e = expand(&k, &m).unwrap();
        assert_eq!(e.modules, ["b", "a", "c"]);
        assert_eq!(e.source.matches("const B").count(), 1);
        let pos = |s: &str| e.source.find(s).unwrap();
        assert!(pos("const B") < pos("const A") && pos("const A") < pos("const C"));
        assert!(pos("const C") < pos("fn main"));
        assert!(!e.source.lines().any(|l| import_of(l).is_some()));
        // Every line maps back to its file and line.
        for (i, l) in e.source.lines().enumerate() {
            let Some((f, n)) = e.locate(i + 1) else {
                assert!(l.starts_with("// ----"), "{l}");
                continue;
            };
            if l.starts_with("const B") {
                assert_eq!((f.as_str(), n), ("shared/b.wgsl", 1));
            }
            if l.starts_with("const C") {
                assert_eq!((f.as_str(), n), ("shared/c.wgsl", 3));
            }
            if l.starts_with("fn main") {
                assert_eq!((f.as_str(), n), ("k.wgsl", 3));
            }
        }
    }

    #[test]
    fn a_kernel_without_imports_is_unchanged() {
        let k = file("k.wgsl", "fn main() {}\n// end\n");
        let e = expand(&k, &BTreeMap::new()).unwrap();
        assert_eq!(e.source, k.text);
    }

    #[test]
    fn missing_modules_and_cycles_are_named() {
        let k = file("k.wgsl", "\n#import nope\n");
        let err = expand(&k, &BTreeMap::new()).unwrap_err();
        assert!(err.contains("k.wgsl:2") && err.contains("nope"), "{err}");
        let m = mods(&[("a", "#import b"), ("b", "#import a")]);
        let err = expand(&file("k.wgsl", "#import a"), &m).unwrap_err();
        assert!(err.contains("a -> b -> a"), "{err}");
    }
}
