//! The settled tank file (`slitflow settle`): the bodies at rest behind the closed gate, with
//! the scenario and seed they came from, reused by every run of the same tank and assembly.

use crate::body::{BodySet, BodyTemplate, SphereSet};
use crate::error::Error;
use crate::geometry::sort_along_curve;
use crate::material::MaterialTable;
use crate::math::Vec3;
use crate::output::{write_atomically, Provenance};
use crate::scenario::{BodySpec, Scenario};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// A settled tank.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct SettledTank {
    /// Where it came from (the settling scenario in full, version, revision, seed).
    pub provenance: serde_json::Value,
    /// Everything the packing depends on (see [`SettledTank::key`]); a run may reuse the file
    /// only when its own key is the same.
    pub key: serde_json::Value,
    /// Simulated settling time, s.
    pub settle_time_s: f64,
    /// The bodies, their positions relative to the top of the upper flume (the tank's back
    /// corner on the centre line of the bed), m: the tank does not move when the flumes below
    /// it change.
    pub bodies: Vec<BodySpec>,
}

impl SettledTank {
    /// What a settled packing depends on: the assembly (but not where it is stored), the tank
    /// and the bed it rests on, the materials and pair coefficients, time step, gravity and
    /// seed. The dam, the lower flume and the measurements do not matter.
    pub fn key(s: &Scenario) -> serde_json::Value {
        let flume = s.flume_spec().map(|f| {
            serde_json::json!({
                "width": f.width, "half_width": f.half_width, "upstream": f.upstream,
                "base_thickness": f.base_thickness, "bed_material": f.bed_material,
                "wall_material": f.wall_material, "tank_length": f.tank.length,
                "tank_height": f.tank.height, "roughness": f.roughness,
            })
        });
        let assembly = s.assembly.as_ref().map(|a| {
            let mut a = a.clone();
            a.settled = None;
            a
        });
        serde_json::json!({
            "flume": flume, "assembly": assembly, "materials": s.materials,
            "interactions": s.interactions, "dt": s.simulation.dt,
            "gravity": s.simulation.gravity, "seed": s.simulation.seed,
        })
    }

    /// The tank of the settled `bodies` from `first` on (with their constituent `spheres`)
    /// and the `templates` they were built from, settled after `time` s in the run of
    /// `provenance`, in a flume whose upper flume starts at `top` (m). The bodies are numbered
    /// along a space-filling curve through their settled places, the numbering of the runs
    /// that read the file.
    pub fn new(
        provenance: &Provenance,
        (templates, first): (&[BodyTemplate], usize),
        bodies: &BodySet,
        spheres: &SphereSet,
        materials: &MaterialTable,
        top: &Vec3,
        time: f64,
    ) -> Self {
        let mut first_sphere = vec![usize::MAX; bodies.len()];
        for (k, &b) in spheres.body.iter().enumerate().rev() {
            first_sphere[b as usize] = k;
        }
        let a = |v: &Vec3| [v.x, v.y, v.z];
        let list = templates
            .iter()
            .enumerate()
            .map(|(i, t)| {
                let i = i + first;
                let k = first_sphere[i];
                let axis = if t.shape.is_sphere() {
                    Vec3::x()
                } else {
                    (spheres.position[k] - spheres.position[k + 1]).normalize()
                };
                BodySpec {
                    radius: t.shape.replaced_radius,
                    alpha: t.shape.alpha,
                    material: materials.get(t.material).name.clone(),
                    position: a(&(bodies.position[i] - top)),
                    axis: a(&axis),
                    velocity: a(&bodies.velocity[i]),
                    angular_velocity: a(&bodies.angular_velocity[i]),
                }
            })
            .collect();
        let mut tank = Self {
            provenance: serde_json::to_value(provenance).expect("provenance serialises"),
            key: Self::key(&provenance.scenario),
            settle_time_s: time,
            bodies: list,
        };
        tank.number_along_curve();
        tank
    }

    /// Numbers the bodies along the Morton curve through their places.
    fn number_along_curve(&mut self) {
        sort_along_curve(&mut self.bodies, |b| Vec3::from(b.position));
    }

