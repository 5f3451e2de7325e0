//! The progress display of a batch: a bar on a terminal, one line per
//! rendered or skipped file on stdout otherwise, nothing with `--quiet`.
//! Each failure is printed once, on stderr, when it happens (through the
//! bar when there is one); the summary counts them at the end.

use std::io::IsTerminal as _;
use std::path::Path;
use std::sync::Mutex;

use crate::cli::context::Context;

/// What became of one job.
#[derive(Debug)]
pub enum Outcome {
    Rendered,
    Skipped,
    Failed(String),
}

/// The progress display: a bar on a terminal, plain lines otherwise,
/// nothing with `--quiet`.
#[derive(Debug)]
pub enum Progress {
    Quiet,
    Lines(Mutex<()>),
    Bar(indicatif::ProgressBar),
}

impl Progress {
    pub fn new(total: usize, ctx: &Context) -> Progress {
        if ctx.quiet {
            Progress::Quiet
        } else if std::io::stderr().is_terminal() && !ctx.verbose {
            let bar = indicatif::ProgressBar::new(total as u64);
            if let Ok(style) = indicatif::ProgressStyle::with_template(
                "{bar:40} {pos}/{len} {elapsed_precise} eta {eta} {wide_msg}",
            ) {
                bar.set_style(style);
            }
            Progress::Bar(bar)
        } else {
            Progress::Lines(Mutex::new(()))
        }
    }

    pub fn done(&self, input: &Path, outcome: &Outcome) {
        let shown = input.display();
        if let Outcome::Failed(reason) = outcome {
            // Printed whatever the verbosity: `-q` silences warnings and
            // progress, never failures.
            let line = format!("strokex: FAILED {shown}: {reason}");
            match self {
                Progress::Bar(bar) => bar.suspend(|| eprintln!("{line}")),
                Progress::Lines(lock) => {
                    let _guard = lock.lock().unwrap_or_else(|e| e.into_inner());
                    eprintln!("{line}");
                }
                Progress::Quiet => eprintln!("{line}"),
            }
        }
        match self {
            Progress::Quiet => {}
            Progress::Lines(lock) => {
                let line = match outcome {
                    Outcome::Rendered => format!("ok {shown}\n"),
                    Outcome::Skipped => format!("skipped {shown}\n"),
                    Outcome::Failed(_) => return,
                };
                let _guard = lock.lock().unwrap_or_else(|e| e.into_inner());
                // A closed stdout only ends the per-file lines.
                let _ = crate::cli::output::print(&line);
            }
            Progress::Bar(bar) => {
                bar.set_message(shown.to_string());
                bar.inc(1);
            }
        }
    }

    pub fn warn(&self, msg: &str, ctx: &Context) {
        match self {
            Progress::Bar(bar) => bar.suspend(|| ctx.warn(msg)),
            _ => ctx.warn(msg),
        }
    }

    pub fn finish(&self) {
        if let Progress::Bar(bar) = self {
            bar.finish_and_clear();
        }
    }
}
