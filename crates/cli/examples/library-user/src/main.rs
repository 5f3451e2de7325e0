//! `library-user IN.svg OUT.png`: renders with `strokex::render_svg` and the
//! default options, and writes the PNG.

use std::process::ExitCode;

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [input, output] = args.as_slice() else {
        eprintln!("usage: library-user IN.svg OUT.png");
        return ExitCode::from(2);
    };
    let run = || -> Result<(), String> {
        let svg = std::fs::read(input).map_err(|e| e.to_string())?;
        let image =
            strokex::render_svg(&svg, &strokex::Options::default()).map_err(|e| e.to_string())?;
        std::fs::write(output, image.to_png()).map_err(|e| e.to_string())
    };
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("library-user: {input}: {e}");
            ExitCode::from(1)
        }
    }
}
