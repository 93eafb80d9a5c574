//! The column collapse of the paper's calibration (its Fig. 2 and the angles of repose,
//! REFERENCE.md section 5): a rectangular column of an `[assembly]` behind a gate in a
//! channel with frictionless side walls, released at once onto a level bed. Lengths in m.
//!
//! A column is built as a level flume: the tank is the column, the bed runs on past the
//! gate for `runout_length`, and the flume's pouring, settling, settled-tank file and walls
//! serve it unchanged ([`ColumnSpec::flume`]).

use super::flume::{
    default_bed_material, default_wall_material, FlumeSpec, RestSpec, RoughnessSpec, SectionSpec,
    TankSpec,
};
use serde::{Deserialize, Serialize};

/// A granular column and the channel it collapses into.
///
/// Frame of its measurements: x along the channel from the column's back wall, z up from
/// the bed's surface (the tops of the roughness spheres, or the smooth base).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ColumnSpec {
    /// Initial length L_i of the column along the channel, m.
    pub length: f64,
    /// Height of the column's container, m: `assembly.count` spheres fill it at
    /// `assembly.solid_fraction`. A column of spheres settles to about this height; one of
    /// clumps lower (a clump of alpha 2 keeps its sphere's mass in a quarter of its volume),
    /// so H_i and a = H_i / L_i are measured on the settled column (`initial_height_m`).
    pub height: f64,
    /// Width of the channel between its frictionless side walls, m (quasi plane strain
    /// when a few grains wide and more).
    pub width: f64,
    /// Length of the level bed beyond the gate, m; when absent, three times the runout that
    /// Lube et al. (2005) measured, L_i [L] with [L] = 1.2 a (a < 1.8) or 1.9 a^(2/3).
    #[serde(default)]
    pub runout_length: Option<f64>,
    /// Radius of the bed's roughness spheres, m; 0 (the default) is a smooth base.
    #[serde(default)]
    pub roughness_radius: f64,
    /// Material of the bed.
    #[serde(default = "default_bed_material")]
    pub bed_material: String,
    /// Material of the side walls, the back wall, the gate and the end wall.
    #[serde(default = "default_wall_material")]
    pub wall_material: String,
    /// How the deposit is read.
    #[serde(default)]
    pub deposit: DepositSpec,
    /// When the run counts as at rest and stops.
    #[serde(default)]
    pub rest: RestSpec,
}

/// Reading the deposit at rest (see `measure::deposit`). Lengths in m; when absent, a
/// multiple of the assembly's largest diameter d_max.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DepositSpec {
    /// Width of the profile's bins along x (d_max).
    #[serde(default)]
    pub bin: Option<f64>,
    /// A run of empty bins longer than this ends the continuous deposit (2 d_max).
    #[serde(default)]
    pub gap: Option<f64>,
    /// Length of the stretches of profile the angle of repose is fitted over (8 d_max).
    #[serde(default)]
    pub window: Option<f64>,
}

/// The normalised runout [L] of Lube et al. (2005) at aspect ratio `a` (REFERENCE.md
/// section 5): 1.2 a below 1.8, 1.9 a^(2/3) above 2.8; `None` in between, where neither fits.
pub fn lube_runout(a: f64) -> Option<f64> {
    if a < 1.8 {
        Some(1.2 * a)
    } else if a > 2.8 {
        Some(1.9 * a.powf(2.0 / 3.0))
    } else {
        None
    }
}

/// Length of the level bed before the gate's foot beyond the column, m: the flume's lower
/// section, which a level column does not need but the profile has.
const LOWER_SECTION: f64 = 0.01;

impl ColumnSpec {
    /// Aspect ratio of the container, height / L_i.
    pub fn aspect_ratio(&self) -> f64 {
        self.height / self.length
    }

    /// The runout that Lube et al. (2005) measured for this aspect ratio, m: L_i [L]
    /// (REFERENCE.md section 5; between a = 1.8 and 2.8, the larger of the two laws).
    pub fn lube_runout(&self) -> f64 {
        let a = self.aspect_ratio();
        let normalized = lube_runout(a).unwrap_or((1.9 * a.powf(2.0 / 3.0)).max(1.2 * a));
        self.length * normalized
    }

    /// Length of the bed beyond the gate, m.
    pub fn runout_length(&self) -> f64 {
        self.runout_length.unwrap_or(3.0 * self.lube_runout())
    }

    /// The level flume the column is built as: the tank is the column; the upper section
    /// ends just past the gate, a short lower section follows and the plain carries the bed
    /// on to `runout_length`.
    pub fn flume(&self) -> FlumeSpec {
        let level = |length| SectionSpec {
            angle_deg: 0.0,
            length,
        };
        FlumeSpec {
            width: self.width,
            upstream: level(self.length + LOWER_SECTION),
            downstream: level(LOWER_SECTION),
            plain_length: self.runout_length() - 2.0 * LOWER_SECTION,
            bed_material: self.bed_material.clone(),
            wall_material: self.wall_material.clone(),
            tank: TankSpec {
                length: self.length,
                height: self.height,
                gate_removed_at: 0.0,
            },
            roughness: RoughnessSpec {
                flume_radius: self.roughness_radius,
                plain_radius: self.roughness_radius,
                spacing_ratio: 1.0,
            },
            dam: None,
            rest: self.rest.clone(),
            ..FlumeSpec::default()
        }
    }
}
