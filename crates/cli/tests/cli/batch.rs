//! `strokex render INPUT... -o OUTDIR`: batch conversion of files and
//! folders, mirrored output paths, failures that do not stop the others,
//! `--skip-existing`, `--jobs`, and outputs byte-identical to single-file
//! rendering.

use std::path::{Path, PathBuf};

use crate::util::{strokex_in, Png, TempDir, SCENE};

/// A second valid scene, different from `SCENE`.
const CIRCLE: &str = r#"<svg xmlns="http://www.w3.org/2000/svg" width="40" height="30">
  <circle cx="20" cy="15" r="10" fill="none" stroke="purple" stroke-width="4"/>
</svg>
"#;

/// Every file under `dir`, relative, sorted (hidden temp files included).
fn all_files(dir: &Path) -> Vec<String> {
    fn walk(base: &Path, dir: &Path, out: &mut Vec<String>) {
        for e in std::fs::read_dir(dir).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                walk(base, &p, out);
            } else {
                out.push(
                    p.strip_prefix(base)
                        .unwrap()
                        .to_string_lossy()
                        .replace('\\', "/"),
                );
            }
        }
    }
    let mut v = Vec::new();
    walk(dir, dir, &mut v);
    v.sort();
    v
}

/// `src/top.svg`, `src/a/one.svg`, `src/a/b/two.svg` (valid) and
/// `src/a/bad.svg` (malformed), plus a file that is not an SVG.
fn nested_tree(t: &TempDir) -> PathBuf {
    let src = t.path().join("src");
    std::fs::create_dir_all(src.join("a/b")).unwrap();
    std::fs::write(src.join("top.svg"), SCENE).unwrap();
    std::fs::write(src.join("a/one.svg"), CIRCLE).unwrap();
    std::fs::write(src.join("a/b/two.svg"), SCENE).unwrap();
    std::fs::write(
        src.join("a/bad.svg"),
        "<svg xmlns='http://www.w3.org/2000/svg'><path",
    )
    .unwrap();
    std::fs::write(src.join("a/readme.txt"), "not an svg").unwrap();
    src
}

#[test]
fn folder_batch_mirrors_paths_and_reports_the_bad_file() {
    let t = TempDir::new();
    nested_tree(&t);
    let r = strokex_in(t.path(), &["render", "src", "-o", "out"]);
    r.expect_code(1);
    let out = t.path().join("out");
    // Exactly the three PNGs at mirrored paths: none for the bad file, no
    // temp files left behind.
    assert_eq!(
        all_files(&out),
        vec!["a/b/two.png", "a/one.png", "top.png"],
        "{}",
        r.stderr
    );
    for p in ["a/b/two.png", "a/one.png", "top.png"] {
        let png = Png::read(&out.join(p));
        assert!(png.rgba.chunks(4).any(|px| px[3] != 0), "{p} is empty");
    }
    assert_eq!(Png::read(&out.join("a/one.png")).width, 40);
    // The summary is the last line; the failure is listed with its reason.
    let lines = r.strokex_lines();
    let last = lines.last().copied().unwrap_or_default();
    assert!(
        last.starts_with("strokex: 3 rendered, 1 failed, 0 skipped in "),
        "{}",
        r.stderr
    );
    assert!(last.ends_with(" s"), "{last}");
    let bad = Path::new("src").join("a").join("bad.svg");
    let failed = format!("strokex: FAILED {}: ", bad.display());
    let failure: Vec<&&str> = lines.iter().filter(|l| l.starts_with(&failed)).collect();
    assert_eq!(failure.len(), 1, "{}", r.stderr);
    assert!(
        failure[0].contains("SVG data parsing failed"),
        "{}",
        failure[0]
    );
    // Not a terminal: one plain line per rendered file on stdout; the
    // failure only on stderr, once.
    let mut stdout: Vec<&str> = r.stdout.lines().collect();
    stdout.sort();
    assert_eq!(stdout.len(), 3, "{}", r.stdout);
    assert!(stdout.iter().all(|l| l.starts_with("ok ")), "{}", r.stdout);
    assert_eq!(r.stderr.matches("bad.svg").count(), 1, "{}", r.stderr);
    // The inputs are untouched.
    assert_eq!(all_files(&t.path().join("src")).len(), 5);
}

