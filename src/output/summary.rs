//! `summary.json`: the results of a run with its provenance.

use super::Provenance;
use crate::energy::EnergySample;
use crate::measure::deposit::ColumnResults;
use crate::measure::{FlumeResults, MassBalance};
use serde::Serialize;

/// Energy terms as fractions of E_0 (paper Eq. 8-12).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct EnergyFractions {
    /// E_p / E_0.
    pub potential: f64,
    /// E_k / E_0.
    pub kinetic: f64,
    /// E_s / E_0.
    pub elastic: f64,
    /// E_d^p / E_0.
    pub damping_pp: f64,
    /// E_d^c / E_0.
    pub damping_pc: f64,
    /// E_f^p / E_0.
    pub friction_pp: f64,
    /// E_f^c / E_0.
    pub friction_pc: f64,
    /// Kinetic energy carried out by escaped bodies / E_0.
    pub escaped: f64,
    /// (E_0 - sum) / E_0.
    pub closure_error: f64,
    /// Largest |closure error| over the sampled instants.
    pub max_abs_closure_error: f64,
}

impl EnergyFractions {
    /// The fractions of `last`, with the worst closure error seen.
    pub fn new(last: &EnergySample, e0: f64, max_abs_closure_error: f64) -> Self {
        let f = last.fractions(e0);
        Self {
            potential: f.potential,
            kinetic: f.kinetic,
            elastic: f.elastic,
            damping_pp: f.damping_pp,
            damping_pc: f.damping_pc,
            friction_pp: f.friction_pp,
            friction_pc: f.friction_pc,
            escaped: f.escaped,
            closure_error: f.closure_error,
            max_abs_closure_error,
        }
    }
}

/// The instability guards as applied (issue 7), with the defaults derived from the geometry.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct GuardsApplied {
    /// Largest speed of a body, m/s (`guards.max_speed`, or derived from the domain's
    /// height).
    pub max_speed_m_s: f64,
    /// Lowest corner of the domain, m.
    pub domain_min_m: [f64; 3],
    /// Highest corner of the domain, m (`null`: open, against gravity).
    pub domain_max_m: [f64; 3],
}

/// The summary of a run.
#[derive(Debug, Clone, Serialize)]
pub struct Summary {
    /// Where the run came from.
    pub provenance: Provenance,
    /// `completed`, or why the run stopped early.
    pub stop_reason: String,
    /// Steps taken.
    pub steps: u64,
    /// Simulated time, s.
    pub sim_time_s: f64,
    /// Number of bodies.
    pub bodies: usize,
    /// Number of constituent spheres.
    pub spheres: usize,
    /// Total mass of the bodies, kg.
    pub total_mass_kg: f64,
    /// Where the mass is at the end: in the domain, escaped, and for a flume upstream,
    /// through and over the dam (issue 7), checked against the mass at the start.
    pub mass_balance: MassBalance,
    /// The guards as applied.
    pub guards: GuardsApplied,
    /// Initial total energy E_0, J.
    pub e0_j: f64,
    /// Final energy terms as fractions of E_0.
    pub energy: EnergyFractions,
    /// Runout at the end, m: the leading edge along +x of the body at which the mass ahead
    /// reaches `output.runout_mass_fraction` (L_f of a column collapse with its back wall at
    /// x = 0; REFERENCE.md section 5).
    pub runout_m: f64,
    /// Shortest contact duration, s.
    pub contact_duration_s: f64,
    /// dt / t_c.
    pub dt_over_contact_duration: f64,
    /// Touching contacts at the end.
    pub contacts: usize,
    /// Candidate pairs (sphere-sphere and sphere-wall) at the end.
    pub candidate_pairs: usize,
    /// Candidate-list rebuilds, whole and partial (`detection.partial_rebuilds`).
    pub neighbour_rebuilds: u64,
    /// Wall-clock time of the time loop in this process, s (a resumed run: since the resume).
    pub wall_time_s: f64,
    /// Bodies times the steps of this process per wall-clock second.
    pub particle_steps_per_second: f64,
    /// What a flume run measured (REFERENCE.md section 4).
    #[serde(flatten)]
    pub flume: Option<FlumeResults>,
    /// What a column run measured (absent otherwise).
    #[serde(flatten)]
    pub column: Option<ColumnResults>,
}
