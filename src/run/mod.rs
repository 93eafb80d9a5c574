//! Running a scenario to its end: a plain run for its duration, or a flume run (pour, settle,
//! release, run to rest), and the files each writes.

mod files;
mod flume;
pub mod time_loop;

pub use flume::{layout, settle, settled_path, Layout};

use crate::assembly::{self, SettledTank};
use crate::bench::host::HostWatch;
use crate::material::MaterialTable;

use crate::checkpoint::{Checkpoint, Origin, Stage, Writer};
use crate::error::Error;
use crate::measure::deposit::{ColumnResults, Profile};
use crate::measure::runout::runout;
use crate::measure::{FlumeMonitor, FlumeResults, MassBalance};
use crate::output::{EnergyFractions, GuardsApplied, Provenance, Summary, TimeSeries};
use crate::record::{Recorder, Scene};
use crate::scenario::{Scenario, ScenarioError};
use crate::simulation::{Simulation, Touching};
use crate::timestep::{self, ContactTime};
use std::path::PathBuf;
use std::sync::atomic::AtomicUsize;
use std::sync::Arc;
use std::time::Duration;
pub use time_loop::Progress;
use time_loop::{LoopEnd, Plan};

/// How to run.
#[derive(Debug, Clone, Default)]
pub struct RunOptions {
    /// Folder for the output files; nothing is written if `None`.
    pub out_dir: Option<PathBuf>,
    /// How to show progress.
    pub progress: Progress,
    /// The `--set` overrides applied to the scenario, recorded in the provenance.
    pub overrides: Vec<String>,
    /// Write `recording.rrd` into the output folder.
    pub record: bool,
    /// Folder that relative paths of the scenario (`assembly.settled`) are taken from: the
    /// scenario file's, or the output folder for the embedded scenario.
    pub base_dir: PathBuf,
    /// The checkpoint to continue from (of this scenario), instead of starting afresh.
    pub resume: Option<Checkpoint>,
    /// The number of the signal that asks the run to stop (0 while none has come): the run
    /// then writes a checkpoint and its outputs so far and fails with
    /// [`Error::Interrupted`].
    pub stop: Option<Arc<AtomicUsize>>,
    /// Print the wall-clock time of each stage of the step in this process on standard
    /// error when the time loop ends, however it ended (a signal, a guard or the end), and
    /// the host's state over the process ([`crate::bench::host`]).
    pub profile: bool,
}

/// A finished run.
pub struct RunOutcome {
    /// The summary (as written to `summary.json`).
    pub summary: Summary,
    /// The energy time series (as written to `energy.csv`).
    pub series: TimeSeries,
    /// The final state.
    pub simulation: Simulation,
}

/// Builds the simulation of a validated scenario read from `source` (for a flume with an
/// assembly: released from the settled `tank`, or, without one, the poured, unsettled tank
/// behind the closed gate) and checks its start for overlaps and its time step against the
/// shortest contact.
pub fn prepare(
    scenario: &Scenario,
    source: &str,
    tank: Option<&SettledTank>,
) -> Result<(Simulation, ContactTime), Error> {
    let mut sim = match scenario.flume_spec() {
        Some(_) => {
            let l = layout(scenario, tank)?;
            Simulation::with_layout(scenario, l.templates, l.walls)
        }
        None => Simulation::new(scenario),
    };
    let contact = checked(&mut sim, scenario, source)?;
    Ok((sim, contact))
}

/// The shortest contact of `sim`, checked against the scenario's time step, after checking
/// that no two bodies (or a body and a wall) start overlapped (`scenario` read from
/// `source`).
fn checked(sim: &mut Simulation, scenario: &Scenario, source: &str) -> Result<ContactTime, Error> {
    let contact = timestep::shortest_contact(sim)
        .ok_or_else(|| Error::Usage("the scenario has no spheres".into()))?;
    unoverlapped(sim, scenario, source)?;
    timestep::check(&scenario.simulation, &contact, source)?;
    Ok(contact)
}

