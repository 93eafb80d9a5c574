//! A wall: rigid, fixed geometry that spheres touch through the same contact law as each
//! other, with the wall's material for the pair coefficients (REFERENCE.md section 1).

use crate::contact::kernel::{sphere_cuboid, sphere_plane, sphere_sphere, ContactGeometry};
use crate::contact::law::Partner;
use crate::material::{MaterialId, MaterialTable};
use crate::math::{Quat, Vec3};
use crate::scenario::WallSpec;

/// The shape of a wall.
#[derive(Debug, Clone, PartialEq)]
pub enum WallShape {
    /// Infinite plane through `point` with unit `normal` into the domain.
    Plane {
        /// A point of the plane, m.
        point: Vec3,
        /// Unit normal into the domain.
        normal: Vec3,
    },
    /// Solid box.
    Cuboid {
        /// Centre, m.
        center: Vec3,
        /// Box frame to world.
        rotation: Quat,
        /// Half extents, m.
        half_extents: Vec3,
    },
    /// Fixed sphere.
    Sphere {
        /// Centre, m.
        center: Vec3,
        /// Radius, m.
        radius: f64,
    },
}

/// A wall of the run.
#[derive(Debug, Clone, PartialEq)]
pub struct Wall {
    /// Shape and pose.
    pub shape: WallShape,
    /// Material (pair coefficients).
    pub material: MaterialId,
    /// Time at which the wall disappears, s.
    pub remove_at: Option<f64>,
}

impl Wall {
    /// The wall described by `spec`.
    pub fn from_spec(spec: &WallSpec, materials: &MaterialTable) -> Self {
        let v = |a: &[f64; 3]| Vec3::new(a[0], a[1], a[2]);
        let shape = match spec {
            WallSpec::Plane { point, normal, .. } => WallShape::Plane {
                point: v(point),
                normal: v(normal).normalize(),
            },
            WallSpec::Box {
                center,
                half_extents,
                rotation,
                ..
            } => WallShape::Cuboid {
                center: v(center),
                rotation: Quat::from_scaled_axis(v(rotation)),
                half_extents: v(half_extents),
            },
            WallSpec::Sphere { center, radius, .. } => WallShape::Sphere {
                center: v(center),
                radius: *radius,
            },
        };
        Self {
            shape,
            material: materials.id(spec.material()),
            remove_at: spec.remove_at(),
        }
    }

    /// True while the wall exists at time `t`, s.
    pub fn is_present(&self, t: f64) -> bool {
        self.remove_at.is_none_or(|r| t < r)
    }

    /// Contact of a sphere (centre `x`, radius `r`) with the wall.
    #[inline]
    pub fn contact(&self, x: &Vec3, r: f64) -> Option<ContactGeometry> {
        match &self.shape {
            WallShape::Plane { point, normal } => sphere_plane(x, r, point, normal),
            WallShape::Cuboid {
                center,
                rotation,
                half_extents,
            } => sphere_cuboid(x, r, center, rotation, half_extents),
            WallShape::Sphere { center, radius } => sphere_sphere(x, r, center, *radius),
        }
    }

    /// What the contact law sees of the wall.
    pub fn partner(&self) -> Partner {
        match &self.shape {
            WallShape::Sphere { radius, .. } => Partner::FixedSphere(*radius),
            WallShape::Plane { .. } | WallShape::Cuboid { .. } => Partner::Flat,
        }
    }

    /// Axis-aligned bounds (min, max), m; `None` for an unbounded plane.
    pub fn bounds(&self) -> Option<(Vec3, Vec3)> {
        match &self.shape {
            WallShape::Plane { .. } => None,
            WallShape::Cuboid {
                center,
                rotation,
                half_extents,
            } => {
                let m = rotation.to_rotation_matrix().into_inner().abs();
                let reach = m * half_extents;
                Some((center - reach, center + reach))
            }
            WallShape::Sphere { center, radius } => {
                let reach = Vec3::repeat(*radius);
                Some((center - reach, center + reach))
            }
        }
    }
}