    /// Reads a settled tank and checks that it fits `scenario`. A file written before tanks
    /// were numbered along the curve (in pouring order) is renumbered so; a newer one reads
    /// in its own order.
    pub fn read(path: &Path, scenario: &Scenario) -> Result<Self, Error> {
        let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
        let mut tank: Self = serde_json::from_str(&text).map_err(|e| {
            Error::Usage(format!("{}: not a settled tank file: {e}", path.display()))
        })?;
        if tank.key != Self::key(scenario) {
            return Err(Error::Usage(format!(
                "{}: settled for another tank, assembly, material or seed than this scenario's; \
                 delete it or point assembly.settled elsewhere to settle anew",
                path.display()
            )));
        }
        tank.number_along_curve();
        Ok(tank)
    }

    /// Writes the file whole or not at all.
    pub fn write(&self, path: &Path) -> Result<(), Error> {
        if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
        }
        let json = serde_json::to_string(self).expect("a settled tank serialises");
        write_atomically(path, json.as_bytes())
    }

    /// The bodies as templates, in a flume whose upper flume starts at `top` (m).
    pub fn templates(&self, materials: &MaterialTable, top: &Vec3) -> Vec<BodyTemplate> {
        self.bodies
            .iter()
            .map(|b| {
                let mut t = super::template(b, materials);
                t.position += top;
                t
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::engine::core::flat_state;
    use crate::geometry::morton_order;
    use crate::math::Quat;
    use crate::scenario::{parse_str, DEFAULT_SCENARIO};

    /// Regression: the tank was written in pouring order, at random in space, so every run that
    /// read it had a body's neighbours anywhere in memory and shared between the threads' pieces;
    /// the paper's tank settled at half the speed it does in curve order.
    #[test]
    fn settled_tank_is_numbered_along_the_curve_and_each_body_keeps_its_state() {
        let scenario = parse_str(DEFAULT_SCENARIO, "quick").unwrap();
        let materials = MaterialTable::from_scenario(&scenario);
        let templates: Vec<BodyTemplate> = (0..64)
            .map(|k| {
                let c = (k * 37 % 64) as f64;
                let position = Vec3::new(c % 4.0, (c / 4.0).floor() % 4.0, (c / 16.0).floor());
                BodyTemplate {
                    shape: crate::body::ClumpGeometry {
                        replaced_radius: 0.01,
                        alpha: if k % 2 == 0 { 1.0 } else { 2.0 },
                        bulk_density: 2650.0,
                    },
                    position: position * 0.03,
                    orientation: Quat::from_scaled_axis(Vec3::new(0.1, 0.2, 0.3) * k as f64),
                    velocity: position * 2.0,
                    angular_velocity: Vec3::new(k as f64, 0.0, 0.0),
                    material: 0,
                }
            })
            .collect();
        let (bodies, spheres) = flat_state(&templates);
        let provenance = Provenance::new(&scenario, "quick", &[]);
        let tank = SettledTank::new(
            &provenance,
            (&templates, 0),
            &bodies,
            &spheres,
            &materials,
            &Vec3::zeros(),
            1.0,
        );
        let places: Vec<Vec3> = tank.bodies.iter().map(|b| Vec3::from(b.position)).collect();
        assert_eq!(morton_order(&places), (0..64).collect::<Vec<_>>());
        // A file in another order (as tanks were written before) reads in curve order; one
        // written now reads in its own order.
        let dir = std::env::temp_dir().join(format!("slitflow-settled-{}", std::process::id()));
        let mut shuffled = tank.clone();
        shuffled.bodies = (0..64).map(|k| tank.bodies[k * 37 % 64].clone()).collect();
        for (name, file) in [("shuffled.json", &shuffled), ("written.json", &tank)] {
            let path = dir.join(name);
            file.write(&path).unwrap();
            let read = SettledTank::read(&path, &scenario).unwrap();
            assert_eq!(read.bodies, tank.bodies, "{name}");
        }
        std::fs::remove_dir_all(&dir).unwrap();
        for t in &templates {
            let found: Vec<&BodySpec> = tank
                .bodies
                .iter()
                .filter(|b| Vec3::from(b.position) == t.position)
                .collect();
            assert_eq!(found.len(), 1, "each body once");
            let b = found[0];
            assert_eq!(Vec3::from(b.velocity), t.velocity);
            assert_eq!(Vec3::from(b.angular_velocity), t.angular_velocity);
            assert_eq!(b.alpha, t.shape.alpha);
            if t.shape.alpha != 1.0 {
                let axis = t.orientation * Vec3::x();
                let along = Vec3::from(b.axis).dot(&axis).abs();
                assert!((along - 1.0).abs() < 1e-12, "the axis follows its body");
            }
        }
    }
}
