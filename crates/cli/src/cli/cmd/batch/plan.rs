//! Which files a batch renders and where each PNG goes.
//!
//! * A folder is searched recursively for `*.svg` and `*.svgz` (extension
//!   case-insensitive; links to folders not followed, so no cycles) and
//!   mirrored: `dir/a/b.svg` → `OUTDIR/a/b.png`. With several folders among
//!   the inputs, each is mirrored under its own name (`OUTDIR/dir/a/b.png`),
//!   so two folders holding the same relative path keep apart; two folders
//!   of the same name are told apart by their paths as given (`x/icons`
//!   and `y/icons` → `OUTDIR/x/icons/…`, `OUTDIR/y/icons/…`). A folder
//!   without any SVG is an error that says so.
//! * A file given on the command line goes to `OUTDIR/<stem>.png`.
//! * A path listed by `--files-from` keeps its path as listed, without
//!   its root and any `.` or `..` parts (`in/a/b.svg` → `OUTDIR/in/a/b.png`),
//!   so `find in -name '*.svg' | strokex render --files-from - -o out`
//!   mirrors `in`.
//! * The same file reached twice for the same output is rendered once;
//!   two different inputs for one output are an error for the second,
//!   naming the first.
//! * Jobs and errors are sorted by input path, so the plan, and therefore
//!   the split of `--shard K/N` (every N-th entry of the sorted list,
//!   starting at the K-th), depend only on the inputs, never on the order
//!   a folder was read in.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Component, Path, PathBuf};

use crate::cli::args::values::Shard;

/// One file to render.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord)]
pub struct Job {
    pub input: PathBuf,
    pub output: PathBuf,
}

/// An input that cannot be rendered, and why.
pub type Bad = (PathBuf, String);

/// Whether `p` is named like an SVG file (`.svg` or `.svgz`).
pub fn is_svg_name(p: &Path) -> bool {
    p.extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("svg") || e.eq_ignore_ascii_case("svgz"))
}

/// `p` without its root, prefix, `.` and `..` components.
fn normalized(p: &Path) -> PathBuf {
    p.components()
        .filter_map(|c| match c {
            Component::Normal(n) => Some(n),
            _ => None,
        })
        .collect()
}

/// The name a folder is mirrored under when several are given: its last
/// component, else (for `.`, `..`, `/`) that of its canonical path.
fn folder_name(dir: &Path) -> PathBuf {
    if let Some(n) = normalized(dir).file_name() {
        return PathBuf::from(n);
    }
    std::fs::canonicalize(dir)
        .ok()
        .and_then(|c| c.file_name().map(PathBuf::from))
        .unwrap_or_else(|| PathBuf::from("root"))
}

/// Where each folder input is mirrored: `""` when there is one folder; its
/// name, else its normalized path, else that with `-2`, `-3`, … when
/// several (module docs). The same folder given twice (by canonical path)
/// is mirrored once.
fn folder_bases(dirs: &[&PathBuf]) -> Vec<Option<PathBuf>> {
    if dirs.len() <= 1 {
        return dirs.iter().map(|_| Some(PathBuf::new())).collect();
    }
    let names: Vec<PathBuf> = dirs.iter().map(|d| folder_name(d)).collect();
    // A folder given twice is one folder: only first mentions count when
    // names are compared.
    let mut seen_canonical = BTreeSet::new();
    let first: Vec<bool> = dirs
        .iter()
        .map(|d| {
            seen_canonical.insert(std::fs::canonicalize(d).unwrap_or_else(|_| d.to_path_buf()))
        })
        .collect();
    let mut taken = BTreeSet::new();
    let mut out = Vec::new();
    for (i, d) in dirs.iter().enumerate() {
        if !first[i] {
            out.push(None);
            continue;
        }
        let unique_name = names
            .iter()
            .zip(&first)
            .filter(|(n, f)| **f && **n == names[i])
            .count()
            == 1;
        let base = if unique_name {
            names[i].clone()
        } else {
            let p = normalized(d);
            if p.as_os_str().is_empty() {
                names[i].clone()
            } else {
                p
            }
        };
        let mut cand = base.clone();
        let mut n = 1;
        while !taken.insert(cand.clone()) {
            n += 1;
            let mut s = base.clone().into_os_string();
            s.push(format!("-{n}"));
            cand = PathBuf::from(s);
        }
        out.push(Some(cand));
    }
    out
}

