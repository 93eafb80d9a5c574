//! The stage order of one step, written once:
//!
//! 1. **detect**: rebuild the candidate lists if the spheres' moves may have closed a gap of
//!    a whole skin or a wall has gone (broad phase), at the positions of this step, searching
//!    only the spheres that moved when they are few (`src/detection/movers.rs`); once every
//!    `detection.renumber_interval`, renumber the bodies along the Morton curve and rebuild
//!    (`src/simulation/numbering.rs`);
//! 2. **forces**: contact kernels and the contact law on every candidate, at the same
//!    positions, so forces of step n come from the positions of step n (no lag);
//! 3. **measure**: the energy ledger books this step's losses; a sample of E_p, E_k and
//!    E_s, when asked for, is taken here, before the integration, so every term refers to
//!    the same state;
//! 4. **integrate**: the guards check the state (deepest overlap, bodies outside the domain),
//!    then symplectic Euler to the next step.
//!
//! Recording (time series, summaries) is done by the caller from [`Simulation::sample`].

use super::forces;
use super::{DeepestContact, Simulation, StageTimes, Touching};
use crate::contact::law::{Partner, Side, SizedParams};
use crate::detection::{Scope, Staleness};
use crate::dynamics::{integrate, Limits};
use crate::energy::EnergySample;
use crate::error::Error;
use crate::math::Vec3;
use crate::parallel::piece;
use crate::scenario::EscapePolicy;
use rayon::prelude::*;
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
    /// the bodies and E_s one over the contacts, so they are computed only when a sample is
    /// taken).
    pub fn sample(&mut self) -> EnergySample {
        self.evaluate();
        let start = Instant::now();
        let contacts = self.evaluated.expect("evaluated above");
        let potential = self.bodies.potential_energy(&self.gravity, self.datum);
        let kinetic = self.bodies.kinetic_energy(&self.gravity, self.dt);
        let elastic = forces::elastic_energy(self);
        let sample = self.ledger.sample(
            self.step,
            self.time(),
            potential,
            kinetic,
            elastic,
            &contacts,
        );
        StageTimes::lap(&mut self.times.measure, start);
        sample
    }

    /// Stage 4: advances the bodies by one step with the forces of [`Simulation::evaluate`]
    /// (run first if it was not). Fails on a non-finite state, naming the body and step.
    pub fn integrate(&mut self) -> Result<(), Error> {
        self.evaluate();
        let start = Instant::now();
        self.check_overlap()?;
        self.check_domain()?;
        let limits = Limits {
            max_speed: self.max_speed,
            domain: &self.domain,
        };
        let verdict = integrate(
            &mut self.bodies,
            (&mut self.spheres, self.detector.tracker.reference()),
            &self.gravity,
            limits,
            self.dt,
        );
        self.may_be_outside = verdict.outside;
        self.detector.tracker.moved(verdict.farthest);
        StageTimes::lap(&mut self.times.integrate, start);
        self.evaluated = None;
        self.step += 1;
        match verdict.bad {
            Some((body, speed)) => Err(Error::Unstable {
                step: self.step,
                body: self.numbering.scenario_body(body),
                what: if speed.is_finite() {
                    format!(
                        "speed {speed:.3e} m/s above guards.max_speed = {:.3} m/s",
                        self.max_speed
                    )
                } else {
                    "position, velocity or angular velocity is not finite".into()
                },
            }),
            None => Ok(()),
        }
    }

    /// The deepest contact of this step (evaluated first if it was not): its overlap over
    /// the smaller radius, its body and what that touches (bodies in the scenario's
    /// numbering).
    pub fn deepest_contact(&mut self) -> DeepestContact {
        self.evaluate();
        let d = self.deepest;
        let body = |s: u32| {
            self.numbering
                .scenario_body(self.spheres.body[s as usize] as usize)
        };
        DeepestContact {
            ratio: d.ratio,
            body: body(d.pair.0),
            partner: if d.wall {
                Touching::Wall(d.pair.1 as usize)
            } else {
                Touching::Body(body(d.pair.1))
            },
        }
    }

    /// Fails when this step's deepest contact exceeds `guards.max_overlap` of its smaller
    /// radius, naming the bodies.
    fn check_overlap(&mut self) -> Result<(), Error> {
        let d = self.deepest_contact();
        if d.ratio <= self.guards.max_overlap {
            return Ok(());
        }
        Err(Error::Unstable {
            step: self.step,
            body: d.body,
            what: format!(
                "overlap of {:.3} of the smaller radius with {}, above guards.max_overlap = {}",
                d.ratio, d.partner, self.guards.max_overlap
            ),
        })
    }

    /// Checks every moving body's centre against the domain: under `guards.on_escape =
    /// "stop"` the first body outside fails the step, naming it; under "continue" each is
    /// frozen where it is, its kinetic energy booked as escaped, and reported on stderr.
    /// The integration that made the state checked its new centres in its own pass: when it
    /// found every moving one inside, there is nothing to scan.
    fn check_domain(&mut self) -> Result<(), Error> {
        if !self.may_be_outside {
            return Ok(());
        }
        let d = self.domain;
        let (position, frozen) = (&self.bodies.position, &self.bodies.frozen);
        let escapes = |(x, frozen): (&Vec3, &bool)| !(*frozen | d.contains(x));
        let span = piece(position.len());
        if !position
            .par_chunks(span)
            .zip(frozen.par_chunks(span))
            .any(|(x, f)| x.iter().zip(f).any(escapes))
        {
            return Ok(());
        }
        let outside: Vec<usize> = (0..position.len())
            .filter(|&i| escapes((&position[i], &frozen[i])))
            .collect();
        for i in outside {
            let p = self.bodies.position[i];
            let what = format!(
                "left the domain at ({:.3}, {:.3}, {:.3}) m, outside ({:.3}, {:.3}, {:.3}) to \
                 ({:.3}, {:.3}, {:.3}) m (the scene's bounds plus guards.domain_margin = {} m)",
                p.x,
                p.y,
                p.z,
                d.min.x,
                d.min.y,
                d.min.z,
                d.max.x,
                d.max.y,
                d.max.z,
                self.guards.domain_margin
            );
            match self.guards.on_escape {
                EscapePolicy::Stop => {
                    return Err(Error::Unstable {
                        step: self.step,
                        body: self.numbering.scenario_body(i),
                        what,
                    })
                }
                EscapePolicy::Continue => {
                    let kinetic = self.bodies.freeze(i, &self.gravity, self.dt);
                    self.ledger.escape(kinetic);
                    eprintln!(
                        "slitflow: step {}: body {} {what}; frozen there and counted as \
                         escaped (guards.on_escape = \"continue\")",
                        self.step,
                        self.numbering.scenario_body(i)
                    );
                }
            }
        }
        Ok(())
    }

    /// One whole step: [`Simulation::evaluate`] then [`Simulation::integrate`].
    pub fn advance(&mut self) -> Result<(), Error> {
        self.evaluate();
        self.integrate()
    }

    /// Stage 1: rebuilds the candidate lists when they may miss a contact, and when a
    /// renumbering of the bodies is due, renumbering them first. The renumberings fall on
    /// their own steps, whenever else the lists are rebuilt: a candidate that does not touch
    /// adds nothing to a body, so when and how the lists are rebuilt (whole, or the movers
    /// alone searched again) changes no bit of the motion.
    fn detect(&mut self) {
        let t = self.time();
        let renumber = self.renumber_due();
        let staleness = if renumber {
            Staleness::Whole
        } else {
            self.detector
                .tracker
                .staleness(&self.spheres, &self.walls, t)
        };
        if staleness == Staleness::Fresh {
            return;
        }
        if renumber {
            self.renumber();
        }
        let start = Instant::now();
        let tracker = &self.detector.tracker;
        let movers = (staleness == Staleness::Moved && self.partial_rebuilds)
            .then(|| tracker.movers(&self.spheres))
            .flatten();
        let tracker = &mut self.detector.tracker;
        match &movers {
            Some(m) => tracker.mark_movers(&self.spheres, m),
            None => tracker.mark(&self.spheres, &self.walls, t),
        }
        let present = tracker.present().to_vec();
        let scope = movers.as_ref().map_or(Scope::All, Scope::Movers);
        let mut found = self
            .detector
            .rebuild(&self.spheres, &self.walls, &present, scope);
        if let Some(m) = &movers {
            found.keep(&self.sphere_contacts, &self.wall_contacts, m);
        }
        let start = StageTimes::lap(&mut self.times.search, start);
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
            SizedParams::mix(&side(a), partner, c.damping)
        };
        self.sphere_contacts.replace(found.sphere_pairs, |a, b| {
            mix(a, &Partner::Sphere(side(b)), spheres.material[b as usize])
        });
        self.wall_contacts.replace(found.wall_pairs, |s, w| {
            let wall = &walls[w as usize];
            mix(s, &wall.partner(), wall.material)
        });
        self.forget_cut();
        StageTimes::lap(&mut self.times.lists, start);
    }
}

