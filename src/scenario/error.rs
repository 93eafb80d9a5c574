//! Errors found while reading or validating a scenario: each names the file, the field path
//! and the reason.

use std::fmt;

/// A scenario that cannot be run, with the place and the reason.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ScenarioError {
    /// The file (or the name of an embedded scenario).
    pub file: String,
    /// Dotted field path, for example `bodies[2].radius`; empty when the whole file is at fault.
    pub field: String,
    /// What is wrong.
    pub reason: String,
}

impl ScenarioError {
    /// A new error at `field` of `file`.
    pub fn new(file: &str, field: impl Into<String>, reason: impl Into<String>) -> Self {
        Self {
            file: file.to_owned(),
            field: field.into(),
            reason: reason.into(),
        }
    }
}

impl fmt::Display for ScenarioError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.field.is_empty() {
            write!(f, "{}: {}", self.file, self.reason)
        } else {
            write!(f, "{}: field `{}`: {}", self.file, self.field, self.reason)
        }
    }
}

impl std::error::Error for ScenarioError {}
