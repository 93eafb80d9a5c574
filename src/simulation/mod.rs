//! A running simulation: the flat state, the contact lists, the walls, the Rapier model of
//! record and the energy ledger. [`step`] holds the stage order of one step.

mod forces;
mod numbering;
mod profile;
mod state;
pub mod step;

pub use numbering::Numbering;
pub use profile::StageTimes;
pub use state::SimState;

use crate::assembly;
use crate::body::{BodySet, BodyTemplate, SphereSet};
use crate::contact::balance::Balance;
use crate::contact::partition::Partition;
use crate::contact::ContactList;
use crate::detection::{Detector, Search, SkinTracker};
use crate::energy::{EnergyLedger, StepEnergy};
use crate::engine::core;
use crate::engine::rapier::RapierModel;
use crate::geometry::{Domain, Wall};
use crate::material::MaterialTable;
use crate::math::Vec3;
use crate::scenario::{EngineKind, GuardSpec, Scenario, WallSpec};
use forces::{Deepest, PairForce, SharedForces};

/// The deepest contact of a step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DeepestContact {
    /// Overlap U_n over the smaller radius (0 when nothing touches).
    pub ratio: f64,
    /// The body of the contact's first sphere.
    pub body: usize,
    /// What it touches.
    pub partner: Touching,
}

/// What a body touches.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Touching {
    /// Another body (its index).
    Body(usize),
    /// A wall (its index into [`Simulation::walls`]).
    Wall(usize),
}

impl std::fmt::Display for Touching {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Touching::Body(b) => write!(f, "body {b}"),
            Touching::Wall(w) => write!(f, "wall {w}"),
        }
    }
}

/// Everything one run advances.
pub struct Simulation {
    /// Rigid-body state, in the simulation's numbering ([`Simulation::numbering`]).
    pub bodies: BodySet,
    /// Constituent spheres, in the simulation's numbering.
    pub spheres: SphereSet,
    /// Static geometry.
    pub walls: Vec<Wall>,
    /// Materials and pair coefficients.
    pub materials: MaterialTable,
    /// Candidate sphere-sphere contacts.
    pub sphere_contacts: ContactList,
    /// Candidate sphere-wall contacts.
    pub wall_contacts: ContactList,
    /// Rapier bodies and colliders (model of record; `None` on the core engine).
    pub rapier: Option<RapierModel>,
    /// Energy budget.
    pub ledger: EnergyLedger,
    /// Gravity, m/s^2.
    pub gravity: Vec3,
    /// Time step, s.
    pub dt: f64,
    /// Steps taken.
    pub step: u64,
    /// Wall-clock time per stage so far.
    pub times: StageTimes,
    partition: Partition,
    balance: Balance,
    /// The force of each sphere-wall candidate this step (the walls' loads).
    wall_forces: Vec<PairForce>,
    /// What each piece of this step's force pass kept for the shared bodies.
    shared_forces: Vec<SharedForces>,
    detector: Detector,
    datum: f64,
    evaluated: Option<StepEnergy>,
    deepest: Deepest,
    guards: GuardSpec,
    domain: Domain,
    /// False when the last integration found every moving body's new centre inside
    /// [`Simulation::domain`]; true before the first and after a restore, when the bodies
    /// were put where no integration checked them.
    may_be_outside: bool,
    max_speed: f64,
    initial_mass: f64,
    numbering: Numbering,
    /// Steps between two renumberings (`None`: never).
    renumber_every: Option<u64>,
    /// True when the movers alone may be searched again (`detection.partial_rebuilds`).
    partial_rebuilds: bool,
}

impl Simulation {
    /// Builds the run described by a validated scenario, on the engine it names: its
    /// `[[bodies]]` and `[[lattices]]` among its `[[walls]]`.
    pub fn new(scenario: &Scenario) -> Self {
        let materials = MaterialTable::from_scenario(scenario);
        let templates = assembly::templates(scenario, &materials);
        Self::with_layout(scenario, templates, scenario.walls.clone())
    }

