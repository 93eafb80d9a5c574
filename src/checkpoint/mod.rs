//! Checkpoints: everything the next step of a run needs, so that a run killed or preempted
//! goes on from where it was and ends with the same bits as one that never stopped.
//!
//! A checkpoint holds the run's provenance (the resolved scenario in full, its overrides and
//! seed), the bodies and walls it was built from, the simulation's state between two steps
//! ([`SimState`]: bodies, spheres, both candidate lists with every contact's tangential
//! history, the skin tracker, the energy ledger, the step), the energy samples so far, the
//! rest detector and the flume's measurements (front, arrival, trapping, portions, their
//! rows). It is written at the boundary between two steps, every
//! `output.checkpoint_interval` simulated seconds and every `output.checkpoint_minutes` of
//! wall-clock time, into the two slots of [`file`] in turn. Settling a tank writes them too,
//! phase by phase; each records its [`Stage`], and the newest is the one furthest into the
//! run.

pub mod file;

use crate::body::BodyTemplate;
use crate::energy::EnergySample;
use crate::error::Error;
use crate::measure::{FlumeMonitor, RestDetector};
use crate::output::{write_atomically, Provenance};
use crate::scenario::{Scenario, WallSpec};
use crate::simulation::{SimState, Simulation};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// What a run was built from, fixed for its whole length. Scenario types go as JSON (they
/// use serde features a compact binary format cannot read back).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Origin {
    /// The run's provenance, JSON.
    pub provenance: String,
    /// The walls, JSON.
    pub walls: String,
    /// The bodies as first built (their shapes and materials; the state is in `state`).
    pub templates: Vec<BodyTemplate>,
    /// Indices of the dam posts among the walls.
    pub posts: Vec<usize>,
    /// Height H_i of a settled column before its release, m.
    pub settled_height: Option<f64>,
}

impl Origin {
    /// The origin of a run of `provenance` built from `templates` among `walls`.
    pub fn new(
        provenance: &Provenance,
        (templates, walls, posts): (&[BodyTemplate], &[WallSpec], &[usize]),
        settled_height: Option<f64>,
    ) -> Self {
        Self {
            provenance: serde_json::to_string(provenance).expect("a provenance serialises"),
            walls: serde_json::to_string(walls).expect("walls serialise"),
            templates: templates.to_vec(),
            posts: posts.to_vec(),
            settled_height,
        }
    }

    /// The provenance it was written with.
    pub fn provenance(&self) -> Result<Provenance, String> {
        serde_json::from_str(&self.provenance).map_err(|e| format!("provenance: {e}"))
    }

    /// Its walls.
    pub fn walls(&self) -> Result<Vec<WallSpec>, String> {
        serde_json::from_str(&self.walls).map_err(|e| format!("walls: {e}"))
    }

    /// True when it ran `scenario` (the resolved scenario, every default filled in).
    pub fn ran(&self, scenario: &Scenario) -> bool {
        self.provenance().is_ok_and(|p| p.scenario == *scenario)
    }
}

/// The part of a run a checkpoint was written in.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum Stage {
    /// Settling the tank with the gate closed: `phase` 0 (spheres) or 1 (clumps in their
    /// place), after `time_before` s of earlier phases.
    Settling {
        /// The settling phase.
        phase: usize,
        /// Simulated time of the phases before it, s.
        time_before: f64,
    },
    /// The run itself (a release, or a plain run for its duration).
    Run,
}

/// A run between two steps.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Checkpoint {
    /// The part of the run it was written in.
    pub stage: Stage,
    /// What the run (or the settling phase) was built from.
    pub origin: Origin,
    /// The simulation.
    pub state: SimState,
    /// The energy samples so far (rows of `energy.csv`).
    pub series: Vec<EnergySample>,
    /// The rest criterion's detector.
    pub rest: Option<RestDetector>,
    /// The flume's measurements.
    pub monitor: Option<FlumeMonitor>,
}

