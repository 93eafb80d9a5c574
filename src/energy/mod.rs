//! The energy budget of a run (paper Eq. 8-12).

mod ledger;

pub use ledger::{EnergyLedger, EnergySample, StepEnergy};