#[cfg(test)]
mod tests {
    use crate::error::Error;
    use crate::math::Vec3;
    use crate::scenario::{parse_str, COLUMN_COLLAPSE};
    use crate::simulation::Simulation;

    /// A box of planes 0.29 x 0.24 m on a bed at z = 0, one grain material, `ENGINE` to be
    /// named: the test scenes add their bodies and walls.
    const BOX: &str = r#"
        [simulation]
        dt = 1e-5
        duration = 0.4
        seed = 3
        engine = "ENGINE"
        [[materials]]
        name = "grain"
        youngs_modulus = 1e8
        poisson_ratio = 0.25
        density = 2650
        [[interactions]]
        materials = ["grain", "grain"]
        friction = 0.5
        damping = 0.01
        [[walls]]
        shape = "plane"
        point = [0.0, 0.0, 0.0]
        normal = [0.0, 0.0, 1.0]
        material = "grain"
        [[walls]]
        shape = "plane"
        point = [0.0, 0.0, 0.0]
        normal = [0.0, 1.0, 0.0]
        material = "grain"
        [[walls]]
        shape = "plane"
        point = [0.0, 0.0, 0.0]
        normal = [1.0, 0.0, 0.0]
        material = "grain"
        [[walls]]
        shape = "plane"
        point = [0.29, 0.0, 0.0]
        normal = [-1.0, 0.0, 0.0]
        material = "grain"
        [[walls]]
        shape = "plane"
        point = [0.0, 0.24, 0.0]
        normal = [0.0, -1.0, 0.0]
        material = "grain"
    "#;

