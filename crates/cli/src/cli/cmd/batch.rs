//! `strokex render INPUT... -o OUTDIR`: batch conversion.
//!
//! Inputs are files and folders; folders are searched recursively for
//! `*.svg` (sorted, so the job list is deterministic) and mirrored under
//! OUTDIR (`dir/a/b.svg` → `OUTDIR/a/b.png`); a file given directly goes to
//! `OUTDIR/<stem>.png`. Files render in parallel on a local rayon pool
//! (`--jobs N`, default every core). With the GPU backend one device serves
//! the whole batch: each file's stroke expansion and rasterizing take their
//! turns on it while the other files parse, encode and write PNGs on the
//! CPU threads (a pipeline through one device). Each file goes through the same
//! [`render_file`] as single-file rendering, so
//! the PNGs are byte-identical to it. One failed file never stops the
//! others: each failure is listed at the end with its reason, followed by
//! the summary `N rendered, M failed, K skipped in X.XX s` on stderr, and the
//! exit code is 1 if any file failed.
//!
//! Progress: a progress bar when stderr is a terminal; otherwise one line
//! per file on stdout (`ok PATH`, `skipped PATH`, `FAILED PATH: reason`).
//! `--quiet` silences both (and the warnings), not the failures or the
//! summary.

use std::collections::HashMap;
use std::io::IsTerminal as _;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::Mutex;

use anyhow::{anyhow, Context as _, Result};
use rayon::prelude::*;

use strokex::Renderer;

use crate::cli::args::RenderArgs;
use crate::cli::context::Context;
use crate::cli::pipeline::{render_file, renderer};

/// One file to render.
#[derive(Debug, Clone, PartialEq)]
pub struct Job {
    pub input: PathBuf,
    pub output: PathBuf,
}

/// What became of one job.
#[derive(Debug)]
enum Outcome {
    Rendered,
    Skipped,
    Failed(String),
}

/// The jobs for `inputs` under `out_dir`, in a deterministic order, and
/// the inputs that cannot be rendered (missing, unreadable folder, two
/// inputs writing the same output) with their reason.
pub fn plan(inputs: &[PathBuf], out_dir: &Path) -> (Vec<Job>, Vec<(PathBuf, String)>) {
    let mut jobs = Vec::new();
    let mut bad = Vec::new();
    for input in inputs {
        if input.is_dir() {
            let mut found = Vec::new();
            find_svgs(input, &mut found, &mut bad);
            found.sort();
            for svg in found {
                let rel = svg.strip_prefix(input).unwrap_or(&svg);
                jobs.push(Job {
                    output: out_dir.join(rel).with_extension("png"),
                    input: svg,
                });
            }
        } else if input.exists() {
            // `a.b.svg` → `a.b.png`, like the mirrored paths.
            let name = input.file_name().map(PathBuf::from).unwrap_or_default();
            jobs.push(Job {
                input: input.clone(),
                output: out_dir.join(name).with_extension("png"),
            });
        } else {
            bad.push((
                input.clone(),
                "cannot read: no such file or folder".to_string(),
            ));
        }
    }
    // Two inputs that would write the same output: the first wins.
    let mut seen: HashMap<PathBuf, PathBuf> = HashMap::new();
    jobs.retain(|j| match seen.get(&j.output) {
        Some(first) => {
            bad.push((
                j.input.clone(),
                format!(
                    "{} is already the output of {}",
                    j.output.display(),
                    first.display()
                ),
            ));
            false
        }
        None => {
            seen.insert(j.output.clone(), j.input.clone());
            true
        }
    });
    (jobs, bad)
}

/// Every `*.svg` entry under `dir` (extension case-insensitive),
/// recursively. Symbolic links to folders are not followed (no cycles).
/// Entries named `*.svg` that are not folders are all taken, readable or
/// not (a dangling link, a special file), so that rendering reports them.
/// A folder that cannot be read is recorded in `bad` and the search goes on.
fn find_svgs(dir: &Path, found: &mut Vec<PathBuf>, bad: &mut Vec<(PathBuf, String)>) {
    let entries = match std::fs::read_dir(dir) {
        Ok(e) => e,
        Err(e) => {
            bad.push((dir.to_path_buf(), format!("cannot read the folder: {e}")));
            return;
        }
    };
    for entry in entries {
        let entry = match entry {
            Ok(e) => e,
            Err(e) => {
                bad.push((dir.to_path_buf(), format!("cannot read the folder: {e}")));
                continue;
            }
        };
        let path = entry.path();
        let is_dir = entry.file_type().map(|t| t.is_dir()).unwrap_or(false);
        if is_dir {
            find_svgs(&path, found, bad);
        } else if path
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("svg"))
            && !path.is_dir()
        {
            found.push(path);
        }
    }
}