impl Checkpoint {
    /// Reads the newest whole checkpoint of `dir`; a damaged or cut one is reported and the
    /// other used. `None` when `dir` has none; an error when every one is damaged.
    pub fn newest(dir: &Path) -> Result<Option<(Checkpoint, PathBuf)>, Error> {
        let mut best: Option<(Checkpoint, PathBuf)> = None;
        let mut damaged = Vec::new();
        for path in file::existing(dir) {
            let bytes = std::fs::read(&path).map_err(|e| Error::io(&path, e))?;
            let read = file::unframe(&bytes).and_then(|p| {
                postcard::from_bytes::<Checkpoint>(p).map_err(|e| format!("undecodable: {e}"))
            });
            match read {
                Ok(c) if best.as_ref().is_none_or(|b| c.is_after(&b.0)) => {
                    best = Some((c, path));
                }
                Ok(_) => {}
                Err(why) => damaged.push(format!("{}: {why}", path.display())),
            }
        }
        for d in &damaged {
            eprintln!("slitflow: skipping a damaged checkpoint: {d}");
        }
        match (best, damaged.is_empty()) {
            (None, false) => Err(Error::Checkpoint(format!(
                "no whole checkpoint in {}: {}",
                dir.display(),
                damaged.join("; ")
            ))),
            (best, _) => Ok(best),
        }
    }

    /// True when it was written later in the run than `other`: in a later stage, or at a
    /// later step of the same one.
    pub fn is_after(&self, other: &Checkpoint) -> bool {
        let stage = |c: &Checkpoint| match c.stage {
            Stage::Settling { phase, .. } => phase,
            Stage::Run => usize::MAX,
        };
        (stage(self), self.state.step) > (stage(other), other.state.step)
    }

    /// Removes the checkpoints of `dir` (a run that ended needs them no more).
    pub fn remove_all(dir: &Path) -> Result<(), Error> {
        for p in file::existing(dir) {
            std::fs::remove_file(&p).map_err(|e| Error::io(&p, e))?;
        }
        Ok(())
    }
}

/// Writes a run's checkpoints when they are due.
pub struct Writer {
    dir: PathBuf,
    stage: Stage,
    origin: Origin,
    every_steps: Option<u64>,
    every_wall: Option<Duration>,
    last_wall: Instant,
    next_slot: usize,
}

impl Writer {
    /// Checkpoints of `stage` of the run built as `origin` into `dir`, every `every_steps`
    /// steps and every `every_wall` of wall-clock time (either may be absent). The first goes
    /// into the slot that does not hold the newest checkpoint there.
    pub fn new(
        dir: &Path,
        (stage, origin): (Stage, Origin),
        every_steps: Option<u64>,
        every_wall: Option<Duration>,
    ) -> Self {
        let newest = Checkpoint::newest(dir).ok().flatten().map(|(_, p)| p);
        let next_slot = match newest {
            Some(p) if p.ends_with(file::SLOTS[0]) => 1,
            _ => 0,
        };
        Self {
            dir: dir.to_path_buf(),
            stage,
            origin,
            every_steps,
            every_wall,
            last_wall: Instant::now(),
            next_slot,
        }
    }

    /// True when a checkpoint is due before step `n`.
    pub fn due(&self, n: u64) -> bool {
        self.every_steps.is_some_and(|k| n.is_multiple_of(k))
            || self
                .every_wall
                .is_some_and(|w| self.last_wall.elapsed() >= w)
    }

    /// Writes the checkpoint of `sim` between two steps, with the samples, the rest detector
    /// and the flume's measurements so far.
    pub fn write(
        &mut self,
        sim: &Simulation,
        series: &[EnergySample],
        rest: Option<&RestDetector>,
        monitor: Option<&FlumeMonitor>,
    ) -> Result<PathBuf, Error> {
        let checkpoint = Checkpoint {
            stage: self.stage,
            origin: self.origin.clone(),
            state: sim.state(),
            series: series.to_vec(),
            rest: rest.cloned(),
            monitor: monitor.cloned(),
        };
        let payload = postcard::to_stdvec(&checkpoint)
            .map_err(|e| Error::Checkpoint(format!("encoding: {e}")))?;
        std::fs::create_dir_all(&self.dir).map_err(|e| Error::io(&self.dir, e))?;
        let path = self.dir.join(file::SLOTS[self.next_slot]);
        write_atomically(&path, &file::frame(&payload))?;
        self.next_slot = 1 - self.next_slot;
        self.last_wall = Instant::now();
        Ok(path)
    }
}
