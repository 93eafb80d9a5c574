//! Torque-free rotation of a clump spinning off its principal axes (engine issue, test 3):
//! kinetic energy and angular momentum conserved to 1e-6 over 1e5 steps, while the angular
//! velocity itself wanders (the body tumbles).

use crate::common::{rel, single_body};
use slitflow::body::BodySet;
use slitflow::math::Vec3;
use slitflow::simulation::Simulation;

/// Angular momentum from the angular velocity and orientation alone: L = R I R^T omega.
fn momentum(b: &BodySet) -> Vec3 {
    let q = b.orientation[0];
    q * (q.inverse() * b.angular_velocity[0]).component_mul(&b.inertia[0])
}

/// Rotational kinetic energy 0.5 omega . I omega, J.
fn energy(b: &BodySet) -> f64 {
    let w = b.orientation[0].inverse() * b.angular_velocity[0];
    0.5 * w.dot(&w.component_mul(&b.inertia[0]))
}

#[test]
fn torque_free_clump_keeps_energy_and_angular_momentum() {
    let s = single_body(
        "radius = 0.015\nalpha = 1.5\naxis = [1.0, 2.0, 0.5]\nposition = [0.0, 0.0, 0.0]\n\
         angular_velocity = [53.2, 17.0, 8.7]",
    );
    let mut sim = Simulation::new(&s);
    let (l0, e0, w0) = (
        momentum(&sim.bodies),
        energy(&sim.bodies),
        sim.bodies.angular_velocity[0],
    );
    let mut wander: f64 = 0.0;
    for _ in 0..100_000 {
        sim.advance().expect("stable");
        let b = &sim.bodies;
        let (l, e) = (momentum(b), energy(b));
        assert!(
            (l - l0).norm() / l0.norm() < 1e-6,
            "angular momentum {l} against {l0}"
        );
        assert!(rel(e, e0) < 1e-6, "kinetic energy {e} J against {e0} J");
        wander = wander.max(b.angular_velocity[0].angle(&w0));
    }
    assert!(
        wander > 0.3,
        "the angular velocity turned by at most {wander} rad: the clump did not tumble"
    );
}
