//! Comparing two runs (`slitflow compare`): every quantity of a tolerance table, read from
//! both runs' `summary.json` and `energy.csv`, side by side with its difference.
//!
//! A quantity is either a dotted path into `summary.json` (`energy.potential`), or
//! `series.COLUMN` for a column of `energy.csv`, compared as the largest difference over the
//! rows both runs sampled at the same step, divided by E_0 (`e0_j`) of the first run.

use crate::error::Error;
use serde::Deserialize;
use std::path::Path;

/// The tolerance table kept in the repository for plain runs (`tolerances.toml`, from the
/// seed spread of the 2000-body collapse).
pub const DEFAULT_TOLERANCES: &str = include_str!("../tolerances.toml");

/// The tolerance table for flume runs (`tolerances-flume.toml`, from the seed spread of the
/// quick flume).
pub const FLUME_TOLERANCES: &str = include_str!("../tolerances-flume.toml");

/// The repository's table for the run in folder `run` (name, text): the flume table when its
/// summary is a flume run's, else the plain one.
pub fn repository_table(run: &Path) -> (&'static str, &'static str) {
    let flume = std::fs::read_to_string(run.join("summary.json"))
        .ok()
        .and_then(|t| serde_json::from_str::<serde_json::Value>(&t).ok())
        .is_some_and(|v| v.get("model").is_some());
    if flume {
        ("tolerances-flume.toml", FLUME_TOLERANCES)
    } else {
        ("tolerances.toml", DEFAULT_TOLERANCES)
    }
}

/// How a difference is judged.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ToleranceKind {
    /// |a - b| <= tolerance.
    Absolute,
    /// |a - b| <= tolerance max(|a|, |b|).
    Relative,
}

/// One row of the tolerance table.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Tolerance {
    /// The quantity (see the module documentation).
    pub quantity: String,
    /// Absolute or relative.
    pub kind: ToleranceKind,
    /// The largest accepted difference.
    pub tolerance: f64,
}

/// The tolerance table.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Tolerances {
    /// Its rows.
    pub quantities: Vec<Tolerance>,
}

impl Tolerances {
    /// Parses a tolerance table; `file` names it in errors.
    pub fn parse(text: &str, file: &str) -> Result<Self, Error> {
        toml::from_str(text).map_err(|e| Error::Usage(format!("{file}: {e}")))
    }
}

/// One compared quantity.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    /// The quantity.
    pub quantity: String,
    /// Value in the first run (for a series: 0).
    pub a: f64,
    /// Value in the second run (for a series: the largest difference / E_0).
    pub b: f64,
    /// The difference judged.
    pub difference: f64,
    /// Its tolerance.
    pub tolerance: Tolerance,
    /// Within the tolerance.
    pub agrees: bool,
}

/// A run's outputs.
struct RunData {
    summary: serde_json::Value,
    columns: Vec<String>,
    rows: Vec<Vec<f64>>,
}

impl RunData {
    fn read(dir: &Path) -> Result<Self, Error> {
        let read = |path: &Path| {
            std::fs::read_to_string(path)
                .map_err(|e| Error::Usage(format!("{}: cannot read: {e}", path.display())))
        };
        let path = dir.join("summary.json");
        let text = read(&path)?;
        let summary = serde_json::from_str(&text)
            .map_err(|e| Error::Usage(format!("{}: not a summary: {e}", path.display())))?;
        let path = dir.join("energy.csv");
        let text = read(&path)?;
        let mut lines = text.lines().filter(|l| !l.starts_with('#'));
        let columns = lines
            .next()
            .map(|h| h.split(',').map(str::to_owned).collect())
            .unwrap_or_default();
        let rows = lines
            .map(|l| {
                l.split(',')
                    .map(|v| v.parse().unwrap_or(f64::NAN))
                    .collect()
            })
            .collect();
        Ok(Self {
            summary,
            columns,
            rows,
        })
    }

    fn summary_value(&self, path: &str) -> Option<f64> {
        path.split('.')
            .try_fold(&self.summary, |v, key| v.get(key))
            .and_then(serde_json::Value::as_f64)
    }

    fn column(&self, name: &str) -> Option<Vec<(u64, f64)>> {
        let c = self.columns.iter().position(|h| h == name)?;
        let step = self.columns.iter().position(|h| h == "step")?;
        Some(self.rows.iter().map(|r| (r[step] as u64, r[c])).collect())
    }
}

/// Compares the runs in folders `a` and `b` quantity by quantity. A quantity that neither
/// run has (the trapping efficiency of two runs without a flume) is left out; one that only
/// one run has is an error.
pub fn compare(a: &Path, b: &Path, table: &Tolerances) -> Result<Vec<Row>, Error> {
    let (ra, rb) = (RunData::read(a)?, RunData::read(b)?);
    let e0 = ra
        .summary_value("e0_j")
        .ok_or_else(|| Error::Usage(format!("{}: summary.json has no e0_j", a.display())))?;
    let has = |run: &RunData, q: &str| match q.strip_prefix("series.") {
        Some(col) => run.column(col).is_some(),
        None => run.summary_value(q).is_some(),
    };
    table
        .quantities
        .iter()
        .filter(|t| has(&ra, &t.quantity) || has(&rb, &t.quantity))
        .map(|t| {
            let missing = |run: &Path| {
                Error::Usage(format!("{}: no quantity `{}`", run.display(), t.quantity))
            };
            let (va, vb, difference) = match t.quantity.strip_prefix("series.") {
                Some(col) => {
                    let (ca, cb) = (
                        ra.column(col).ok_or_else(|| missing(a))?,
                        rb.column(col).ok_or_else(|| missing(b))?,
                    );
                    let worst = ca
                        .iter()
                        .filter_map(|(s, x)| {
                            cb.iter().find(|(t, _)| t == s).map(|(_, y)| (x - y).abs())
                        })
                        .fold(0.0, f64::max);
                    (0.0, worst / e0, worst / e0)
                }
                None => {
                    let va = ra.summary_value(&t.quantity).ok_or_else(|| missing(a))?;
                    let vb = rb.summary_value(&t.quantity).ok_or_else(|| missing(b))?;
                    (va, vb, (va - vb).abs())
                }
            };
            let limit = match t.kind {
                ToleranceKind::Absolute => t.tolerance,
                ToleranceKind::Relative => t.tolerance * va.abs().max(vb.abs()),
            };
            Ok(Row {
                quantity: t.quantity.clone(),
                a: va,
                b: vb,
                difference,
                tolerance: t.clone(),
                agrees: difference <= limit,
            })
        })
        .collect()
}
