//! Reading a scenario from TOML, with errors that name the field path.

use super::{validate::validate, Scenario, ScenarioError};
use std::path::Path;

/// Name under which the embedded default scenario reports errors and provenance.
pub const DEFAULT_SCENARIO_NAME: &str = "<embedded scenarios/quick/a1-b3.toml>";

/// The embedded default scenario of `slitflow run`: the quick flume case, 1000 spheres
/// settled in the tank and released against a slit dam.
pub const DEFAULT_SCENARIO: &str = include_str!("../../scenarios/quick/a1-b3.toml");

/// A small column of spheres and clumps collapsing along a rough channel (the engine's test
/// case).
pub const COLUMN_COLLAPSE: &str = include_str!("../../scenarios/column-collapse.toml");

/// Reads and validates the scenario file at `path`.
pub fn load_file(path: &Path) -> Result<Scenario, ScenarioError> {
    parse_str(&read_file(path)?, &path.display().to_string())
}

/// The text of the scenario file at `path`.
pub fn read_file(path: &Path) -> Result<String, ScenarioError> {
    std::fs::read_to_string(path).map_err(|e| {
        ScenarioError::new(
            &path.display().to_string(),
            "",
            format!("cannot read the file: {e}"),
        )
    })
}

/// Scenario `text` with every `key.path=value` of `overrides` set (command line `--set`).
/// A path names tables and keys with dots and array entries as `name[i]`; missing tables
/// are created, so a default can be overridden. The value is read as TOML (`0.02`, `true`,
/// `[0.0, 0.0, -9.81]`), or else taken as a string (`engine=core`). The result is parsed and
/// validated like a file, so a bad override fails with its field path.
pub fn with_overrides(
    text: &str,
    file: &str,
    overrides: &[String],
) -> Result<String, ScenarioError> {
    if overrides.is_empty() {
        return Ok(text.to_owned());
    }
    let mut root: toml::Table =
        toml::from_str(text).map_err(|e| ScenarioError::new(file, "", one_line(&e.to_string())))?;
    for o in overrides {
        let (path, raw) = o
            .split_once('=')
            .ok_or_else(|| ScenarioError::new(file, o.as_str(), "an override is key.path=value"))?;
        let value = toml::from_str::<toml::Table>(&format!("v = {raw}"))
            .ok()
            .and_then(|mut t| t.remove("v"))
            .unwrap_or_else(|| toml::Value::String(raw.to_owned()));
        set(&mut root, path.trim(), value)
            .map_err(|reason| ScenarioError::new(file, path, reason))?;
    }
    Ok(toml::to_string(&root).expect("a TOML table serialises"))
}

/// Sets `path` in `root` to `value`.
fn set(root: &mut toml::Table, path: &str, value: toml::Value) -> Result<(), String> {
    let mut segments = path.split('.').peekable();
    let mut table = root;
    while let Some(segment) = segments.next() {
        let (name, index) = match segment.split_once('[') {
            Some((name, rest)) => {
                let i = rest
                    .strip_suffix(']')
                    .and_then(|i| i.parse::<usize>().ok())
                    .ok_or_else(|| format!("`{segment}` is not name[index]"))?;
                (name, Some(i))
            }
            None => (segment, None),
        };
        let last = segments.peek().is_none();
        if last && index.is_none() {
            table.insert(name.to_owned(), value);
            return Ok(());
        }
        let entry = table
            .entry(name.to_owned())
            .or_insert_with(|| toml::Value::Table(toml::Table::new()));
        let entry = match index {
            None => entry,
            Some(i) => {
                let array = entry
                    .as_array_mut()
                    .ok_or_else(|| format!("`{name}` is not a list"))?;
                let len = array.len();
                let slot = array
                    .get_mut(i)
                    .ok_or_else(|| format!("`{name}` has {len} entries, no [{i}]"))?;
                if last {
                    *slot = value;
                    return Ok(());
                }
                slot
            }
        };
        table = entry
            .as_table_mut()
            .ok_or_else(|| format!("`{segment}` is not a table"))?;
    }
    Err("an empty key path".into())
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
