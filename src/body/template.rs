//! A body as placed by the scenario, before it becomes Rapier bodies and flat state.

use super::ClumpGeometry;
use crate::material::MaterialId;
use crate::math::{Quat, Vec3};

/// One body to create: its shape, pose, motion and material.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct BodyTemplate {
    /// Shape: the replaced sphere and the aspect ratio.
    pub shape: ClumpGeometry,
    /// Centre of mass, m.
    pub position: Vec3,
    /// Orientation; the clump axis is the body's local x axis.
    pub orientation: Quat,
    /// Velocity, m/s.
    pub velocity: Vec3,
    /// Angular velocity, rad/s.
    pub angular_velocity: Vec3,
    /// Material.
    pub material: MaterialId,
}

impl BodyTemplate {
    /// The orientation that turns the body's x axis (the clump axis) onto unit `axis`.
    pub fn axis_orientation(axis: &Vec3) -> Quat {
        Quat::rotation_between(&Vec3::x(), axis)
            .unwrap_or_else(|| Quat::from_axis_angle(&Vec3::z_axis(), std::f64::consts::PI))
    }
}
