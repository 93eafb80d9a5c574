//! 3D recordings for the Rerun viewer: `DIR/recording.rrd`, written while the run goes.
//!
//! What a recording holds (entity paths; lengths in m, energies as fractions of E_0):
//! - `world/particles`: every constituent sphere at its true radius (a clump shows as its two
//!   spheres), one frame every `output.record_interval`, coloured by portion P1-P5 once the
//!   flume run has cut them (REFERENCE.md section 4), else by speed; `legend` says which.
//! - `world/walls`, `world/dam`, `world/roughness`, logged once as static; `world/gate` (a
//!   wall with a removal time) shown until it goes.
//! - `energy/<term>`: E_p, E_k, E_s, E_d^p, E_d^c, E_f^p, E_f^c / E_0 (paper Eq. 8-12) at
//!   every row of `energy.csv`; for a flume run also `flume/trapping_efficiency`,
//!   `flume/front_m` and `dam/post_<i>_n` at every row of `front.csv` and `dam_force.csv`.
//! - `provenance`: the provenance of the run, the scenario in full.
//!
//! Timelines: `step`, `sim_time` (s) and, for a flume run, `t_star` ([t] = t / sqrt(H_i / g),
//! REFERENCE.md section 4, logged as a duration whose seconds are [t]).

mod blueprint;
mod colour;
mod geometry;

pub use blueprint::blueprint;
pub use colour::Colouring;

use crate::energy::EnergySample;
use crate::error::Error;
use crate::measure::FlumeMonitor;
use crate::output::Provenance;
use crate::simulation::Simulation;
use rerun::{RecordingStream, RecordingStreamBuilder};
use std::path::{Path, PathBuf};

/// The file name of the recording in a run's folder.
pub const RECORDING_FILE: &str = "recording.rrd";

/// An energy term: its entity name and how to read it off a sample, J.
type Term = (&'static str, fn(&EnergySample) -> f64);

/// The energy terms of a sample, by entity name (paper Eq. 8-12, J).
const ENERGY_TERMS: [Term; 7] = [
    ("potential", |r| r.potential),
    ("kinetic", |r| r.kinetic),
    ("elastic", |r| r.elastic),
    ("damping_pp", |r| r.damping_pp),
    ("damping_pc", |r| r.damping_pc),
    ("friction_pp", |r| r.friction_pp),
    ("friction_pc", |r| r.friction_pc),
];

/// What the recording needs to know of the run besides its bodies and walls.
pub struct Scene<'a> {
    /// Indices of the dam posts among the walls.
    pub posts: &'a [usize],
    /// The unit of [t], s (flume and column runs).
    pub time_unit: Option<f64>,
}

/// The family of a scenario: the application id its recordings share (with their layout),
/// so that the viewer groups a sweep.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Family {
    /// A flume run.
    Flume,
    /// A column collapse.
    Column,
    /// Anything else: bodies and walls.
    Box,
}

impl Family {
    /// The family of `scenario`.
    pub fn of(scenario: &crate::scenario::Scenario) -> Self {
        match (&scenario.flume, &scenario.column) {
            (Some(_), _) => Family::Flume,
            (None, Some(_)) => Family::Column,
            (None, None) => Family::Box,
        }
    }

    /// The application id.
    pub fn application_id(self) -> &'static str {
        match self {
            Family::Flume => "slitflow-flume",
            Family::Column => "slitflow-column",
            Family::Box => "slitflow-box",
        }
    }
}

/// An open recording.
pub struct Recorder {
    stream: RecordingStream,
    path: PathBuf,
    every: u64,
    time_unit: Option<f64>,
    colouring: Colouring,
    gates: Vec<(usize, bool)>,
}

/// The recording id of one case: the scenario file's name, the seed and the overrides.
pub fn recording_id(provenance: &Provenance) -> String {
    let stem = Path::new(&provenance.scenario_source)
        .file_stem()
        .map_or_else(
            || provenance.scenario_source.clone(),
            |s| s.to_string_lossy().into_owned(),
        );
    let mut id = format!("{stem} seed {}", provenance.seed);
    for o in &provenance.overrides {
        id.push(' ');
        id.push_str(o);
    }
    id
}