#[test]
fn batch_output_is_byte_identical_to_single_render() {
    let t = TempDir::new();
    nested_tree(&t);
    let opts = [
        "--zoom",
        "1.5",
        "--background",
        "#ffeedd",
        "--tolerance",
        "0.1",
    ];
    let mut args = vec!["render", "src/top.svg", "src/a", "-o", "out"];
    args.extend_from_slice(&opts);
    strokex_in(t.path(), &args).expect_code(1);
    for (svg, batch) in [
        ("src/top.svg", "out/top.png"),
        ("src/a/one.svg", "out/one.png"),
        ("src/a/b/two.svg", "out/b/two.png"),
    ] {
        let mut args = vec!["render", svg, "single.png"];
        args.extend_from_slice(&opts);
        strokex_in(t.path(), &args).expect_code(0);
        let single = std::fs::read(t.path().join("single.png")).unwrap();
        let batch = std::fs::read(t.path().join(batch)).unwrap();
        assert!(single == batch, "{svg}: batch and single renders differ");
        // The options applied: 1.5x the size, opaque background.
        let png = Png::read(&t.path().join("single.png"));
        assert!(png.width == 150 || png.width == 60, "{svg}: {}", png.width);
        assert_eq!(
            png.pixel(png.width - 1, png.height - 1),
            [0xff, 0xee, 0xdd, 255]
        );
    }
}

#[test]
fn direct_files_and_missing_inputs() {
    let t = TempDir::new();
    t.write("x.v1.svg", SCENE);
    t.write("y.svg", CIRCLE);
    let r = strokex_in(
        t.path(),
        &[
            "render",
            "x.v1.svg",
            "y.svg",
            "missing.svg",
            "-o",
            "new/dir",
        ],
    );
    r.expect_code(1);
    assert_eq!(
        all_files(&t.path().join("new/dir")),
        vec!["x.v1.png", "y.png"]
    );
    assert!(
        r.stderr
            .contains("strokex: FAILED missing.svg: cannot read: no such file"),
        "{}",
        r.stderr
    );
    assert!(
        r.stderr
            .contains("strokex: 2 rendered, 1 failed, 0 skipped in "),
        "{}",
        r.stderr
    );
    // All good: exit 0.
    let r = strokex_in(t.path(), &["render", "x.v1.svg", "y.svg", "-o", "out"]);
    r.expect_code(0);
    assert!(
        r.stderr.contains("2 rendered, 0 failed, 0 skipped"),
        "{}",
        r.stderr
    );
}

#[test]
fn skip_existing_leaves_outputs_alone() {
    let t = TempDir::new();
    t.write("a.svg", SCENE);
    t.write("b.svg", CIRCLE);
    std::fs::create_dir(t.path().join("out")).unwrap();
    let kept = t.write("out/a.png", "keep me");
    let mtime = std::fs::metadata(&kept).unwrap().modified().unwrap();
    std::thread::sleep(std::time::Duration::from_millis(20));
    let r = strokex_in(
        t.path(),
        &["render", "a.svg", "b.svg", "-o", "out", "--skip-existing"],
    );
    r.expect_code(0);
    assert_eq!(std::fs::read(&kept).unwrap(), b"keep me");
    assert_eq!(std::fs::metadata(&kept).unwrap().modified().unwrap(), mtime);
    assert!(t.path().join("out/b.png").exists());
    assert!(
        r.stderr
            .contains("strokex: 1 rendered, 0 failed, 1 skipped in "),
        "{}",
        r.stderr
    );
    assert!(r.stdout.contains("skipped a.svg"), "{}", r.stdout);
    // Without it, the output is replaced.
    let r = strokex_in(t.path(), &["render", "a.svg", "b.svg", "-o", "out"]);
    r.expect_code(0);
    assert!(
        r.stderr.contains("2 rendered, 0 failed, 0 skipped"),
        "{}",
        r.stderr
    );
    assert_eq!(Png::read(&kept).width, 100);
}

