//! The project's layering, checked on its sources:
//!
//! * no import circle inside any crate: the modules of a crate (one per
//!   source file) with an edge from a module to every other module its code
//!   names through `crate::…` or `super::…` (a `use` or a path in code),
//!   form no cycle. The crate root (lib.rs / main.rs) is the crate's facade
//!   and is left out: every module may name what it defines or re-exports.
//! * `strokex-raster` does not depend on `strokex-stroke` (the line soup
//!   lives below both, in `strokex-encode`).

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

fn workspace() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// Module path (`["cli", "args"]`) of every source file under `src`,
/// the crate root as `[]`.
fn modules(src: &Path) -> BTreeMap<Vec<String>, PathBuf> {
    fn walk(dir: &Path, prefix: &[String], out: &mut BTreeMap<Vec<String>, PathBuf>) {
        let mut entries: Vec<PathBuf> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().path())
            .collect();
        entries.sort();
        for p in entries {
            let name = p.file_stem().unwrap().to_string_lossy().into_owned();
            if p.is_dir() {
                let mut m = prefix.to_vec();
                m.push(name);
                walk(&p, &m, out);
            } else if p.extension().is_some_and(|e| e == "rs") {
                let mut m = prefix.to_vec();
                if !(name == "mod" || (prefix.is_empty() && (name == "lib" || name == "main"))) {
                    m.push(name);
                }
                out.insert(m, p);
            }
        }
    }
    let mut out = BTreeMap::new();
    walk(src, &[], &mut out);
    out
}

/// The text with comments and string literals blanked (so that a path in a
/// doc comment or a message names nothing).
fn code_only(text: &str) -> String {
    let b = text.as_bytes();
    let mut out = String::with_capacity(text.len());
    let mut i = 0;
    while i < b.len() {
        if b[i] == b'/' && b.get(i + 1) == Some(&b'/') {
            while i < b.len() && b[i] != b'\n' {
                i += 1;
            }
        } else if b[i] == b'/' && b.get(i + 1) == Some(&b'*') {
            i += 2;
            while i + 1 < b.len() && !(b[i] == b'*' && b[i + 1] == b'/') {
                i += 1;
            }
            i += 2;
        } else if b[i] == b'"' {
            i += 1;
            while i < b.len() && b[i] != b'"' {
                if b[i] == b'\\' {
                    i += 1;
                }
                i += 1;
            }
            i += 1;
            out.push_str("\"\"");
        } else if b[i] == b'\'' && i + 2 < b.len() && (b[i + 2] == b'\'' || b[i + 1] == b'\\') {
            // A char literal ('"', '\n'); lifetimes have no closing quote.
            let end = (i + 1..b.len().min(i + 12)).find(|&j| j > i + 1 && b[j] == b'\'');
            i = end.map_or(i + 1, |e| e + 1);
            out.push(' ');
        } else {
            out.push(b[i] as char);
            i += 1;
        }
    }
    out
}

fn ident_at(s: &[u8], mut i: usize) -> (String, usize) {
    let start = i;
    while i < s.len() && (s[i].is_ascii_alphanumeric() || s[i] == b'_') {
        i += 1;
    }
    (String::from_utf8_lossy(&s[start..i]).into_owned(), i)
}

/// The paths (as segment lists, `crate::` resolved, `super::` resolved
/// against `module`) named in `code`. A brace group after `crate::` or
/// `super::` contributes each entry's path.
fn named_paths(code: &str, module: &[String]) -> Vec<Vec<String>> {
    let s = code.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < s.len() {
        let before_ok = i == 0 || !(s[i - 1].is_ascii_alphanumeric() || s[i - 1] == b'_');
        let (base, rest) = if before_ok && code[i..].starts_with("crate::") {
            (Vec::new(), i + 7)
        } else if before_ok && code[i..].starts_with("super::") {
            let mut base = module.to_vec();
            let mut j = i;
            while code[j..].starts_with("super::") {
                base.pop();
                j += 7;
            }
            (base, j)
        } else {
            i += 1;
            continue;
        };
        collect(s, rest, base, &mut out);
        i = rest;
    }
    out
}

/// The path(s) starting at `i` after `base`: `a::b::c` or `a::{b, c::d}`.
fn collect(s: &[u8], mut i: usize, mut base: Vec<String>, out: &mut Vec<Vec<String>>) {
    loop {
        while i < s.len() && s[i].is_ascii_whitespace() {
            i += 1;
        }
        if i < s.len() && s[i] == b'{' {
            // Each comma-separated entry at depth 1.
            let mut depth = 0;
            let mut entry = i + 1;
            let mut j = i;
            while j < s.len() {
                match s[j] {
                    b'{' => depth += 1,
                    b'}' => {
                        depth -= 1;
                        if depth == 0 {
                            collect(s, entry, base.clone(), out);
                            return;
                        }
                    }
                    b',' if depth == 1 => {
                        collect(s, entry, base.clone(), out);
                        entry = j + 1;
                    }
                    _ => {}
                }
                j += 1;
            }
            return;
        }
        let (id, j) = ident_at(s, i);
        if id.is_empty() {
            out.push(base);
            return;
        }
        base.push(id);
        if s[j..].starts_with(b"::") {
            i = j + 2;
        } else {
            out.push(base);
            return;
        }
    }
}