impl Recorder {
    /// Opens the recording of a run in `dir` and logs the blueprint, the provenance and the
    /// static geometry of `sim`: `recording.rrd`, or for a run resumed from a checkpoint
    /// `recording-<step>.rrd` from that step on (the same recording id, so the viewer
    /// shows the files opened together as one recording).
    pub fn create(
        dir: &Path,
        provenance: &Provenance,
        sim: &Simulation,
        scene: &Scene,
    ) -> Result<Self, Error> {
        std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
        let path = match sim.step {
            0 => dir.join(RECORDING_FILE),
            n => dir.join(format!("recording-{n}.rrd")),
        };
        let family = Family::of(&provenance.scenario);
        let fail = |e: &dyn std::fmt::Display| failed(&path, e);
        let id = recording_id(provenance);
        let stream = RecordingStreamBuilder::new(family.application_id())
            .recording_id(id.clone())
            .enabled(true)
            .save(&path)
            .map_err(|e| fail(&e))?;
        stream.send_recording_name(id).map_err(|e| fail(&e))?;
        blueprint(family, &provenance.scenario)
            .send(&stream, rerun::blueprint::BlueprintActivation::default())
            .map_err(|e| fail(&e))?;
        let json = serde_json::to_string_pretty(provenance).expect("a provenance serialises");
        stream
            .log_static(
                "provenance",
                &rerun::TextDocument::new(format!("```json\n{json}\n```"))
                    .with_media_type(rerun::MediaType::markdown()),
            )
            .map_err(|e| fail(&e))?;
        let every = ((provenance.scenario.output.record_interval / sim.dt).round() as u64).max(1);
        let mut recorder = Self {
            stream,
            path,
            every,
            time_unit: scene.time_unit,
            colouring: Colouring::for_scene(sim),
            gates: Vec::new(),
        };
        recorder.at(sim.step, sim.time());
        let gates = geometry::log_static(&recorder.stream, sim, scene.posts)
            .map_err(|e| failed(&recorder.path, &e))?;
        recorder.gates = gates.into_iter().map(|g| (g, true)).collect();
        Ok(recorder)
    }

    /// Steps between two frames.
    pub fn every(&self) -> u64 {
        self.every
    }

    /// Sets the timelines to the state of `step` at `time` (s).
    fn at(&self, step: u64, time: f64) {
        self.stream.set_time_sequence("step", step as i64);
        self.stream.set_duration_secs("sim_time", time);
        if let Some(u) = self.time_unit {
            self.stream.set_duration_secs("t_star", time / u);
        }
    }

    /// Logs a frame of the bodies at the current state of `sim`, coloured by `portions`
    /// (one per body, 1-5) when given, else by speed; takes a gate away once it is gone.
    pub fn frame(&mut self, sim: &Simulation, portions: Option<&[u8]>) -> Result<(), Error> {
        let time = sim.time();
        self.at(sim.step, time);
        let positions: Vec<[f32; 3]> = sim
            .scenario_spheres()
            .position
            .iter()
            .map(|p| [p.x as f32, p.y as f32, p.z as f32])
            .collect();
        let (colours, legend) = self.colouring.colours(sim, portions);
        let fail = |e| failed(&self.path, &e);
        self.stream
            .log(
                "world/particles",
                &rerun::Points3D::update_fields()
                    .with_positions(positions)
                    .with_colors(colours),
            )
            .map_err(fail)?;
        if let Some(text) = legend {
            self.stream
                .log(
                    "legend",
                    &rerun::TextDocument::new(text).with_media_type(rerun::MediaType::markdown()),
                )
                .map_err(fail)?;
        }
        for (wall, shown) in &mut self.gates {
            if *shown && !sim.walls[*wall].is_present(time) {
                *shown = false;
                self.stream
                    .log(geometry::gate_path(*wall), &rerun::Clear::recursive())
                    .map_err(fail)?;
            }
        }
        Ok(())
    }

    /// Logs every energy term of `row` as a fraction of `e0` (J) at the row's time.
    pub fn energy(&self, row: &EnergySample, e0: f64) -> Result<(), Error> {
        self.at(row.step, row.time);
        for (name, term) in ENERGY_TERMS {
            self.scalar(&format!("energy/{name}"), term(row) / e0)?;
        }
        Ok(())
    }

    /// Logs the latest measurements of a flume run: trapping efficiency so far, front
    /// position along the bed (m) and the force on each post (N).
    pub fn flume(&self, step: u64, monitor: &FlumeMonitor) -> Result<(), Error> {
        if let Some(r) = monitor.front_rows.last() {
            self.at(step, r.time);
            self.scalar("flume/front_m", r.front_s)?;
            if let Some(t) = r.trapping {
                self.scalar("flume/trapping_efficiency", t.trapping_efficiency)?;
            }
        }
        if let Some(r) = monitor.force_rows.last() {
            for (i, f) in r.posts.iter().enumerate() {
                self.scalar(&format!("dam/post_{i}_n"), *f)?;
            }
        }
        Ok(())
    }

    fn scalar(&self, path: &str, value: f64) -> Result<(), Error> {
        self.stream
            .log(path, &rerun::Scalars::single(value))
            .map_err(|e| failed(&self.path, &e))
    }

    /// Writes everything logged so far to the file (before a checkpoint, so that a run
    /// killed after it and resumed loses no frame).
    pub fn flush(&self) -> Result<(), Error> {
        self.stream
            .flush_blocking()
            .map_err(|e| failed(&self.path, &e))
    }

    /// Writes everything logged to the file.
    pub fn close(self) -> Result<(), Error> {
        self.flush()
    }
}

/// A recording error on `path`.
fn failed(path: &Path, e: &dyn std::fmt::Display) -> Error {
    Error::Record(format!("{}: {e}", path.display()))
}