/// The jobs and bad inputs for `inputs` (given on the command line) and
/// `listed` (from `--files-from`), sorted by input (module docs).
pub fn plan(inputs: &[PathBuf], listed: &[PathBuf], out_dir: &Path) -> (Vec<Job>, Vec<Bad>) {
    let mut jobs = Vec::new();
    let mut bad = Vec::new();
    let dirs: Vec<&PathBuf> = inputs.iter().filter(|p| p.is_dir()).collect();
    let bases = folder_bases(&dirs);
    let mut base_of: BTreeMap<&PathBuf, Option<PathBuf>> = BTreeMap::new();
    for (d, b) in dirs.iter().zip(bases) {
        base_of.entry(d).or_insert(b);
    }
    let folder = |dir: &Path, base: &Path, jobs: &mut Vec<Job>, bad: &mut Vec<Bad>| {
        let mut found = Vec::new();
        find_svgs(dir, &mut found, bad);
        if found.is_empty() {
            bad.push((
                dir.to_path_buf(),
                "no SVG files in this folder (searched for *.svg and *.svgz)".to_string(),
            ));
        }
        for svg in found {
            let rel = svg.strip_prefix(dir).unwrap_or(&svg);
            jobs.push(Job {
                output: out_dir.join(base).join(rel).with_extension("png"),
                input: svg,
            });
        }
    };
    for input in inputs {
        if crate::cli::args::is_stdio(input) {
            bad.push((
                input.clone(),
                "standard input can only be rendered alone: `render - OUT.png`".to_string(),
            ));
        } else if input.is_dir() {
            if let Some(Some(base)) = base_of.get(input) {
                folder(input, base, &mut jobs, &mut bad);
            }
        } else if input.exists() {
            // `a.b.svg` → `a.b.png`, like the mirrored paths.
            let name = input.file_name().map(PathBuf::from).unwrap_or_default();
            jobs.push(Job {
                input: input.clone(),
                output: out_dir.join(name).with_extension("png"),
            });
        } else {
            bad.push((input.clone(), missing(input)));
        }
    }
    for input in listed {
        if input.is_dir() {
            folder(input, &normalized(input), &mut jobs, &mut bad);
        } else if input.exists() {
            jobs.push(Job {
                input: input.clone(),
                output: out_dir.join(normalized(input)).with_extension("png"),
            });
        } else {
            bad.push((input.clone(), missing(input)));
        }
    }
    jobs.sort();
    jobs.dedup();
    // Two inputs that would write the same output: the first (in sorted
    // order) wins.
    let mut seen: BTreeMap<PathBuf, PathBuf> = BTreeMap::new();
    jobs.retain(|j| match seen.get(&j.output) {
        Some(first) => {
            let same = matches!(
                (std::fs::canonicalize(first), std::fs::canonicalize(&j.input)),
                (Ok(a), Ok(b)) if a == b
            );
            if !same {
                bad.push((
                    j.input.clone(),
                    format!(
                        "{} is already the output of {}",
                        j.output.display(),
                        first.display()
                    ),
                ));
            }
            false
        }
        None => {
            seen.insert(j.output.clone(), j.input.clone());
            true
        }
    });
    bad.sort();
    bad.dedup();
    (jobs, bad)
}

fn missing(input: &Path) -> String {
    if input.symlink_metadata().is_ok() {
        "cannot read: a link to nothing".to_string()
    } else {
        "cannot read: no such file or folder".to_string()
    }
}

