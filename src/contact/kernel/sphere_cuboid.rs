//! Sphere against a solid box (cuboid): faces, edges and corners.

use super::ContactGeometry;
use crate::math::{Quat, Vec3};

/// Contact of a sphere (centre `x`, radius `r`) with the box of `center`, `rotation` and
/// `half_extents`. Outside the box the normal runs from the closest point of the box to the
/// centre (a face, an edge or a corner); a centre inside the box is pushed out through the
/// nearest face. The contact point is the closest point on the box surface.
#[inline]
pub fn sphere_cuboid(
    x: &Vec3,
    r: f64,
    center: &Vec3,
    rotation: &Quat,
    half_extents: &Vec3,
) -> Option<ContactGeometry> {
    let local = rotation.inverse() * (x - center);
    let closest = local.zip_map(half_extents, |p, h| p.clamp(-h, h));
    let d = local - closest;
    let dist2 = d.norm_squared();
    if dist2 > 0.0 {
        if dist2 >= r * r {
            return None;
        }
        let dist = dist2.sqrt();
        return Some(ContactGeometry {
            normal: rotation * (d / dist),
            overlap: r - dist,
            point: center + rotation * closest,
        });
    }
    let depth = half_extents - local.abs();
    let axis = depth.imin();
    let mut n = Vec3::zeros();
    n[axis] = if local[axis] >= 0.0 { 1.0 } else { -1.0 };
    let mut surface = local;
    surface[axis] = n[axis] * half_extents[axis];
    Some(ContactGeometry {
        normal: rotation * n,
        overlap: r + depth[axis],
        point: center + rotation * surface,
    })
}
