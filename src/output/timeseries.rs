//! Time series written as CSV: `energy.csv`, one row per output interval.

use super::{write_atomically, Provenance};
use crate::energy::EnergySample;
use crate::error::Error;
use std::fmt::Write;
use std::path::Path;

/// The energy time series of a run, in J (paper Eq. 8-12), kept in memory and written whole.
#[derive(Debug, Clone, Default)]
pub struct TimeSeries {
    /// Sampled rows.
    pub rows: Vec<EnergySample>,
}

/// CSV header of the energy series.
pub const ENERGY_COLUMNS: &str = "step,time_s,potential_j,kinetic_j,elastic_j,damping_pp_j,\
damping_pc_j,friction_pp_j,friction_pc_j,closure_error,contacts";

impl TimeSeries {
    /// Writes the series to `path` with the provenance as comment lines at its head.
    pub fn write_csv(&self, path: &Path, provenance: &Provenance) -> Result<(), Error> {
        let mut out = provenance.csv_header();
        out.push_str(ENERGY_COLUMNS);
        out.push('\n');
        for r in &self.rows {
            writeln!(
                out,
                "{},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{}",
                r.step,
                r.time,
                r.potential,
                r.kinetic,
                r.elastic,
                r.damping_pp,
                r.damping_pc,
                r.friction_pp,
                r.friction_pc,
                r.closure_error,
                r.contacts
            )
            .expect("writing to a String cannot fail");
        }
        write_atomically(path, out.as_bytes())
    }
}
