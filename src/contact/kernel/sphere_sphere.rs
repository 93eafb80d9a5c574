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
        normal: d * dist.recip(),
        overlap: reach - dist,
        point: xb + d * (rb / reach),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn contact_point_is_weighted_by_radius() {
        let g = sphere_sphere(
            &Vec3::new(0.0, 0.0, 0.0),
            0.2,
            &Vec3::new(0.25, 0.0, 0.0),
            0.1,
        )
        .unwrap();
        assert_eq!(g.normal, -Vec3::x());
        assert!((g.overlap - 0.05).abs() < 1e-15);
        // x_B + r_B / (r_A + r_B) (x_A - x_B) = 0.25 - 0.25 / 3.
        assert!((g.point.x - (0.25 - 0.25 / 3.0)).abs() < 1e-15);
        assert!(sphere_sphere(&Vec3::zeros(), 0.2, &Vec3::new(0.31, 0.0, 0.0), 0.1).is_none());
    }
}