/// Refuses a start whose deepest contact exceeds `guards.max_initial_overlap` of its smaller
/// radius, naming both sides by their scenario entries (bad input, exit code 2).
fn unoverlapped(sim: &mut Simulation, scenario: &Scenario, source: &str) -> Result<(), Error> {
    let limit = scenario.guards.max_initial_overlap;
    let d = sim.deepest_contact();
    if d.ratio <= limit {
        return Ok(());
    }
    let named = |body: usize| {
        let own = scenario.bodies.len();
        if body < own {
            return format!("`bodies[{body}]`");
        }
        let mut first = own;
        for (k, l) in scenario.lattices.iter().enumerate() {
            if body < first + l.len() {
                return format!("body {} of `lattices[{k}]`", body - first);
            }
            first += l.len();
        }
        format!("body {} of the assembly", body - first)
    };
    let partner = match d.partner {
        Touching::Body(b) => named(b),
        Touching::Wall(w) if w < scenario.walls.len() => format!("`walls[{w}]`"),
        Touching::Wall(w) => format!("wall {} of the flume", w - scenario.walls.len()),
    };
    Err(ScenarioError::new(
        source,
        "guards.max_initial_overlap",
        format!(
            "{} starts overlapping {partner} by {:.3} of the smaller radius, more than {limit}",
            named(d.body),
            d.ratio
        ),
    )
    .into())
}

/// Runs `scenario` (read from `source`). A run that goes unstable stops there, still writes
/// its outputs (the summary's `stop_reason` says why, `bodies.csv` holds the state at that
/// step) and returns the error.
pub fn run(scenario: &Scenario, source: &str, options: &RunOptions) -> Result<RunOutcome, Error> {
    let cx = Context::new(scenario, source, options);
    if scenario.flume_spec().is_some() {
        return flume::run(&cx);
    }
    let layout = match cx.resumed_run() {
        Some(c) => resumed_layout(c)?,
        None => Layout {
            templates: assembly::templates(scenario, &MaterialTable::from_scenario(scenario)),
            walls: scenario.walls.clone(),
            posts: Vec::new(),
        },
    };
    let mut sim = Simulation::with_layout(scenario, layout.templates.clone(), layout.walls.clone());
    let contact = checked(&mut sim, scenario, source)?;
    announce(&sim, &contact);
    let mut writer = cx.checkpoints(Stage::Run, &layout, None);
    let series = restore(&mut sim, cx.resumed_run());
    let mut recorder = cx.recorder(
        &sim,
        &Scene {
            posts: &[],
            time_unit: None,
        },
    )?;
    let mut plan = plan(scenario, options);
    plan.recorder = recorder.as_mut();
    plan.checkpoint = writer.as_mut();
    plan.series = series;
    let end = time_loop::run(&mut sim, plan);
    cx.finish(sim, &contact, (end, recorder), None)
}

/// Continues `sim` from checkpoint `c`, if any, and returns the energy samples taken before
/// it.
fn restore(sim: &mut Simulation, c: Option<&Checkpoint>) -> TimeSeries {
    match c {
        Some(c) => {
            sim.restore(c.state.clone());
            eprintln!(
                "slitflow: resumed at step {} (t = {:.4} s)",
                sim.step,
                sim.time()
            );
            TimeSeries {
                rows: c.series.clone(),
            }
        }
        None => TimeSeries::default(),
    }
}

/// The bodies and walls a checkpoint's run was built from.
fn resumed_layout(c: &Checkpoint) -> Result<Layout, Error> {
    Ok(Layout {
        templates: c.origin.templates.clone(),
        walls: c.origin.walls().map_err(Error::Checkpoint)?,
        posts: c.origin.posts.clone(),
    })
}

