//! `render --expect GOLDEN` never destroys a golden: output and golden
//! being one file is refused (also through `..` and links); a missing
//! golden leaves the output and says how to accept it; `--update` and
//! `STROKEX_UPDATE_GOLDEN=1` create or replace it and say which; a
//! passing run removes a stale diff image; exit codes 0 / 1 / 2.

use crate::util::{dir_entries, strokex_env, strokex_in, Png, TempDir, SCENE};

/// `SCENE` with the red fill one level darker: a change of 1.
fn scene_off_by_one() -> String {
    SCENE.replace(r#"fill="red""#, r##"fill="#fe0000""##)
}

#[test]
fn rendering_over_the_golden_is_refused() {
    let t = TempDir::new();
    t.write("a.svg", SCENE);
    t.write("other.svg", scene_off_by_one());
    strokex_in(t.path(), &["render", "a.svg", "g.png"]).expect_code(0);
    std::fs::create_dir(t.path().join("sub")).unwrap();
    #[cfg(unix)]
    std::os::unix::fs::symlink("g.png", t.path().join("link.png")).unwrap();
    let golden = std::fs::read(t.path().join("g.png")).unwrap();
    let mut outs = vec!["g.png", "./g.png", "sub/../g.png"];
    if cfg!(unix) {
        outs.push("link.png");
    }
    for out in outs {
        let r = strokex_in(t.path(), &["render", "other.svg", out, "--expect", "g.png"]);
        r.expect_code(2);
        assert!(
            r.stderr.contains("is the golden") && r.stderr.contains("nothing written"),
            "{out}: {}",
            r.stderr
        );
        // Also with --update: the output is never the golden.
        strokex_in(
            t.path(),
            &["render", "other.svg", out, "--expect", "g.png", "--update"],
        )
        .expect_code(2);
        assert!(std::fs::read(t.path().join("g.png")).unwrap() == golden);
    }
    let mut want = vec!["a.svg", "g.png", "other.svg", "sub"];
    if cfg!(unix) {
        want.insert(2, "link.png");
    }
    assert_eq!(dir_entries(t.path()), want);
}

#[test]
fn a_missing_golden_leaves_the_output_and_says_how_to_accept_it() {
    let t = TempDir::new();
    t.write("a.svg", SCENE);
    let r = strokex_in(
        t.path(),
        &["render", "a.svg", "out.png", "--expect", "g.png"],
    );
    r.expect_code(1);
    assert!(t.path().join("out.png").is_file());
    assert!(!t.path().join("g.png").exists());
    let lines = r.strokex_lines();
    assert_eq!(lines.len(), 1, "{}", r.stderr);
    assert!(
        lines[0].starts_with("strokex: g.png: no such golden image; the output is out.png"),
        "{}",
        lines[0]
    );
    assert!(lines[0].contains("--update"), "{}", lines[0]);

    // Accepting it: --update creates the golden from the output.
    let r = strokex_in(
        t.path(),
        &[
            "render", "a.svg", "out.png", "--expect", "g.png", "--update",
        ],
    );
    r.expect_code(0);
    assert!(
        r.stderr
            .contains("strokex: g.png: created from out.png (there was none)"),
        "{}",
        r.stderr
    );
    assert!(
        std::fs::read(t.path().join("g.png")).unwrap()
            == std::fs::read(t.path().join("out.png")).unwrap()
    );
    // Now it passes without --update.
    strokex_in(
        t.path(),
        &["render", "a.svg", "out.png", "--expect", "g.png"],
    )
    .expect_code(0);
}

#[test]
fn update_replaces_a_differing_golden_and_says_so() {
    let t = TempDir::new();
    t.write("a.svg", SCENE);
    t.write("b.svg", scene_off_by_one());
    strokex_in(t.path(), &["render", "a.svg", "g.png"]).expect_code(0);
    let before = std::fs::read(t.path().join("g.png")).unwrap();

    // A change of 1 with tolerance 0: a failure, with a diff image.
    let r = strokex_in(
        t.path(),
        &[
            "render",
            "b.svg",
            "out.png",
            "--expect",
            "g.png",
            "--channel-tolerance",
            "0",
        ],
    );
    r.expect_code(1);
    let diff = Png::read(&t.path().join("out.diff.png"));
    // The fill covers (0..50, 0..40): the change of 1 shows as red 128.
    assert_eq!(diff.pixel(100 + 25, 20), [128, 0, 0, 255]);
    assert!(std::fs::read(t.path().join("g.png")).unwrap() == before);

    // The environment variable accepts it, as --update would.
    let r = strokex_env(
        t.path(),
        &[
            "render",
            "b.svg",
            "out.png",
            "--expect",
            "g.png",
            "--channel-tolerance",
            "0",
        ],
        &[("STROKEX_UPDATE_GOLDEN", "1")],
    );
    r.expect_code(0);
    assert!(
        r.stderr
            .contains("strokex: g.png: replaced from out.png (it differed: differing pixels: "),
        "{}",
        r.stderr
    );
    assert!(
        std::fs::read(t.path().join("g.png")).unwrap()
            == std::fs::read(t.path().join("out.png")).unwrap()
    );
    // The stale diff is gone; a second update leaves the golden alone.
    assert!(!t.path().join("out.diff.png").exists());
    let r = strokex_in(
        t.path(),
        &[
            "render", "b.svg", "out.png", "--expect", "g.png", "--update",
        ],
    );
    r.expect_code(0);
    assert!(
        r.stderr.contains("strokex: g.png: unchanged"),
        "{}",
        r.stderr
    );
    // STROKEX_UPDATE_GOLDEN=0 does not update.
    let r = strokex_env(
        t.path(),
        &[
            "render",
            "a.svg",
            "out.png",
            "--expect",
            "g.png",
            "--channel-tolerance",
            "0",
        ],
        &[("STROKEX_UPDATE_GOLDEN", "0")],
    );
    r.expect_code(1);
}

#[test]
fn a_passing_run_removes_a_stale_diff() {
    let t = TempDir::new();
    t.write("a.svg", SCENE);
    strokex_in(t.path(), &["render", "a.svg", "g.png"]).expect_code(0);
    let r = strokex_in(
        t.path(),
        &[
            "render",
            "a.svg",
            "out.png",
            "--expect",
            "g.png",
            "--background",
            "white",
        ],
    );
    r.expect_code(1);
    assert!(t.path().join("out.diff.png").is_file());
    strokex_in(
        t.path(),
        &["render", "a.svg", "out.png", "--expect", "g.png"],
    )
    .expect_code(0);
    assert_eq!(dir_entries(t.path()), vec!["a.svg", "g.png", "out.png"]);
    // The same for `compare`.
    strokex_in(
        t.path(),
        &["render", "a.svg", "w.png", "--background", "white"],
    )
    .expect_code(0);
    strokex_in(t.path(), &["compare", "g.png", "w.png"]).expect_code(1);
    assert!(t.path().join("w.diff.png").is_file());
    strokex_in(
        t.path(),
        &["compare", "g.png", "out.png", "--diff", "w.diff.png"],
    )
    .expect_code(0);
    assert!(!t.path().join("w.diff.png").exists());
}

#[test]
fn an_unreadable_golden_is_trouble_unless_updating() {
    let t = TempDir::new();
    t.write("a.svg", SCENE);
    t.write("g.png", b"\xff\xd8\xff\xe0 a JPEG, really");
    let r = strokex_in(
        t.path(),
        &["render", "a.svg", "out.png", "--expect", "g.png"],
    );
    r.expect_code(2);
    assert!(
        r.stderr.contains("strokex: g.png: not a PNG (JPEG data)"),
        "{}",
        r.stderr
    );
    // Checked before rendering: nothing written.
    assert!(!t.path().join("out.png").exists());
    let r = strokex_in(
        t.path(),
        &[
            "render", "a.svg", "out.png", "--expect", "g.png", "--update",
        ],
    );
    r.expect_code(0);
    assert!(
        r.stderr
            .contains("g.png: replaced from out.png (it could not be compared"),
        "{}",
        r.stderr
    );
    assert_eq!(Png::read(&t.path().join("g.png")).width, 100);
}

#[test]
fn expect_with_the_output_on_stdout() {
    let t = TempDir::new();
    t.write("a.svg", SCENE);
    strokex_in(t.path(), &["render", "a.svg", "g.png"]).expect_code(0);
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_strokex"))
        .args(["render", "a.svg", "-", "--expect", "g.png"])
        .current_dir(t.path())
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0));
    // stdout is the PNG alone; the summary went to stderr.
    assert!(out.stdout == std::fs::read(t.path().join("g.png")).unwrap());
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("differing pixels: 0 of 8000"), "{stderr}");
}
