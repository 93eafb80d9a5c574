//! The time-step check: the shortest contact duration of the run against dt.

use crate::contact::law::{PairParams, Partner, Side};
use crate::scenario::{ScenarioError, SimulationSpec};
use crate::simulation::Simulation;
use std::collections::BTreeMap;
use std::f64::consts::PI;

/// The shortest contact of a run.
#[derive(Debug, Clone, PartialEq)]
pub struct ContactTime {
    /// Shortest contact duration t_c, s.
    pub t_c: f64,
    /// dt / t_c.
    pub dt_over_tc: f64,
    /// Which pair gives it.
    pub pair: String,
}

/// Duration of a linear spring-dashpot contact, s: t_c = pi / (omega_0 sqrt(1 - z^2)) with
/// omega_0 = sqrt(K_n / m*) and damping ratio z = c / (2 sqrt(K_n m*)), m* the reduced mass
/// in kg. An overdamped contact (z >= 1) is given pi / omega_0.
pub fn contact_duration(p: &PairParams, reduced_mass: f64) -> f64 {
    let omega0 = (p.kn / reduced_mass).sqrt();
    let z = p.damping / (2.0 * (p.kn * reduced_mass).sqrt());
    if z < 1.0 {
        PI / (omega0 * (1.0 - z * z).sqrt())
    } else {
        PI / omega0
    }
}

/// The shortest contact duration over the run's spheres: each sphere against a copy of
/// itself, against the sphere of the lightest body and against the largest sphere (for a
/// given sphere the contact frequency is largest at an extreme of the partner's radius or
/// mass), and against each kind of wall present.
pub fn shortest_contact(sim: &Simulation) -> Option<ContactTime> {
    let s = &sim.spheres;
    let side = |k: usize| {
        let m = sim.materials.get(s.material[k]);
        Side {
            radius: s.radius[k],
            mass: sim.bodies.mass[s.body[k] as usize],
            youngs_modulus: m.youngs_modulus,
            poisson_ratio: m.poisson_ratio,
        }
    };
    let lightest = (0..s.len()).min_by(|&a, &b| side(a).mass.total_cmp(&side(b).mass))?;
    let largest = (0..s.len()).max_by(|&a, &b| s.radius[a].total_cmp(&s.radius[b]))?;
    let mut walls = BTreeMap::new();
    for w in &sim.walls {
        let radius = match w.partner() {
            Partner::FixedSphere(r) => r,
            Partner::Sphere(_) | Partner::Flat => 0.0,
        };
        walls.insert((w.material, radius.to_bits()), w.partner());
    }
    let mut best: Option<ContactTime> = None;
    let mut consider = |t_c: f64, pair: &dyn Fn() -> String| {
        if best.as_ref().is_none_or(|b| t_c < b.t_c) {
            best = Some(ContactTime {
                t_c,
                dt_over_tc: sim.dt / t_c,
                pair: pair(),
            });
        }
    };
    for k in 0..s.len() {
        let a = side(k);
        for j in [k, lightest, largest] {
            let b = side(j);
            let c = sim.materials.pair(s.material[k], s.material[j]);
            let p = PairParams::mix(&a, &Partner::Sphere(b), c.friction, c.damping);
            let t_c = contact_duration(&p, a.mass * b.mass / (a.mass + b.mass));
            consider(t_c, &|| {
                format!(
                    "sphere of radius {:.4} m (body mass {:.3e} kg) against one of radius {:.4} m \
                     (body mass {:.3e} kg)",
                    a.radius, a.mass, b.radius, b.mass
                )
            });
        }
        for (&(material, _), partner) in &walls {
            let c = sim.materials.pair(s.material[k], material);
            let p = PairParams::mix(&a, partner, c.friction, c.damping);
            let t_c = contact_duration(&p, a.mass);
            consider(t_c, &|| {
                format!(
                    "sphere of radius {:.4} m (body mass {:.3e} kg) against a wall of material `{}`",
                    a.radius,
                    a.mass,
                    sim.materials.get(material).name
                )
            });
        }
    }
    best
}

/// Refuses a time step above `max_dt_over_tc` t_c unless the scenario (read from `source`)
/// allows it.
pub fn check(
    spec: &SimulationSpec,
    contact: &ContactTime,
    source: &str,
) -> Result<(), ScenarioError> {
    if contact.dt_over_tc <= spec.max_dt_over_tc || spec.allow_large_dt {
        return Ok(());
    }
    Err(ScenarioError::new(
        source,
        "simulation.dt",
        format!(
            "{:e} s is {:.3} of the shortest contact duration t_c = {:.3e} s ({}), above \
             simulation.max_dt_over_tc = {}; lower dt, or set simulation.allow_large_dt = true",
            spec.dt, contact.dt_over_tc, contact.t_c, contact.pair, spec.max_dt_over_tc
        ),
    ))
}
