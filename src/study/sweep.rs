//! `slitflow sweep`: many scenarios, one `slitflow run` process each, `--jobs` at a time, and
//! a table of their summaries. Settled tanks that more than one case reads are settled first,
//! once each (`slitflow settle`), so the cases of a shape do not settle it side by side.
//!
//! The sweep is first written down as a [`Manifest`] (`OUT/manifest.json`): its settle jobs
//! and its run jobs, each a `slitflow` command line with its log. The same manifest runs
//! here (`--jobs N`), as a Slurm job array ([`super::slurm`], one task per job, `--task N`),
//! and is what `--status` reads ([`super::status`]). A run job that finds a checkpoint of its
//! case resumes it, so a requeued task or a sweep started again goes on where it stopped.

use super::table::{self, RunRow};
use crate::error::Error;
use crate::output::write_atomically;
use crate::scenario;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;

/// The scenario files of `inputs`: files as given, folders as their `*.toml` files, sorted.
pub fn scenario_files(inputs: &[PathBuf]) -> Result<Vec<PathBuf>, Error> {
    let mut files = Vec::new();
    for p in inputs {
        if p.is_dir() {
            let mut found: Vec<PathBuf> = std::fs::read_dir(p)
                .map_err(|e| Error::io(p, e))?
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|f| f.extension().is_some_and(|x| x == "toml"))
                .collect();
            found.sort();
            files.extend(found);
        } else {
            files.push(p.clone());
        }
    }
    if files.is_empty() {
        return Err(Error::Usage("the sweep found no scenario files".into()));
    }
    Ok(files)
}

/// The manifest's file in a sweep's folder.
pub const MANIFEST: &str = "manifest.json";

/// One job of a sweep: a `slitflow` command line, what it is, and its log.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Job {
    /// What it does: the scenario file of a run, `settle <tank>` for a settling.
    pub label: String,
    /// The arguments of `slitflow`.
    pub args: Vec<String>,
    /// Its log file.
    pub log: PathBuf,
    /// What it writes: the run's output folder, or the settled tank's file.
    pub out: PathBuf,
}

/// Every job of a sweep: the settlings first (their tanks are read by the runs), then the
/// runs. Paths are absolute, so a job runs from any folder.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Manifest {
    /// The settlings of tanks that more than one case reads and that do not exist yet.
    pub settles: Vec<Job>,
    /// One run per scenario file.
    pub runs: Vec<Job>,
}

impl Manifest {
    /// The sweep of `files` into `out/<file stem>` with the `--set` overrides `set`.
    pub fn new(files: &[PathBuf], out: &Path, set: &[String]) -> Result<Self, Error> {
        let absolute = |p: &Path| std::path::absolute(p).map_err(|e| Error::io(p, e));
        let out = absolute(out)?;
        let overrides: Vec<String> = set
            .iter()
            .flat_map(|s| ["--set".into(), s.clone()])
            .collect();
        let mut tanks: BTreeMap<PathBuf, (PathBuf, usize)> = BTreeMap::new();
        let mut runs = Vec::new();
        for f in files {
            let f = absolute(f)?;
            let source = f.display().to_string();
            let text = scenario::with_overrides(&scenario::read_file(&f)?, &source, set)?;
            let s = scenario::parse_str(&text, &source)?;
            if let Some(p) = s.assembly.as_ref().and_then(|a| a.settled.as_ref()) {
                let path = f.parent().unwrap_or(Path::new(".")).join(p);
                tanks.entry(path).or_insert((f.clone(), 0)).1 += 1;
            }
            let dir = out.join(stem(&f));
            let mut args = vec!["run".into(), source.clone()];
            args.extend(["--out".into(), dir.display().to_string()]);
            args.extend(["--threads".into(), "1".into()]);
            args.extend(overrides.iter().cloned());
            runs.push(Job {
                label: source,
                args,
                log: out.join(format!("{}.log", stem(&f))),
                out: dir,
            });
        }
        let settles = tanks
            .iter()
            .filter(|(path, (_, uses))| *uses > 1 && !path.exists())
            .map(|(path, (f, _))| {
                let mut args = vec!["settle".into(), f.display().to_string()];
                args.extend(["--threads".into(), "1".into()]);
                args.extend(overrides.iter().cloned());
                Job {
                    label: format!("settle {}", path.display()),
                    args,
                    log: out.join(format!("settle-{}.log", stem(f))),
                    out: path.clone(),
                }
            })
            .collect();
        Ok(Self { settles, runs })
    }

