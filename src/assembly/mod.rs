//! Turning a scenario's bodies and lattices into body templates, with seeded randomness.

mod lattice;

use crate::body::{BodyTemplate, ClumpGeometry};
use crate::material::MaterialTable;
use crate::math::{Quat, Vec3};
use crate::scenario::Scenario;
use rand::SeedableRng;
use rand_pcg::Pcg64;

/// The bodies of a scenario, in order: first the `[[bodies]]`, then each lattice's sites
/// (x fastest, then y, then z). Same scenario and seed, same bodies.
pub fn templates(s: &Scenario, materials: &MaterialTable) -> Vec<BodyTemplate> {
    let mut rng = Pcg64::seed_from_u64(s.simulation.seed);
    let mut out: Vec<BodyTemplate> = s
        .bodies
        .iter()
        .map(|b| {
            let material = materials.id(&b.material);
            let axis = Vec3::from(b.axis).normalize();
            BodyTemplate {
                shape: ClumpGeometry {
                    replaced_radius: b.radius,
                    alpha: b.alpha,
                    bulk_density: materials.get(material).density,
                },
                position: Vec3::from(b.position),
                orientation: Quat::rotation_between(&Vec3::x(), &axis).unwrap_or_else(|| {
                    Quat::from_axis_angle(&Vec3::z_axis(), std::f64::consts::PI)
                }),
                velocity: Vec3::from(b.velocity),
                angular_velocity: Vec3::from(b.angular_velocity),
                material,
            }
        })
        .collect();
    for l in &s.lattices {
        lattice::place(l, materials, &mut rng, &mut out);
    }
    out
}
