//! What every command shares: verbosity. Warnings go to stderr unless
//! `--quiet`; progress notes only with `--verbose`. Errors are not printed
//! here but returned, and `main` prints them whatever the verbosity.

use crate::cli::args::GlobalArgs;

#[derive(Debug, Clone, Copy, Default)]
pub struct Context {
    pub verbose: bool,
    pub quiet: bool,
}

impl Context {
    pub fn from_args(g: &GlobalArgs) -> Context {
        Context {
            verbose: g.verbose,
            quiet: g.quiet,
        }
    }

    /// A warning, silenced by `--quiet`.
    pub fn warn(&self, msg: impl std::fmt::Display) {
        if !self.quiet {
            eprintln!("strokex: warning: {msg}");
        }
    }

    /// A progress note, shown with `--verbose`.
    pub fn note(&self, msg: impl std::fmt::Display) {
        if self.verbose {
            eprintln!("strokex: {msg}");
        }
    }
}