/// A run's scenario, where it came from, and how it runs.
struct Context<'a> {
    scenario: &'a Scenario,
    source: &'a str,
    options: &'a RunOptions,
    /// The watch on the host, from the start of the run (with `--profile`).
    host: Option<HostWatch>,
}

/// What a flume or column run adds to its outputs.
struct FlumeEnd<'a> {
    /// `at_rest` or `max_time`.
    stop_reason: &'static str,
    /// A flume's measurements and the monitor that took them.
    flume: Option<(FlumeResults, &'a FlumeMonitor)>,
    /// A column's deposit: results, L_f (m) and profile.
    column: Option<(ColumnResults, f64, Profile)>,
}

/// The plan of a run for the scenario's duration, without rest or measurements.
fn plan<'a>(scenario: &Scenario, options: &'a RunOptions) -> Plan<'a> {
    let dt = scenario.simulation.dt;
    Plan {
        steps: (scenario.simulation.duration / dt).round() as u64,
        every: ((scenario.output.interval / dt).round() as u64).max(1),
        progress: options.progress,
        watch_host: options.profile,
        line_every: time_loop::LINE_EVERY,
        rest: None,
        monitor: None,
        recorder: None,
        checkpoint: None,
        stop: options.stop.as_deref(),
        series: TimeSeries::default(),
    }
}

fn announce(sim: &Simulation, contact: &ContactTime) {
    eprintln!(
        "slitflow: {} bodies, {} spheres; shortest contact t_c = {:.3e} s, dt / t_c = {:.4} ({})",
        sim.bodies.len(),
        sim.spheres.len(),
        contact.t_c,
        contact.dt_over_tc,
        contact.pair
    );
}

impl<'a> Context<'a> {
    /// The context of a run, its watch on the host started when it is profiled.
    fn new(scenario: &'a Scenario, source: &'a str, options: &'a RunOptions) -> Self {
        let host = options.profile.then(|| {
            let mut watch = HostWatch::start();
            watch.mark();
            watch
        });
        Self {
            scenario,
            source,
            options,
            host,
        }
    }

    /// The provenance of the run.
    fn provenance(&self) -> Provenance {
        Provenance::new(self.scenario, self.source, &self.options.overrides)
    }

    /// The checkpoint being resumed, when it was written in the run itself (not while
    /// settling its tank).
    fn resumed_run(&self) -> Option<&Checkpoint> {
        self.options
            .resume
            .as_ref()
            .filter(|c| c.stage == Stage::Run)
    }

    /// The checkpoint writer of `stage` of a run built from `layout` (and, for a column, of
    /// settled height `settled_height`, m), when it has an output folder.
    fn checkpoints(
        &self,
        stage: Stage,
        layout: &Layout,
        settled_height: Option<f64>,
    ) -> Option<Writer> {
        let dir = self.options.out_dir.as_ref()?;
        let out = &self.scenario.output;
        let dt = self.scenario.simulation.dt;
        let origin = Origin::new(
            &self.provenance(),
            (&layout.templates, &layout.walls, &layout.posts),
            settled_height,
        );
        Some(Writer::new(
            dir,
            (stage, origin),
            out.checkpoint_interval
                .map(|i| ((i / dt).round() as u64).max(1)),
            (out.checkpoint_minutes > 0.0)
                .then(|| Duration::from_secs_f64(60.0 * out.checkpoint_minutes)),
        ))
    }

    /// The recording of the run, when it writes one.
    fn recorder(&self, sim: &Simulation, scene: &Scene) -> Result<Option<Recorder>, Error> {
        match (&self.options.out_dir, self.options.record) {
            (Some(dir), true) => Recorder::create(dir, &self.provenance(), sim, scene).map(Some),
            _ => Ok(None),
        }
    }