/// The entries of shard `s` of the sorted jobs and bad inputs together:
/// every `n`-th entry by input path, starting at the `k`-th.
pub fn shard(jobs: Vec<Job>, bad: Vec<Bad>, s: Shard) -> (Vec<Job>, Vec<Bad>) {
    enum Entry {
        Job(Job),
        Bad(Bad),
    }
    let mut all: Vec<(PathBuf, Entry)> = jobs
        .into_iter()
        .map(|j| (j.input.clone(), Entry::Job(j)))
        .chain(bad.into_iter().map(|b| (b.0.clone(), Entry::Bad(b))))
        .collect();
    // Stable: a job and an error of the same input keep their order.
    all.sort_by(|a, b| a.0.cmp(&b.0));
    let (mut jobs, mut bad) = (Vec::new(), Vec::new());
    for (i, (_, e)) in all.into_iter().enumerate() {
        if i as u64 % u64::from(s.n) == u64::from(s.k - 1) {
            match e {
                Entry::Job(j) => jobs.push(j),
                Entry::Bad(b) => bad.push(b),
            }
        }
    }
    (jobs, bad)
}

/// Every `*.svg` and `*.svgz` entry under `dir`, recursively. Symbolic
/// links to folders are not followed (no cycles). Entries with those names
/// that are not folders are all taken, readable or not (a dangling link, a
/// special file), so that rendering reports them. A folder that cannot be
/// read is recorded in `bad` and the search goes on.
fn find_svgs(dir: &Path, found: &mut Vec<PathBuf>, bad: &mut Vec<Bad>) {
    let entries = match std::fs::read_dir(dir) {
        Ok(e) => e,
        Err(e) => {
            bad.push((dir.to_path_buf(), format!("cannot read the folder: {e}")));
            return;
        }
    };
    for entry in entries {
        let entry = match entry {
            Ok(e) => e,
            Err(e) => {
                bad.push((dir.to_path_buf(), format!("cannot read the folder: {e}")));
                continue;
            }
        };
        let path = entry.path();
        let is_dir = entry.file_type().map(|t| t.is_dir()).unwrap_or(false);
        if is_dir {
            find_svgs(&path, found, bad);
        } else if is_svg_name(&path) && !path.is_dir() {
            found.push(path);
        }
    }
}

/// The paths listed in `text`, one a line (a final `\r` dropped, empty
/// lines skipped; bytes that are not UTF-8 kept as they are on Unix).
pub fn listed_paths(text: &[u8]) -> Vec<PathBuf> {
    text.split(|&b| b == b'\n')
        .map(|l| l.strip_suffix(b"\r").unwrap_or(l))
        .filter(|l| !l.is_empty())
        .map(path_from_bytes)
        .collect()
}

#[cfg(unix)]
fn path_from_bytes(b: &[u8]) -> PathBuf {
    use std::os::unix::ffi::OsStrExt as _;
    PathBuf::from(std::ffi::OsStr::from_bytes(b))
}