pub fn run(args: &RenderArgs, ctx: &Context) -> Result<ExitCode> {
    let start = std::time::Instant::now();
    let out_dir = args
        .out_dir
        .as_deref()
        .ok_or_else(|| anyhow!("batch rendering needs an output folder (-o OUTDIR)"))?;
    let renderer = renderer(args.opts.backend.into(), ctx).context("nothing was written")?;
    if out_dir.exists() && !out_dir.is_dir() {
        return Err(anyhow!("the output folder is not a folder"))
            .context(out_dir.display().to_string());
    }
    std::fs::create_dir_all(out_dir)
        .map_err(|e| anyhow!("cannot create the output folder: {e}"))
        .with_context(|| out_dir.display().to_string())?;

    let (jobs, bad) = plan(&args.paths, out_dir);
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

    let mut failures: Vec<(&Path, &str)> =
        bad.iter().map(|(p, r)| (p.as_path(), r.as_str())).collect();
    let (mut rendered, mut skipped) = (0, 0);
    for (job, outcome) in jobs.iter().zip(&outcomes) {
        match outcome {
            Outcome::Rendered => rendered += 1,
            Outcome::Skipped => skipped += 1,
            Outcome::Failed(reason) => failures.push((&job.input, reason)),
        }
    }
    for (input, reason) in &failures {
        eprintln!("strokex: FAILED {}: {reason}", input.display());
    }
    eprintln!(
        "strokex: {rendered} rendered, {} failed, {skipped} skipped in {:.2} s",
        failures.len(),
        start.elapsed().as_secs_f64()
    );
    Ok(if failures.is_empty() {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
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

/// The progress display: a bar on a terminal, plain lines otherwise,
/// nothing with `--quiet`.
#[derive(Debug)]
enum Progress {
    Quiet,
    Lines(Mutex<()>),
    Bar(indicatif::ProgressBar),
}

impl Progress {
    fn new(total: usize, ctx: &Context) -> Progress {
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

    fn done(&self, input: &Path, outcome: &Outcome) {
        let shown = input.display();
        let line = match outcome {
            Outcome::Rendered => format!("ok {shown}\n"),
            Outcome::Skipped => format!("skipped {shown}\n"),
            Outcome::Failed(reason) => format!("FAILED {shown}: {reason}\n"),
        };
        match self {
            Progress::Quiet => {}
            Progress::Lines(lock) => {
                let _guard = lock.lock().unwrap_or_else(|e| e.into_inner());
                // A closed stdout only ends the per-file lines.
                let _ = crate::cli::output::print(&line);
            }
            Progress::Bar(bar) => {
                if let Outcome::Failed(_) = outcome {
                    bar.println(line.trim_end());
                }
                bar.set_message(shown.to_string());
                bar.inc(1);
            }
        }
    }

    fn warn(&self, msg: &str, ctx: &Context) {
        match self {
            Progress::Bar(bar) => bar.suspend(|| ctx.warn(msg)),
            _ => ctx.warn(msg),
        }
    }

    fn finish(&self) {
        if let Progress::Bar(bar) = self {
            bar.finish_and_clear();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn temp_dir(tag: &str) -> PathBuf {
        let d =
            std::env::temp_dir().join(format!("strokex-batch-test-{tag}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    #[test]
    fn plan_mirrors_folders_and_sorts() {
        let d = temp_dir("plan");
        let src = d.join("src");
        std::fs::create_dir_all(src.join("b/c")).unwrap();
        for f in [
            "z.svg",
            "a.SVG",
            "b/c/x.svg",
            "b/y.svg",
            "notes.txt",
            "b/p.png",
        ] {
            std::fs::write(src.join(f), "x").unwrap();
        }
        std::fs::write(d.join("one.svg"), "x").unwrap();
        let out = Path::new("OUT");
        let (jobs, bad) = plan(
            &[src.clone(), d.join("one.svg"), d.join("missing.svg")],
            out,
        );
        let got: Vec<(PathBuf, PathBuf)> = jobs
            .iter()
            .map(|j| {
                (
                    j.input.strip_prefix(&d).unwrap().to_path_buf(),
                    j.output.clone(),
                )
            })
            .collect();
        let want: Vec<(PathBuf, PathBuf)> = [
            ("src/a.SVG", "OUT/a.png"),
            ("src/b/c/x.svg", "OUT/b/c/x.png"),
            ("src/b/y.svg", "OUT/b/y.png"),
            ("src/z.svg", "OUT/z.png"),
            ("one.svg", "OUT/one.png"),
        ]
        .iter()
        .map(|(i, o)| (PathBuf::from(i), PathBuf::from(o)))
        .collect();
        assert_eq!(got, want);
        assert_eq!(bad.len(), 1);
        assert_eq!(bad[0].0, d.join("missing.svg"));
        assert!(bad[0].1.contains("cannot read"), "{}", bad[0].1);
        std::fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn plan_rejects_two_inputs_with_one_output() {
        let d = temp_dir("dup");
        std::fs::create_dir_all(d.join("x")).unwrap();
        std::fs::write(d.join("a.svg"), "x").unwrap();
        std::fs::write(d.join("x/a.svg"), "x").unwrap();
        let (jobs, bad) = plan(&[d.join("a.svg"), d.join("x")], Path::new("o"));
        assert_eq!(jobs.len(), 1);
        assert_eq!(jobs[0].input, d.join("a.svg"));
        assert_eq!(bad.len(), 1);
        assert_eq!(bad[0].0, d.join("x/a.svg"));
        assert!(bad[0].1.contains("already the output of"), "{}", bad[0].1);
        std::fs::remove_dir_all(&d).unwrap();
    }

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
