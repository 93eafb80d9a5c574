//! Torque-free rotation of a rigid body with a full, axially symmetric inertia tensor (every
//! body here is a sphere or a clump of two equal spheres).

use crate::math::{Quat, Vec3};

/// Turns `orientation` (principal frame to world) by the exact torque-free motion over `dt` s
/// of a symmetric top with world angular momentum `momentum` L (kg m^2/s), principal moments
/// `inertia` (kg m^2) and symmetry axis `axis` (0, 1 or 2 of the principal frame), and returns
/// the new world angular velocity, rad/s.
///
/// With I_a the moment about the symmetry axis e and I_p the transverse one, the angular
/// velocity is omega = L / I_p + (1 / I_a - 1 / I_p) (L . e) e, where L and L . e are
/// constant: the body turns about L at the rate |L| / I_p while spinning about its own axis
/// at (1 / I_a - 1 / I_p) (L . e), so R(t + dt) = exp(dt L / I_p) R(t) exp(dt spin e_body).
/// Energy and angular momentum are kept to rounding. A sphere (I_a = I_p) only turns about L.
#[inline]
pub fn free_rotation(
    orientation: &mut Quat,
    momentum: &Vec3,
    inertia: &Vec3,
    axis: usize,
    dt: f64,
) -> Vec3 {
    let axial = inertia[axis];
    let transverse = 0.5 * (inertia.sum() - axial);
    let precession = momentum * transverse.recip();
    if precession != Vec3::zeros() {
        *orientation = turn(&(precession * dt)) * *orientation;
    }
    if (axial - transverse).abs() <= 1e-12 * axial {
        orientation.renormalize_fast();
        return precession;
    }
    let mut e = Vec3::zeros();
    e[axis] = 1.0;
    // L . e is a constant of the motion: the turn about L above leaves it unchanged.
    let spin = (1.0 / axial - 1.0 / transverse) * momentum.dot(&(*orientation * e));
    *orientation *= turn(&(e * (spin * dt)));
    orientation.renormalize_fast();
    precession + (*orientation * e) * spin
}

/// The rotation by the axis-angle vector `angle` (rad). Small angles, the usual case of one
/// time step, use the Taylor series of cos and sin of the half angle to fifth order (exact to
/// rounding below 1e-3 rad), larger ones the trigonometric functions.
#[inline]
fn turn(angle: &Vec3) -> Quat {
    let half = angle * 0.5;
    let a2 = half.norm_squared();
    if a2 < 1e-6 {
        let w = 1.0 - a2 * 0.5 + a2 * a2 * (1.0 / 24.0);
        let s = 1.0 - a2 * (1.0 / 6.0) + a2 * a2 * (1.0 / 120.0);
        Quat::new_unchecked(nalgebra::Quaternion::new(
            w,
            s * half.x,
            s * half.y,
            s * half.z,
        ))
    } else {
        Quat::from_scaled_axis(*angle)
    }
}
