//! Stage 2: contact forces and torques on every body, and the contact energy terms.
//!
//! On one thread every contact force goes straight onto its bodies. On more, every candidate
//! pair writes its force into a buffer beside it (pairs cut into fixed chunks), then every
//! body gathers the forces of its pairs ([`Incidence`]). Both add, for every body, its
//! sphere-sphere pairs in pair order and then its sphere-wall pairs, and the energy totals
//! chunk by chunk in chunk order: any number of threads gives the same bits.

use super::Simulation;
use crate::body::BodySet;
use crate::contact::incidence::Incidence;
use crate::contact::kernel::{sphere_sphere, ContactGeometry};
use crate::contact::law::{evaluate, tangential::History, PairParams};
use crate::contact::ContactList;
use crate::energy::StepEnergy;
use crate::math::Vec3;
use crate::parallel::{add_in_order, CHUNK};
use rayon::prelude::*;

/// The force of one candidate pair this step (zero when it does not touch).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct PairForce {
    /// Force on the pair's first sphere, N.
    pub force: Vec3,
    /// Where it acts, m.
    pub point: Vec3,
}

/// Energy terms of the contacts of one list, J.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
struct Totals {
    elastic: f64,
    damping: f64,
    friction: f64,
    contacts: usize,
    deepest: Deepest,
}

impl std::ops::AddAssign for Totals {
    fn add_assign(&mut self, o: Self) {
        self.elastic += o.elastic;
        self.damping += o.damping;
        self.friction += o.friction;
        self.contacts += o.contacts;
        if o.deepest.ratio > self.deepest.ratio {
            self.deepest = o.deepest;
        }
    }
}

/// The deepest contact of a step: overlap over the smaller radius, and its pair.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Deepest {
    /// U_n / min(r_A, r_B).
    pub ratio: f64,
    /// The pair (sphere, sphere or wall).
    pub pair: (u32, u32),
    /// True for a sphere-wall pair.
    pub wall: bool,
}

/// Positions and velocities of the bodies, read by the contact pass.
#[derive(Clone, Copy)]
struct Motion<'a> {
    position: &'a [Vec3],
    velocity: &'a [Vec3],
    angular_velocity: &'a [Vec3],
}

impl Motion<'_> {
    /// Velocity of the material point of body `b` at `p`, m/s.
    #[inline]
    fn at(&self, b: usize, p: &Vec3) -> Vec3 {
        self.velocity[b] + self.angular_velocity[b].cross(&(p - self.position[b]))
    }
}

/// One contact list's pass: how to find a pair's geometry, whether the partner is a body
/// (else a wall), and what the pairs read: sphere owners, body motion, the time step (s).
struct Pass<'a, G: Fn(u32, u32) -> Option<ContactGeometry> + Sync, R: Fn(u32, u32) -> f64 + Sync> {
    geometry: G,
    smaller_radius: R,
    with_partner: bool,
    owner: &'a [u32],
    motion: Motion<'a>,
    dt: f64,
}

impl<G, R> Pass<'_, G, R>
where
    G: Fn(u32, u32) -> Option<ContactGeometry> + Sync,
    R: Fn(u32, u32) -> f64 + Sync,
{
    /// The body of sphere `s`.
    #[inline]
    fn body(&self, s: u32) -> usize {
        self.owner[s as usize] as usize
    }

    /// The force of candidate pair (`a`, `b`) with coefficients `params`, updating its history
    /// and adding its energy terms to `totals`; `None` (and a reset history) when it does not
    /// touch.
    #[inline]
    fn pair_force(
        &self,
        (a, b): (u32, u32),
        params: &PairParams,
        history: &mut History,
        totals: &mut Totals,
    ) -> Option<PairForce> {
        let Some(g) = (self.geometry)(a, b) else {
            *history = History::default();
            return None;
        };
        let mut v_rel = self.motion.at(self.body(a), &g.point);
        if self.with_partner {
            v_rel -= self.motion.at(self.body(b), &g.point);
        }
        let f = evaluate(params, &g, &v_rel, self.dt, history);
        *totals += Totals {
            elastic: f.elastic_energy,
            damping: f.damping_loss,
            friction: f.friction_loss,
            contacts: 1,
            deepest: Deepest {
                ratio: g.overlap / (self.smaller_radius)(a, b),
                pair: (a, b),
                wall: !self.with_partner,
            },
        };
        Some(PairForce {
            force: f.force,
            point: g.point,
        })
    }
}

