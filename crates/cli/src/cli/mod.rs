//! The command line: parse arguments ([`args`]), turn them into library
//! [`strokex::Options`], run the command ([`cmd`]), print any error as
//! `strokex: <file>: <problem>` and exit 1 (2 for comparisons that could
//! not be made, [`exit`]). Usage errors are clap's and exit 2.
//!
//! Modules, leaves first: [`args`] (clap definitions and their conversion
//! to options), [`context`] (verbosity), [`output`] (atomic writes, stdout),
//! [`pipeline`] (one file rendered and written, shared by single-file and
//! batch rendering), [`golden`] (`render --expect`), [`exit`] (exit
//! codes), [`cmd`] (one module per subcommand).

mod args;
mod cmd;
mod context;
mod exit;
mod golden;
mod output;
mod pipeline;

use std::process::ExitCode;

use clap::{CommandFactory as _, Parser};

pub fn main() -> ExitCode {
    quiet_headless_wsi();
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
            ExitCode::from(exit::code_of(&e))
        }
    }
}

/// wgpu's Vulkan backend probes window-system support even for compute
/// work, and on a headless machine without `XDG_RUNTIME_DIR` libwayland
/// prints `error: XDG_RUNTIME_DIR is invalid or not set` for every device
/// probe, which reads like a strokex failure. strokex draws no window, so
/// when neither `XDG_RUNTIME_DIR` nor `WAYLAND_DISPLAY` is set it points
/// `XDG_RUNTIME_DIR` (for its own process only) at a path that does not
/// exist: the probe then fails quietly, as it should. This runs first in
/// `main`, before any other thread exists.
fn quiet_headless_wsi() {
    if std::env::var_os("XDG_RUNTIME_DIR").is_none()
        && std::env::var_os("WAYLAND_DISPLAY").is_none()
    {
        std::env::set_var("XDG_RUNTIME_DIR", "/nonexistent/strokex-headless");
    }
}
