//! Contact kernels, named by shape pair. Each returns the contact geometry of a sphere `A`
//! touching a partner, or `None` when they do not touch.

mod sphere_cuboid;
mod sphere_plane;
mod sphere_sphere;

pub use sphere_cuboid::sphere_cuboid;
pub use sphere_plane::sphere_plane;
pub use sphere_sphere::sphere_sphere;

use crate::math::Vec3;

/// Where and how deep sphere `A` touches its partner.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactGeometry {
    /// Unit normal pointing from the partner towards `A` (the direction of the repulsive force
    /// on `A`).
    pub normal: Vec3,
    /// Overlap U_n, m (positive while touching).
    pub overlap: f64,
    /// Contact point, m: forces act here (REFERENCE.md section 1, contact point).
    pub point: Vec3,
}
