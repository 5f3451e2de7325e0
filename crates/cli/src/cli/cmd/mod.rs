//! One module per subcommand. `render` with one input and one PNG output
//! is [`render`]; with an output folder it is [`batch`].

pub mod batch;
pub mod compare;
pub mod expand;
pub mod info;
pub mod render;

use std::process::ExitCode;

use anyhow::Result;

use crate::cli::args::Command;
use crate::cli::context::Context;

/// Run the command. `Ok(code)` when the command reported its own outcome
/// (a batch with failures exits 1 after its summary); `Err` is printed by
/// `main` and exits 1, or with its [`crate::cli::exit::Coded`] code.
pub fn run(command: &Command, ctx: &Context) -> Result<ExitCode> {
    match command {
        Command::Render(a) if a.list_fonts => render::list_fonts(a),
        Command::Render(a) if a.query_all => render::query_all(a, &a.paths[0]),
        Command::Render(a) => match a.single() {
            Some((input, output)) => render::run(a, input, output, ctx),
            None => batch::run(a, ctx),
        },
        Command::Compare(a) => compare::run(a, ctx),
        Command::Info(a) => info::run(a, ctx).map(|()| ExitCode::SUCCESS),
        Command::Expand(a) => expand::run(a, ctx).map(|()| ExitCode::SUCCESS),
    }
}