#[cfg(not(unix))]
fn path_from_bytes(b: &[u8]) -> PathBuf {
    PathBuf::from(String::from_utf8_lossy(b).into_owned())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn temp_dir(tag: &str) -> PathBuf {
        let d =
            std::env::temp_dir().join(format!("strokex-plan-test-{tag}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    fn rel(jobs: &[Job], base: &Path) -> Vec<(String, String)> {
        jobs.iter()
            .map(|j| {
                (
                    j.input.strip_prefix(base).unwrap().display().to_string(),
                    j.output.display().to_string(),
                )
            })
            .collect()
    }

    #[test]
    fn one_folder_mirrors_its_content_and_finds_svgz() {
        let d = temp_dir("plan");
        let src = d.join("src");
        std::fs::create_dir_all(src.join("b/c")).unwrap();
        for f in [
            "z.svg",
            "a.SVG",
            "b/c/x.svg",
            "b/y.svgz",
            "notes.txt",
            "b/p.png",
        ] {
            std::fs::write(src.join(f), "x").unwrap();
        }
        std::fs::write(d.join("one.svg"), "x").unwrap();
        let (jobs, bad) = plan(
            &[src.clone(), d.join("one.svg"), d.join("missing.svg")],
            &[],
            Path::new("OUT"),
        );
        assert_eq!(
            rel(&jobs, &d),
            [
                ("one.svg", "OUT/one.png"),
                ("src/a.SVG", "OUT/a.png"),
                ("src/b/c/x.svg", "OUT/b/c/x.png"),
                ("src/b/y.svgz", "OUT/b/y.png"),
                ("src/z.svg", "OUT/z.png"),
            ]
            .map(|(a, b)| (a.to_string(), b.to_string()))
        );
        assert_eq!(bad.len(), 1);
        assert_eq!(bad[0].0, d.join("missing.svg"));
        assert!(bad[0].1.contains("cannot read"), "{}", bad[0].1);
        std::fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn several_folders_keep_apart() {
        let d = temp_dir("apart");
        for f in ["x/icons/a.svg", "y/icons/a.svg", "z/a.svg"] {
            std::fs::create_dir_all(d.join(f).parent().unwrap()).unwrap();
            std::fs::write(d.join(f), "x").unwrap();
        }
        std::fs::create_dir_all(d.join("empty")).unwrap();
        let inputs = [
            d.join("x/icons"),
            d.join("y/icons"),
            d.join("z"),
            d.join("z"),
            d.join("empty"),
        ];
        let (jobs, bad) = plan(&inputs, &[], Path::new("O"));
        let outs: Vec<String> = jobs
            .iter()
            .map(|j| j.output.display().to_string())
            .collect();
        let dn = normalized(&d).display().to_string();
        assert_eq!(
            outs,
            [
                format!("O/{dn}/x/icons/a.png"),
                format!("O/{dn}/y/icons/a.png"),
                "O/z/a.png".to_string(),
            ]
        );
        assert_eq!(bad.len(), 1, "{bad:?}");
        assert_eq!(bad[0].0, d.join("empty"));
        assert!(bad[0].1.starts_with("no SVG files"), "{}", bad[0].1);
        std::fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn two_inputs_with_one_output_and_the_same_file_twice() {
        let d = temp_dir("dup");
        std::fs::create_dir_all(d.join("x")).unwrap();
        std::fs::write(d.join("a.svg"), "x").unwrap();
        std::fs::write(d.join("x/a.svg"), "x").unwrap();
        let (jobs, bad) = plan(
            &[d.join("a.svg"), d.join("x/a.svg"), d.join("a.svg")],
            &[],
            Path::new("o"),
        );
        assert_eq!(jobs.len(), 1);
        assert_eq!(jobs[0].input, d.join("a.svg"));
        assert_eq!(bad.len(), 1);
        assert_eq!(bad[0].0, d.join("x/a.svg"));
        assert!(bad[0].1.contains("already the output of"), "{}", bad[0].1);
        std::fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn listed_paths_keep_their_layout() {
        assert_eq!(
            listed_paths(b"in/a.svg\r\n\n./in/b/c.svg\n/abs/d.svgz\n../up/e.svg"),
            ["in/a.svg", "./in/b/c.svg", "/abs/d.svgz", "../up/e.svg"].map(PathBuf::from)
        );
        assert_eq!(
            normalized(Path::new("./in/b/c.svg")),
            Path::new("in/b/c.svg")
        );
        assert_eq!(
            normalized(Path::new("/abs/d.svgz")),
            Path::new("abs/d.svgz")
        );
        assert_eq!(normalized(Path::new("../up/e.svg")), Path::new("up/e.svg"));
    }

    #[test]
    fn shards_partition_the_sorted_entries() {
        let jobs: Vec<Job> = (0..10)
            .map(|i| Job {
                input: PathBuf::from(format!("in/{i:02}.svg")),
                output: PathBuf::from(format!("o/{i:02}.png")),
            })
            .collect();
        let bad = vec![(PathBuf::from("in/05b.svg"), "missing".to_string())];
        let mut seen = Vec::new();
        for k in 1..=3 {
            let (j, b) = shard(jobs.clone(), bad.clone(), Shard { k, n: 3 });
            seen.extend(j.iter().map(|j| j.input.clone()));
            seen.extend(b.iter().map(|b| b.0.clone()));
            if k == 1 {
                let names: Vec<String> = j.iter().map(|j| j.input.display().to_string()).collect();
                // Sorted: 00 01 02 03 04 05 05b 06 07 08 09; shard 1 takes
                // entries 0, 3, 6 (the bad 05b) and 9.
                assert_eq!(names, ["in/00.svg", "in/03.svg", "in/08.svg"]);
                assert_eq!(b.len(), 1);
            }
        }
        seen.sort();
        assert_eq!(seen.len(), 11);
        seen.dedup();
        assert_eq!(seen.len(), 11, "every entry in exactly one shard");
    }
}
