//! Stage 2: contact forces and torques on every body, and the contact energy terms.
//!
//! The pass is cut among the threads by a [`Partition`]: each thread evaluates its pieces of
//! the two candidate lists in pair order and adds every force straight onto the bodies only
//! its pairs touch; of the few bodies touched from two pieces (shared) each piece keeps the
//! forces of its touching pairs ([`SharedForce`]), which the shared bodies add once the
//! pieces are done. Every body adds its sphere-sphere pairs in pair order, then its
//! sphere-wall pairs, and the energy totals are added chunk by chunk in chunk order (the
//! pieces start at whole chunks): any number of threads, and any cut, gives the same bits.
//! On one thread it is one piece and nothing is shared. Each piece's pass is timed, and the
//! pass is cut again when the threads' paces drift apart
//! ([`crate::contact::balance::Balance`]).

use super::{Simulation, StageTimes};
use crate::body::{BodySet, SphereSet};
use crate::contact::kernel::{sphere_sphere, ContactGeometry};
use crate::contact::law::{
    self, evaluate, tangential::History, MaterialParams, PairParams, SizedParams,
};
use crate::contact::partition::{Partition, Piece};
use crate::contact::ContactList;
use crate::energy::StepEnergy;
use crate::geometry::Wall;
use crate::material::MaterialTable;
use crate::math::Vec3;
use crate::parallel::{self, add_in_order, cut, CHUNK};
use rayon::prelude::*;
use std::ops::Range;
use std::time::Instant;

/// The force of one candidate pair this step (zero when it does not touch).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct PairForce {
    /// Force on the pair's first sphere, N.
    pub force: Vec3,
    /// Where it acts, m.
    pub point: Vec3,
}

/// The force of a touching pair on a shared body, kept by its piece of the force pass.
#[derive(Debug, Clone, Copy)]
pub(super) struct SharedForce {
    /// The pair's bodies: its first sphere's, its partner's (`None` for a wall).
    bodies: (usize, Option<usize>),
    /// The force on the first.
    force: PairForce,
}

/// What one piece of the force pass keeps for the shared bodies: the forces of its touching
/// sphere-sphere pairs, then of its sphere-wall pairs, that act on a shared body, each in
/// pair order.
pub(super) type SharedForces = [Vec<SharedForce>; 2];

/// Losses of the contacts of one list this step, J, how many touch, and the deepest.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
struct Totals {
    damping: f64,
    friction: f64,
    contacts: usize,
    deepest: Deepest,
}

impl std::ops::AddAssign for Totals {
    fn add_assign(&mut self, o: Self) {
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

/// The geometry of sphere pair (`a`, `b`) at the spheres' current places.
fn pair_geometry(spheres: &SphereSet) -> impl Fn(u32, u32) -> Option<ContactGeometry> + Sync + '_ {
    |a, b| {
        let (a, b) = (a as usize, b as usize);
        let (x, r) = (&spheres.position, &spheres.radius);
        sphere_sphere(&x[a], r[a], &x[b], r[b])
    }
}

/// The geometry of sphere `s` against wall `w` at the sphere's current place.
fn wall_geometry<'a>(
    spheres: &'a SphereSet,
    walls: &'a [Wall],
) -> impl Fn(u32, u32) -> Option<ContactGeometry> + Sync + 'a {
    |s, w| walls[w as usize].contact(&spheres.position[s as usize], spheres.radius[s as usize])
}

/// The material part of the coefficients of sphere pair (`a`, `b`).
fn pair_materials<'a>(
    spheres: &'a SphereSet,
    materials: &'a MaterialTable,
) -> impl Fn(u32, u32) -> MaterialParams + Sync + 'a {
    |a, b| {
        let (a, b) = (spheres.material[a as usize], spheres.material[b as usize]);
        MaterialParams::new(
            materials.get(a).poisson_ratio,
            Some(materials.get(b).poisson_ratio),
            materials.pair(a, b).friction,
        )
    }
}