    /// Writes it to `out/manifest.json`.
    pub fn write(&self, out: &Path) -> Result<(), Error> {
        std::fs::create_dir_all(out).map_err(|e| Error::io(out, e))?;
        let json = serde_json::to_string_pretty(self).expect("a manifest serialises");
        write_atomically(&out.join(MANIFEST), json.as_bytes())
    }

    /// Reads `out/manifest.json`.
    pub fn read(out: &Path) -> Result<Self, Error> {
        let path = out.join(MANIFEST);
        let text = std::fs::read_to_string(&path).map_err(|e| Error::io(&path, e))?;
        serde_json::from_str(&text)
            .map_err(|e| Error::Usage(format!("{}: not a sweep manifest: {e}", path.display())))
    }
}

/// The name of a case: its file's stem.
fn stem(f: &Path) -> String {
    f.file_stem()
        .map_or_else(|| "case".into(), |s| s.to_string_lossy().into_owned())
}

/// Runs `job` as a child `slitflow` process writing into its log; true when it succeeded.
fn child(exe: &Path, job: &Job) -> bool {
    std::fs::File::create(&job.log)
        .and_then(|f| {
            Command::new(exe)
                .args(&job.args)
                .stdout(f.try_clone()?)
                .stderr(f)
                .status()
        })
        .is_ok_and(|s| s.success())
}

/// Replaces this process by `job`, appending to its log (a Slurm task: the signals Slurm
/// sends the task then reach the run). Returns only on failure.
pub fn exec(job: &Job) -> Error {
    use std::os::unix::process::CommandExt;
    let exe = match std::env::current_exe() {
        Ok(exe) => exe,
        Err(e) => return Error::io("slitflow executable", e),
    };
    let log = std::fs::OpenOptions::new()
        .create(true)
        .append(true)
        .open(&job.log)
        .and_then(|f| Ok((f.try_clone()?, f)));
    match log {
        Ok((out, err)) => Error::io(
            &exe,
            Command::new(&exe)
                .args(&job.args)
                .stdout(out)
                .stderr(err)
                .exec(),
        ),
        Err(e) => Error::io(&job.log, e),
    }
}

/// Runs the sweep of `manifest` here, `jobs` at a time, writing the manifest and
/// `out/sweep.csv`. Returns the rows and the jobs that failed.
pub fn sweep(
    manifest: &Manifest,
    out: &Path,
    jobs: usize,
) -> Result<(Vec<RunRow>, Vec<String>), Error> {
    let exe = std::env::current_exe().map_err(|e| Error::io("slitflow executable", e))?;
    manifest.write(out)?;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs.max(1))
        .build()
        .map_err(|e| Error::Usage(format!("cannot start {jobs} jobs: {e}")))?;
    let run_all = |list: &[Job]| -> Vec<String> {
        pool.install(|| {
            list.par_iter()
                .filter_map(|job| {
                    eprintln!("sweep: {}", job.label);
                    let ok = child(&exe, job);
                    eprintln!(
                        "sweep: {} {}",
                        job.label,
                        if ok { "done" } else { "FAILED" }
                    );
                    (!ok).then(|| job.label.clone())
                })
                .collect()
        })
    };
    let mut failed = run_all(&manifest.settles);
    failed.extend(run_all(&manifest.runs));
    let dirs: Vec<PathBuf> = manifest
        .runs
        .iter()
        .map(|j| j.out.clone())
        .filter(|d| d.join("summary.json").is_file())
        .collect();
    let rows = if dirs.is_empty() {
        Vec::new()
    } else {
        table::read_runs(&dirs)?
    };
    write_atomically(&out.join("sweep.csv"), table::csv(&rows).as_bytes())?;
    Ok((rows, failed))
}
