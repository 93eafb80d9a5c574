//! Stage 2: contact forces and torques on every body, and the contact energy terms.

use super::Simulation;
use crate::body::BodySet;
use crate::contact::kernel::sphere_sphere;
use crate::contact::law::{evaluate, tangential::History, ContactForce};
use crate::energy::StepEnergy;
use crate::math::Vec3;

/// Clears the accumulators, then adds the force of every touching candidate pair to its
/// bodies. A candidate that does not touch loses its history (REFERENCE.md section 1: reset
/// on separation).
pub(super) fn accumulate(sim: &mut Simulation) -> StepEnergy {
    let Simulation {
        bodies,
        spheres,
        walls,
        sphere_contacts,
        wall_contacts,
        dt,
        ..
    } = sim;
    bodies.force.iter_mut().for_each(|f| *f = Vec3::zeros());
    bodies.torque.iter_mut().for_each(|t| *t = Vec3::zeros());
    let mut energy = StepEnergy::default();

    for k in 0..sphere_contacts.len() {
        let (a, b) = sphere_contacts.pairs[k];
        let (a, b) = (a as usize, b as usize);
        let Some(g) = sphere_sphere(
            &spheres.position[a],
            spheres.radius[a],
            &spheres.position[b],
            spheres.radius[b],
        ) else {
            sphere_contacts.history[k] = History::default();
            continue;
        };
        let (ba, bb) = (spheres.body[a] as usize, spheres.body[b] as usize);
        let v_rel = point_velocity(bodies, ba, &g.point) - point_velocity(bodies, bb, &g.point);
        let c = evaluate(&sphere_contacts.params[k], &g, &v_rel, *dt, &mut sphere_contacts.history[k]);
        apply(bodies, ba, &g.point, &c.force);
        apply(bodies, bb, &g.point, &-c.force);
        book(&mut energy, &c, false);
    }

    for k in 0..wall_contacts.len() {
        let (s, w) = wall_contacts.pairs[k];
        let s = s as usize;
        let Some(g) = walls[w as usize].contact(&spheres.position[s], spheres.radius[s]) else {
            wall_contacts.history[k] = History::default();
            continue;
        };
        let b = spheres.body[s] as usize;
        let v_rel = point_velocity(bodies, b, &g.point);
        let c = evaluate(&wall_contacts.params[k], &g, &v_rel, *dt, &mut wall_contacts.history[k]);
        apply(bodies, b, &g.point, &c.force);
        book(&mut energy, &c, true);
    }
    energy
}

/// Velocity of the material point of body `b` at `p`, m/s.
#[inline]
fn point_velocity(bodies: &BodySet, b: usize, p: &Vec3) -> Vec3 {
    bodies.velocity[b] + bodies.angular_velocity[b].cross(&(p - bodies.position[b]))
}

/// Adds force `f` acting at `p` to body `b`, with its torque about the centre of mass.
#[inline]
fn apply(bodies: &mut BodySet, b: usize, p: &Vec3, f: &Vec3) {
    bodies.force[b] += f;
    bodies.torque[b] += (p - bodies.position[b]).cross(f);
}

/// Adds one contact's energy terms to the particle-particle or particle-channel totals.
#[inline]
fn book(energy: &mut StepEnergy, c: &ContactForce, channel: bool) {
    energy.elastic += c.elastic_energy;
    energy.contacts += 1;
    if channel {
        energy.damping_pc += c.damping_loss;
        energy.friction_pc += c.friction_loss;
    } else {
        energy.damping_pp += c.damping_loss;
        energy.friction_pp += c.friction_loss;
    }
}
