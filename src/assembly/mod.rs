//! Turning a scenario's bodies and lattices into body templates, with seeded randomness.

mod lattice;
mod pour;
mod settled;
mod size_distribution;

pub use pour::{modelled_count, pour, power_law, shape, tank_volume};
pub use settled::SettledTank;
pub use size_distribution::PowerLaw;

use crate::body::{BodyTemplate, ClumpGeometry};
use crate::material::MaterialTable;
use crate::math::Vec3;
use crate::scenario::{BodySpec, Scenario};
use rand::SeedableRng;
use rand_pcg::Pcg64;

/// The body of `b`.
pub fn template(b: &BodySpec, materials: &MaterialTable) -> BodyTemplate {
    let material = materials.id(&b.material);
    BodyTemplate {
        shape: ClumpGeometry {
            replaced_radius: b.radius,
            alpha: b.alpha,
            bulk_density: materials.get(material).density,
        },
        position: Vec3::from(b.position),
        orientation: BodyTemplate::axis_orientation(&Vec3::from(b.axis).normalize()),
        velocity: Vec3::from(b.velocity),
        angular_velocity: Vec3::from(b.angular_velocity),
        material,
    }
}

/// The bodies of a scenario, in order: first the `[[bodies]]`, then each lattice's sites
/// (x fastest, then y, then z). Same scenario and seed, same bodies.
pub fn templates(s: &Scenario, materials: &MaterialTable) -> Vec<BodyTemplate> {
    let mut rng = Pcg64::seed_from_u64(s.simulation.seed);
    let mut out: Vec<BodyTemplate> = s.bodies.iter().map(|b| template(b, materials)).collect();
    for l in &s.lattices {
        lattice::place(l, materials, &mut rng, &mut out);
    }
    out
}
