//! Torque-free rotation of a rigid body with a full, axially symmetric inertia tensor (every
//! body here is a sphere or a clump of two equal spheres).

use crate::math::{Quat, Vec3};

/// The constants of a body's torque-free rotation, from its principal moments (every body
/// here is a sphere or a clump of two equal spheres, an axially symmetric top). Kept per body
/// so that a step multiplies where it would divide.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Rotor {
    /// The principal axis of symmetry (0, 1, 2 of the principal frame): the one whose moment
    /// differs from the other two; `None` when the three are equal (to 1e-12), as for a sphere.
    axis: Option<u8>,
    /// False for a sphere whose orientation is left as it was placed
    /// (`simulation.sphere_orientation = false`): its angular velocity is followed, its
    /// orientation is not.
    turns: bool,
    /// 1 / I_p, the inverse of the transverse moment, 1/(kg m^2).
    inverse_transverse: f64,
    /// 1 / I_a - 1 / I_p, with I_a the moment about the symmetry axis, 1/(kg m^2).
    spin_rate: f64,
}

impl Rotor {
    /// The rotor of a body of principal moments `inertia`, kg m^2.
    pub fn new(inertia: &Vec3) -> Self {
        let mean = inertia.mean();
        let odd = (0..3)
            .max_by(|&a, &b| {
                (inertia[a] - mean)
                    .abs()
                    .total_cmp(&(inertia[b] - mean).abs())
            })
            .expect("three moments");
        let axial = inertia[odd];
        let transverse = 0.5 * (inertia.sum() - axial);
        let symmetric = (axial - transverse).abs() <= 1e-12 * axial;
        Self {
            axis: (!symmetric).then_some(odd as u8),
            turns: true,
            inverse_transverse: transverse.recip(),
            spin_rate: 1.0 / axial - 1.0 / transverse,
        }
    }

    /// This rotor, leaving the orientation as it is when the body is a sphere (equal
    /// moments), whose orientation changes neither its angular velocity nor its energy; a
    /// top's is unchanged.
    pub fn without_sphere_orientation(self) -> Self {
        Self {
            turns: self.turns && self.axis.is_some(),
            ..self
        }
    }

    /// Turns `orientation` (principal frame to world) by the exact torque-free motion over
    /// `dt` s of the top with world angular momentum `momentum` L (kg m^2/s), and returns the
    /// new world angular velocity, rad/s.
    ///
    /// With I_a the moment about the symmetry axis e and I_p the transverse one, the angular
    /// velocity is omega = L / I_p + (1 / I_a - 1 / I_p) (L . e) e, where L and L . e are
    /// constant: the body turns about L at the rate |L| / I_p while spinning about its own
    /// axis at (1 / I_a - 1 / I_p) (L . e), so R(t + dt) = exp(dt L / I_p) R(t) exp(dt spin
    /// e_body). Energy and angular momentum are kept to rounding. A sphere (I_a = I_p) only
    /// turns about L, or not at all without its orientation
    /// ([`Rotor::without_sphere_orientation`]).
    #[inline]
    pub fn turn(&self, orientation: &mut Quat, momentum: &Vec3, dt: f64) -> Vec3 {
        let precession = momentum * self.inverse_transverse;
        if !self.turns {
            return precession;
        }
        if precession != Vec3::zeros() {
            *orientation = turn(&(precession * dt)) * *orientation;
        }
        let Some(axis) = self.axis else {
            orientation.renormalize_fast();
            return precession;
        };
        let mut e = Vec3::zeros();
        e[usize::from(axis)] = 1.0;
        // L . e is a constant of the motion: the turn about L above leaves it unchanged.
        let spin = self.spin_rate * momentum.dot(&(*orientation * e));
        *orientation *= turn(&(e * (spin * dt)));
        orientation.renormalize_fast();
        precession + (*orientation * e) * spin
    }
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_odd_moment_is_the_axis_and_a_sphere_has_none() {
        let rod = Rotor::new(&Vec3::new(2.0, 1.0, 2.0));
        assert_eq!(rod.axis, Some(1));
        assert_eq!(rod.inverse_transverse, 0.5);
        assert_eq!(rod.spin_rate, 0.5);
        assert_eq!(Rotor::new(&Vec3::repeat(0.4)).axis, None);
    }

    #[test]
    fn a_sphere_without_orientation_keeps_it_and_a_top_turns_anyway() {
        let ball = Rotor::new(&Vec3::repeat(0.5)).without_sphere_orientation();
        let start = Quat::from_scaled_axis(Vec3::new(0.1, 0.2, 0.3));
        let mut q = start;
        let omega = ball.turn(&mut q, &Vec3::new(0.0, 0.0, 0.5), 0.1);
        assert_eq!(omega, Vec3::new(0.0, 0.0, 1.0));
        assert_eq!(q, start);
        let rod = Rotor::new(&Vec3::new(2.0, 1.0, 2.0));
        assert_eq!(rod.without_sphere_orientation(), rod);
        let mut q = start;
        rod.turn(&mut q, &Vec3::new(0.0, 0.0, 0.5), 0.1);
        assert!(q.angle_to(&start) > 0.02);
    }

    #[test]
    fn a_sphere_turns_about_its_angular_momentum() {
        let ball = Rotor::new(&Vec3::repeat(0.5));
        let mut q = Quat::identity();
        let omega = ball.turn(&mut q, &Vec3::new(0.0, 0.0, 0.5), 0.1);
        assert_eq!(omega, Vec3::new(0.0, 0.0, 1.0));
        assert!((q.angle() - 0.1).abs() < 1e-12);
        assert!((q.axis().unwrap().into_inner() - Vec3::z()).norm() < 1e-12);
    }
}
