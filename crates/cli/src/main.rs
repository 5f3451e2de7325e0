//! `strokex`: headless SVG-to-raster renderer built on GPU stroke expansion.
//!
//! Thin entry point: the command line lives in [`cli`], the renderer in the
//! `strokex` library.

mod cli;

fn main() -> std::process::ExitCode {
    cli::main()
}
