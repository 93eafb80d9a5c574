//! The common benchmark (engine issue): a lattice of 10,108 spheres collapsing in a box once
//! one wall is removed. The same case was timed with LAMMPS, LIGGGHTS and ESyS-Particle on
//! this kind of machine; the scenario is `scenarios/bench.toml`. Any other scenario can be
//! timed the same way; a flume's (or a column's) from the release of its settled tank, as
//! `slitflow run` starts it, so that the paper's cases are timed in the state they run in.
//! The host's state over the timed steps is measured with them ([`host`]).

pub mod host;

use self::host::{HostState, HostWatch};
use crate::assembly::SettledTank;
use crate::error::Error;
use crate::run::{prepare, settled_path};
use crate::scenario::Scenario;
use crate::simulation::StageTimes;
use serde::Serialize;
use std::path::Path;
use std::time::Instant;

/// The embedded benchmark scenario.
pub const BENCH_SCENARIO: &str = include_str!("../../scenarios/bench.toml");
/// Name of the embedded benchmark scenario in messages.
pub const BENCH_SCENARIO_NAME: &str = "<embedded scenarios/bench.toml>";

/// What one benchmark run measured.
#[derive(Debug, Clone, Serialize)]
pub struct BenchResult {
    /// Bodies times timed steps per wall-clock second.
    pub particle_steps_per_second: f64,
    /// Threads used by the step.
    pub threads: usize,
    /// Touching contacts at the end of the timed steps.
    pub contacts: usize,
    /// Candidate pairs (sphere-sphere and sphere-wall) at the end of the timed steps.
    pub candidates: usize,
    /// Number of bodies.
    pub bodies: usize,
    /// Timed steps.
    pub steps: u64,
    /// Untimed steps before (settling, or the simulated time asked to be skipped).
    pub settle_steps: u64,
    /// Wall-clock time of the timed steps, s.
    pub wall_time_s: f64,
    /// Candidate-list rebuilds during the timed steps, whole and partial.
    pub rebuilds: u64,
    /// Partial rebuilds among them (`detection.partial_rebuilds`).
    pub partial_rebuilds: u64,
    /// Peak resident memory of the process, bytes (`VmHWM` of /proc/self/status; `None`
    /// where the system does not tell).
    pub peak_memory_bytes: Option<u64>,
    /// What the host did while the steps were timed.
    pub host: HostState,
    /// Wall-clock time per stage of the timed steps.
    #[serde(skip)]
    pub stage_times: StageTimes,
}

/// Runs `scenario` (read from `source`, its relative paths taken from `base_dir`) untimed
/// for `after` simulated seconds (by default until its last wall removal), then times
/// `steps` steps. A scenario with an `[assembly]` starts from its settled tank
/// (`assembly.settled`, which must exist), released as `slitflow run` releases it.
pub fn run(
    scenario: &Scenario,
    source: &str,
    base_dir: &Path,
    steps: u64,
    after: Option<f64>,
) -> Result<BenchResult, Error> {
    if let Some(t) = after.filter(|t| !(t.is_finite() && *t >= 0.0)) {
        return Err(Error::Usage(format!(
            "--after {t}: the untimed lead must be a finite number of seconds, 0 or more"
        )));
    }
    let mut watch = HostWatch::start();
    let tank = release_tank(scenario, source, base_dir)?;
    let (mut sim, _) = prepare(scenario, source, tank.as_ref())?;
    let settle = after.unwrap_or_else(|| {
        sim.walls
            .iter()
            .filter_map(|w| w.remove_at)
            .fold(0.0, f64::max)
    });
    let settle_steps = (settle / scenario.simulation.dt).round() as u64;
    for _ in 0..settle_steps {
        sim.advance()?;
    }
    sim.evaluate();
    sim.times = StageTimes::default();
    let rebuilds = (sim.rebuilds(), sim.partial_rebuilds());
    watch.mark();
    let start = Instant::now();
    for _ in 0..steps {
        sim.advance()?;
    }
    let wall = start.elapsed().as_secs_f64();
    let peak_memory_bytes = peak_memory();
    let host = watch.stop();
    let contacts = sim.sample().contacts;
    Ok(BenchResult {
        particle_steps_per_second: sim.bodies.len() as f64 * steps as f64 / wall,
        threads: rayon::current_num_threads(),
        contacts,
        candidates: sim.sphere_contacts.len() + sim.wall_contacts.len(),
        bodies: sim.bodies.len(),
        steps,
        settle_steps,
        wall_time_s: wall,
        rebuilds: sim.rebuilds() - rebuilds.0,
        partial_rebuilds: sim.partial_rebuilds() - rebuilds.1,
        peak_memory_bytes,
        host,
        stage_times: sim.times.clone(),
    })
}

/// The settled tank a scenario with an `[assembly]` is released from (`None` without one):
/// the file `assembly.settled`, which `slitflow settle` writes; timing the pour instead (a
/// loose column behind the closed gate) would time another state than the run's.
fn release_tank(
    scenario: &Scenario,
    source: &str,
    base_dir: &Path,
) -> Result<Option<SettledTank>, Error> {
    let Some(assembly) = &scenario.assembly else {
        return Ok(None);
    };
    let why = format!(
        "bench times the release from the settled tank, which `slitflow settle {source}` writes"
    );
    let path = settled_path(assembly, base_dir).ok_or_else(|| {
        Error::Usage(format!(
            "{source}: assembly.settled: not given; name the settled tank's file there ({why})"
        ))
    })?;
    if !path.exists() {
        return Err(Error::Usage(format!(
            "{source}: assembly.settled: {} does not exist ({why})",
            path.display()
        )));
    }
    SettledTank::read(&path, scenario).map(Some)
}

/// Peak resident memory of this process, bytes, from /proc/self/status (Linux).
fn peak_memory() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kib: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib * 1024)
}
