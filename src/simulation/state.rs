//! The state one step of a simulation starts from: what a checkpoint keeps. Everything else
//! of a [`Simulation`] (walls, materials, the Rapier model, buffers) is rebuilt from the
//! scenario and the bodies' templates.

use super::{Numbering, Simulation};
use crate::body::{BodySet, SphereSet};
use crate::contact::ContactList;
use crate::detection::SkinTracker;
use crate::energy::EnergyLedger;
use serde::{Deserialize, Serialize};

/// The state between two steps: bodies (pose, velocity, angular momentum, m, I), spheres,
/// both candidate lists with their coefficients and tangential history (REFERENCE.md
/// section 1), the positions of the last list rebuild, the energy ledger and the step.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct SimState {
    /// Bodies.
    pub bodies: BodySet,
    /// Constituent spheres.
    pub spheres: SphereSet,
    /// Candidate sphere-sphere contacts.
    pub sphere_contacts: ContactList,
    /// Candidate sphere-wall contacts.
    pub wall_contacts: ContactList,
    /// When the lists are next rebuilt.
    pub tracker: SkinTracker,
    /// Cumulative losses and E_0, J.
    pub ledger: EnergyLedger,
    /// Steps taken.
    pub step: u64,
    /// The simulation's numbering of the bodies and spheres above.
    pub numbering: Numbering,
}

impl Simulation {
    /// The state between two steps (call it after [`Simulation::integrate`], not between
    /// evaluating and integrating a step).
    pub fn state(&self) -> SimState {
        SimState {
            bodies: self.bodies.clone(),
            spheres: self.spheres.clone(),
            sphere_contacts: self.sphere_contacts.clone(),
            wall_contacts: self.wall_contacts.clone(),
            tracker: self.detector.tracker.clone(),
            ledger: self.ledger.clone(),
            step: self.step,
            numbering: self.numbering.clone(),
        }
    }

    /// Continues from `state`, taken from a simulation built from the same scenario and
    /// bodies: the next step is the one the saved simulation would have taken, to the bit.
    pub fn restore(&mut self, state: SimState) {
        self.bodies = state.bodies;
        self.spheres = state.spheres;
        self.sphere_contacts = state.sphere_contacts;
        self.wall_contacts = state.wall_contacts;
        self.detector.tracker = state.tracker;
        self.detector.tracker.resume(&self.walls);
        self.ledger = state.ledger;
        self.step = state.step;
        self.renumber_to(state.numbering);
        self.evaluated = None;
        self.may_be_outside = true;
        self.forget_cut();
    }
}
