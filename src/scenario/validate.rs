//! Checks of a parsed scenario that the types alone cannot express. The first problem found
//! is returned, naming its field path.

use super::{Scenario, ScenarioError, WallSpec};
use std::collections::BTreeSet;

/// Validates `s`; `file` names it in the error.
pub(super) fn validate(s: &Scenario, file: &str) -> Result<(), ScenarioError> {
    let v = Checker { file };
    let sim = &s.simulation;
    v.positive(sim.dt, "simulation.dt")?;
    v.positive(sim.duration, "simulation.duration")?;
    v.finite3(&sim.gravity, "simulation.gravity")?;
    v.positive(sim.max_dt_over_tc, "simulation.max_dt_over_tc")?;
    v.positive(s.detection.skin, "detection.skin")?;
    v.non_negative(s.detection.renumber_interval, "detection.renumber_interval")?;
    v.finite(s.energy.datum, "energy.datum")?;
    v.positive(s.output.interval, "output.interval")?;
    v.positive(s.output.record_interval, "output.record_interval")?;
    if let Some(i) = s.output.checkpoint_interval {
        v.positive(i, "output.checkpoint_interval")?;
    }
    v.non_negative(s.output.checkpoint_minutes, "output.checkpoint_minutes")?;
    v.ensure(
        s.output.runout_mass_fraction > 0.0 && s.output.runout_mass_fraction < 1.0,
        "output.runout_mass_fraction",
        format!("must lie in (0, 1), got {}", s.output.runout_mass_fraction),
    )?;
    v.positive(s.guards.max_overlap, "guards.max_overlap")?;
    v.positive(s.guards.max_initial_overlap, "guards.max_initial_overlap")?;
    if let Some(m) = s.guards.max_speed {
        v.positive(m, "guards.max_speed")?;
    }
    v.positive(s.guards.domain_margin, "guards.domain_margin")?;

    let mut names = BTreeSet::new();
    for (i, m) in s.materials.iter().enumerate() {
        let at = |f: &str| format!("materials[{i}].{f}");
        v.ensure(!m.name.is_empty(), &at("name"), "must not be empty")?;
        v.ensure(
            names.insert(m.name.as_str()),
            &at("name"),
            format!("material `{}` is defined twice", m.name),
        )?;
        v.positive(m.youngs_modulus, &at("youngs_modulus"))?;
        v.ensure(
            m.poisson_ratio > -1.0 && m.poisson_ratio < 0.5,
            &at("poisson_ratio"),
            format!("must lie in (-1, 0.5), got {}", m.poisson_ratio),
        )?;
        v.positive(m.density, &at("density"))?;
    }
    let known = |name: &str, field: &str| {
        v.ensure(
            names.contains(name),
            field,
            format!(
                "unknown material `{name}` (defined: {})",
                names.iter().copied().collect::<Vec<_>>().join(", ")
            ),
        )
    };

    let mut pairs = BTreeSet::new();
    for (i, p) in s.interactions.iter().enumerate() {
        let at = |f: &str| format!("interactions[{i}].{f}");
        known(&p.materials[0], &at("materials[0]"))?;
        known(&p.materials[1], &at("materials[1]"))?;
        v.ensure(
            pairs.insert(ordered(&p.materials[0], &p.materials[1])),
            &at("materials"),
            "this pair of materials is given twice",
        )?;
        v.non_negative(p.friction, &at("friction"))?;
        v.non_negative(p.damping, &at("damping"))?;
    }

    let mut particle_materials = BTreeSet::new();
    for (i, b) in s.bodies.iter().enumerate() {
        let at = |f: &str| format!("bodies[{i}].{f}");
        v.positive(b.radius, &at("radius"))?;
        v.alpha(b.alpha, &at("alpha"))?;
        v.finite3(&b.position, &at("position"))?;
        v.nonzero3(&b.axis, &at("axis"))?;
        v.finite3(&b.velocity, &at("velocity"))?;
        v.finite3(&b.angular_velocity, &at("angular_velocity"))?;
        known(&b.material, &at("material"))?;
        particle_materials.insert(b.material.as_str());
    }
    for (i, l) in s.lattices.iter().enumerate() {
        let at = |f: &str| format!("lattices[{i}].{f}");
        v.finite3(&l.origin, &at("origin"))?;
        for (k, &c) in l.count.iter().enumerate() {
            v.ensure(
                c > 0,
                &format!("lattices[{i}].count[{k}]"),
                "must be at least 1",
            )?;
        }
        v.positive(l.spacing, &at("spacing"))?;
        v.positive(l.diameter[0], &format!("lattices[{i}].diameter[0]"))?;
        v.ensure(
            l.diameter[1] >= l.diameter[0] && l.diameter[1].is_finite(),
            &format!("lattices[{i}].diameter[1]"),
            "the largest diameter must not be below the smallest",
        )?;
        for (k, &j) in l.jitter.iter().enumerate() {
            v.non_negative(j, &format!("lattices[{i}].jitter[{k}]"))?;
        }
        v.ensure(
            !l.alphas.is_empty(),
            &at("alphas"),
            "must list at least one",
        )?;
        for (k, &a) in l.alphas.iter().enumerate() {
            v.alpha(a, &format!("lattices[{i}].alphas[{k}]"))?;
        }
        v.finite3(&l.velocity, &at("velocity"))?;
        known(&l.material, &at("material"))?;
        particle_materials.insert(l.material.as_str());
    }
    // An assembly's own count is checked with the assembly.
    let bodies = s.bodies.len() + s.lattices.iter().map(|l| l.len()).sum::<usize>();
    v.ensure(
        bodies > 0 || s.assembly.is_some(),
        "bodies",
        "the scenario has no bodies (no [[bodies]], [[lattices]] or [assembly])",
    )?;

    let mut wall_materials = BTreeSet::new();
    for (i, w) in s.walls.iter().enumerate() {
        let at = |f: &str| format!("walls[{i}].{f}");
        match w {
            WallSpec::Plane { point, normal, .. } => {
                v.finite3(point, &at("point"))?;
                v.nonzero3(normal, &at("normal"))?;
            }
            WallSpec::Box {
                center,
                half_extents,
                rotation,
                ..
            } => {
                v.finite3(center, &at("center"))?;
                for (k, &h) in half_extents.iter().enumerate() {
                    v.positive(h, &format!("walls[{i}].half_extents[{k}]"))?;
                }
                v.finite3(rotation, &at("rotation"))?;
            }
            WallSpec::Sphere { center, radius, .. } => {
                v.finite3(center, &at("center"))?;
                v.positive(*radius, &at("radius"))?;
            }
        }
        if let Some(t) = w.remove_at() {
            v.non_negative(t, &at("remove_at"))?;
        }
        known(w.material(), &at("material"))?;
        wall_materials.insert(w.material());
    }

    if let Some(f) = &s.flume {
        super::validate_flume::flume(&v, f, &known)?;
        wall_materials.insert(f.bed_material.as_str());
        wall_materials.insert(f.wall_material.as_str());
    }
    if let Some(c) = &s.column {
        v.ensure(
            s.flume.is_none(),
            "column",
            "a scenario has a [flume] or a [column], not both",
        )?;
        super::validate_column::column(&v, c, &known)?;
        wall_materials.insert(c.bed_material.as_str());
        wall_materials.insert(c.wall_material.as_str());
    }
    if let Some(a) = &s.assembly {
        let flume = s.flume_spec().ok_or_else(|| {
            ScenarioError::new(
                file,
                "assembly",
                "an [assembly] is poured into a [flume] or a [column]; the scenario has neither",
            )
        })?;
        super::validate_flume::assembly(&v, a, &flume, &known)?;
        particle_materials.insert(a.material.as_str());
    }

    for a in &particle_materials {
        for b in particle_materials.iter().chain(&wall_materials) {
            v.ensure(
                pairs.contains(&ordered(a, b)),
                "interactions",
                format!("no [[interactions]] entry for materials `{a}` and `{b}`, which can touch"),
            )?;
        }
    }
    Ok(())
}

