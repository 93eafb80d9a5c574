//! The settled tank file (`slitflow settle`): the bodies at rest behind the closed gate, with
//! the scenario and seed they came from, reused by every run of the same tank and assembly.

use crate::body::{BodySet, BodyTemplate, SphereSet};
use crate::error::Error;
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
    /// `provenance`, in a flume whose upper flume starts at `top` (m).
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
        Self {
            provenance: serde_json::to_value(provenance).expect("provenance serialises"),
            key: Self::key(&provenance.scenario),
            settle_time_s: time,
            bodies: list,
        }
    }

    /// Reads a settled tank and checks that it fits `scenario`.
    pub fn read(path: &Path, scenario: &Scenario) -> Result<Self, Error> {
        let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
        let tank: Self = serde_json::from_str(&text).map_err(|e| {
            Error::Usage(format!("{}: not a settled tank file: {e}", path.display()))
        })?;
        if tank.key != Self::key(scenario) {
            return Err(Error::Usage(format!(
                "{}: settled for another tank, assembly, material or seed than this scenario's; \
                 delete it or point assembly.settled elsewhere to settle anew",
                path.display()
            )));
        }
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