#[test]
fn jobs_1_and_2_give_identical_outputs() {
    let t = TempDir::new();
    std::fs::create_dir_all(t.path().join("src/sub")).unwrap();
    for i in 0..6 {
        let svg = if i % 2 == 0 { SCENE } else { CIRCLE };
        t.write(&format!("src/s{i}.svg"), svg);
        t.write(&format!("src/sub/t{i}.svg"), svg);
    }
    strokex_in(t.path(), &["render", "src", "-o", "j1", "--jobs", "1"]).expect_code(0);
    let r = strokex_in(t.path(), &["render", "src", "-o", "j2", "-j", "2"]);
    r.expect_code(0);
    assert!(
        r.stderr.contains("12 rendered, 0 failed, 0 skipped"),
        "{}",
        r.stderr
    );
    let files = all_files(&t.path().join("j1"));
    assert_eq!(files.len(), 12);
    assert_eq!(files, all_files(&t.path().join("j2")));
    for f in &files {
        let a = std::fs::read(t.path().join("j1").join(f)).unwrap();
        let b = std::fs::read(t.path().join("j2").join(f)).unwrap();
        assert!(a == b, "{f} differs between --jobs 1 and --jobs 2");
    }
}

#[test]
fn quiet_keeps_only_failures_and_summary() {
    let t = TempDir::new();
    nested_tree(&t);
    let r = strokex_in(t.path(), &["-q", "render", "src", "-o", "out"]);
    r.expect_code(1);
    assert!(r.stdout.is_empty(), "{}", r.stdout);
    let lines = r.strokex_lines();
    assert_eq!(lines.len(), 2, "{}", r.stderr);
    assert!(lines[0].starts_with("strokex: FAILED "), "{}", lines[0]);
    assert!(
        lines[1].starts_with("strokex: 3 rendered, 1 failed"),
        "{}",
        lines[1]
    );
}

#[test]
fn batch_usage_and_setup_errors() {
    let t = TempDir::new();
    t.write("a.svg", SCENE);
    t.write("file", "x");
    // Several inputs or a folder without -o, --jobs 0, batch-only options
    // in the single-file form: usage errors, nothing written.
    for args in [
        &["render", "a.svg", "a.svg", "x.png"][..],
        &["render", "a.svg", "b.svg"],
        &["render", ".", "out.png"],
        &["render", "a.svg", "-o", "out", "--jobs", "0"],
        &["render", "a.svg", "out.png", "--skip-existing"],
        &["render", "a.svg", "-o", "out", "--expect", "g.png"],
    ] {
        strokex_in(t.path(), args).expect_code(2);
    }
    // The output folder is a file; --backend gpu without an adapter: one
    // clear error.
    let r = strokex_in(t.path(), &["render", "a.svg", "-o", "file"]);
    r.expect_code(1);
    assert!(
        r.stderr
            .contains("strokex: file: the output folder is not a folder"),
        "{}",
        r.stderr
    );
    let r = crate::util::strokex_env(
        t.path(),
        &["render", "a.svg", "-o", "out", "--backend", "gpu"],
        crate::util::NO_ADAPTER_ENV,
    );
    r.expect_code(1);
    assert!(
        r.stderr
            .contains("nothing was written: --backend gpu: no wgpu adapter"),
        "{}",
        r.stderr
    );
    let mut entries = crate::util::dir_entries(t.path());
    entries.sort();
    assert_eq!(entries, vec!["a.svg".to_string(), "file".to_string()]);
}

