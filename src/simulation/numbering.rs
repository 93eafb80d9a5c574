//! The simulation's own numbering of its bodies and spheres. Once every
//! `detection.renumber_interval` (s), at that step whatever the lists' staleness, the lists
//! are rebuilt and the bodies numbered again along the Morton curve of where they are
//! ([`crate::geometry::morton`]), each body's spheres following it. A flow stretches the
//! settled tank's curve order along the flume: at rest after the paper's release (half
//! width, A-1, b/d_max = 3) consecutive bodies were 0.39 m apart on average, against
//! 0.024 m along the curve of their final places, and the contact pass read its partners
//! from anywhere in memory again.
//!
//! Everything read from outside the step (files, recordings, measurements, messages) is in
//! the scenario's numbering: [`Simulation::scenario_bodies`], [`Simulation::scenario_spheres`]
//! and [`Numbering::scenario_body`].

use super::Simulation;
use crate::body::permutation::{gathered, inverse, is_identity};
use crate::body::{BodySet, SphereSet};
use crate::geometry::morton_order;
use serde::{Deserialize, Serialize};
use std::borrow::Cow;

/// Where the simulation's bodies and spheres stand in the scenario's numbering.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Numbering {
    /// The scenario's index of each of the simulation's bodies.
    body: Vec<u32>,
    /// The scenario's index of each of the simulation's spheres.
    sphere: Vec<u32>,
    /// The step of the last renumbering (`None` before the first).
    renumbered_at: Option<u64>,
}

impl Numbering {
    /// The scenario's own numbering of `bodies` bodies and `spheres` spheres.
    pub fn identity(bodies: usize, spheres: usize) -> Self {
        Self {
            body: (0..bodies as u32).collect(),
            sphere: (0..spheres as u32).collect(),
            renumbered_at: None,
        }
    }

    /// The scenario's index of the simulation's body `i`.
    pub fn scenario_body(&self, i: usize) -> usize {
        self.body[i] as usize
    }

    /// Per-body `items` of the simulation, in the scenario's numbering.
    pub fn in_scenario_order<T: Copy>(&self, items: &[T]) -> Vec<T> {
        gathered(items, &inverse(&self.body))
    }

    /// True while the simulation numbers its bodies as the scenario does.
    pub fn is_identity(&self) -> bool {
        is_identity(&self.body)
    }

    /// True when a renumbering is due at step `step`, one every `every` steps.
    fn due(&self, step: u64, every: Option<u64>) -> bool {
        every.is_some_and(|e| self.renumbered_at.is_none_or(|last| step >= last + e))
    }
}

impl Simulation {
    /// The bodies in the scenario's numbering (borrowed while the simulation's is the same).
    pub fn scenario_bodies(&self) -> Cow<'_, BodySet> {
        if self.numbering.is_identity() {
            Cow::Borrowed(&self.bodies)
        } else {
            Cow::Owned(self.bodies.gathered(&inverse(&self.numbering.body)))
        }
    }

    /// The spheres in the scenario's numbering, each naming its body in that numbering.
    pub fn scenario_spheres(&self) -> Cow<'_, SphereSet> {
        if self.numbering.is_identity() {
            Cow::Borrowed(&self.spheres)
        } else {
            Cow::Owned(
                self.spheres
                    .gathered(&inverse(&self.numbering.sphere), &self.numbering.body),
            )
        }
    }

    /// How the simulation numbers its bodies and spheres.
    pub fn numbering(&self) -> &Numbering {
        &self.numbering
    }

    /// True when the bodies are to be renumbered at this step.
    pub(super) fn renumber_due(&self) -> bool {
        self.numbering.due(self.step, self.renumber_every)
    }

    /// Before a list rebuild: numbers the bodies along the Morton curve of their centres,
    /// and with them the spheres, both candidate lists (coefficients and tangential history
    /// kept), the Rapier handles, and the numbering. The spheres' tree of the search is
    /// built anew.
    pub(super) fn renumber(&mut self) {
        self.numbering.renumbered_at = Some(self.step);
        let from: Vec<u32> = morton_order(&self.bodies.position)
            .into_iter()
            .map(|i| i as u32)
            .collect();
        if is_identity(&from) {
            return;
        }
        let mut first = vec![0u32; self.bodies.len() + 1];
        for &b in &self.spheres.body {
            first[b as usize + 1] += 1;
        }
        for b in 0..self.bodies.len() {
            first[b + 1] += first[b];
        }
        let sphere_from: Vec<u32> = from
            .iter()
            .flat_map(|&b| first[b as usize]..first[b as usize + 1])
            .collect();
        let sphere_to = inverse(&sphere_from);
        self.bodies = self.bodies.gathered(&from);
        self.spheres = self.spheres.gathered(&sphere_from, &inverse(&from));
        self.sphere_contacts.renumber(&sphere_to, true);
        self.wall_contacts.renumber(&sphere_to, false);
        if let Some(model) = &mut self.rapier {
            model.handles = gathered(&model.handles, &from);
        }
        self.numbering.body = gathered(&self.numbering.body, &from);
        self.numbering.sphere = gathered(&self.numbering.sphere, &sphere_from);
        self.detector.search.forget_spheres();
    }

    /// Takes on `numbering` (restoring a state), with the Rapier handles to match.
    pub(super) fn renumber_to(&mut self, numbering: Numbering) {
        if let Some(model) = &mut self.rapier {
            let scenario = gathered(&model.handles, &inverse(&self.numbering.body));
            model.handles = gathered(&scenario, &numbering.body);
        }
        self.numbering = numbering;
        self.detector.search.forget_spheres();
    }
}
