//! First-order symplectic Euler, as ESyS-Particle (REFERENCE.md section 1): the velocity is
//! kicked by the force of this step, then the position drifts with the new velocity.

use super::rotation::free_rotation;
use crate::body::BodySet;
use crate::math::Vec3;

/// Advances every body by `dt` s under its accumulated force and torque and `gravity`
/// (m/s^2): v += (F / m + g) dt, x += v dt (paper Eq. 1); L += M dt, then the orientation
/// turns by the torque-free motion of the full inertia tensor over dt (paper Eq. 2).
pub fn integrate(bodies: &mut BodySet, gravity: &Vec3, dt: f64) {
    for i in 0..bodies.len() {
        let v = bodies.velocity[i] + (bodies.force[i] / bodies.mass[i] + gravity) * dt;
        bodies.velocity[i] = v;
        bodies.position[i] += v * dt;
        bodies.angular_momentum[i] += bodies.torque[i] * dt;
        bodies.angular_velocity[i] = free_rotation(
            &mut bodies.orientation[i],
            &bodies.angular_momentum[i],
            &bodies.inertia[i],
            dt,
        );
    }
}
