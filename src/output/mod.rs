//! What a run writes: provenance, the summary and time series.

mod provenance;
mod summary;
mod timeseries;

pub use provenance::Provenance;
pub use summary::{EnergyFractions, GuardsApplied, Summary};
pub use timeseries::TimeSeries;

use crate::error::Error;
use std::io::Write;
use std::path::Path;

/// Writes `bytes` to `path` whole or not at all: into a temporary file beside it, flushed to
/// disk, renamed over it, and the folder synced so that the rename survives a crash.
pub fn write_atomically(path: &Path, bytes: &[u8]) -> Result<(), Error> {
    let tmp = path.with_extension("partial");
    let write = || -> std::io::Result<()> {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        std::fs::rename(&tmp, path)?;
        match path.parent().map(std::fs::File::open) {
            Some(Ok(dir)) => dir.sync_all(),
            _ => Ok(()),
        }
    };
    write().map_err(|e| Error::io(path, e))
}
