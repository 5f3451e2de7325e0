//! `strokex`: headless SVG-to-raster renderer built on GPU stroke expansion.
//!
//! Thin entry point: parse arguments ([`args`]), run the command ([`cmd`]),
//! print any error as `strokex: <file>: <problem>` and exit 1. Usage errors
//! are clap's and exit 2.

mod args;
mod cmd;
mod context;
mod load;
mod output;
mod size;

use std::process::ExitCode;

use clap::Parser;

fn main() -> ExitCode {
    let cli = args::Cli::parse();
    let ctx = context::Context::from_args(&cli.global);
    match cmd::run(&cli.command, &ctx) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            // `{:#}` prints the whole context chain: "file: problem: cause".
            eprintln!("strokex: {e:#}");
            ExitCode::from(1)
        }
    }
}
