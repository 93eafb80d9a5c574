//! `slitflow plot`: the figures of finished runs as PNG and SVG (REFERENCE.md section 5 for
//! what the paper shows): per run the energy evolution (Fig. 7) and, for a flume run, the
//! front position and the force on the dam; over all runs with a dam, trapping efficiency
//! against b/d_max per shape with the fits of Eq. 13 (Fig. 8).

mod chart;
mod columns;
mod figures;

pub use chart::SIZE;
pub use columns::Columns;

use crate::error::Error;
use crate::study::fit::{trapping_points, ShapePoints};
use crate::study::table::{read_runs, RunRow};
use std::path::{Path, PathBuf};

/// The name a run's figures carry: its folder's name.
fn run_name(row: &RunRow) -> String {
    row.dir.file_name().map_or_else(
        || row.dir.display().to_string(),
        |n| n.to_string_lossy().into_owned(),
    )
}

/// Draws the figures of the runs under `runs` (run folders or folders of them) into `out`;
/// returns the files written.
pub fn plot(runs: &[PathBuf], out: &Path) -> Result<Vec<PathBuf>, Error> {
    let rows = read_runs(runs)?;
    std::fs::create_dir_all(out).map_err(|e| Error::io(out, e))?;
    let mut written = Vec::new();
    for row in &rows {
        let name = run_name(row);
        let e0 = row.number("e0_j").ok_or_else(|| {
            Error::Usage(format!("{}: summary.json has no e0_j", row.dir.display()))
        })?;
        let energy = Columns::read(&row.dir.join("energy.csv"))?;
        written.extend(
            figures::energy(&name, &energy, e0)?.write(&out.join(format!("{name}-energy")))?,
        );
        let front = row.dir.join("front.csv");
        if front.is_file() {
            let c = Columns::read(&front)?;
            written.extend(figures::front(&name, &c)?.write(&out.join(format!("{name}-front")))?);
        }
        let profile = row.dir.join("profile.csv");
        if profile.is_file() {
            let c = Columns::read(&profile)?;
            written
                .extend(figures::profile(&name, &c)?.write(&out.join(format!("{name}-profile")))?);
        }
        let force = row.dir.join("dam_force.csv");
        if force.is_file() {
            let c = Columns::read(&force)?;
            written.extend(
                figures::dam_force(&name, &c)?.write(&out.join(format!("{name}-dam-force")))?,
            );
        }
    }
    let points = trapping_points(&rows);
    if !points.is_empty() {
        written.extend(figures::trapping(&points).write(&out.join("trapping"))?);
    }
    let mut runouts = ShapePoints::new();
    for r in &rows {
        if let (Some(a), Some(l)) = (r.number("aspect_ratio"), r.number("runout_normalized")) {
            runouts.entry(r.shape()).or_default().push((a, l));
        }
    }
    if !runouts.is_empty() {
        written.extend(figures::runout(&runouts).write(&out.join("runout"))?);
    }
    Ok(written)
}
