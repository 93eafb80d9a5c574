//! The paper's results (REFERENCE.md section 5; paper Fig. 2, Fig. 7, Fig. 8, Table 3 and
//! the angles of repose) beside the measured values of the runs given.

use super::table::RunRow;
use crate::scenario::lube_runout;
use std::fmt::Write;

/// One target: what it is, the summary path it is read from, and the paper's value.
struct Target {
    what: &'static str,
    path: &'static str,
    paper: f64,
}

const fn t(what: &'static str, path: &'static str, paper: f64) -> Target {
    Target { what, path, paper }
}

/// The A-1, b/d_max = 3 case (paper Fig. 7 and text).
const A1_B3: &[Target] = &[
    t("front reaches the dam, [t]", "front.arrival_t_star", 2.4),
    t("kinetic energy peak, [t]", "kinetic_peak_t_star", 3.4),
    t("mass passed the dam", "passed_fraction", 0.26),
    t("final E_p / E_0", "energy.potential", 0.177),
    t("E_d^c / E_0", "energy.damping_pc", 0.011),
    t("E_f^c / E_0", "energy.friction_pc", 0.012),
    t("E_d^p / E_0", "energy.damping_pp", 0.191),
    t("E_f^p / E_0", "energy.friction_pp", 0.608),
];

/// Table 3 and the inertial numbers: (assembly, v m/s, h m, F_r, h/d, I).
const TABLE_3: &[(&str, [f64; 5])] = &[
    ("A-1", [4.48, 0.123, 4.1, 6.15, 0.66]),
    ("A-2", [3.46, 0.081, 3.9, 6.07, 0.64]),
    ("A-3", [3.03, 0.065, 3.8, 6.50, 0.58]),
    ("A-4", [4.22, 0.117, 4.0, 7.26, 0.65]),
];

const TABLE_3_PATHS: [(&str, &str); 5] = [
    ("front velocity at the dam, m/s", "front.velocity"),
    ("flow depth at the dam, m", "front.depth"),
    ("Froude number F_r", "front.froude"),
    ("h / d", "front.h_over_d"),
    ("inertial number I", "front.inertial_number"),
];

/// The angles of repose of the a = 1 columns, deg (REFERENCE.md section 5).
const ANGLES_OF_REPOSE: &[(&str, f64)] =
    &[("A-1", 16.0), ("A-2", 25.0), ("A-3", 26.0), ("A-4", 23.0)];

/// The paper's range of trapping efficiency at a spacing: b/d_max 0 and 1: 82-100 %;
/// 7: 26-57 % (every shape; REFERENCE.md section 5).
fn trapping_range(b_over_dmax: f64) -> Option<(f64, f64)> {
    if b_over_dmax <= 1.0 {
        Some((0.82, 1.0))
    } else if (b_over_dmax - 7.0).abs() < 1e-9 {
        Some((0.26, 0.57))
    } else {
        None
    }
}

fn measured(row: &RunRow, path: &str) -> Option<f64> {
    if path == "passed_fraction" {
        return row.number("trapping_efficiency").map(|t| 1.0 - t);
    }
    row.number(path)
}

fn line(out: &mut String, what: &str, measured: Option<f64>, paper: f64) {
    let m = measured.map_or_else(|| "-".to_owned(), |m| format!("{m:.4}"));
    let dev = measured.map_or_else(String::new, |m| {
        format!("{:+.1} %", 100.0 * (m - paper) / paper)
    });
    writeln!(out, "  {what:<34} {m:>10} {paper:>10.4} {dev:>10}")
        .expect("writing to a String cannot fail");
}

/// The report of `rows`, one block per run.
pub fn report(rows: &[RunRow]) -> String {
    let mut out = String::new();
    for row in rows {
        let shape = row.shape();
        let b = row.number("dam.b_over_dmax");
        let model = row
            .get("model")
            .and_then(|v| v.as_str())
            .unwrap_or("not a flume run");
        writeln!(
            out,
            "{} ({shape}, b/d_max = {}, {model}, stop: {})",
            row.dir.display(),
            b.map_or_else(|| "-".into(), |b| format!("{b}")),
            row.get("stop_reason")
                .and_then(|v| v.as_str())
                .unwrap_or("?")
        )
        .expect("writing to a String cannot fail");
        writeln!(
            out,
            "  {:<34} {:>10} {:>10} {:>10}",
            "quantity", "measured", "paper", "dev"
        )
        .expect("writing to a String cannot fail");
        if shape == "A-1" && b == Some(3.0) {
            for target in A1_B3 {
                line(
                    &mut out,
                    target.what,
                    measured(row, target.path),
                    target.paper,
                );
            }
        }
        let flume = row.get("model").is_some();
        if let Some((_, values)) = TABLE_3.iter().find(|(s, _)| *s == shape && flume) {
            for ((what, path), paper) in TABLE_3_PATHS.iter().zip(values) {
                line(&mut out, what, row.number(path), *paper);
            }
        }
        if let Some(a) = row.number("aspect_ratio") {
            let paper = ANGLES_OF_REPOSE.iter().find(|(s, _)| *s == shape);
            if let (Some((_, phi)), true) = (paper, (a - 1.0).abs() < 0.25) {
                line(
                    &mut out,
                    "angle of repose, deg",
                    row.number("angle_of_repose_deg"),
                    *phi,
                );
            }
            if let Some(l) = lube_runout(a) {
                line(
                    &mut out,
                    "runout [L] (Lube et al. 2005)",
                    row.number("runout_normalized"),
                    l,
                );
            }
        }
        if let (Some(b), Some(t)) = (b, row.number("trapping_efficiency")) {
            let range = trapping_range(b).map_or_else(
                || "paper: falls with b/d_max, rises with alpha".to_owned(),
                |(lo, hi)| format!("paper: {:.0}-{:.0} %", 100.0 * lo, 100.0 * hi),
            );
            writeln!(out, "  trapping efficiency {:.1} % ({range})", 100.0 * t)
                .expect("writing to a String cannot fail");
        }
    }
    out
}