fn ordered<'a>(a: &'a str, b: &'a str) -> (&'a str, &'a str) {
    if a <= b {
        (a, b)
    } else {
        (b, a)
    }
}

pub(super) struct Checker<'a> {
    pub(super) file: &'a str,
}

impl Checker<'_> {
    pub(super) fn ensure(
        &self,
        ok: bool,
        field: &str,
        reason: impl Into<String>,
    ) -> Result<(), ScenarioError> {
        if ok {
            Ok(())
        } else {
            Err(ScenarioError::new(self.file, field, reason))
        }
    }

    pub(super) fn finite(&self, x: f64, field: &str) -> Result<(), ScenarioError> {
        self.ensure(
            x.is_finite(),
            field,
            format!("must be a finite number, got {x}"),
        )
    }

    pub(super) fn positive(&self, x: f64, field: &str) -> Result<(), ScenarioError> {
        self.ensure(
            x > 0.0 && x.is_finite(),
            field,
            format!("must be positive, got {x}"),
        )
    }

    pub(super) fn non_negative(&self, x: f64, field: &str) -> Result<(), ScenarioError> {
        self.ensure(
            x >= 0.0 && x.is_finite(),
            field,
            format!("must not be negative, got {x}"),
        )
    }

    fn finite3(&self, x: &[f64; 3], field: &str) -> Result<(), ScenarioError> {
        self.ensure(
            x.iter().all(|c| c.is_finite()),
            field,
            format!("must be three finite numbers, got {x:?}"),
        )
    }

    fn nonzero3(&self, x: &[f64; 3], field: &str) -> Result<(), ScenarioError> {
        self.finite3(x, field)?;
        self.ensure(
            x.iter().any(|&c| c != 0.0),
            field,
            "must not be the zero vector",
        )
    }

    /// Clump aspect ratio: 1 (a sphere) up to 2 (two spheres touching at one point); above 2
    /// the two spheres would not touch (REFERENCE.md section 2: s = 2 r (alpha - 1)).
    pub(super) fn alpha(&self, a: f64, field: &str) -> Result<(), ScenarioError> {
        self.ensure(
            (1.0..=2.0).contains(&a),
            field,
            format!("clump aspect ratio alpha must lie in [1, 2], got {a}"),
        )
    }
}
