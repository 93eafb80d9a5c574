//! A running simulation: the flat state, the contact lists, the walls, the Rapier model of
//! record and the energy ledger. [`step`] holds the stage order of one step.

mod forces;
pub mod step;

use crate::assembly;
use crate::body::{BodySet, BodyTemplate, SphereSet};
use crate::contact::ContactList;
use crate::detection::BroadPhase;
use crate::energy::{EnergyLedger, EnergySample};
use crate::geometry::Wall;
use crate::material::MaterialTable;
use crate::math::Vec3;
use crate::rapier_model::RapierModel;
use crate::scenario::Scenario;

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
    /// Rapier bodies and colliders (model of record).
    pub rapier: RapierModel,
    /// Energy budget.
    pub ledger: EnergyLedger,
    /// Gravity, m/s^2.
    pub gravity: Vec3,
    /// Time step, s.
    pub dt: f64,
    /// Steps taken.
    pub step: u64,
    broad_phase: BroadPhase,
    datum: f64,
    evaluated: Option<EnergySample>,
}

impl Simulation {
    /// Builds the run described by a validated scenario.
    pub fn new(scenario: &Scenario) -> Self {
        let materials = MaterialTable::from_scenario(scenario);
        let templates = assembly::templates(scenario, &materials);
        Self::from_templates(scenario, materials, &templates)
    }

    /// Builds the run from explicit body templates (the scenario's bodies are ignored).
    pub fn from_templates(
        scenario: &Scenario,
        materials: MaterialTable,
        templates: &[BodyTemplate],
    ) -> Self {
        let rapier = RapierModel::build(templates, &scenario.walls);
        let (bodies, mut spheres) = rapier.flat_state(templates);
        spheres.update_positions(&bodies);
        let walls = scenario
            .walls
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
            broad_phase: BroadPhase::new(scenario.detection.skin),
            datum: scenario.energy.datum,
            evaluated: None,
        }
    }

    /// Simulated time, s.
    pub fn time(&self) -> f64 {
        self.step as f64 * self.dt
    }

    /// Number of candidate-list rebuilds so far.
    pub fn rebuilds(&self) -> u64 {
        self.broad_phase.rebuilds()
    }

    /// Brings the Rapier bodies up to date with the flat state and returns them.
    pub fn rapier_model(&mut self) -> &RapierModel {
        self.rapier.sync(&self.bodies);
        &self.rapier
    }
}
