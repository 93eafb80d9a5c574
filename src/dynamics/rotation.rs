//! Torque-free rotation of a rigid body with a full (principal) inertia tensor.

use crate::math::{Quat, Vec3};

/// Turns `orientation` (principal frame to world) by the torque-free motion over `dt` s of a
/// body with world angular momentum `momentum` (kg m^2/s) and principal moments `inertia`
/// (kg m^2), and returns the new world angular velocity, rad/s.
///
/// An isotropic body turns about omega = L / I. Otherwise the free-rotor Hamiltonian
/// sum L_k^2 / (2 I_k) is split into its three terms, each an exact rotation about one
/// principal axis, composed symmetrically (1, 2, 3, 2, 1 with half steps on 1 and 2): the
/// angular momentum is kept exactly, the energy error stays bounded at O((omega dt)^2)
/// without drift, and the quaternion is renormalised.
pub fn free_rotation(orientation: &mut Quat, momentum: &Vec3, inertia: &Vec3, dt: f64) -> Vec3 {
    let isotropic = (inertia.x - inertia.y).abs() <= 1e-12 * inertia.x
        && (inertia.y - inertia.z).abs() <= 1e-12 * inertia.x;
    if isotropic {
        let omega = momentum / inertia.x;
        *orientation = Quat::from_scaled_axis(omega * dt) * *orientation;
        return omega;
    }
    let mut q = *orientation;
    let mut body = q.inverse() * momentum;
    for (axis, h) in [(0, 0.5), (1, 0.5), (2, 1.0), (1, 0.5), (0, 0.5)] {
        let angle = body[axis] / inertia[axis] * h * dt;
        let mut turn = Vec3::zeros();
        turn[axis] = angle;
        let step = Quat::from_scaled_axis(turn);
        q *= step;
        body = step.inverse() * body;
    }
    q.renormalize();
    *orientation = q;
    q * (q.inverse() * momentum).component_div(inertia)
}
