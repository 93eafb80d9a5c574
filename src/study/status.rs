//! `slitflow sweep --status OUT`: where each job of a sweep stands, from the files in its
//! folder: done, stopped with a checkpoint (resumable), running, failed or missing.

use super::sweep::{Job, Manifest};
use crate::checkpoint::Checkpoint;
use crate::error::Error;
use std::path::Path;
use std::time::{Duration, SystemTime};

/// A log written to within this long belongs to a running job (a run writes a progress line
/// a minute into its log).
const FRESH: Duration = Duration::from_secs(180);

/// Where one job stands.
#[derive(Debug, Clone, PartialEq)]
pub enum State {
    /// Finished: the stop reason of a run (`at_rest`, `max_time`, `completed`), or `settled`.
    Done(String),
    /// Not running, with a checkpoint at this step to resume from.
    Stopped(u64),
    /// Its log was written to in the last three minutes (the checkpoint's step, if any).
    Running(Option<u64>),
    /// Ended without its outputs, or stopped by an instability: why.
    Failed(String),
    /// Not started.
    Missing,
}

impl std::fmt::Display for State {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        match self {
            State::Done(r) => write!(f, "done ({r})"),
            State::Stopped(s) => write!(f, "stopped (checkpoint at step {s}; resumable)"),
            State::Running(Some(s)) => write!(f, "running (checkpoint at step {s})"),
            State::Running(None) => write!(f, "running"),
            State::Failed(why) => write!(f, "failed ({why})"),
            State::Missing => write!(f, "missing"),
        }
    }
}

/// The state of every job of the sweep in `out` (settlings first), by label.
pub fn status(out: &Path) -> Result<Vec<(String, State)>, Error> {
    let manifest = Manifest::read(out)?;
    let settles = manifest.settles.iter().map(|j| (j, true));
    let runs = manifest.runs.iter().map(|j| (j, false));
    settles
        .chain(runs)
        .map(|(job, settle)| Ok((job.label.clone(), of(job, settle)?)))
        .collect()
}

/// Where `job` stands (a settling when `settle`, else a run).
pub fn of(job: &Job, settle: bool) -> Result<State, Error> {
    let fresh = std::fs::metadata(&job.log)
        .and_then(|m| m.modified())
        .ok()
        .map(|t| SystemTime::now().duration_since(t).unwrap_or_default() < FRESH);
    if settle {
        return Ok(match (job.out.exists(), fresh) {
            (true, _) => State::Done("settled".into()),
            (false, Some(true)) => State::Running(None),
            (false, Some(false)) => State::Failed(last_error(job)),
            (false, None) => State::Missing,
        });
    }
    let summary = std::fs::read_to_string(job.out.join("summary.json")).ok();
    let reason = summary
        .and_then(|s| serde_json::from_str::<serde_json::Value>(&s).ok())
        .and_then(|v| v["stop_reason"].as_str().map(str::to_owned));
    let checkpoint = Checkpoint::newest(&job.out)
        .ok()
        .flatten()
        .map(|(c, _)| c.state.step);
    Ok(match (reason, checkpoint, fresh) {
        (_, c, Some(true)) if c.is_some() || !job.out.join("summary.json").exists() => {
            State::Running(c)
        }
        (Some(r), _, _) if ["at_rest", "max_time", "completed"].contains(&r.as_str()) => {
            State::Done(r)
        }
        (_, Some(step), _) => State::Stopped(step),
        (Some(r), None, _) => State::Failed(r),
        (None, None, Some(_)) => State::Failed(last_error(job)),
        (None, None, None) => State::Missing,
    })
}

/// The last error line of a job's log, or a note that it has none.
fn last_error(job: &Job) -> String {
    std::fs::read_to_string(&job.log)
        .ok()
        .and_then(|t| {
            t.lines()
                .rev()
                .find(|l| l.contains("error"))
                .map(str::to_owned)
        })
        .unwrap_or_else(|| format!("ended without its outputs; see {}", job.log.display()))
}
