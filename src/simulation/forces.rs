//! Stage 2: contact forces and torques on every body, and the contact energy terms.
//!
//! The pass is cut among the threads by a [`Partition`]: each thread evaluates its pieces of
//! the two candidate lists in pair order and adds every force straight onto the bodies only
//! its pairs touch; the few bodies touched from two pieces sum their pairs' stored forces
//! afterwards, in the integration's pass ([`SharedLoads`], through the partition's [`Incidence`]). Every
//! body adds its sphere-sphere pairs in pair order, then its sphere-wall pairs, and the
//! energy totals are added chunk by chunk in chunk order (the pieces start at whole chunks):
//! any number of threads, and any cut, gives the same bits.
//! On one thread it is one piece and nothing is shared. Each piece's pass is timed, and the
//! pass is cut again when the threads' paces drift apart
//! ([`crate::contact::balance::Balance`]).

use super::{Simulation, StageTimes};
use crate::body::{BodySet, SphereSet};
use crate::contact::incidence::Incidence;
use crate::contact::kernel::{sphere_sphere, ContactGeometry};
use crate::contact::law::{self, evaluate, tangential::History, PairParams};
use crate::contact::partition::{Partition, Piece};
use crate::contact::ContactList;
use crate::energy::StepEnergy;
use crate::geometry::Wall;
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
    /// and adding its losses to `totals`; `None` (and a reset history) when it does not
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

/// Computes every contact force and the forces and torques on every body but the shared
/// ones (left to [`SharedLoads`]), and returns the contacts' energy terms and the deepest
/// contact. A candidate that does not touch loses its history (REFERENCE.md section 1: reset
/// on separation).
pub(super) fn accumulate(sim: &mut Simulation) -> (StepEnergy, Deepest) {
    let Simulation {
        bodies,
        spheres,
        walls,
        sphere_contacts,
        wall_contacts,
        partition,
        balance,
        pair_forces,
        wall_forces,
        dt,
        times,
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
        geometry: pair_geometry(spheres),
        smaller_radius: |a: u32, b: u32| spheres.radius[a as usize].min(spheres.radius[b as usize]),
        with_partner: true,
        owner: &spheres.body,
        motion,
        dt,
    };
    let wall_pairs = Pass {
        geometry: wall_geometry(spheres, walls),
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
    pair_forces.resize(sphere_contacts.len(), PairForce::default());
    wall_forces.resize(wall_contacts.len(), PairForce::default());
    let partition = &*partition;
    let pieces: Vec<Piece> = partition.pieces().collect();
    let forces = cut(force, pieces.iter().map(|p| p.bodies.clone()));
    let torques = cut(torque, pieces.iter().map(|p| p.bodies.clone()));
    let sphere_ranges: Vec<Range<usize>> = pieces.iter().map(|p| p.sphere_pairs.clone()).collect();
    let wall_ranges: Vec<Range<usize>> = pieces.iter().map(|p| p.wall_pairs.clone()).collect();
    let sphere_parts = parts(&mut sphere_contacts.history, pair_forces, &sphere_ranges);
    let wall_parts = parts(&mut wall_contacts.history, wall_forces, &wall_ranges);
    let sphere_list = (&sphere_contacts.pairs[..], &sphere_contacts.params[..]);
    let wall_list = (&wall_contacts.pairs[..], &wall_contacts.params[..]);
    let (partials, seconds): (Vec<_>, Vec<f64>) = pieces
        .into_par_iter()
        .zip(forces)
        .zip(torques)
        .zip(sphere_parts)
        .zip(wall_parts)
        .map(|((((piece, force), torque), sp), wp)| {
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
            let totals = (
                piece_pass(sphere_list, sp, &pairs, &mut own),
                piece_pass(wall_list, wp, &wall_pairs, &mut own),
            );
            (totals, start.elapsed().as_secs_f64())
        })
        .unzip();
    balance.record(seconds);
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

    /// Adds `sign` times the force of `pf` to body `b` and its torque about the centre of
    /// mass, when `b` is the piece's own.
    #[inline]
    fn apply(&mut self, b: usize, pf: &PairForce, sign: f64) {
        if self.is_shared(b) {
            return;
        }
        let f = pf.force * sign;
        self.force[b - self.first] += f;
        self.torque[b - self.first] += (pf.point - self.position[b]).cross(&f);
    }
}

/// Evaluates the candidates `range` of a list (`pairs` and their `params`; `history` and
/// `out` the range's own) in pair order, adds each force onto the piece's own bodies and
/// keeps it in `out` where a shared body or the wall loads will read it. Returns the energy
/// terms chunk by chunk (the range starts at a whole chunk).
fn piece_pass<G, R>(
    (pairs, params): (&[(u32, u32)], &[PairParams]),
    (history, out, range): Part,
    pass: &Pass<G, R>,
    own: &mut Own,
) -> Vec<Totals>
where
    G: Fn(u32, u32) -> Option<ContactGeometry> + Sync,
    R: Fn(u32, u32) -> f64 + Sync,
{
    let mut chunks = Vec::with_capacity(range.len().div_ceil(CHUNK));
    for (c, (history, out)) in history
        .chunks_mut(CHUNK)
        .zip(out.chunks_mut(CHUNK))
        .enumerate()
    {
        let mut chunk = Totals::default();
        for (j, (h, o)) in history.iter_mut().zip(out).enumerate() {
            let k = range.start + c * CHUNK + j;
            let pair = pairs[k];
            let force = pass.pair_force(pair, &params[k], h, &mut chunk);
            let a = pass.body(pair.0);
            // The partner: another body, or none for a wall (whose index is not a sphere's).
            let b = pass.with_partner.then(|| pass.body(pair.1));
            if let Some(pf) = &force {
                own.apply(a, pf, 1.0);
                if let Some(b) = b {
                    own.apply(b, pf, -1.0);
                }
            }
            if b.is_none_or(|b| own.is_shared(a) || own.is_shared(b)) {
                *o = force.unwrap_or_default();
            }
        }
        chunks.push(chunk);
    }
    chunks
}

/// One piece's part of a candidate list: its histories, its stored forces, its pairs.
type Part<'a> = (&'a mut [History], &'a mut [PairForce], Range<usize>);

/// The parts of a candidate list (histories `history`, stored forces `out`) of the pieces'
/// pair `ranges`.
fn parts<'a>(
    history: &'a mut [History],
    out: &'a mut [PairForce],
    ranges: &[Range<usize>],
) -> Vec<Part<'a>> {
    cut(history, ranges.iter().cloned())
        .into_iter()
        .zip(cut(out, ranges.iter().cloned()))
        .zip(ranges.iter().cloned())
        .map(|((h, o), r)| (h, o, r))
        .collect()
}