/// The material part of the coefficients of sphere `s` against wall `w`.
fn wall_materials<'a>(
    spheres: &'a SphereSet,
    walls: &'a [Wall],
    materials: &'a MaterialTable,
) -> impl Fn(u32, u32) -> MaterialParams + Sync + 'a {
    |s, w| {
        let s = spheres.material[s as usize];
        let pair = materials.pair(s, walls[w as usize].material);
        MaterialParams::new(materials.get(s).poisson_ratio, None, pair.friction)
    }
}

/// One contact list's pass: how to find a pair's geometry and the material part of its
/// coefficients, whether the partner is a body (else a wall), and what the pairs read:
/// sphere owners, body motion, the time step (s).
struct Pass<'a, G, M, R>
where
    G: Fn(u32, u32) -> Option<ContactGeometry> + Sync,
    M: Fn(u32, u32) -> MaterialParams + Sync,
    R: Fn(u32, u32) -> f64 + Sync,
{
    geometry: G,
    material: M,
    smaller_radius: R,
    with_partner: bool,
    owner: &'a [u32],
    motion: Motion<'a>,
    dt: f64,
}

impl<G, M, R> Pass<'_, G, M, R>
where
    G: Fn(u32, u32) -> Option<ContactGeometry> + Sync,
    M: Fn(u32, u32) -> MaterialParams + Sync,
    R: Fn(u32, u32) -> f64 + Sync,
{
    /// The body of sphere `s`.
    #[inline]
    fn body(&self, s: u32) -> usize {
        self.owner[s as usize] as usize
    }

    /// The force of candidate pair (`a`, `b`) with the sized part of its coefficients
    /// `sized`, updating its history and adding its losses to `totals`; `None` (and a reset
    /// history) when it does not touch.
    #[inline]
    fn pair_force(
        &self,
        (a, b): (u32, u32),
        sized: &SizedParams,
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
        let params = PairParams::of(sized, &(self.material)(a, b));
        let f = evaluate(&params, &g, &v_rel, self.dt, history);
        totals.damping += f.damping_loss;
        totals.friction += f.friction_loss;
        totals.contacts += 1;
        let radius = (self.smaller_radius)(a, b);
        if g.overlap > totals.deepest.ratio * radius {
            totals.deepest = Deepest {
                ratio: g.overlap / radius,
                pair: (a, b),
                wall: !self.with_partner,
            };
        }
        Some(PairForce {
            force: f.force,
            point: g.point,
        })
    }
}