    /// Writes the outputs of a finished loop and closes its recording, then returns the
    /// outcome, or the instability that stopped it.
    fn finish(
        &self,
        mut sim: Simulation,
        contact: &ContactTime,
        (mut end, recorder): (LoopEnd, Option<Recorder>),
        flume: Option<FlumeEnd>,
    ) -> Result<RunOutcome, Error> {
        let (scenario, options) = (self.scenario, self.options);
        if options.profile {
            eprint!("stage times:\n{}", sim.times);
        }
        if let Some(host) = &self.host {
            eprintln!("{}", host.stop().with_minutes(&end.read_latencies));
        }
        let bodies = sim.scenario_bodies().into_owned();
        let by_side = flume
            .as_ref()
            .and_then(|f| f.flume.as_ref())
            .and_then(|(_, m)| m.masses_by_side(&bodies.mass));
        let mass_balance = MassBalance::new(&bodies, sim.initial_mass(), by_side);
        if !mass_balance.holds() && end.failure.is_none() {
            end.failure = Some(Error::MassBalance(format!(
                "the parts differ from the {:.6} kg at the start by {:.3e} of it: {:?}",
                mass_balance.total_kg, mass_balance.closure_error, mass_balance
            )));
        }
        let last = *end
            .series
            .rows
            .last()
            .expect("the loop samples the final state");
        let e0 = sim.ledger.e0.unwrap_or(last.total());
        let worst = end
            .series
            .rows
            .iter()
            .map(|r| r.closure_error.abs())
            .fold(0.0, f64::max);
        let stop_reason = match (&end.failure, &flume) {
            (Some(e), _) => e.to_string(),
            (None, Some(f)) => f.stop_reason.to_owned(),
            (None, None) => "completed".to_owned(),
        };
        let (flume, column) = match flume {
            Some(f) => (f.flume, f.column),
            None => (None, None),
        };
        let (results, monitor) = match flume {
            Some((r, m)) => (Some(r), Some(m)),
            None => (None, None),
        };
        let (column, deposit) = match column {
            Some((c, l_f, p)) => (Some(c), Some((l_f, p))),
            None => (None, None),
        };
        let summary = Summary {
            provenance: self.provenance(),
            stop_reason,
            steps: sim.step,
            sim_time_s: sim.time(),
            bodies: sim.bodies.len(),
            spheres: sim.spheres.len(),
            total_mass_kg: sim.bodies.total_mass(),
            mass_balance,
            guards: GuardsApplied {
                max_speed_m_s: sim.max_speed(),
                domain_min_m: sim.domain().min.into(),
                domain_max_m: sim.domain().max.into(),
            },
            e0_j: e0,
            energy: EnergyFractions::new(&last, e0, worst),
            runout_m: deposit.as_ref().map_or_else(
                || {
                    runout(
                        &sim.bodies,
                        &sim.spheres,
                        scenario.output.runout_mass_fraction,
                    )
                },
                |d| d.0,
            ),
            contact_duration_s: contact.t_c,
            dt_over_contact_duration: contact.dt_over_tc,
            contacts: last.contacts,
            candidate_pairs: sim.sphere_contacts.len() + sim.wall_contacts.len(),
            neighbour_rebuilds: sim.rebuilds(),
            wall_time_s: end.wall_time,
            particle_steps_per_second: sim.bodies.len() as f64 * end.steps_taken as f64
                / end.wall_time.max(1e-9),
            flume: results,
            column,
        };
        if let Some(dir) = &options.out_dir {
            files::write(
                dir,
                &summary,
                &end.series,
                &mut sim,
                (monitor, deposit.as_ref().map(|d| &d.1)),
            )?;
        }
        let closed = recorder.map_or(Ok(()), Recorder::close);
        if let Some(dir) = &options.out_dir {
            if !matches!(end.failure, Some(Error::Interrupted { .. })) {
                Checkpoint::remove_all(dir)?;
            }
        }
        if let Some(e) = end.failure {
            return Err(e);
        }
        closed?;
        Ok(RunOutcome {
            summary,
            series: end.series,
            simulation: sim,
        })
    }
}
