//! Provenance carried by every output file.

use crate::scenario::Scenario;
use serde::{Deserialize, Serialize};

/// Where an output came from: code version, source revision, the scenario in full (every
/// default filled in) and the seed.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Provenance {
    /// slitflow version.
    pub slitflow_version: String,
    /// Git revision of the source the binary was built from (`-dirty` when the files it is
    /// built from differ from it: `SOURCES` of `build.rs`).
    pub git_revision: String,
    /// The scenario file, or the name of the embedded scenario.
    pub scenario_source: String,
    /// Command-line overrides (`--set key.path=value`) applied to it, in order.
    pub overrides: Vec<String>,
    /// Random seed of the run.
    pub seed: u64,
    /// The scenario as run, every default filled in.
    pub scenario: Scenario,
}

impl Provenance {
    /// Provenance of a run of `scenario` read from `source` with `overrides`.
    pub fn new(scenario: &Scenario, source: &str, overrides: &[String]) -> Self {
        Self {
            slitflow_version: env!("CARGO_PKG_VERSION").to_owned(),
            git_revision: env!("SLITFLOW_GIT_REVISION").to_owned(),
            scenario_source: source.to_owned(),
            overrides: overrides.to_vec(),
            seed: scenario.simulation.seed,
            scenario: scenario.clone(),
        }
    }

    /// The provenance as `# `-prefixed comment lines for the head of a CSV file: one line of
    /// version, revision, source and seed, then the scenario as compact JSON.
    pub fn csv_header(&self) -> String {
        format!(
            "# slitflow {} (git {}) scenario {} overrides [{}] seed {}\n# scenario {}\n",
            self.slitflow_version,
            self.git_revision,
            self.scenario_source,
            self.overrides.join(" "),
            self.seed,
            serde_json::to_string(&self.scenario).expect("a scenario serialises")
        )
    }
}