    /// In the [`BOX`], 120 spheres and clumps dropped 0.045 m apart, from 0.1 to 0.24 m,
    /// onto the bed with fixed spheres and a box on it: they fall apart, bounce off the bed
    /// and the box, and meet each other in the air and on the bed.
    const BOUNCERS: &str = r#"
        [[lattices]]
        origin = [0.03, 0.03, 0.1]
        count = [6, 5, 4]
        spacing = 0.045
        diameter = [0.02, 0.03]
        jitter = [0.01, 0.01, 0.01]
        alphas = [1.0, 2.0]
        random_orientation = true
        material = "grain"
        [[walls]]
        shape = "box"
        center = [0.15, 0.12, 0.0]
        half_extents = [0.04, 0.03, 0.02]
        rotation = [0.0, 0.0, 0.5]
        material = "grain"
        [[walls]]
        shape = "sphere"
        center = [0.05, 0.07, 0.0]
        radius = 0.025
        material = "grain"
        [[walls]]
        shape = "sphere"
        center = [0.24, 0.17, 0.0]
        radius = 0.025
        material = "grain"
    "#;

    /// In the [`BOX`], a few grains dropped from 0.06 to 0.12 m onto a layer of 130 spheres
    /// 20 mm wide at rest on the bed: the stragglers and the deposit of a flume's end.
    const LAYER: &str = r#"
        [[lattices]]
        origin = [0.012, 0.012, 0.0101]
        count = [13, 10, 1]
        spacing = 0.022
        diameter = [0.02, 0.02]
        material = "grain"
        [[lattices]]
        origin = [0.06, 0.06, 0.06]
        count = [3, 2, 2]
        spacing = 0.06
        diameter = [0.02, 0.03]
        jitter = [0.01, 0.01, 0.01]
        alphas = [1.0, 2.0]
        material = "grain"
    "#;

    /// The bodies' positions and angular momenta (scenario numbering) at the end of a run,
    /// its rebuilds (all, partial) and the contact-steps it took.
    type Outcome = ((Vec<Vec3>, Vec<Vec3>), (u64, u64), usize);

    /// The [`Outcome`] of `steps` steps of the scene `bodies` in the [`BOX`] on `engine` with a
    /// skin of `skin` m, whole or partial rebuilds.
    fn run(bodies: &str, engine: &str, (skin, partial): (f64, bool), steps: u32) -> Outcome {
        let text = format!("{BOX}{bodies}").replace("ENGINE", engine);
        let mut s = parse_str(&text, "<test>").unwrap();
        s.detection.skin = skin;
        s.detection.renumber_interval = 0.03;
        s.detection.partial_rebuilds = partial;
        let mut sim = Simulation::new(&s);
        let mut touching = 0;
        for _ in 0..steps {
            sim.evaluate();
            touching += sim.evaluated.expect("evaluated").contacts;
            sim.integrate().unwrap();
        }
        let bodies = sim.scenario_bodies();
        let motion = (bodies.position.clone(), bodies.angular_momentum.clone());
        (motion, (sim.rebuilds(), sim.partial_rebuilds()), touching)
    }

