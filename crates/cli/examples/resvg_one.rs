//! Renders one SVG to PNG with resvg 0.50 (the reference renderer), at the
//! SVG's own size, as `strokex render IN.svg OUT.png` does: the per-file
//! peer of `benches/batch.sh`, which runs it once per file (there is no
//! resvg command-line tool on this project's machines).
//!
//! ```sh
//! cargo run --release -p strokex --example resvg_one -- IN.svg OUT.png
//! ```
//!
//! Like strokex, it loads the system fonts only when the file may hold
//! text (`<text` in its bytes), and resolves relative references against
//! the file's folder. Exit 1 with a message on any error, 2 on bad usage.

use std::path::Path;
use std::process::ExitCode;

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [input, output] = args.as_slice() else {
        eprintln!("usage: resvg_one IN.svg OUT.png");
        return ExitCode::from(2);
    };
    match run(Path::new(input), Path::new(output)) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("resvg_one: {input}: {e}");
            ExitCode::from(1)
        }
    }
}

fn run(input: &Path, output: &Path) -> Result<(), String> {
    let data = std::fs::read(input).map_err(|e| format!("cannot read: {e}"))?;
    let mut opt = usvg::Options {
        resources_dir: std::fs::canonicalize(input)
            .ok()
            .and_then(|p| p.parent().map(Path::to_path_buf)),
        ..usvg::Options::default()
    };
    if data.windows(5).any(|w| w == b"<text") {
        opt.fontdb_mut().load_system_fonts();
    }
    let tree = usvg::Tree::from_data(&data, &opt).map_err(|e| e.to_string())?;
    let size = tree.size().to_int_size();
    let mut pixmap = tiny_skia::Pixmap::new(size.width(), size.height())
        .ok_or_else(|| format!("cannot allocate {}x{}", size.width(), size.height()))?;
    resvg::render(&tree, tiny_skia::Transform::default(), &mut pixmap.as_mut());
    pixmap
        .save_png(output)
        .map_err(|e| format!("{}: {e}", output.display()))
}
