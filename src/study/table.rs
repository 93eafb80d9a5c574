//! Reading the summaries of finished runs: a row per run with the numbers the study compares.

use crate::error::Error;
use serde_json::Value;
use std::path::{Path, PathBuf};

/// What the study reads from one run's `summary.json`.
#[derive(Debug, Clone, PartialEq)]
pub struct RunRow {
    /// The run's folder.
    pub dir: PathBuf,
    /// The whole summary.
    pub summary: Value,
}

/// The columns of the sweep table: header and the dotted path into `summary.json`.
pub const COLUMNS: &[(&str, &str)] = &[
    ("assembly", "provenance.scenario.assembly.name"),
    ("model", "model"),
    ("b_over_dmax", "dam.b_over_dmax"),
    ("stop_reason", "stop_reason"),
    ("sim_time_s", "sim_time_s"),
    ("bodies", "bodies"),
    ("trapping_efficiency", "trapping_efficiency"),
    ("passed_through_slits", "passed_through_slits"),
    ("overtopped", "overtopped"),
    ("escaped_kg", "mass_balance.escaped_kg"),
    ("arrival_t_star", "front.arrival_t_star"),
    ("front_velocity_m_s", "front.velocity"),
    ("front_depth_m", "front.depth"),
    ("froude", "front.froude"),
    ("h_over_d", "front.h_over_d"),
    ("inertial_number", "front.inertial_number"),
    ("kinetic_peak_t_star", "kinetic_peak_t_star"),
    ("dam_force_peak_n", "dam_force_peak_n"),
    ("potential", "energy.potential"),
    ("kinetic", "energy.kinetic"),
    ("damping_pc", "energy.damping_pc"),
    ("friction_pc", "energy.friction_pc"),
    ("damping_pp", "energy.damping_pp"),
    ("friction_pp", "energy.friction_pp"),
    ("closure_error", "energy.closure_error"),
    ("runout_m", "runout_m"),
    ("aspect_ratio", "aspect_ratio"),
    ("runout_normalized", "runout_normalized"),
    ("final_height_m", "final_height_m"),
    ("angle_of_repose_deg", "angle_of_repose_deg"),
    ("wall_time_s", "wall_time_s"),
];

impl RunRow {
    /// The value at dotted `path` of the summary.
    pub fn get(&self, path: &str) -> Option<&Value> {
        path.split('.').try_fold(&self.summary, |v, key| v.get(key))
    }

    /// The number at dotted `path`.
    pub fn number(&self, path: &str) -> Option<f64> {
        self.get(path).and_then(Value::as_f64)
    }

    /// The assembly's name (`A-1`), or the folder's name without one.
    pub fn shape(&self) -> String {
        self.get("provenance.scenario.assembly.name")
            .and_then(Value::as_str)
            .filter(|s| !s.is_empty())
            .map_or_else(|| self.dir.display().to_string(), str::to_owned)
    }

    /// The row as CSV cells in the order of [`COLUMNS`], with the folder first.
    pub fn cells(&self) -> Vec<String> {
        std::iter::once(self.dir.display().to_string())
            .chain(COLUMNS.iter().map(|(_, path)| match self.get(path) {
                Some(Value::String(s)) => s.replace(',', ";"),
                Some(Value::Null) | None => String::new(),
                Some(v) => v.to_string(),
            }))
            .collect()
    }
}

/// The runs under `paths`: each a run folder (with a `summary.json`) or a folder searched for
/// run folders one level down.
pub fn read_runs(paths: &[PathBuf]) -> Result<Vec<RunRow>, Error> {
    let mut dirs = Vec::new();
    for p in paths {
        if p.join("summary.json").is_file() {
            dirs.push(p.clone());
            continue;
        }
        let entries = std::fs::read_dir(p).map_err(|e| Error::io(p, e))?;
        let mut found: Vec<PathBuf> = entries
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|d| d.join("summary.json").is_file())
            .collect();
        if found.is_empty() {
            return Err(Error::Usage(format!(
                "{}: neither a run folder (no summary.json) nor a folder of runs",
                p.display()
            )));
        }
        found.sort();
        dirs.extend(found);
    }
    dirs.into_iter().map(|d| read_run(&d)).collect()
}

fn read_run(dir: &Path) -> Result<RunRow, Error> {
    let path = dir.join("summary.json");
    let text = std::fs::read_to_string(&path).map_err(|e| Error::io(&path, e))?;
    let summary = serde_json::from_str(&text)
        .map_err(|e| Error::Usage(format!("{}: not a summary: {e}", path.display())))?;
    Ok(RunRow {
        dir: dir.to_path_buf(),
        summary,
    })
}

/// The table of `rows` as CSV.
pub fn csv(rows: &[RunRow]) -> String {
    let mut out = String::from("run");
    for (name, _) in COLUMNS {
        out.push(',');
        out.push_str(name);
    }
    out.push('\n');
    for r in rows {
        out.push_str(&r.cells().join(","));
        out.push('\n');
    }
    out
}
