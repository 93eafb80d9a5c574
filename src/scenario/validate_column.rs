//! Checks of the `[column]` section (REFERENCE.md section 5).

use super::validate::Checker;
use super::{ColumnSpec, ScenarioError};

type Known<'a> = dyn Fn(&str, &str) -> Result<(), ScenarioError> + 'a;

/// Validates the column's size, channel, bed and deposit reading.
pub(super) fn column(v: &Checker, c: &ColumnSpec, known: &Known) -> Result<(), ScenarioError> {
    v.positive(c.length, "column.length")?;
    v.positive(c.height, "column.height")?;
    v.positive(c.width, "column.width")?;
    if let Some(l) = c.runout_length {
        v.positive(l, "column.runout_length")?;
    }
    v.ensure(
        c.runout_length() > 0.05,
        "column.runout_length",
        format!(
            "the bed beyond the gate must be longer than 0.05 m, got {} m",
            c.runout_length()
        ),
    )?;
    v.non_negative(c.roughness_radius, "column.roughness_radius")?;
    known(&c.bed_material, "column.bed_material")?;
    known(&c.wall_material, "column.wall_material")?;
    for (value, field) in [
        (c.deposit.bin, "column.deposit.bin"),
        (c.deposit.gap, "column.deposit.gap"),
        (c.deposit.window, "column.deposit.window"),
    ] {
        if let Some(x) = value {
            v.positive(x, field)?;
        }
    }
    v.positive(c.rest.threshold, "column.rest.threshold")?;
    v.non_negative(c.rest.hold, "column.rest.hold")
}
