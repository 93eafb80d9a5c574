//! Vector types used by slitflow (nalgebra, f64) and conversions to the glam types that
//! rapier and parry use at their boundary.

use parry3d_f64::math::{Rot3, Vector as GlamVector};

/// A 3-vector in SI units (m, m/s, N, ...).
pub type Vec3 = nalgebra::Vector3<f64>;
/// A rotation (unit quaternion).
pub type Quat = nalgebra::UnitQuaternion<f64>;

/// nalgebra vector to glam vector.
pub fn to_glam(v: &Vec3) -> GlamVector {
    GlamVector::new(v.x, v.y, v.z)
}

/// glam vector to nalgebra vector.
pub fn from_glam(v: GlamVector) -> Vec3 {
    Vec3::new(v.x, v.y, v.z)
}

/// nalgebra quaternion to glam quaternion.
pub fn quat_to_glam(q: &Quat) -> Rot3 {
    Rot3::from_xyzw(q.i, q.j, q.k, q.w)
}

/// glam quaternion to nalgebra unit quaternion.
pub fn quat_from_glam(q: Rot3) -> Quat {
    Quat::from_quaternion(nalgebra::Quaternion::new(q.w, q.x, q.y, q.z))
}