/// Computes every contact force and the force and torque on every body, and returns the
/// contacts' energy terms and the deepest contact. A candidate that does not touch loses its
/// history (REFERENCE.md section 1: reset on separation).
pub(super) fn accumulate(sim: &mut Simulation) -> (StepEnergy, Deepest) {
    let Simulation {
        bodies,
        spheres,
        walls,
        materials,
        sphere_contacts,
        wall_contacts,
        partition,
        balance,
        wall_forces,
        shared_forces,
        dt,
        times,
        ..
    } = sim;
    let (spheres, walls, materials, dt) = (&*spheres, &*walls, &*materials, *dt);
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
        geometry: pair_geometry(spheres),
        material: pair_materials(spheres, materials),
        smaller_radius: |a: u32, b: u32| spheres.radius[a as usize].min(spheres.radius[b as usize]),
        with_partner: true,
        owner: &spheres.body,
        motion,
        dt,
    };
    let wall_pairs = Pass {
        geometry: wall_geometry(spheres, walls),
        material: wall_materials(spheres, walls, materials),
        smaller_radius: |s: u32, _| spheres.radius[s as usize],
        with_partner: false,
        owner: &spheres.body,
        motion,
        dt,
    };
    if balance.rebalance(partition.work()) || !partition.fits(force.len()) {
        let start = Instant::now();
        *partition = Partition::new(
            force.len(),
            &spheres.body,
            (sphere_contacts, wall_contacts),
            |pieces| balance.shares(pieces),
        );
        balance.start(partition.work().len());
        StageTimes::lap(&mut times.cut, start);
    }
    wall_forces.resize(wall_contacts.len(), PairForce::default());
    let partition = &*partition;
    let pieces: Vec<Piece> = partition.pieces().collect();
    shared_forces.resize_with(pieces.len(), SharedForces::default);
    let forces = cut(force, pieces.iter().map(|p| p.bodies.clone()));
    let torques = cut(torque, pieces.iter().map(|p| p.bodies.clone()));
    let sphere_ranges = pieces.iter().map(|p| p.sphere_pairs.clone());
    let wall_ranges: Vec<Range<usize>> = pieces.iter().map(|p| p.wall_pairs.clone()).collect();
    let sphere_parts = cut(&mut sphere_contacts.history, sphere_ranges);
    let wall_parts: Vec<_> = cut(&mut wall_contacts.history, wall_ranges.iter().cloned())
        .into_iter()
        .zip(cut(wall_forces, wall_ranges.iter().cloned()))
        .collect();
    let sphere_list = (&sphere_contacts.pairs[..], &sphere_contacts.params[..]);
    let wall_list = (&wall_contacts.pairs[..], &wall_contacts.params[..]);
    let (partials, seconds): (Vec<_>, Vec<f64>) = pieces
        .into_par_iter()
        .zip(forces)
        .zip(torques)
        .zip(shared_forces.par_iter_mut())
        .zip(sphere_parts)
        .zip(wall_parts)
        .map(
            |(((((piece, force), torque), [to_spheres, to_walls]), sphere_history), walls)| {
                let start = Instant::now();
                force.iter_mut().for_each(|f| *f = Vec3::zeros());
                torque.iter_mut().for_each(|t| *t = Vec3::zeros());
                let mut own = Own {
                    first: piece.bodies.start,
                    force,
                    torque,
                    position: motion.position,
                    shared: partition.shared(),
                };
                let (wall_history, out) = walls;
                let totals = (
                    piece_pass(
                        sphere_list,
                        (sphere_history, None, piece.sphere_pairs.start),
                        &pairs,
                        (&mut own, to_spheres),
                    ),
                    piece_pass(
                        wall_list,
                        (wall_history, Some(out), piece.wall_pairs.start),
                        &wall_pairs,
                        (&mut own, to_walls),
                    ),
                );
                (totals, start.elapsed().as_secs_f64())
            },
        )
        .unzip();
    balance.record(seconds);
    add_shared(bodies, partition.shared(), shared_forces);
    let (spheres_totals, walls_totals): (Vec<_>, Vec<_>) = partials.into_iter().unzip();
    let pp = add_in_order(spheres_totals.into_iter().flatten());
    let pc = add_in_order(walls_totals.into_iter().flatten());
    let deepest = if pc.deepest.ratio > pp.deepest.ratio {
        pc.deepest
    } else {
        pp.deepest
    };
    let energy = StepEnergy {
        damping_pp: pp.damping,
        damping_pc: pc.damping,
        friction_pp: pp.friction,
        friction_pc: pc.friction,
        contacts: pp.contacts + pc.contacts,
    };
    (energy, deepest)
}

/// Adds the forces the pieces kept for the shared bodies (`shared`, per body) onto them, and
/// their torques about the bodies' centres: the pieces' sphere-sphere pairs in piece order,
/// then their sphere-wall pairs, so each body adds its pairs in pair order, as a body that
/// is not shared does ([`Own::add`]). Each piece kept them in its pair order and the pieces'
/// ranges follow each other in the lists.
fn add_shared(bodies: &mut BodySet, shared: Option<&[bool]>, kept: &[SharedForces]) {
    let Some(shared) = shared else { return };
    let BodySet {
        position,
        force,
        torque,
        ..
    } = bodies;
    for list in 0..2 {
        for s in kept.iter().flat_map(|k| &k[list]) {
            for (body, sign) in signed_ends(s.bodies).filter(|&(x, _)| shared[x]) {
                let load = (&mut force[body], &mut torque[body]);
                Own::add(load, &position[body], &s.force, sign);
            }
        }
    }
}

