//! Bodies on a cubic lattice: seeded diameters, shapes, jitter and orientations.

use crate::body::{BodyTemplate, ClumpGeometry};
use crate::material::MaterialTable;
use crate::math::{Quat, Vec3};
use crate::scenario::LatticeSpec;
use rand::Rng;
use rand_pcg::Pcg64;

/// Appends the bodies of lattice `l` to `out`, drawing from `rng` in site order.
pub(super) fn place(
    l: &LatticeSpec,
    materials: &MaterialTable,
    rng: &mut Pcg64,
    out: &mut Vec<BodyTemplate>,
) {
    let material = materials.id(&l.material);
    let density = materials.get(material).density;
    let [nx, ny, nz] = l.count;
    for k in 0..nz {
        for j in 0..ny {
            for i in 0..nx {
                let site =
                    Vec3::from(l.origin) + l.spacing * Vec3::new(i as f64, j as f64, k as f64);
                let shift = Vec3::from_fn(|c, _| uniform(rng, l.jitter[c]));
                let diameter =
                    l.diameter[0] + rng.random::<f64>() * (l.diameter[1] - l.diameter[0]);
                let alpha = l.alphas[rng.random_range(0..l.alphas.len())];
                let orientation = if l.random_orientation {
                    random_rotation(rng)
                } else {
                    Quat::identity()
                };
                out.push(BodyTemplate {
                    shape: ClumpGeometry {
                        replaced_radius: diameter / 2.0,
                        alpha,
                        bulk_density: density,
                    },
                    position: site + shift,
                    orientation,
                    velocity: Vec3::from(l.velocity),
                    angular_velocity: Vec3::zeros(),
                    material,
                });
            }
        }
    }
}

/// Uniform in [-half_width, half_width].
fn uniform(rng: &mut Pcg64, half_width: f64) -> f64 {
    if half_width == 0.0 {
        0.0
    } else {
        (2.0 * rng.random::<f64>() - 1.0) * half_width
    }
}

/// A rotation drawn uniformly over SO(3) (Shoemake's method).
pub(super) fn random_rotation(rng: &mut Pcg64) -> Quat {
    let (u1, u2, u3): (f64, f64, f64) = (rng.random(), rng.random(), rng.random());
    let tau = std::f64::consts::TAU;
    let (a, b) = ((1.0 - u1).sqrt(), u1.sqrt());
    Quat::from_quaternion(nalgebra::Quaternion::new(
        b * (tau * u3).cos(),
        a * (tau * u2).sin(),
        a * (tau * u2).cos(),
        b * (tau * u3).sin(),
    ))
}
