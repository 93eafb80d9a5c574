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

#[cfg(test)]
mod tests {
    use super::*;

    fn unit_box(x: Vec3) -> Option<ContactGeometry> {
        sphere_cuboid(
            &x,
            0.1,
            &Vec3::zeros(),
            &Quat::identity(),
            &Vec3::new(1.0, 1.0, 1.0),
        )
    }

    #[test]
    fn face_contact_points_out_of_the_face() {
        let g = unit_box(Vec3::new(0.2, 0.3, 1.05)).unwrap();
        assert_eq!(g.normal, Vec3::z());
        assert!((g.overlap - 0.05).abs() < 1e-12);
        assert_eq!(g.point, Vec3::new(0.2, 0.3, 1.0));
    }

    #[test]
    fn edge_contact_points_away_from_the_edge() {
        let d = 0.05 / 2f64.sqrt();
        let g = unit_box(Vec3::new(1.0 + d, 0.0, 1.0 + d)).unwrap();
        let n = Vec3::new(1.0, 0.0, 1.0).normalize();
        assert!((g.normal - n).norm() < 1e-12);
        assert!((g.overlap - 0.05).abs() < 1e-12);
        assert!((g.point - Vec3::new(1.0, 0.0, 1.0)).norm() < 1e-12);
    }

    #[test]
    fn corner_contact_and_separation() {
        let g = unit_box(Vec3::new(1.05, 1.05, 1.05)).unwrap();
        assert!((g.normal - Vec3::repeat(1.0).normalize()).norm() < 1e-12);
        assert!(unit_box(Vec3::new(1.06, 1.06, 1.06)).is_none());
    }

    #[test]
    fn centre_inside_is_pushed_out_through_the_nearest_face() {
        let g = unit_box(Vec3::new(0.5, -0.95, 0.0)).unwrap();
        assert_eq!(g.normal, -Vec3::y());
        assert!((g.overlap - 0.15).abs() < 1e-12);
    }

    #[test]
    fn rotated_box_turns_the_normal() {
        let q = Quat::from_axis_angle(&Vec3::z_axis(), std::f64::consts::FRAC_PI_2);
        let g = sphere_cuboid(
            &Vec3::new(0.0, 2.05, 0.0),
            0.1,
            &Vec3::zeros(),
            &q,
            &Vec3::new(2.0, 1.0, 1.0),
        )
        .unwrap();
        assert!((g.normal - Vec3::y()).norm() < 1e-12);
        assert!((g.overlap - 0.05).abs() < 1e-12);
    }
}
