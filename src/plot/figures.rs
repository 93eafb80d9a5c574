//! The figures of `slitflow plot`: the energy evolution of a run (paper Fig. 7), its front
//! position and the force on its dam, and trapping efficiency against b/d_max per shape with
//! the fits of paper Eq. 13 (Fig. 8).

use super::chart::{Chart, Mark, Series};
use super::columns::Columns;
use crate::error::Error;
use crate::study::fit::{fit, TrappingPoints};

/// The energy terms of Fig. 7: column of `energy.csv` and legend name.
const ENERGY: [(&str, &str); 6] = [
    ("potential_j", "E_p potential"),
    ("kinetic_j", "E_k kinetic"),
    ("damping_pc_j", "E_d^c damping, particle-channel"),
    ("friction_pc_j", "E_f^c friction, particle-channel"),
    ("damping_pp_j", "E_d^p damping, particle-particle"),
    ("friction_pp_j", "E_f^p friction, particle-particle"),
];

/// The time axis of a series: [t] when the file has it (a flume run), else seconds.
fn time_axis(c: &Columns) -> Result<(Vec<f64>, String), Error> {
    if c.has("t_star") {
        Ok((c.column("t_star")?, "[t] = t / sqrt(H_i / g) (-)".into()))
    } else {
        Ok((c.column("time_s")?, "time t (s)".into()))
    }
}

/// A chart of columns of `c` over its time axis: each (column, legend name) as a line, its
/// values divided by `scale`.
fn over_time(
    c: &Columns,
    title: String,
    y_label: &str,
    lines: &[(String, String)],
    scale: f64,
) -> Result<Chart, Error> {
    let (x, x_label) = time_axis(c)?;
    let series = lines
        .iter()
        .enumerate()
        .map(|(i, (column, name))| {
            let y = c.column(column)?;
            Ok(Series {
                name: name.clone(),
                points: x.iter().zip(y).map(|(&t, v)| (t, v / scale)).collect(),
                mark: Mark::Line,
                colour: i,
            })
        })
        .collect::<Result<_, Error>>()?;
    Ok(Chart {
        title,
        x_label,
        y_label: y_label.into(),
        series,
    })
}

/// Fig. 7: every energy term of `energy.csv` as a fraction of `e0` (J) over time.
pub fn energy(run: &str, c: &Columns, e0: f64) -> Result<Chart, Error> {
    let lines: Vec<(String, String)> = ENERGY
        .iter()
        .map(|(column, name)| ((*column).into(), (*name).into()))
        .collect();
    over_time(
        c,
        format!("{run}: energy evolution (E_0 = {e0:.4e} J)"),
        "energy / E_0 (-)",
        &lines,
        e0,
    )
}

/// The front's leading edge along the bed over time, from `front.csv`.
pub fn front(run: &str, c: &Columns) -> Result<Chart, Error> {
    over_time(
        c,
        format!("{run}: flow front"),
        "front position along the bed from the top (m)",
        &[("front_s_m".into(), "front (0.5 % of the mass ahead)".into())],
        1.0,
    )
}

/// The force of the flow on each post and their sum over time, from `dam_force.csv`.
pub fn dam_force(run: &str, c: &Columns) -> Result<Chart, Error> {
    let lines: Vec<(String, String)> = c
        .names()
        .iter()
        .filter(|n| n.starts_with("post_") || *n == "total_n")
        .map(|n| (n.clone(), n.trim_end_matches("_n").replace('_', " ")))
        .collect();
    over_time(
        c,
        format!("{run}: force on the dam along the flow"),
        "force (N)",
        &lines,
        1.0,
    )
}

/// Samples of a fitted Eq. 13 curve on the plotted range.
const FIT_SAMPLES: usize = 100;

/// Fig. 8: trapping efficiency against b/d_max, a colour per shape, with the fit of Eq. 13
/// where a shape has three spacings or more.
pub fn trapping(points: &TrappingPoints) -> Chart {
    let top = points
        .values()
        .flatten()
        .map(|p| p.0)
        .fold(1.0_f64, f64::max);
    let mut series = Vec::new();
    for (i, (shape, pts)) in points.iter().enumerate() {
        series.push(Series {
            name: format!("{shape} measured"),
            points: pts.clone(),
            mark: Mark::Dots,
            colour: i,
        });
        if let Some(f) = fit(pts) {
            let curve = (0..=FIT_SAMPLES)
                .map(|k| {
                    let x = top * k as f64 / FIT_SAMPLES as f64;
                    (x, f.a1 * (-f.a2 * x).exp() + f.a3)
                })
                .collect();
            series.push(Series {
                name: format!(
                    "{shape} Eq. 13: {:.3} exp(-{:.3} b/d_max) + {:.3}",
                    f.a1, f.a2, f.a3
                ),
                points: curve,
                mark: Mark::Dashed,
                colour: i,
            });
        }
    }
    Chart {
        title: "Trapping efficiency against slit width (paper Fig. 8)".into(),
        x_label: "b / d_max (-)".into(),
        y_label: "trapping efficiency T (-)".into(),
        series,
    }
}
