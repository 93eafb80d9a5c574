//! The stage order of one step, written once:
//!
//! 1. **detect**: rebuild the candidate lists if a sphere has moved half the skin or a wall
//!    has gone (broad phase), at the positions of this step;
//! 2. **forces**: contact kernels and the contact law on every candidate, at the same
//!    positions, so forces of step n come from the positions of step n (no lag);
//! 3. **measure**: the energy ledger books this step's losses and samples E_p, E_k and E_s
//!    of this instant (before the integration, so every term refers to the same state);
//! 4. **integrate**: symplectic Euler to the next step.
//!
//! Recording (time series, summaries) is done by the caller from the sample [`Simulation::evaluate`] returns.

use super::{forces, Simulation};
use crate::contact::law::{PairParams, Partner, Side};
use crate::dynamics::integrate;
use crate::energy::EnergySample;
use crate::error::Error;

impl Simulation {
    /// Stages 1 to 3 at the current state; returns this instant's energy sample. Calling it
    /// again before [`Simulation::integrate`] returns the same sample without recomputing.
    pub fn evaluate(&mut self) -> EnergySample {
        if let Some(sample) = self.evaluated {
            return sample;
        }
        self.detect();
        let contacts = forces::accumulate(self);
        let potential = self.bodies.potential_energy(&self.gravity, self.datum);
        let kinetic = self.bodies.kinetic_energy(&self.gravity, self.dt);
        let sample = self
            .ledger
            .record(self.step, self.time(), potential, kinetic, &contacts);
        self.evaluated = Some(sample);
        sample
    }

    /// Stage 4: advances the bodies by one step with the forces of [`Simulation::evaluate`]
    /// (run first if it was not). Fails on a non-finite state, naming the body and step.
    pub fn integrate(&mut self) -> Result<(), Error> {
        self.evaluate();
        integrate(&mut self.bodies, &self.gravity, self.dt);
        self.spheres.update_positions(&self.bodies);
        self.evaluated = None;
        self.step += 1;
        let bad = (0..self.bodies.len()).find(|&i| {
            !(self.bodies.position[i].iter().all(|c| c.is_finite())
                && self.bodies.velocity[i].iter().all(|c| c.is_finite())
                && self.bodies.angular_velocity[i].iter().all(|c| c.is_finite()))
        });
        match bad {
            Some(body) => Err(Error::Unstable {
                step: self.step,
                body,
                what: "position, velocity or angular velocity is not finite".into(),
            }),
            None => Ok(()),
        }
    }

    /// One whole step: [`Simulation::evaluate`] then [`Simulation::integrate`].
    pub fn advance(&mut self) -> Result<EnergySample, Error> {
        let sample = self.evaluate();
        self.integrate()?;
        Ok(sample)
    }

    /// Stage 1: rebuilds the candidate lists when they may miss a contact.
    fn detect(&mut self) {
        let t = self.time();
        if !self.broad_phase.is_stale(&self.spheres, &self.walls, t) {
            return;
        }
        let found = self.broad_phase.rebuild(&self.spheres, &self.walls, t);
        let (spheres, bodies, materials, walls) =
            (&self.spheres, &self.bodies, &self.materials, &self.walls);
        let side = |s: u32| {
            let s = s as usize;
            let m = materials.get(spheres.material[s]);
            Side {
                radius: spheres.radius[s],
                mass: bodies.mass[spheres.body[s] as usize],
                youngs_modulus: m.youngs_modulus,
                poisson_ratio: m.poisson_ratio,
            }
        };
        let mix = |a: u32, partner: &Partner, material_b| {
            let c = materials.pair(spheres.material[a as usize], material_b);
            PairParams::mix(&side(a), partner, c.friction, c.damping)
        };
        self.sphere_contacts.replace(found.sphere_pairs, |a, b| {
            mix(a, &Partner::Sphere(side(b)), spheres.material[b as usize])
        });
        self.wall_contacts.replace(found.wall_pairs, |s, w| {
            let wall = &walls[w as usize];
            mix(s, &wall.partner(), wall.material)
        });
    }
}
