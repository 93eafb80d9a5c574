//! The study across runs: `slitflow sweep` runs many scenarios and tabulates their summaries,
//! `slitflow fit` fits the trapping law of paper Eq. 13 per shape, and `slitflow report`
//! puts the paper's results (REFERENCE.md section 5) beside the measured ones.

pub mod fit;
pub mod report;
pub mod slurm;
pub mod status;
pub mod sweep;
pub mod table;
