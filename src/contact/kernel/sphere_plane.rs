//! Sphere against an infinite plane.

use super::ContactGeometry;
use crate::math::Vec3;

/// Contact of a sphere (centre `x`, radius `r`) with the plane through `point` with unit
/// `normal` pointing into the domain. The contact point is the centre's foot on the plane:
/// the radius-weighted point between the sphere and its mirror image (REFERENCE.md section 1).
#[inline]
pub fn sphere_plane(x: &Vec3, r: f64, point: &Vec3, normal: &Vec3) -> Option<ContactGeometry> {
    let dist = (x - point).dot(normal);
    if dist >= r {
        return None;
    }
    Some(ContactGeometry {
        normal: *normal,
        overlap: r - dist,
        point: x - normal * dist,
    })
}
