//! Checks of the `[flume]` and `[assembly]` sections (REFERENCE.md sections 2-3).

use super::validate::Checker;
use super::{AssemblySpec, FlumeSpec, ScenarioError};
use crate::assembly::{modelled_count, power_law, tank_volume};
use crate::flume::Flume;

type Known<'a> = dyn Fn(&str, &str) -> Result<(), ScenarioError> + 'a;

/// Validates the flume's geometry, dam and measurements.
pub(super) fn flume(v: &Checker, f: &FlumeSpec, known: &Known) -> Result<(), ScenarioError> {
    v.positive(f.width, "flume.width")?;
    for (name, c) in [("upstream", &f.upstream), ("downstream", &f.downstream)] {
        v.ensure(
            c.angle_deg > 0.0 && c.angle_deg < 90.0,
            &format!("flume.{name}.angle_deg"),
            format!("must lie in (0, 90) degrees, got {}", c.angle_deg),
        )?;
        v.positive(c.length, &format!("flume.{name}.length"))?;
    }
    v.positive(f.plain_length, "flume.plain_length")?;
    v.positive(f.base_thickness, "flume.base_thickness")?;
    known(&f.bed_material, "flume.bed_material")?;
    known(&f.wall_material, "flume.wall_material")?;
    v.positive(f.tank.length, "flume.tank.length")?;
    v.ensure(
        f.tank.length < f.upstream.length,
        "flume.tank.length",
        format!(
            "the tank ({} m) must be shorter than the upstream flume it sits on ({} m)",
            f.tank.length, f.upstream.length
        ),
    )?;
    v.positive(f.tank.height, "flume.tank.height")?;
    v.non_negative(f.tank.gate_removed_at, "flume.tank.gate_removed_at")?;
    v.non_negative(f.roughness.flume_radius, "flume.roughness.flume_radius")?;
    v.non_negative(f.roughness.plain_radius, "flume.roughness.plain_radius")?;
    v.ensure(
        f.roughness.spacing_ratio >= 1.0 && f.roughness.spacing_ratio.is_finite(),
        "flume.roughness.spacing_ratio",
        format!(
            "must be at least 1 (touching spheres), got {}",
            f.roughness.spacing_ratio
        ),
    )?;
    let m = &f.measure;
    v.positive(m.interval, "flume.measure.interval")?;
    v.ensure(
        m.front_mass_fraction > 0.0 && m.front_mass_fraction < 1.0,
        "flume.measure.front_mass_fraction",
        format!("must lie in (0, 1), got {}", m.front_mass_fraction),
    )?;
    v.non_negative(m.arrival_gap, "flume.measure.arrival_gap")?;
    v.non_negative(m.gauge_offset, "flume.measure.gauge_offset")?;
    v.positive(m.gauge_length, "flume.measure.gauge_length")?;
    v.ensure(
        m.depth_quantile > 0.0 && m.depth_quantile <= 1.0,
        "flume.measure.depth_quantile",
        format!("must lie in (0, 1], got {}", m.depth_quantile),
    )?;
    v.non_negative(m.portions_t_star, "flume.measure.portions_t_star")?;
    if let Some(d) = m.mean_diameter {
        v.positive(d, "flume.measure.mean_diameter")?;
    }
    v.positive(f.rest.threshold, "flume.rest.threshold")?;
    v.non_negative(f.rest.hold, "flume.rest.hold")?;

    let Some(d) = &f.dam else { return Ok(()) };
    v.ensure(
        d.b.is_some() != d.b_over_dmax.is_some(),
        "flume.dam",
        "give exactly one of `b` (m) and `b_over_dmax`",
    )?;
    if let Some(b) = d.b {
        v.non_negative(b, "flume.dam.b")?;
    }
    if let Some(b) = d.b_over_dmax {
        v.non_negative(b, "flume.dam.b_over_dmax")?;
    }
    v.positive(d.d_max, "flume.dam.d_max")?;
    v.positive(d.height, "flume.dam.height")?;
    v.positive(d.thickness, "flume.dam.thickness")?;
    v.non_negative(d.distance, "flume.dam.distance")?;
    let built = Flume::new(f);
    let dam = built.dam.as_ref().expect("the spec has a dam");
    v.ensure(
        dam.post_width > 0.0,
        "flume.dam",
        format!(
            "two slits of b = {} m leave no room for three posts in a {} m channel",
            dam.b, f.width
        ),
    )?;
    let lower = &built.profile.sections[1];
    v.ensure(
        dam.face_s > f.tank.length && dam.face_s + dam.thickness <= lower.s0 + lower.length,
        "flume.dam.distance",
        format!(
            "puts the dam's face at {:.3} m along the bed, outside the flumes between the tank \
             ({} m) and the plain ({:.3} m)",
            dam.face_s,
            f.tank.length,
            lower.s0 + lower.length
        ),
    )
}

/// Validates the assembly poured into flume `f`.
pub(super) fn assembly(
    v: &Checker,
    a: &AssemblySpec,
    f: &FlumeSpec,
    known: &Known,
) -> Result<(), ScenarioError> {
    v.ensure(a.count > 0, "assembly.count", "must be at least 1")?;
    v.positive(a.diameter[0], "assembly.diameter[0]")?;
    v.ensure(
        a.diameter[1] >= a.diameter[0] && a.diameter[1].is_finite(),
        "assembly.diameter[1]",
        "the largest diameter must not be below the smallest",
    )?;
    if let Some(k) = a.exponent {
        v.finite(k, "assembly.exponent")?;
    }
    v.ensure(
        a.solid_fraction > 0.0 && a.solid_fraction < 0.75,
        "assembly.solid_fraction",
        format!("must lie in (0, 0.75), got {}", a.solid_fraction),
    )?;
    v.ensure(
        !a.alphas.is_empty(),
        "assembly.alphas",
        "must list at least one",
    )?;
    for (k, &x) in a.alphas.iter().enumerate() {
        v.alpha(x, &format!("assembly.alphas[{k}]"))?;
    }
    known(&a.material, "assembly.material")?;
    let s = &a.settle;
    v.ensure(
        s.loose_fraction > 0.0 && s.loose_fraction <= 0.4,
        "assembly.settle.loose_fraction",
        format!(
            "must lie in (0, 0.4] (random placement jams near 0.4), got {}",
            s.loose_fraction
        ),
    )?;
    v.positive(s.threshold, "assembly.settle.threshold")?;
    v.non_negative(s.hold, "assembly.settle.hold")?;
    v.positive(s.max_time, "assembly.settle.max_time")?;
    let flume = Flume::new(f);
    let volume = tank_volume(&flume);
    v.ensure(
        power_law(a, &flume).is_some(),
        "assembly.count",
        format!(
            "{} spheres of {}-{} m cannot fill the {volume:.4} m^3 tank at solid fraction {} \
             with any power-law exponent; change the count, the diameters or the fraction",
            modelled_count(a, &flume),
            a.diameter[0],
            a.diameter[1],
            a.solid_fraction
        ),
    )
}