/// The longest prefix of `path` that is a module of the crate.
fn module_of<'a>(
    path: &[String],
    mods: &'a BTreeMap<Vec<String>, PathBuf>,
) -> Option<&'a Vec<String>> {
    (1..=path.len())
        .rev()
        .find_map(|n| mods.get_key_value(&path[..n]).map(|(k, _)| k))
}

/// One cycle of the module graph of the crate under `src`, if any.
fn find_cycle(src: &Path) -> Option<Vec<String>> {
    let mods = modules(src);
    let mut edges: BTreeMap<Vec<String>, BTreeSet<Vec<String>>> = BTreeMap::new();
    for (m, file) in &mods {
        if m.is_empty() {
            continue;
        }
        let code = code_only(&std::fs::read_to_string(file).unwrap());
        for p in named_paths(&code, m) {
            if let Some(target) = module_of(&p, &mods) {
                if target != m && !target.is_empty() {
                    edges.entry(m.clone()).or_default().insert(target.clone());
                }
            }
        }
    }
    // Depth-first search for a back edge.
    #[derive(Clone, Copy, PartialEq)]
    enum State {
        Open,
        Done,
    }
    fn dfs(
        m: &Vec<String>,
        edges: &BTreeMap<Vec<String>, BTreeSet<Vec<String>>>,
        state: &mut BTreeMap<Vec<String>, State>,
        stack: &mut Vec<Vec<String>>,
    ) -> Option<Vec<String>> {
        state.insert(m.clone(), State::Open);
        stack.push(m.clone());
        for t in edges.get(m).into_iter().flatten() {
            match state.get(t) {
                Some(State::Open) => {
                    let at = stack.iter().position(|s| s == t).unwrap();
                    let mut cycle: Vec<String> = stack[at..].iter().map(|s| s.join("::")).collect();
                    cycle.push(t.join("::"));
                    return Some(cycle);
                }
                Some(State::Done) => {}
                None => {
                    if let Some(c) = dfs(t, edges, state, stack) {
                        return Some(c);
                    }
                }
            }
        }
        stack.pop();
        state.insert(m.clone(), State::Done);
        None
    }
    let mut state = BTreeMap::new();
    for m in mods.keys() {
        if !state.contains_key(m) {
            if let Some(c) = dfs(m, &edges, &mut state, &mut Vec::new()) {
                return Some(c);
            }
        }
    }
    None
}

#[test]
fn the_checker_finds_circles() {
    let dir = std::env::temp_dir().join(format!("strokex-layering-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(dir.join("src/cmd")).unwrap();
    let write = |p: &str, t: &str| std::fs::write(dir.join(p), t).unwrap();
    write("src/lib.rs", "mod a; mod b; mod cmd;");
    write("src/a.rs", "use crate::b::B; // crate::cmd in a comment\n");
    write("src/b.rs", "pub struct B; fn f() { let _ = \"crate::a\"; }");
    write("src/cmd/mod.rs", "pub mod x; pub mod y;");
    write("src/cmd/x.rs", "use super::y::Y;");
    write("src/cmd/y.rs", "pub struct Y;");
    assert_eq!(find_cycle(&dir.join("src")), None);
    // b → a closes a circle; so does y → x through a brace group.
    write("src/b.rs", "pub struct B; fn f() { crate::a::g(); }");
    assert_eq!(
        find_cycle(&dir.join("src")),
        Some(vec!["a".into(), "b".into(), "a".into()])
    );
    write("src/b.rs", "pub struct B;");
    write("src/cmd/y.rs", "use crate::{a, cmd::{x::X}};");
    assert_eq!(
        find_cycle(&dir.join("src")),
        Some(vec!["cmd::x".into(), "cmd::y".into(), "cmd::x".into()])
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn no_import_circle_inside_any_crate() {
    let crates = workspace().join("crates");
    let mut names: Vec<PathBuf> = std::fs::read_dir(&crates)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.join("src").is_dir())
        .collect();
    names.sort();
    assert!(names.len() >= 5, "{names:?}");
    for c in names {
        let cycle = find_cycle(&c.join("src"));
        assert_eq!(cycle, None, "import circle in {}", c.display());
    }
}

#[test]
fn the_rasterizer_does_not_depend_on_the_stroker() {
    let toml = std::fs::read_to_string(workspace().join("crates/raster/Cargo.toml")).unwrap();
    let deps = toml
        .split("[dependencies]")
        .nth(1)
        .expect("a [dependencies] table")
        .split("\n[")
        .next()
        .unwrap();
    assert!(deps.contains("strokex-encode"), "{deps}");
    assert!(!deps.contains("strokex-stroke"), "{deps}");
}
