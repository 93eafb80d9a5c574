//! Sphere against sphere (also a sphere against a fixed sphere of the bed).

use super::ContactGeometry;
use crate::math::Vec3;

/// Contact of sphere `A` (centre `xa`, radius `ra`) with sphere `B`. The contact point lies on
/// the centre line at x_B + r_B / (r_A + r_B) (x_A - x_B), as in ESyS-Particle (REFERENCE.md
/// section 1).
#[inline]
pub fn sphere_sphere(xa: &Vec3, ra: f64, xb: &Vec3, rb: f64) -> Option<ContactGeometry> {
    let d = xa - xb;
    let reach = ra + rb;
    let dist2 = d.norm_squared();
    if dist2 >= reach * reach || dist2 == 0.0 {
        return None;
    }
    let dist = dist2.sqrt();
    Some(ContactGeometry {
        normal: d / dist,
        overlap: reach - dist,
        point: xb + d * (rb / reach),
    })
}
