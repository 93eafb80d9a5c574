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
damping_pc_j,friction_pp_j,friction_pc_j,escaped_j,closure_error,contacts";

impl TimeSeries {
    /// Writes the series to `path` with the provenance as comment lines at its head, and a
    /// last column [t] = t / `time_unit` when a time unit (s) is given (flume runs).
    pub fn write_csv(
        &self,
        path: &Path,
        provenance: &Provenance,
        time_unit: Option<f64>,
    ) -> Result<(), Error> {
        let mut out = provenance.csv_header();
        out.push_str(ENERGY_COLUMNS);
        out.push_str(if time_unit.is_some() {
            ",t_star\n"
        } else {
            "\n"
        });
        for r in &self.rows {
            write!(
                out,
                "{},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{}",
                r.step,
                r.time,
                r.potential,
                r.kinetic,
                r.elastic,
                r.damping_pp,
                r.damping_pc,
                r.friction_pp,
                r.friction_pc,
                r.escaped,
                r.closure_error,
                r.contacts
            )
            .expect("writing to a String cannot fail");
            if let Some(u) = time_unit {
                write!(out, ",{:e}", r.time / u).expect("writing to a String cannot fail");
            }
            out.push('\n');
        }
        write_atomically(path, out.as_bytes())
    }
}
