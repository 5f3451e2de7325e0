//! One module per subcommand.

pub mod batch;
pub mod compare;
pub mod expand;
pub mod info;
pub mod render;

use std::process::ExitCode;

use anyhow::Result;

use crate::args::Command;
use crate::context::Context;

/// Run the command. `Ok(code)` when the command reported its own outcome
/// (a batch with failures exits 1 after its summary); `Err` is printed by
/// `main` and exits 1.
pub fn run(command: &Command, ctx: &Context) -> Result<ExitCode> {
    match command {
        Command::Render(a) => render::run(a, ctx),
        Command::Compare(a) => compare::run(a, ctx),
        Command::Info(a) => info::run(a, ctx).map(|()| ExitCode::SUCCESS),
        Command::Expand(a) => expand::run(a, ctx).map(|()| ExitCode::SUCCESS),
    }
}

/// Warn about scene features the renderer does not draw yet.
pub fn warn_unsupported(scene: &crate::load::Scene, ctx: &Context) {
    if !scene.encoding.unsupported.is_empty() {
        ctx.warn(format_args!(
            "{}: not drawn yet: {}",
            scene.path.display(),
            scene.encoding.unsupported.join(", ")
        ));
    }
}