/// `--backend gpu` batch: every file goes through the one shared device,
/// and each PNG is byte-identical to the same file rendered alone with the
/// GPU backend (the soup is sorted, so the order in which the files' CPU
/// threads reach the device does not matter).
#[test]
fn gpu_batch_matches_single_gpu_renders() {
    if !crate::util::have_gpu() {
        return;
    }
    let t = TempDir::new();
    std::fs::create_dir_all(t.path().join("in")).unwrap();
    let names = ["a", "b", "c", "d"];
    for (i, n) in names.iter().enumerate() {
        // Different stroke widths, so the files differ.
        let svg = SCENE.replace("stroke-width=\"3\"", &format!("stroke-width=\"{}\"", i + 2));
        t.write(&format!("in/{n}.svg"), svg);
    }
    let r = strokex_in(
        t.path(),
        &[
            "-v",
            "render",
            "in",
            "-o",
            "out",
            "--backend",
            "gpu",
            "--jobs",
            "2",
        ],
    );
    r.expect_code(0);
    assert!(
        r.stderr
            .contains("backend: GPU stroke expansion and rasterizing on "),
        "{}",
        r.stderr
    );
    assert!(r.stderr.contains("4 rendered, 0 failed"), "{}", r.stderr);
    for n in names {
        let single = format!("{n}.png");
        strokex_in(
            t.path(),
            &[
                "render",
                &format!("in/{n}.svg"),
                &single,
                "--backend",
                "gpu",
            ],
        )
        .expect_code(0);
        assert_eq!(
            std::fs::read(t.path().join("out").join(&single)).unwrap(),
            std::fs::read(t.path().join(&single)).unwrap(),
            "{n}"
        );
    }
}

#[test]
fn svgz_files_are_found_in_folders() {
    let t = TempDir::new();
    std::fs::create_dir_all(t.path().join("in/sub")).unwrap();
    t.write("in/a.svg", SCENE);
    t.write("in/sub/b.svgz", crate::util::gzip_stored(CIRCLE.as_bytes()));
    t.write("in/sub/c.SVGZ", crate::util::gzip_stored(SCENE.as_bytes()));
    let r = strokex_in(t.path(), &["render", "in", "-o", "out"]);
    r.expect_code(0);
    assert_eq!(
        all_files(&t.path().join("out")),
        vec!["a.png", "sub/b.png", "sub/c.png"]
    );
    assert_eq!(Png::read(&t.path().join("out/sub/b.png")).width, 40);
}

#[test]
fn a_folder_without_svgs_is_an_error() {
    let t = TempDir::new();
    std::fs::create_dir_all(t.path().join("empty/deeper")).unwrap();
    t.write("empty/readme.txt", "no svg here");
    let r = strokex_in(t.path(), &["render", "empty", "-o", "out"]);
    r.expect_code(1);
    assert!(
        r.stderr.contains(
            "strokex: FAILED empty: no SVG files in this folder (searched for *.svg and *.svgz)"
        ),
        "{}",
        r.stderr
    );
    assert!(r.stderr.contains("0 rendered, 1 failed"), "{}", r.stderr);
}

/// An output folder that exists but cannot be written fails before any
/// rendering (`/proc/self` refuses new files, even to root).
#[cfg(target_os = "linux")]
#[test]
fn an_unwritable_output_folder_fails_first() {
    let t = TempDir::new();
    t.write("a.svg", SCENE);
    let r = strokex_in(t.path(), &["render", "a.svg", "-o", "/proc/self"]);
    r.expect_code(1);
    let lines = r.strokex_lines();
    assert_eq!(lines.len(), 1, "{}", r.stderr);
    assert!(
        lines[0].starts_with("strokex: /proc/self: cannot write in the output folder"),
        "{}",
        lines[0]
    );
    assert!(r.stdout.is_empty(), "rendered anyway: {}", r.stdout);
}

