//! One module per subcommand.

pub mod expand;
pub mod info;
pub mod render;

use anyhow::Result;

use crate::args::Command;
use crate::context::Context;

pub fn run(command: &Command, ctx: &Context) -> Result<()> {
    match command {
        Command::Render(a) => render::run(a, ctx),
        Command::Info(a) => info::run(a, ctx),
        Command::Expand(a) => expand::run(a, ctx),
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
