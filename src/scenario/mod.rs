//! The scenario file: the whole truth of a run (TOML, typed with serde, validated on load).
//!
//! Every field is in SI units. Optional fields have defaults that [`Scenario`] writes back
//! out in full (`slitflow check`, and `provenance.scenario` in every summary), so a reader sees
//! every number a run used.

mod column;
mod error;
mod flume;
mod load;
mod spec;
mod validate;
mod validate_column;
mod validate_flume;

pub use column::{lube_runout, ColumnSpec, DepositSpec};
pub use error::ScenarioError;
pub use flume::*;
pub use load::{
    load_file, parse_str, read_file, with_overrides, COLUMN_COLLAPSE, DEFAULT_SCENARIO,
    DEFAULT_SCENARIO_NAME,
};
pub use spec::*;