#[test]
fn folders_with_the_same_relative_names_keep_apart() {
    let t = TempDir::new();
    for d in ["a", "b", "x/icons", "y/icons"] {
        std::fs::create_dir_all(t.path().join(d)).unwrap();
    }
    t.write("a/same.svg", SCENE);
    t.write("b/same.svg", CIRCLE);
    t.write("x/icons/i.svg", SCENE);
    t.write("y/icons/i.svg", CIRCLE);
    let r = strokex_in(
        t.path(),
        &["render", "a", "b", "x/icons", "y/icons", "-o", "out"],
    );
    r.expect_code(0);
    let out = t.path().join("out");
    assert_eq!(
        all_files(&out),
        vec!["a/same.png", "b/same.png", "x/icons/i.png", "y/icons/i.png"]
    );
    assert_eq!(Png::read(&out.join("a/same.png")).width, 100);
    assert_eq!(Png::read(&out.join("b/same.png")).width, 40);
}

#[test]
fn a_png_named_svg_is_not_an_svg() {
    let t = TempDir::new();
    std::fs::create_dir(t.path().join("in")).unwrap();
    t.write("in/good.svg", SCENE);
    let png = strokex::encode_png(1, 1, &[1, 2, 3, 4]);
    t.write("in/photo.svg", &png);
    let r = strokex_in(t.path(), &["render", "in", "-o", "out"]);
    r.expect_code(1);
    let photo = Path::new("in").join("photo.svg");
    assert!(
        r.stderr.contains(&format!(
            "strokex: FAILED {}: not an SVG (PNG data)",
            photo.display()
        )),
        "{}",
        r.stderr
    );
    // Single-file rendering says the same.
    let r = strokex_in(t.path(), &["render", "in/photo.svg", "p.png"]);
    r.expect_code(1);
    assert!(r.stderr.contains("not an SVG (PNG data)"), "{}", r.stderr);
}

/// `src/f0.svg` … `src/f9.svg` (alternating scenes) in `t`.
fn ten_files(t: &TempDir) -> Vec<String> {
    std::fs::create_dir_all(t.path().join("src/deep")).unwrap();
    (0..10)
        .map(|i| {
            let name = if i < 5 {
                format!("src/f{i}.svg")
            } else {
                format!("src/deep/f{i}.svg")
            };
            t.write(&name, if i % 2 == 0 { SCENE } else { CIRCLE });
            name
        })
        .collect()
}

#[test]
fn files_from_a_list_or_stdin_keep_their_paths() {
    let t = TempDir::new();
    let names = ten_files(&t);
    t.write("list.txt", format!("{}\n\n", names.join("\n")));
    let r = strokex_in(
        t.path(),
        &["render", "--files-from", "list.txt", "-o", "o1"],
    );
    r.expect_code(0);
    let want: Vec<String> = names
        .iter()
        .map(|n| n.replace(".svg", ".png"))
        .collect::<std::collections::BTreeSet<_>>()
        .into_iter()
        .collect();
    assert_eq!(all_files(&t.path().join("o1")), want);
    // From standard input, as `find src -name '*.svg' | strokex render
    // --files-from - -o o2`.
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_strokex"))
        .args(["render", "--files-from", "-", "-o", "o2"])
        .current_dir(t.path())
        .stdin(std::process::Stdio::piped())
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    std::io::Write::write_all(
        &mut child.stdin.take().unwrap(),
        names.join("\r\n").as_bytes(),
    )
    .unwrap();
    let out = child.wait_with_output().unwrap();
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(all_files(&t.path().join("o2")), want);
    let r = strokex_in(
        t.path(),
        &["render", "--files-from", "nope.txt", "-o", "o3"],
    );
    r.expect_code(1);
    assert!(
        r.stderr.contains("nope.txt: --files-from: cannot read"),
        "{}",
        r.stderr
    );
}