    /// A candidate that does not touch adds nothing, and the renumberings fall on their own
    /// steps: lists of a 0.5, 3 or 20 mm skin, rebuilt whole at other steps, give the
    /// bouncing grains the same motion to the bit, on both engines.
    #[test]
    fn the_skin_changes_no_bit_of_the_motion() {
        for engine in ["rapier", "core"] {
            let (reference, rebuilds, touching) = run(BOUNCERS, engine, (0.003, false), 50_000);
            assert!(
                touching > 50_000,
                "{engine}: {touching} contact-steps, too few to tell"
            );
            for skin in [0.0005, 0.02] {
                let (motion, other, _) = run(BOUNCERS, engine, (skin, false), 50_000);
                assert_ne!(rebuilds, other, "{engine}: rebuilt as often");
                let what = format!("{engine}: a skin of {skin} m moved the bodies otherwise");
                assert!(motion == reference, "{what}");
            }
        }
    }

    /// Searching only the movers again keeps every contact in the lists: grains falling onto
    /// a layer at rest and bouncing on it move to the same bit with lists mostly rebuilt in
    /// part as with lists rebuilt whole, on both engines (a missed contact would change it).
    #[test]
    fn partial_rebuilds_change_no_bit_of_the_motion() {
        for engine in ["rapier", "core"] {
            let (reference, whole, touching) = run(LAYER, engine, (0.003, false), 40_000);
            assert!(
                touching > 500_000,
                "{engine}: {touching} contact-steps, too few to tell"
            );
            assert_eq!(whole.1, 0, "{engine}: partial rebuilds when asked for none");
            let (motion, rebuilds, _) = run(LAYER, engine, (0.003, true), 40_000);
            assert!(
                rebuilds.1 > 20 && 2 * rebuilds.1 > rebuilds.0,
                "{engine}: {rebuilds:?} rebuilds (all, partial), {whole:?} whole"
            );
            assert!(
                motion == reference,
                "{engine}: partial rebuilds moved the bodies otherwise"
            );
        }
    }

    /// The integration places each piece's spheres in its own pass: on two threads, after
    /// a collapse of spheres and clumps, every sphere sits where its body's pose puts it,
    /// and the skin tracker was told the same farthest move as placing them afresh gives.
    #[test]
    fn spheres_placed_by_the_integration_sit_on_their_bodies() {
        let s = parse_str(COLUMN_COLLAPSE, "<test>").unwrap();
        crate::parallel::with_threads(2, || {
            let mut sim = Simulation::new(&s);
            for _ in 0..2000 {
                sim.advance().unwrap();
            }
            let (spheres, bodies) = (&sim.spheres, &sim.bodies);
            let turned = (0..spheres.len())
                .filter(|&k| spheres.offset[k].norm() > 0.0)
                .filter(|&k| bodies.orientation[spheres.body[k] as usize].angle() > 0.1)
                .count();
            assert!(turned > 100, "{turned} spheres of clumps turned by 0.1 rad");
            let mut placed = sim.spheres.clone();
            let reference = sim.detector.tracker.reference();
            let farthest = placed.update_positions(&sim.bodies, reference);
            let off = (placed.position.iter().zip(&sim.spheres.position))
                .filter(|(a, b)| a != b)
                .count();
            assert_eq!(off, 0, "{off} spheres are not where their bodies put them");
            assert!(farthest.is_finite() && farthest > 0.0, "{farthest}");
            assert_eq!(Some(farthest), sim.detector.tracker.farthest());
        })
        .unwrap();
    }

    #[test]
    fn a_body_restored_outside_the_domain_is_caught() {
        let s = parse_str(COLUMN_COLLAPSE, "<test>").unwrap();
        let mut sim = Simulation::new(&s);
        sim.advance().unwrap();
        let mut state = sim.state();
        sim.advance().unwrap();
        // Put where no integration checked it: the first body, far outside.
        let far = sim.domain().max + Vec3::repeat(1.0);
        state.bodies.position[0] = far;
        sim.restore(state);
        let body = sim.numbering.scenario_body(0);
        match sim.advance() {
            Err(Error::Unstable { body: b, what, .. }) => {
                assert_eq!(b, body);
                assert!(what.contains("left the domain"), "{what}");
            }
            other => panic!("the restored escape went unseen: {other:?}"),
        }
    }
}
