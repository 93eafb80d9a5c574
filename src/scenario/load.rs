//! Reading a scenario from TOML, with errors that name the field path.

use super::{validate::validate, Scenario, ScenarioError};
use std::path::Path;

/// Name under which the embedded default scenario reports errors and provenance.
pub const DEFAULT_SCENARIO_NAME: &str = "<embedded scenarios/column-collapse.toml>";

/// The embedded default scenario: a small column of spheres and clumps collapsing.
pub const DEFAULT_SCENARIO: &str = include_str!("../../scenarios/column-collapse.toml");

/// Reads and validates the scenario file at `path`.
pub fn load_file(path: &Path) -> Result<Scenario, ScenarioError> {
    let name = path.display().to_string();
    let text = std::fs::read_to_string(path)
        .map_err(|e| ScenarioError::new(&name, "", format!("cannot read the file: {e}")))?;
    parse_str(&text, &name)
}

/// Parses and validates scenario `text`; `file` names it in errors.
pub fn parse_str(text: &str, file: &str) -> Result<Scenario, ScenarioError> {
    let deserializer = toml::Deserializer::parse(text)
        .map_err(|e| ScenarioError::new(file, "", one_line(&e.to_string())))?;
    let scenario: Scenario = serde_path_to_error::deserialize(deserializer).map_err(|e| {
        let mut field = e.path().to_string();
        let message = one_line(&e.inner().to_string());
        if let Some(missing) = backquoted_after(&message, "missing field ") {
            field = join_path(&field, missing);
        }
        if field == "." {
            field.clear();
        }
        ScenarioError::new(file, field, message)
    })?;
    validate(&scenario, file)?;
    Ok(scenario)
}

/// The text between backquotes right after `prefix` in `message`.
fn backquoted_after<'a>(message: &'a str, prefix: &str) -> Option<&'a str> {
    let rest = &message[message.find(prefix)? + prefix.len()..];
    let rest = rest.strip_prefix('`')?;
    Some(&rest[..rest.find('`')?])
}

fn join_path(parent: &str, child: &str) -> String {
    if parent.is_empty() || parent == "." {
        child.to_owned()
    } else {
        format!("{parent}.{child}")
    }
}

/// TOML errors come with a source excerpt over several lines; keep them on one.
fn one_line(message: &str) -> String {
    message
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty())
        .collect::<Vec<_>>()
        .join(" ")
}
