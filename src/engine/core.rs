//! The custom core: flat state straight from the clump formulas (REFERENCE.md section 2),
//! without Rapier.

use crate::body::{BodySet, BodyTemplate, SphereSet};
use crate::math::Vec3;

/// Bodies and spheres of `templates`: mass and principal inertia from [`ClumpGeometry`]
/// (the clump axis is the body's x axis, a principal axis), the two spheres of a clump at
/// +-s/2 along it, in the same order as the Rapier engine's compound.
///
/// [`ClumpGeometry`]: crate::body::ClumpGeometry
pub fn flat_state(templates: &[BodyTemplate]) -> (BodySet, SphereSet) {
    let mut bodies = BodySet::with_capacity(templates.len());
    let mut spheres = SphereSet::default();
    for (i, t) in templates.iter().enumerate() {
        let g = t.shape;
        let (axial, across) = g.principal_inertia();
        bodies.push(
            t.position,
            t.velocity,
            t.orientation,
            t.angular_velocity,
            g.mass(),
            Vec3::new(axial, across, across),
        );
        if g.is_sphere() {
            spheres.push(i as u32, Vec3::zeros(), g.sphere_radius(), t.material);
        } else {
            let half = Vec3::new(g.spacing() / 2.0, 0.0, 0.0);
            spheres.push(i as u32, half, g.sphere_radius(), t.material);
            spheres.push(i as u32, -half, g.sphere_radius(), t.material);
        }
    }
    spheres.update_positions(&bodies, &[]);
    (bodies, spheres)
}
