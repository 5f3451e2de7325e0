//! The README's command-line promises: the install command installs this
//! package's binary, the resvg / rsvg-convert flag table names only flags
//! strokex has (and every resvg flag strokex shares is in it), the sharding
//! examples use the real flag, and the "Supported SVG" table says which
//! command made it, with options the suite example reads.

use std::path::{Path, PathBuf};

use crate::util::{strokex_in, TempDir};

fn workspace() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn readme() -> String {
    std::fs::read_to_string(workspace().join("README.md")).unwrap()
}

/// The text of the README section that starts with `heading`, up to the
/// next heading.
fn section<'a>(text: &'a str, heading: &str) -> &'a str {
    let start = text
        .find(heading)
        .unwrap_or_else(|| panic!("README has no {heading:?}"));
    let body = &text[start + heading.len()..];
    let end = body.find("\n#").unwrap_or(body.len());
    &body[..end]
}

/// The option names (`-w`, `--export-id`) in backticks in `cell`.
fn options_in(cell: &str) -> Vec<String> {
    let mut out = Vec::new();
    for quoted in cell.split('`').skip(1).step_by(2) {
        for word in quoted.split_whitespace() {
            let name: String = word
                .chars()
                .take_while(|c| c.is_ascii_alphanumeric() || *c == '-')
                .collect();
            let letters = name.trim_start_matches('-');
            if name.starts_with('-') && !letters.is_empty() && !letters.starts_with('-') {
                out.push(name);
            }
        }
    }
    out
}

#[test]
fn the_install_command_installs_the_strokex_binary() {
    let text = readme();
    assert!(
        text.contains("cargo install --locked --path crates/cli\nstrokex render "),
        "README lost its install step"
    );
    let manifest = std::fs::read_to_string(workspace().join("crates/cli/Cargo.toml")).unwrap();
    assert!(manifest.contains("name = \"strokex\""), "{manifest}");
    assert!(workspace().join("crates/cli/src/main.rs").is_file());
}

#[test]
fn the_flag_table_names_flags_strokex_has() {
    let text = readme();
    let table = section(&text, "### Coming from resvg or rsvg-convert");
    let t = TempDir::new();
    let help = format!(
        "{}{}",
        strokex_in(t.path(), &["--help"]).stdout,
        strokex_in(t.path(), &["render", "--help"]).stdout
    );
    let mut rows = 0;
    let mut resvg_flags = Vec::new();
    for line in table.lines().filter(|l| l.starts_with("| ")).skip(1) {
        let cells: Vec<&str> = line.trim_matches('|').split(" | ").collect();
        assert_eq!(cells.len(), 3, "{line}");
        rows += 1;
        resvg_flags.extend(options_in(cells[0]));
        for opt in options_in(cells[2]) {
            // `-w`: "-w, --width"; `--dpi`: "--dpi <".
            let listed = help.contains(&format!("{opt}, --"))
                || help.contains(&format!("{opt} "))
                || help.contains(&format!("{opt}\n"));
            assert!(listed, "README's table names {opt}, which strokex lacks");
        }
    }
    assert!(rows >= 15, "{rows} rows");
    // Every resvg flag that strokex also has is in the table.
    let t_help = strokex_in(t.path(), &["render", "--help"]).stdout;
    for shared in [
        "--dpi",
        "--background",
        "--export-id",
        "--export-area-drawing",
        "--query-all",
        "--font-family",
        "--use-fonts-dir",
        "--skip-system-fonts",
        "--list-fonts",
        "--resources-dir",
        "--languages",
        "--shape-rendering",
        "--text-rendering",
        "--image-rendering",
    ] {
        assert!(t_help.contains(shared), "strokex render lacks {shared}");
        assert!(
            resvg_flags.iter().any(|f| f == shared),
            "the table leaves out {shared}"
        );
    }
}

#[test]
fn the_sharding_examples_use_the_shard_flag() {
    let text = readme();
    let shard_lines: Vec<&str> = text
        .lines()
        .filter(|l| l.starts_with("parallel strokex render") || l.contains("--shard \"$"))
        .collect();
    assert!(shard_lines.len() >= 2, "{shard_lines:?}");
    for l in shard_lines {
        assert!(l.contains(" -o ") && l.contains("--shard "), "{l}");
    }
}

#[test]
fn the_supported_svg_table_says_how_it_was_made() {
    let text = readme();
    let s = section(&text, "## Supported SVG");
    let cmd = "cargo run -p strokex --example suite -- --resvg --depth 1";
    assert!(s.contains(cmd), "the table's command is gone");
    let example =
        std::fs::read_to_string(workspace().join("crates/cli/examples/suite.rs")).unwrap();
    for opt in ["\"--resvg\"", "\"--depth\"", "\"--fails\"", "\"--gpu\""] {
        assert!(example.contains(opt), "the suite example reads no {opt}");
    }
    // One row per top-level folder of the suite, and the total.
    let rows: Vec<&str> = s.lines().filter(|l| l.starts_with("| ")).skip(1).collect();
    for folder in [
        "filters",
        "masking",
        "paint-servers",
        "painting",
        "shapes",
        "structure",
        "text",
    ] {
        assert!(
            rows.iter().any(|r| r.starts_with(&format!("| {folder} |"))),
            "no row for {folder}"
        );
    }
    assert!(rows.iter().any(|r| r.starts_with("| **all** |")));
}
