//! Reading back the CSV time series a run writes (provenance comment lines, a header, rows
//! of numbers).

use crate::error::Error;
use std::path::{Path, PathBuf};

/// The columns of one CSV file.
pub struct Columns {
    path: PathBuf,
    names: Vec<String>,
    rows: Vec<Vec<f64>>,
}

impl Columns {
    /// Reads `path`.
    pub fn read(path: &Path) -> Result<Self, Error> {
        let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
        let bad = |what: String| Error::Usage(format!("{}: {what}", path.display()));
        let mut lines = text
            .lines()
            .filter(|l| !l.starts_with('#') && !l.is_empty());
        let names: Vec<String> = lines
            .next()
            .ok_or_else(|| bad("no header line".into()))?
            .split(',')
            .map(str::to_owned)
            .collect();
        let rows = lines
            .enumerate()
            .map(|(i, l)| {
                let row: Vec<f64> = l
                    .split(',')
                    .map(|c| c.parse::<f64>())
                    .collect::<Result<_, _>>()
                    .map_err(|e| bad(format!("data row {}: {e}", i + 1)))?;
                if row.len() == names.len() {
                    Ok(row)
                } else {
                    Err(bad(format!(
                        "data row {} has {} cells, the header {}",
                        i + 1,
                        row.len(),
                        names.len()
                    )))
                }
            })
            .collect::<Result<_, _>>()?;
        Ok(Self {
            path: path.to_path_buf(),
            names,
            rows,
        })
    }

    /// The column names.
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// True when the file has a column `name`.
    pub fn has(&self, name: &str) -> bool {
        self.names.iter().any(|n| n == name)
    }

    /// The values of column `name`.
    pub fn column(&self, name: &str) -> Result<Vec<f64>, Error> {
        let k =
            self.names.iter().position(|n| n == name).ok_or_else(|| {
                Error::Usage(format!("{}: no column `{name}`", self.path.display()))
            })?;
        Ok(self.rows.iter().map(|r| r[k]).collect())
    }
}
