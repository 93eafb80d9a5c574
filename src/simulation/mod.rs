//! A running simulation: the flat state, the contact lists, the walls, the Rapier model of
//! record and the energy ledger. [`step`] holds the stage order of one step.

mod forces;
mod profile;
mod state;
pub mod step;

pub use profile::StageTimes;
pub use state::SimState;

use crate::assembly;
use crate::body::{BodySet, BodyTemplate, SphereSet};
use crate::contact::incidence::Incidence;
use crate::contact::ContactList;
use crate::detection::{BvhSearch, Detector, GridSearch, Search, SkinTracker};
use crate::energy::{EnergyLedger, StepEnergy};
use crate::engine::core;
use crate::engine::rapier::RapierModel;
use crate::geometry::Wall;
use crate::material::MaterialTable;
use crate::math::Vec3;
use crate::scenario::{EngineKind, GuardSpec, Scenario, WallSpec};
use forces::{Deepest, PairForce};

/// Everything one run advances.
pub struct Simulation {
    /// Rigid-body state.
    pub bodies: BodySet,
    /// Constituent spheres.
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
    incidence: Incidence,
    pair_forces: Vec<PairForce>,
    wall_forces: Vec<PairForce>,
    detector: Detector,
    datum: f64,
    evaluated: Option<StepEnergy>,
    deepest: Deepest,
    guards: GuardSpec,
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
        let (rapier, (bodies, spheres), search) = match scenario.simulation.engine {
            EngineKind::Rapier => {
                let model = RapierModel::build(&templates, &walls);
                let state = model.flat_state(&templates);
                (Some(model), state, Search::Bvh(BvhSearch::default()))
            }
            EngineKind::Core => (
                None,
                core::flat_state(&templates),
                Search::Grid(GridSearch::default()),
            ),
        };
        let walls = walls
            .iter()
            .map(|w| Wall::from_spec(w, &materials))
            .collect();
        Self {
            bodies,
            spheres,
            walls,
            materials,
            sphere_contacts: ContactList::default(),
            wall_contacts: ContactList::default(),
            rapier,
            ledger: EnergyLedger::default(),
            gravity: Vec3::from(scenario.simulation.gravity),
            dt: scenario.simulation.dt,
            step: 0,
            times: StageTimes::default(),
            incidence: Incidence::default(),
            pair_forces: Vec::new(),
            wall_forces: Vec::new(),
            detector: Detector {
                tracker: skin,
                search,
            },
            datum: scenario.energy.datum,
            evaluated: None,
            deepest: Deepest::default(),
            guards: scenario.guards.clone(),
        }
    }

    /// Simulated time, s.
    pub fn time(&self) -> f64 {
        self.step as f64 * self.dt
    }

    /// Number of candidate-list rebuilds so far.
    pub fn rebuilds(&self) -> u64 {
        self.detector.tracker.rebuilds()
    }

    /// The force the bodies exert on each wall of `walls` (indices into [`Simulation::walls`])
    /// at this step, N.
    pub fn wall_loads(&mut self, walls: &[usize]) -> Vec<Vec3> {
        self.evaluate();
        forces::wall_loads(self, walls)
    }

    /// Brings the Rapier bodies up to date with the flat state and returns them (`None` on
    /// the core engine).
    pub fn rapier_model(&mut self) -> Option<&RapierModel> {
        let model = self.rapier.as_mut()?;
        model.sync(&self.bodies);
        Some(model)
    }
}