/// `--shard K/N` over the same inputs: every file in exactly one shard,
/// the same split whatever order the inputs come in.
#[test]
fn shards_split_the_sorted_inputs() {
    let t = TempDir::new();
    ten_files(&t);
    let mut union = Vec::new();
    for k in 1..=3 {
        let shard = format!("{k}/3");
        let r = strokex_in(t.path(), &["render", "src", "-o", "out", "--shard", &shard]);
        r.expect_code(0);
        let n = r.stdout.lines().count();
        assert!(
            (3..=4).contains(&n),
            "shard {shard}: {n} files\n{}",
            r.stdout
        );
        let mut files: Vec<String> = r
            .stdout
            .lines()
            .map(|l| l.strip_prefix("ok ").unwrap().to_string())
            .collect();
        // The listed order of the same files gives the same shard.
        let listed: Vec<String> = ten_files(&t).into_iter().rev().collect();
        t.write("list.txt", listed.join("\n"));
        let r2 = strokex_in(
            t.path(),
            &[
                "render",
                "--files-from",
                "list.txt",
                "-o",
                "out2",
                "--shard",
                &shard,
            ],
        );
        r2.expect_code(0);
        let mut files2: Vec<String> = r2
            .stdout
            .lines()
            .map(|l| l.strip_prefix("ok ").unwrap().to_string())
            .collect();
        files.sort();
        files2.sort();
        assert_eq!(files, files2, "shard {shard}");
        union.extend(files);
    }
    union.sort();
    let n = union.len();
    union.dedup();
    assert_eq!((n, union.len()), (10, 10), "{union:?}");
    assert_eq!(all_files(&t.path().join("out")).len(), 10);
}

/// Outputs are renamed into place, not synced to disk one by one (an
/// `fsync` per file made a batch wait on the disk for every PNG): traced
/// with strace, which must see the renames (so the trace is real) and no
/// sync call. Skipped, saying why, where strace is missing or may not
/// trace.
#[cfg(target_os = "linux")]
#[test]
fn outputs_are_renamed_into_place_without_syncing() {
    let t = TempDir::new();
    ten_files(&t);
    let trace = t.path().join("trace.txt");
    let run = std::process::Command::new("strace")
        .args([
            "-f",
            "-qq",
            "-e",
            "trace=fsync,fdatasync,sync,syncfs,sync_file_range,rename,renameat,renameat2",
            "-e",
            "signal=none",
            "-o",
        ])
        .arg(&trace)
        .arg(env!("CARGO_BIN_EXE_strokex"))
        .args(["-q", "render", "src", "-o", "out", "--backend", "cpu"])
        .current_dir(t.path())
        .output();
    let out = match run {
        Ok(o) if o.status.success() && trace.is_file() => o,
        Ok(o) => {
            eprintln!(
                "skipped: strace could not trace strokex ({}): {}",
                o.status,
                String::from_utf8_lossy(&o.stderr).trim()
            );
            return;
        }
        Err(e) => {
            eprintln!("skipped: strace is not available ({e})");
            return;
        }
    };
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("10 rendered, 0 failed"), "{stderr}");
    let text = std::fs::read_to_string(&trace).unwrap();
    let calls: Vec<&str> = text
        .lines()
        // `PID call(args) = result`; a call another thread interrupted
        // ends on a `<... call resumed>` line, counted once.
        .filter(|l| !l.contains(" resumed>"))
        // A thread that exits while strace has not yet read which call it
        // is in shows as `PID ???( <detached ...>`: no call strace could
        // name (so none it was told to trace); seen once in CI.
        .filter(|l| !(l.contains(" ???(") && l.trim_end().ends_with("<detached ...>")))
        .filter_map(|l| l.split_whitespace().nth(1))
        .filter_map(|c| c.split('(').next())
        .collect();
    let renames = calls.iter().filter(|c| c.starts_with("rename")).count();
    assert_eq!(renames, 10, "one rename per output:\n{text}");
    assert!(
        calls.iter().all(|c| c.starts_with("rename")),
        "a sync call:\n{text}"
    );
    assert_eq!(all_files(&t.path().join("out")).len(), 10);
}
