//! The stage order of one step, written once:
//!
//! 1. **detect**: rebuild the candidate lists if a sphere has moved half the skin or a wall
//!    has gone (broad phase), at the positions of this step;
//! 2. **forces**: contact kernels and the contact law on every candidate, at the same
//!    positions, so forces of step n come from the positions of step n (no lag);
//! 3. **measure**: the energy ledger books this step's losses; a sample of E_p, E_k and
//!    E_s, when asked for, is taken here, before the integration, so every term refers to
//!    the same state;
//! 4. **integrate**: symplectic Euler to the next step.
//!
//! Recording (time series, summaries) is done by the caller from [`Simulation::sample`].

use super::{forces, Simulation, StageTimes};
use crate::contact::law::{PairParams, Partner, Side};
use crate::dynamics::integrate;
use crate::energy::EnergySample;
use crate::error::Error;
use std::time::Instant;

impl Simulation {
    /// Stages 1 to 3 at the current state: detect, forces, and booking this step's losses.
    /// Calling it again before [`Simulation::integrate`] does nothing. At step 0 it takes
    /// the first sample, which sets E_0.
    pub fn evaluate(&mut self) {
        if self.evaluated.is_some() {
            return;
        }
        let start = Instant::now();
        self.detect();
        let start = StageTimes::lap(&mut self.times.detect, start);
        let (contacts, deepest) = forces::accumulate(self);
        self.deepest = deepest;
        self.ledger.book(&contacts);
        StageTimes::lap(&mut self.times.forces, start);
        self.evaluated = Some(contacts);
        if self.ledger.e0.is_none() {
            self.sample();
        }
    }

    /// The energy sample of this instant (stage 3, on demand: E_p and E_k cost a pass over
    /// the bodies, so they are computed only when a sample is taken).
    pub fn sample(&mut self) -> EnergySample {
        self.evaluate();
        let start = Instant::now();
        let contacts = self.evaluated.expect("evaluated above");
        let potential = self.bodies.potential_energy(&self.gravity, self.datum);
        let kinetic = self.bodies.kinetic_energy(&self.gravity, self.dt);
        let sample = self
            .ledger
            .sample(self.step, self.time(), potential, kinetic, &contacts);
        StageTimes::lap(&mut self.times.measure, start);
        sample
    }

    /// Stage 4: advances the bodies by one step with the forces of [`Simulation::evaluate`]
    /// (run first if it was not). Fails on a non-finite state, naming the body and step.
    pub fn integrate(&mut self) -> Result<(), Error> {
        self.evaluate();
        self.check_overlap()?;
        let start = Instant::now();
        let bad = integrate(
            &mut self.bodies,
            &self.gravity,
            self.guards.max_speed,
            self.dt,
        );
        self.spheres.update_positions(&self.bodies);
        StageTimes::lap(&mut self.times.integrate, start);
        self.evaluated = None;
        self.step += 1;
        match bad {
            Some((body, speed)) => Err(Error::Unstable {
                step: self.step,
                body,
                what: if speed.is_finite() {
                    format!(
                        "speed {speed:.3e} m/s above guards.max_speed = {} m/s",
                        self.guards.max_speed
                    )
                } else {
                    "position, velocity or angular velocity is not finite".into()
                },
            }),
            None => Ok(()),
        }
    }

    /// Fails when this step's deepest contact exceeds `guards.max_overlap` of its smaller
    /// radius, naming the bodies.
    fn check_overlap(&self) -> Result<(), Error> {
        let d = self.deepest;
        if d.ratio <= self.guards.max_overlap {
            return Ok(());
        }
        let body = |s: u32| self.spheres.body[s as usize];
        let partner = if d.wall {
            format!("wall {}", d.pair.1)
        } else {
            format!("body {}", body(d.pair.1))
        };
        Err(Error::Unstable {
            step: self.step,
            body: body(d.pair.0) as usize,
            what: format!(
                "overlap of {:.3} of the smaller radius with {partner}, above guards.max_overlap = {}",
                d.ratio, self.guards.max_overlap
            ),
        })
    }

    /// One whole step: [`Simulation::evaluate`] then [`Simulation::integrate`].
    pub fn advance(&mut self) -> Result<(), Error> {
        self.evaluate();
        self.integrate()
    }

    /// Stage 1: rebuilds the candidate lists when they may miss a contact.
    fn detect(&mut self) {
        let t = self.time();
        if !self
            .detector
            .tracker
            .is_stale(&self.spheres, &self.walls, t)
        {
            return;
        }
        self.detector.tracker.mark(&self.spheres, &self.walls, t);
        let present = self.detector.tracker.present().to_vec();
        let found = self.detector.rebuild(&self.spheres, &self.walls, &present);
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
        self.incidence.rebuild(
            self.bodies.len(),
            &self.spheres,
            &self.sphere_contacts.pairs,
            &self.wall_contacts.pairs,
        );
    }
}
