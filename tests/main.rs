//! The integration tests, one module per subject, built as one test binary (Cargo.toml:
//! `autotests = false`), so the test harness keeps both cores busy across subjects: run
//! binary by binary, each subject's last long test left a core idle (the tests took 24.9 min
//! in one binary against 28.9 min over 21 binaries, fresh-clone CI, 2026-12-16).
//! `cargo test --release <module>::` runs one subject.

mod common;

mod assembly;
mod broken_scenarios;
mod checkpoint;
mod cli;
mod clump_mass;
mod collapse;
mod collision;
mod column;
mod conservation;
mod determinism;
mod engines;
mod fit;
mod flume_geometry;
mod flume_run;
mod guards;
mod incline;
mod numbering;
mod recording;
mod rotation;
mod runout;
mod scenario_errors;