/// The bodies of a pair (its first sphere's, its partner's or `None` for a wall) with the
/// sign of the pair's force on each: plus on the first, minus on the partner.
#[inline]
fn signed_ends((a, b): (usize, Option<usize>)) -> impl Iterator<Item = (usize, f64)> {
    [(Some(a), 1.0), (b, -1.0)]
        .into_iter()
        .filter_map(|(x, sign)| Some((x?, sign)))
}

/// The bodies one piece adds forces to directly: those of its range that no other piece's
/// pairs touch.
struct Own<'a> {
    /// The first body of the piece.
    first: usize,
    force: &'a mut [Vec3],
    torque: &'a mut [Vec3],
    position: &'a [Vec3],
    /// Which bodies are shared ([`Partition::shared`]).
    shared: Option<&'a [bool]>,
}

impl Own<'_> {
    /// True when body `b` is shared between pieces.
    #[inline]
    fn is_shared(&self, b: usize) -> bool {
        self.shared.is_some_and(|s| s[b])
    }

    /// Adds `sign` times the force of `pf` to the piece's body `b` and its torque about the
    /// centre of mass.
    #[inline]
    fn apply(&mut self, b: usize, pf: &PairForce, sign: f64) {
        let i = b - self.first;
        Own::add(
            (&mut self.force[i], &mut self.torque[i]),
            &self.position[b],
            pf,
            sign,
        );
    }

    /// Adds `sign` times the force of `pf` to a body's `force` (N) and its torque about the
    /// body's centre `x` (m) to its `torque` (N m).
    #[inline]
    fn add((force, torque): (&mut Vec3, &mut Vec3), x: &Vec3, pf: &PairForce, sign: f64) {
        let f = pf.force * sign;
        *force += f;
        *torque += (pf.point - x).cross(&f);
    }
}

/// Evaluates the candidates of a list (`pairs` and their `params`) from `first` on, one per
/// `history` of the piece's range, in pair order, adds each force onto the piece's own bodies
/// and keeps it in `out` when given (the wall list's, for the walls' loads) and in `shared`
/// when it touches a shared body. Returns the energy terms chunk by chunk (the range starts
/// at a whole chunk).
fn piece_pass<G, M, R>(
    (pairs, params): (&[(u32, u32)], &[SizedParams]),
    (history, mut out, first): (&mut [History], Option<&mut [PairForce]>, usize),
    pass: &Pass<G, M, R>,
    (own, shared): (&mut Own, &mut Vec<SharedForce>),
) -> Vec<Totals>
where
    G: Fn(u32, u32) -> Option<ContactGeometry> + Sync,
    M: Fn(u32, u32) -> MaterialParams + Sync,
    R: Fn(u32, u32) -> f64 + Sync,
{
    shared.clear();
    let mut chunks = Vec::with_capacity(history.len().div_ceil(CHUNK));
    for (c, history) in history.chunks_mut(CHUNK).enumerate() {
        let mut chunk = Totals::default();
        for (j, h) in history.iter_mut().enumerate() {
            let i = c * CHUNK + j;
            let pair = pairs[first + i];
            let force = pass.pair_force(pair, &params[first + i], h, &mut chunk);
            if let Some(out) = out.as_deref_mut() {
                out[i] = force.unwrap_or_default();
            }
            let Some(force) = force else { continue };
            // The partner: another body, or none for a wall (whose index is not a sphere's).
            let bodies = (
                pass.body(pair.0),
                pass.with_partner.then(|| pass.body(pair.1)),
            );
            let mut keep = false;
            for (body, sign) in signed_ends(bodies) {
                if own.is_shared(body) {
                    keep = true;
                } else {
                    own.apply(body, &force, sign);
                }
            }
            if keep {
                shared.push(SharedForce { bodies, force });
            }
        }
        chunks.push(chunk);
    }
    chunks
}