/// The elastic energy stored in every contact at the current state, J (paper Eq. 10,
/// [`crate::contact::law::elastic_energy`]), from the overlaps at the spheres' places and
/// the tangential springs as the last force pass left them: run between the force pass and
/// the integration, it is the energy of that pass's contacts. Sphere pairs then wall pairs,
/// each added chunk by chunk in pair order, on any number of threads.
pub(super) fn elastic_energy(sim: &Simulation) -> f64 {
    let (spheres, walls) = (&sim.spheres, &sim.walls);
    stored_energy(&sim.sphere_contacts, pair_geometry(spheres))
        + stored_energy(&sim.wall_contacts, wall_geometry(spheres, walls))
}

/// The elastic energy of the candidates of `list` that touch, with `geometry` the list's
/// contact kernel, J.
fn stored_energy<G>(list: &ContactList, geometry: G) -> f64
where
    G: Fn(u32, u32) -> Option<ContactGeometry> + Sync,
{
    parallel::sum(list.len(), |k| {
        let (a, b) = list.pairs[k];
        geometry(a, b).map_or(0.0, |g| {
            law::elastic_energy(&list.params[k], g.overlap, &list.history[k])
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

/// The loads of the bodies shared between the pieces of the last force pass, which no piece
/// could add alone (the partition's module says which): each is the sum of its pairs' stored
/// forces, sphere pairs then wall pairs, each in pair order, as a body that is not shared
/// adds them. The integration sums them in its own pass over the bodies, each piece of
/// bodies visiting only its shared ones ([`crate::dynamics::integrate`]); whatever reads the
/// bodies' forces before it (an energy sample, a body frozen outside the domain) has them
/// summed first ([`complete_shared`]).
pub(super) struct SharedLoads<'a> {
    bodies: &'a [usize],
    incidence: &'a Incidence,
    pairs: &'a [PairForce],
    walls: &'a [PairForce],
}

impl<'a> SharedLoads<'a> {
    /// The shared bodies of `partition`, with the contacts acting on each
    /// ([`Partition::incidence`]) and the stored forces of the two lists (none shared on one
    /// thread).
    pub(super) fn new(
        partition: &'a Partition,
        pairs: &'a [PairForce],
        walls: &'a [PairForce],
    ) -> Self {
        Self {
            bodies: partition.shared_bodies(),
            incidence: partition.incidence(),
            pairs,
            walls,
        }
    }

    /// The shared bodies, ascending.
    pub(super) fn bodies(&self) -> &'a [usize] {
        self.bodies
    }

    /// The force (N) on shared body `b` and its torque about the body's centre of mass at
    /// `centre` (N m).
    #[inline]
    pub(super) fn of(&self, b: usize, centre: &Vec3) -> (Vec3, Vec3) {
        let (mut force, mut torque) = (Vec3::zeros(), Vec3::zeros());
        for i in self.incidence.of(b) {
            let p = if i.wall {
                &self.walls[i.pair]
            } else {
                &self.pairs[i.pair]
            };
            let f = if i.second { -p.force } else { p.force };
            force += f;
            torque += (p.point - centre).cross(&f);
        }
        (force, torque)
    }
}

/// Sums the loads of the shared bodies of the last force pass into their force and torque
/// now ([`SharedLoads`]); the integration sums them again to the same bits, and on one
/// thread nothing is shared.
pub(super) fn complete_shared(sim: &mut Simulation) {
    let loads = SharedLoads::new(&sim.partition, &sim.pair_forces, &sim.wall_forces);
    let bodies = &mut sim.bodies;
    for &b in loads.bodies() {
        (bodies.force[b], bodies.torque[b]) = loads.of(b, &bodies.position[b]);
    }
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
