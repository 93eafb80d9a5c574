//! Errors of a run.

use crate::scenario::ScenarioError;
use std::path::PathBuf;

/// Why a command failed.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// The scenario is invalid (exit code 2).
    #[error("{0}")]
    Scenario(#[from] ScenarioError),
    /// A file could not be written or read.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// The run went unstable.
    #[error("unstable at step {step}: body {body}: {what}")]
    Unstable {
        /// Step at which it was found.
        step: u64,
        /// Body at fault.
        body: usize,
        /// What went wrong.
        what: String,
    },
    /// The mass balance does not close: a body was lost or counted twice (exit code 1).
    #[error("mass balance: {0}")]
    MassBalance(String),
    /// The tank did not settle (exit code 1).
    #[error("{0}")]
    Settle(String),
    /// The recording could not be written (exit code 1).
    #[error("recording {0}")]
    Record(String),
    /// A figure could not be drawn (exit code 1).
    #[error("figure {0}")]
    Plot(String),
    /// A command-line argument is invalid (exit code 2).
    #[error("{0}")]
    Usage(String),
    /// A checkpoint could not be written or read (exit code 1).
    #[error("checkpoint: {0}")]
    Checkpoint(String),
    /// A signal stopped the run, after a checkpoint when it writes them (exit code 128 + the
    /// signal's number).
    #[error("interrupted by signal {signal} at step {step}{}", match checkpoint {
        Some(p) => format!("; checkpoint {}: the same command again continues from it", p.display()),
        None => String::new(),
    })]
    Interrupted {
        /// The signal's number (2: SIGINT, 15: SIGTERM).
        signal: i32,
        /// The step it stopped before.
        step: u64,
        /// The checkpoint written then.
        checkpoint: Option<PathBuf>,
    },
}

impl Error {
    /// The process exit code for this error: 2 for bad input, 1 for a failed run.
    pub fn exit_code(&self) -> i32 {
        match self {
            Error::Scenario(_) | Error::Usage(_) => 2,
            Error::Io { .. }
            | Error::Unstable { .. }
            | Error::MassBalance(_)
            | Error::Settle(_)
            | Error::Record(_)
            | Error::Plot(_)
            | Error::Checkpoint(_) => 1,
            Error::Interrupted { signal, .. } => 128 + signal,
        }
    }

    /// An I/O error on `path`.
    pub fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        Error::Io {
            path: path.into(),
            source,
        }
    }
}