/// The elastic energy stored in every contact at the current state, J (paper Eq. 10,
/// [`crate::contact::law::elastic_energy`]), from the overlaps at the spheres' places and
/// the tangential springs as the last force pass left them: run between the force pass and
/// the integration, it is the energy of that pass's contacts. Sphere pairs then wall pairs,
/// each added chunk by chunk in pair order, on any number of threads.
pub(super) fn elastic_energy(sim: &Simulation) -> f64 {
    let (spheres, walls, materials) = (&sim.spheres, &sim.walls, &sim.materials);
    stored_energy(
        &sim.sphere_contacts,
        (pair_geometry(spheres), pair_materials(spheres, materials)),
    ) + stored_energy(
        &sim.wall_contacts,
        (
            wall_geometry(spheres, walls),
            wall_materials(spheres, walls, materials),
        ),
    )
}

/// The elastic energy of the candidates of `list` that touch, with `geometry` the list's
/// contact kernel and `material` the material part of its coefficients, J.
fn stored_energy<G, M>(list: &ContactList, (geometry, material): (G, M)) -> f64
where
    G: Fn(u32, u32) -> Option<ContactGeometry> + Sync,
    M: Fn(u32, u32) -> MaterialParams + Sync,
{
    parallel::sum(list.len(), |k| {
        let (a, b) = list.pairs[k];
        geometry(a, b).map_or(0.0, |g| {
            let params = PairParams::of(&list.params[k], &material(a, b));
            law::elastic_energy(&params, g.overlap, &list.history[k])
        })
    })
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

#[cfg(test)]
mod tests {
    use crate::contact::balance::WINDOW;
    use crate::math::Vec3;
    use crate::scenario::{parse_str, COLUMN_COLLAPSE};
    use crate::simulation::Simulation;

    /// The state of the default column after `steps` steps on `threads` threads, and the
    /// first body of the second piece of each cut it was given. With `slowed`, every 500
    /// steps a window of passes is booked in which one thread (the first, then the second)
    /// took three times as long as the other, so that the next pass is cut again by those
    /// paces, wherever the clock would have put the cut.
    fn column(threads: usize, steps: u64, slowed: bool) -> (Vec<Vec3>, Vec<Vec3>, Vec<usize>) {
        let s = parse_str(COLUMN_COLLAPSE, "<test>").unwrap();
        crate::parallel::with_threads(threads, || {
            let mut sim = Simulation::new(&s);
            let mut cuts = Vec::new();
            for step in 0..steps {
                if slowed && step % 500 == 499 {
                    let slow = [[3e-3, 1e-3], [1e-3, 3e-3]][(step / 500 % 2) as usize];
                    sim.balance.start(2);
                    (0..WINDOW).for_each(|_| sim.balance.record(slow));
                }
                sim.integrate().unwrap();
                let second = sim.partition.pieces().nth(1).map(|p| p.bodies.start);
                if cuts.last() != second.as_ref() {
                    cuts.extend(second);
                }
            }
            (
                sim.bodies.position.clone(),
                sim.bodies.angular_momentum.clone(),
                cuts,
            )
        })
        .unwrap()
    }

    #[test]
    fn the_cut_is_timed_as_part_of_the_forces() {
        let s = parse_str(COLUMN_COLLAPSE, "<test>").unwrap();
        for threads in [1, 2] {
            let times = crate::parallel::with_threads(threads, || {
                let mut sim = Simulation::new(&s);
                sim.integrate().unwrap();
                sim.times.clone()
            })
            .unwrap();
            assert!(
                times.cut > std::time::Duration::ZERO && times.cut <= times.forces,
                "{threads} threads: {times:?}"
            );
        }
    }

    #[test]
    fn a_cut_changed_mid_run_changes_no_bit() {
        let steps = 6000;
        let (x1, l1, _) = column(1, steps, false);
        let (x2, l2, cuts) = column(2, steps, true);
        // Cut at first by the work model, then twice per 1000 steps by the booked paces,
        // each thread slowed in turn: the cut moves both ways.
        assert!(cuts.len() >= 12, "cuts {cuts:?}");
        let (low, high) = (cuts.iter().min().unwrap(), cuts.iter().max().unwrap());
        assert!(high - low > 100, "the cut hardly moved: {cuts:?}");
        assert_eq!(x1, x2, "positions differ");
        assert_eq!(l1, l2, "angular momenta differ");
    }
}
