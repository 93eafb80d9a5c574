//! `slitflow sweep`: many scenarios, one `slitflow run` process each, `--jobs` at a time, and
//! a table of their summaries. Settled tanks that more than one case reads are settled first,
//! once each (`slitflow settle`), so the cases of a shape do not settle it side by side.

use super::table::{self, RunRow};
use crate::error::Error;
use crate::output::write_atomically;
use crate::scenario;
use rayon::prelude::*;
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

/// How one child process ended.
struct Outcome {
    label: String,
    ok: bool,
}

/// Runs `slitflow ARGS` and reports whether it succeeded.
fn child(exe: &Path, args: &[String], label: String, log: &Path) -> Outcome {
    let ok = std::fs::File::create(log)
        .and_then(|f| {
            Command::new(exe)
                .args(args)
                .stdout(f.try_clone()?)
                .stderr(f)
                .status()
        })
        .is_ok_and(|s| s.success());
    Outcome { label, ok }
}

/// Runs every scenario of `files` into `out/<file stem>` with the `--set` overrides `set`,
/// `jobs` at a time, and writes `out/sweep.csv`. Returns the rows and the cases that failed.
pub fn sweep(
    files: &[PathBuf],
    out: &Path,
    jobs: usize,
    set: &[String],
) -> Result<(Vec<RunRow>, Vec<String>), Error> {
    let exe = std::env::current_exe().map_err(|e| Error::io("slitflow executable", e))?;
    std::fs::create_dir_all(out).map_err(|e| Error::io(out, e))?;
    let overrides: Vec<String> = set
        .iter()
        .flat_map(|s| ["--set".into(), s.clone()])
        .collect();

    let mut tanks: BTreeMap<PathBuf, (PathBuf, usize)> = BTreeMap::new();
    for f in files {
        let text =
            scenario::with_overrides(&scenario::read_file(f)?, &f.display().to_string(), set)?;
        let s = scenario::parse_str(&text, &f.display().to_string())?;
        if let Some(p) = s.assembly.as_ref().and_then(|a| a.settled.as_ref()) {
            let path = f.parent().unwrap_or(Path::new(".")).join(p);
            tanks.entry(path).or_insert((f.clone(), 0)).1 += 1;
        }
    }
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs.max(1))
        .build()
        .map_err(|e| Error::Usage(format!("cannot start {jobs} jobs: {e}")))?;
    let stem = |f: &Path| {
        f.file_stem()
            .map_or_else(|| "case".into(), |s| s.to_string_lossy().into_owned())
    };
    let settles: Vec<Outcome> = pool.install(|| {
        tanks
            .par_iter()
            .filter(|(path, (_, uses))| *uses > 1 && !path.exists())
            .map(|(path, (f, _))| {
                let mut args = vec!["settle".into(), f.display().to_string(), "--quiet".into()];
                args.extend(["--threads".into(), "1".into()]);
                args.extend(overrides.iter().cloned());
                let log = out.join(format!("settle-{}.log", stem(f)));
                eprintln!("sweep: settling {}", path.display());
                child(&exe, &args, format!("settle {}", path.display()), &log)
            })
            .collect()
    });
    let runs: Vec<Outcome> = pool.install(|| {
        files
            .par_iter()
            .map(|f| {
                let dir = out.join(stem(f));
                let mut args = vec!["run".into(), f.display().to_string(), "--quiet".into()];
                args.extend(["--out".into(), dir.display().to_string()]);
                args.extend(["--threads".into(), "1".into()]);
                args.extend(overrides.iter().cloned());
                eprintln!("sweep: running {}", f.display());
                let outcome = child(
                    &exe,
                    &args,
                    f.display().to_string(),
                    &out.join(format!("{}.log", stem(f))),
                );
                eprintln!(
                    "sweep: {} {}",
                    f.display(),
                    if outcome.ok { "done" } else { "FAILED" }
                );
                outcome
            })
            .collect()
    });
    let failed: Vec<String> = settles
        .iter()
        .chain(&runs)
        .filter(|o| !o.ok)
        .map(|o| o.label.clone())
        .collect();
    let dirs: Vec<PathBuf> = files
        .iter()
        .map(|f| out.join(stem(f)))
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
