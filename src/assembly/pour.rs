//! Pouring an assembly into the flume's tank (REFERENCE.md section 2): spheres drawn from the
//! power law, placed without overlaps by random sequential addition (largest first) in a loose
//! column over the tank's floor, then given their shapes: each sphere replaced in place by a
//! clump of the same length and mass with a random orientation.

use super::lattice::random_rotation;
use super::size_distribution::PowerLaw;
use crate::body::{BodyTemplate, ClumpGeometry};
use crate::flume::Flume;
use crate::geometry::sort_along_curve;
use crate::material::MaterialId;
use crate::math::{Quat, Vec3};
use crate::scenario::AssemblySpec;
use rand::seq::SliceRandom;
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use std::collections::HashMap;

/// Tries for one sphere before the column counts as too full.
const TRIES: usize = 5000;
/// Random stream of the shapes, apart from the sizes and places, so that every assembly of a
/// seed has the same spheres in the same places.
const SHAPE_STREAM: u128 = 0x5eed_0f5a_a9e5;

/// The power law of `spec` in the tank of `flume`: its own exponent, or the one at which
/// `count` spheres fill the tank at `solid_fraction`.
pub fn power_law(spec: &AssemblySpec, flume: &Flume) -> Option<PowerLaw> {
    let [d_min, d_max] = spec.diameter;
    match spec.exponent {
        Some(k) => Some(PowerLaw {
            d_min,
            d_max,
            exponent: k,
        }),
        None => PowerLaw::solve(
            d_min,
            d_max,
            spec.solid_fraction * tank_volume(flume) / modelled_count(spec, flume) as f64,
        ),
    }
}

/// Number of bodies in the modelled channel: `count`, or half of it in the half-width model.
pub fn modelled_count(spec: &AssemblySpec, flume: &Flume) -> usize {
    if flume.spec.half_width {
        spec.count.div_ceil(2)
    } else {
        spec.count
    }
}

/// Volume of the flume's tank as modelled, m^3.
pub fn tank_volume(flume: &Flume) -> f64 {
    flume.spec.tank.length * flume.modelled_width() * flume.spec.tank.height
}

/// The spheres of `spec`, placed without overlaps in the tank of `flume`, largest first, then
/// numbered along a space-filling curve (placed at random, in placing order neighbours would
/// be anywhere in memory). Fails when a sphere finds no free place.
pub fn pour(
    flume: &Flume,
    spec: &AssemblySpec,
    material: MaterialId,
    bulk_density: f64,
    seed: u64,
) -> Result<Vec<BodyTemplate>, String> {
    let law = power_law(spec, flume).ok_or("no exponent fits the tank")?;
    let mut rng = Pcg64::seed_from_u64(seed);
    let mut diameters: Vec<f64> = (0..modelled_count(spec, flume))
        .map(|_| law.sample(&mut rng))
        .collect();
    diameters.sort_unstable_by(|a, b| b.total_cmp(a));
    let solid: f64 = diameters.iter().map(|d| d * d * d).sum::<f64>() * std::f64::consts::PI / 6.0;
    let length = flume.spec.tank.length;
    let (y_lo, y_hi) = flume.lateral;
    let floor = flume.roughness_top(0);
    let top = floor + solid / (spec.settle.loose_fraction * length * (y_hi - y_lo));

    let cell = spec.diameter[1];
    let key = |p: &Vec3| p.map(|c| (c / cell).floor() as i64);
    let mut grid: HashMap<(i64, i64, i64), Vec<usize>> = HashMap::new();
    let mut placed: Vec<(Vec3, f64)> = Vec::with_capacity(diameters.len());
    for (i, d) in diameters.iter().enumerate() {
        let r = d / 2.0;
        let free = |p: &Vec3, placed: &[(Vec3, f64)]| {
            let c = key(p);
            (0..27).all(|n| {
                let k = (c.x + n % 3 - 1, c.y + (n / 3) % 3 - 1, c.z + n / 9 - 1);
                grid.get(&k).is_none_or(|v| {
                    v.iter().all(|&j| {
                        let (q, rq) = placed[j];
                        (p - q).norm_squared() >= (r + rq) * (r + rq)
                    })
                })
            })
        };
        let spot = (0..TRIES).find_map(|_| {
            let p = Vec3::new(
                rng.random_range(r..length - r),
                rng.random_range(y_lo + r..y_hi - r),
                rng.random_range(floor + r..top - r),
            );
            free(&p, &placed).then_some(p)
        });
        let p = spot.ok_or_else(|| {
            format!(
                "sphere {i} (diameter {d:.4} m) found no free place in the loose column after \
                 {TRIES} tries; lower assembly.settle.loose_fraction"
            )
        })?;
        let c = key(&p);
        grid.entry((c.x, c.y, c.z)).or_default().push(i);
        placed.push((p, r));
    }
    sort_along_curve(&mut placed, |&(p, _)| p);
    Ok(placed
        .into_iter()
        .map(|(p, r)| BodyTemplate {
            shape: ClumpGeometry {
                replaced_radius: r,
                alpha: 1.0,
                bulk_density,
            },
            position: flume.point(p.x, p.z, p.y),
            orientation: Quat::identity(),
            velocity: Vec3::zeros(),
            angular_velocity: Vec3::zeros(),
            material,
        })
        .collect())
}

/// Gives the bodies their shapes in place: an equal share of each of `alphas`, assigned at
/// random, each clump with a uniformly random orientation (REFERENCE.md section 2; A-4 is a
/// random third each of alpha 1, 1.5 and 2).
pub fn shape(bodies: &mut [BodyTemplate], alphas: &[f64], seed: u64) {
    let mut rng = Pcg64::new(seed as u128, SHAPE_STREAM);
    let mut assigned: Vec<f64> = (0..bodies.len())
        .map(|i| alphas[i % alphas.len()])
        .collect();
    assigned.shuffle(&mut rng);
    for (b, alpha) in bodies.iter_mut().zip(assigned) {
        b.shape.alpha = alpha;
        b.orientation = if alpha == 1.0 {
            Quat::identity()
        } else {
            random_rotation(&mut rng)
        };
    }
}
