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
    // Not a terminal: one plain line per file on stdout.
    let mut stdout: Vec<&str> = r.stdout.lines().collect();
    stdout.sort();
    assert_eq!(stdout.len(), 4, "{}", r.stdout);
    assert!(
        stdout.iter().filter(|l| l.starts_with("ok ")).count() == 3,
        "{}",
        r.stdout
    );
    assert!(
        stdout.iter().any(|l| l.starts_with(&format!(
            "FAILED {}: SVG data parsing failed",
            bad.display()
        ))),
        "{}",
        r.stdout
    );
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
