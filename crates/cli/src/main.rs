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

use clap::{CommandFactory as _, Parser};

fn main() -> ExitCode {
    let cli = args::Cli::parse();
    if let args::Command::Render(r) = &cli.command {
        if let Some(msg) = r.usage_error() {
            let mut cmd = args::Cli::command();
            cmd.build();
            let render = cmd
                .find_subcommand_mut("render")
                .expect("render subcommand");
            render
                .error(clap::error::ErrorKind::WrongNumberOfValues, msg)
                .exit();
        }
    }
    let ctx = context::Context::from_args(&cli.global);
    match cmd::run(&cli.command, &ctx) {
        Ok(code) => code,
        Err(e) => {
            // `{:#}` prints the whole context chain: "file: problem: cause".
            eprintln!("strokex: {e:#}");
            ExitCode::from(1)
        }
    }
}