    /// Builds the run of a validated scenario with the bodies `templates` among `walls`
    /// instead of the scenario's own (a flume run: the scenario's walls and the flume's).
    pub fn with_layout(
        scenario: &Scenario,
        templates: Vec<BodyTemplate>,
        walls: Vec<WallSpec>,
    ) -> Self {
        let materials = MaterialTable::from_scenario(scenario);
        let skin = SkinTracker::new(scenario.detection.skin);
        let (rapier, (mut bodies, spheres), search) = match scenario.simulation.engine {
            EngineKind::Rapier => {
                let model = RapierModel::build(&templates, &walls);
                let state = model.flat_state(&templates);
                (Some(model), state, Search::Bvh(Box::default()))
            }
            EngineKind::Core => (
                None,
                core::flat_state(&templates),
                Search::Grid(Box::default()),
            ),
        };
        if !scenario.simulation.sphere_orientation {
            bodies.keep_sphere_orientations(&spheres);
        }
        let walls: Vec<Wall> = walls
            .iter()
            .map(|w| Wall::from_spec(w, &materials))
            .collect();
        let gravity = Vec3::from(scenario.simulation.gravity);
        let closed = Domain::around(
            &walls,
            &spheres.position,
            &spheres.radius,
            scenario.guards.domain_margin,
        );
        let max_speed = scenario
            .guards
            .max_speed
            .unwrap_or_else(|| default_max_speed(&closed, &gravity, &bodies.velocity));
        let domain = closed.open_against(&gravity);
        let every = scenario.detection.renumber_interval / scenario.simulation.dt;
        let numbering = Numbering::identity(bodies.len(), spheres.len());
        Self {
            spheres,
            walls,
            materials,
            sphere_contacts: ContactList::default(),
            wall_contacts: ContactList::default(),
            rapier,
            ledger: EnergyLedger::default(),
            gravity,
            dt: scenario.simulation.dt,
            step: 0,
            times: StageTimes::default(),
            partition: Partition::default(),
            balance: Balance::default(),
            wall_forces: Vec::new(),
            shared_forces: Vec::new(),
            detector: Detector {
                tracker: skin,
                search,
            },
            datum: scenario.energy.datum,
            evaluated: None,
            deepest: Deepest::default(),
            guards: scenario.guards.clone(),
            domain,
            may_be_outside: true,
            max_speed,
            initial_mass: bodies.total_mass(),
            numbering,
            renumber_every: (every > 0.0).then(|| (every.round() as u64).max(1)),
            partial_rebuilds: scenario.detection.partial_rebuilds,
            bodies,
        }
    }

    /// Simulated time, s.
    pub fn time(&self) -> f64 {
        self.step as f64 * self.dt
    }

    /// The box the bodies' centres must stay in: the scene's bounds at the start plus
    /// `guards.domain_margin`, open against gravity, m.
    pub fn domain(&self) -> Domain {
        self.domain
    }

    /// Largest speed of a body before the run counts as unstable, m/s:
    /// `guards.max_speed`, or the default derived from the geometry.
    pub fn max_speed(&self) -> f64 {
        self.max_speed
    }

    /// Mass of the bodies as built, kg: what the mass balance is checked against.
    pub fn initial_mass(&self) -> f64 {
        self.initial_mass
    }

    /// Number of candidate-list rebuilds so far, whole and partial.
    pub fn rebuilds(&self) -> u64 {
        self.detector.tracker.rebuilds()
    }

    /// Number of partial rebuilds since the run was built or restored.
    pub fn partial_rebuilds(&self) -> u64 {
        self.detector.tracker.partial_rebuilds()
    }

    /// The force the bodies exert on each wall of `walls` (indices into [`Simulation::walls`])
    /// at this step, N.
    pub fn wall_loads(&mut self, walls: &[usize]) -> Vec<Vec3> {
        self.evaluate();
        forces::wall_loads(self, walls)
    }

    /// Drops the cut among threads after the candidate lists changed: the next force pass
    /// cuts them again.
    fn forget_cut(&mut self) {
        self.partition = Partition::default();
    }

    /// Brings the Rapier bodies up to date with the flat state and returns them (`None` on
    /// the core engine).
    pub fn rapier_model(&mut self) -> Option<&RapierModel> {
        let model = self.rapier.as_mut()?;
        model.sync(&self.bodies);
        Some(model)
    }
}

/// The default speed limit, m/s: five times the larger of the free-fall speed sqrt(2 g H)
/// over the height H of `domain` along `gravity` (m/s^2) and the fastest of `velocities`
/// (m/s) at the start; 1 m/s at least.
fn default_max_speed(domain: &Domain, gravity: &Vec3, velocities: &[Vec3]) -> f64 {
    let g = gravity.norm();
    let height = if g > 0.0 {
        (domain.max - domain.min).dot(&gravity.abs()) / g
    } else {
        0.0
    };
    let fall = (2.0 * g * height).sqrt();
    let fastest = velocities.iter().map(|v| v.norm()).fold(0.0, f64::max);
    (5.0 * fall.max(fastest)).max(1.0)
}