/// Computes every contact force and the forces and torques on every body, and returns the
/// contacts' energy terms and the deepest contact. A candidate that does not touch loses its
/// history (REFERENCE.md section 1: reset on separation).
pub(super) fn accumulate(sim: &mut Simulation) -> (StepEnergy, Deepest) {
    let Simulation {
        bodies,
        spheres,
        walls,
        sphere_contacts,
        wall_contacts,
        incidence,
        pair_forces,
        wall_forces,
        dt,
        ..
    } = sim;
    let (spheres, walls, dt) = (&*spheres, &*walls, *dt);
    let BodySet {
        position,
        velocity,
        angular_velocity,
        force,
        torque,
        ..
    } = bodies;
    let motion = Motion {
        position,
        velocity,
        angular_velocity,
    };
    let pairs = Pass {
        geometry: |a: u32, b: u32| {
            let (a, b) = (a as usize, b as usize);
            let (x, r) = (&spheres.position, &spheres.radius);
            sphere_sphere(&x[a], r[a], &x[b], r[b])
        },
        smaller_radius: |a: u32, b: u32| spheres.radius[a as usize].min(spheres.radius[b as usize]),
        with_partner: true,
        owner: &spheres.body,
        motion,
        dt,
    };
    let wall_pairs = Pass {
        geometry: |s: u32, w: u32| {
            walls[w as usize].contact(&spheres.position[s as usize], spheres.radius[s as usize])
        },
        smaller_radius: |s: u32, _| spheres.radius[s as usize],
        with_partner: false,
        owner: &spheres.body,
        motion,
        dt,
    };
    let (pp, pc) = if rayon::current_num_threads() == 1 {
        force.iter_mut().for_each(|f| *f = Vec3::zeros());
        torque.iter_mut().for_each(|t| *t = Vec3::zeros());
        let mut apply = |b: usize, pf: &PairForce, sign: f64| {
            let f = pf.force * sign;
            force[b] += f;
            torque[b] += (pf.point - motion.position[b]).cross(&f);
        };
        let pp = serial_pass(sphere_contacts, &pairs, &mut apply, None);
        let pc = serial_pass(wall_contacts, &wall_pairs, &mut apply, Some(wall_forces));
        (pp, pc)
    } else {
        let pp = parallel_pass(sphere_contacts, pair_forces, &pairs);
        let pc = parallel_pass(wall_contacts, wall_forces, &wall_pairs);
        gather(
            force,
            torque,
            motion.position,
            incidence,
            pair_forces,
            wall_forces,
        );
        (pp, pc)
    };
    let deepest = if pc.deepest.ratio > pp.deepest.ratio {
        pc.deepest
    } else {
        pp.deepest
    };
    let energy = StepEnergy {
        elastic: pp.elastic + pc.elastic,
        damping_pp: pp.damping,
        damping_pc: pc.damping,
        friction_pp: pp.friction,
        friction_pc: pc.friction,
        contacts: pp.contacts + pc.contacts,
    };
    (energy, deepest)
}

/// One thread: evaluates every candidate of `list` and applies each force at once with
/// `apply(body, force, sign)`; keeps every pair's force in `store` when given (the wall
/// loads are read from it).
fn serial_pass<G, R>(
    list: &mut ContactList,
    pass: &Pass<G, R>,
    apply: &mut impl FnMut(usize, &PairForce, f64),
    mut store: Option<&mut Vec<PairForce>>,
) -> Totals
where
    G: Fn(u32, u32) -> Option<ContactGeometry> + Sync,
    R: Fn(u32, u32) -> f64 + Sync,
{
    if let Some(out) = store.as_deref_mut() {
        out.resize(list.len(), PairForce::default());
    }
    let mut chunks = Vec::with_capacity(list.len().div_ceil(CHUNK));
    for (c, history) in list.history.chunks_mut(CHUNK).enumerate() {
        let mut chunk = Totals::default();
        for (j, h) in history.iter_mut().enumerate() {
            let k = c * CHUNK + j;
            let pair = list.pairs[k];
            let force = pass.pair_force(pair, &list.params[k], h, &mut chunk);
            if let Some(pf) = &force {
                apply(pass.body(pair.0), pf, 1.0);
                if pass.with_partner {
                    apply(pass.body(pair.1), pf, -1.0);
                }
            }
            if let Some(out) = store.as_deref_mut() {
                out[k] = force.unwrap_or_default();
            }
        }
        chunks.push(chunk);
    }
    add_in_order(chunks)
}

/// Many threads: evaluates every candidate of `list` into `out` (zero when not touching).
fn parallel_pass<G, R>(
    list: &mut ContactList,
    out: &mut Vec<PairForce>,
    pass: &Pass<G, R>,
) -> Totals
where
    G: Fn(u32, u32) -> Option<ContactGeometry> + Sync,
    R: Fn(u32, u32) -> f64 + Sync,
{
    out.resize(list.len(), PairForce::default());
    let (pairs, params) = (&list.pairs, &list.params);
    let partials = out
        .par_chunks_mut(CHUNK)
        .zip(list.history.par_chunks_mut(CHUNK))
        .enumerate()
        .map(|(c, (out, history))| {
            let mut chunk = Totals::default();
            for (j, (o, h)) in out.iter_mut().zip(history).enumerate() {
                let k = c * CHUNK + j;
                *o = pass
                    .pair_force(pairs[k], &params[k], h, &mut chunk)
                    .unwrap_or_default();
            }
            chunk
        })
        .collect::<Vec<Totals>>();
    add_in_order(partials)
}

/// The force the spheres exert on each wall of `walls` this step, N (minus the sum of the
/// forces the wall's contacts put on the spheres; paper Eq. 6-7 through the contact law).
pub(super) fn wall_loads(sim: &Simulation, walls: &[usize]) -> Vec<Vec3> {
    let mut loads = vec![Vec3::zeros(); walls.len()];
    for (pair, pf) in sim.wall_contacts.pairs.iter().zip(&sim.wall_forces) {
        if let Some(i) = walls.iter().position(|&w| w == pair.1 as usize) {
            loads[i] -= pf.force;
        }
    }
    loads
}

/// Sets every body's force and torque (about its centre of mass) to the sum of its pairs'.
fn gather(
    force: &mut [Vec3],
    torque: &mut [Vec3],
    position: &[Vec3],
    incidence: &Incidence,
    pairs: &[PairForce],
    walls: &[PairForce],
) {
    force
        .par_iter_mut()
        .zip(torque.par_iter_mut())
        .with_min_len(1024)
        .enumerate()
        .for_each(|(b, (f, t))| {
            let (mut fs, mut ts) = (Vec3::zeros(), Vec3::zeros());
            for i in incidence.of(b) {
                let p = if i.wall {
                    &walls[i.pair]
                } else {
                    &pairs[i.pair]
                };
                let pf = if i.second { -p.force } else { p.force };
                fs += pf;
                ts += (p.point - position[b]).cross(&pf);
            }
            *f = fs;
            *t = ts;
        });
}
