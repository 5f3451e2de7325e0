//! `strokex render INPUT... -o OUTDIR`: batch conversion.
//!
//! Inputs are files and folders given on the command line and paths listed
//! by `--files-from FILE` (`-`: standard input); [`plan`] says which files
//! are found (`*.svg` and `*.svgz`) and where each PNG goes, and `--shard
//! K/N` keeps every N-th of the sorted entries from the K-th, so N
//! processes (GNU parallel, a Slurm array, a Kubernetes indexed Job) split
//! one conversion with no overlap and no gap. The output folder is created
//! and checked for writing before anything is rendered.
//!
//! Files render in parallel on a local rayon pool (`--jobs N`, default
//! every core). With the GPU backend one device serves the whole batch:
//! each file's stroke expansion and rasterizing take their turns on it
//! while the other files parse, encode and write PNGs on the CPU threads (a
//! pipeline through one device). Each file goes through the same
//! [`render_file`] as single-file rendering, so the PNGs are byte-identical
//! to it. One failed file never stops the others: each failure is printed
//! once, when it happens, with its reason; the summary `N rendered, M
//! failed, K skipped in X.XX s` ends the run on stderr, and the exit code
//! is 1 if any file failed. Progress: [`progress`].

pub mod plan;
pub mod progress;

use std::path::Path;
use std::process::ExitCode;

use anyhow::{anyhow, Context as _, Result};
use rayon::prelude::*;

use strokex::Renderer;

use crate::cli::args::{is_stdio, RenderArgs};
use crate::cli::context::Context;
use crate::cli::pipeline::{render_file, renderer};
use plan::Job;
use progress::{Outcome, Progress};

pub fn run(args: &RenderArgs, ctx: &Context) -> Result<ExitCode> {
    let start = std::time::Instant::now();
    let out_dir = args
        .out_dir
        .as_deref()
        .ok_or_else(|| anyhow!("batch rendering needs an output folder (-o OUTDIR)"))?;
    let listed = match &args.files_from {
        Some(list) => read_list(list)?,
        None => Vec::new(),
    };
    // Font files and folders are checked once, before any work.
    args.opts.svg.fonts.options()?;
    let renderer = renderer(args.opts.backend.into(), ctx).context("nothing was written")?;
    prepare_out_dir(out_dir).with_context(|| out_dir.display().to_string())?;

    let (jobs, bad) = plan::plan(&args.paths, &listed, out_dir);
    let (jobs, bad) = match args.shard {
        Some(s) => {
            let (j, b) = plan::shard(jobs, bad, s);
            ctx.note(format_args!(
                "shard {}/{}: {} files",
                s.k,
                s.n,
                j.len() + b.len()
            ));
            (j, b)
        }
        None => (jobs, bad),
    };
    ctx.note(format_args!("{} files to render", jobs.len()));

    let threads = match args.jobs {
        Some(n) => n as usize,
        None => std::thread::available_parallelism().map_or(1, |n| n.get()),
    };
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| anyhow!("cannot start {threads} render threads: {e}"))?;
    ctx.note(format_args!("{threads} render threads"));

    let progress = Progress::new(jobs.len() + bad.len(), ctx);
    for (input, reason) in &bad {
        progress.done(input, &Outcome::Failed(reason.clone()));
    }
    let outcomes: Vec<Outcome> = pool.install(|| {
        jobs.par_iter()
            .map(|job| {
                let outcome = run_job(job, args, ctx, &progress, &renderer);
                progress.done(&job.input, &outcome);
                outcome
            })
            .collect()
    });
    progress.finish();

    let (mut rendered, mut skipped, mut failed) = (0, 0, bad.len());
    for outcome in &outcomes {
        match outcome {
            Outcome::Rendered => rendered += 1,
            Outcome::Skipped => skipped += 1,
            Outcome::Failed(_) => failed += 1,
        }
    }
    eprintln!(
        "strokex: {rendered} rendered, {failed} failed, {skipped} skipped in {:.2} s",
        start.elapsed().as_secs_f64()
    );
    Ok(if failed == 0 {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}

/// The paths of `--files-from` (module docs of [`plan`]).
fn read_list(list: &Path) -> Result<Vec<std::path::PathBuf>> {
    let shown = if is_stdio(list) {
        "<stdin>".to_string()
    } else {
        list.display().to_string()
    };
    let text =
        crate::cli::pipeline::read_input(list).with_context(|| format!("{shown}: --files-from"))?;
    Ok(plan::listed_paths(&text))
}

/// Creates the output folder and checks that files can be created in it
/// (a probe file, removed at once), so that a read-only or full target
/// fails before any rendering. Errors name no path (the caller adds it).
fn prepare_out_dir(out_dir: &Path) -> Result<()> {
    if out_dir.exists() && !out_dir.is_dir() {
        return Err(anyhow!("the output folder is not a folder"));
    }
    std::fs::create_dir_all(out_dir)
        .map_err(|e| anyhow!("cannot create the output folder: {e}"))?;
    let probe = out_dir.join(format!(".strokex-write-probe-{}", std::process::id()));
    std::fs::write(&probe, b"").map_err(|e| anyhow!("cannot write in the output folder: {e}"))?;
    std::fs::remove_file(&probe)
        .map_err(|e| anyhow!("cannot remove a file from the output folder: {e}"))?;
    Ok(())
}

fn run_job(
    job: &Job,
    args: &RenderArgs,
    ctx: &Context,
    progress: &Progress,
    renderer: &Renderer,
) -> Outcome {
    if args.skip_existing && job.output.exists() {
        return Outcome::Skipped;
    }
    let result = (|| -> Result<Option<String>> {
        if let Some(parent) = job.output.parent() {
            std::fs::create_dir_all(parent)
                .map_err(|e| anyhow!("cannot create the output folder: {e}"))
                .with_context(|| parent.display().to_string())?;
        }
        render_file(&job.input, &job.output, &args.opts, ctx, renderer)
    })();
    match result {
        Ok(warning) => {
            if let Some(w) = warning {
                progress.warn(&w, ctx);
            }
            Outcome::Rendered
        }
        Err(e) => Outcome::Failed(reason(&job.input, &e)),
    }
}

/// The error without its leading `INPUT: ` (the caller names the input).
fn reason(input: &Path, e: &anyhow::Error) -> String {
    let full = format!("{e:#}");
    let prefix = format!("{}: ", input.display());
    match full.strip_prefix(&prefix) {
        Some(rest) => rest.to_string(),
        None => full,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reason_drops_the_input_prefix() {
        let e = anyhow!("SVG data parsing failed").context("dir/bad.svg");
        assert_eq!(
            reason(Path::new("dir/bad.svg"), &e),
            "SVG data parsing failed"
        );
        let e = anyhow!("cannot write").context("out/x.png");
        assert_eq!(
            reason(Path::new("dir/x.svg"), &e),
            "out/x.png: cannot write"
        );
    }
}
