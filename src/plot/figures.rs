//! The figures of `slitflow plot`: the energy evolution of a run (paper Fig. 7), its front
//! position and the force on its dam, trapping efficiency against b/d_max per shape with the
//! fits of paper Eq. 13 (Fig. 8); a column's deposit profile and the normalised runout
//! against aspect ratio with the laws of Lube et al. (2005) (Fig. 2).

use super::chart::{Chart, Mark, Series};
use super::columns::Columns;
use crate::error::Error;
use crate::study::fit::{fit, ShapePoints};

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

/// A chart of columns of `c` against the axis `(x, x_label)`: each (column, legend name) as a
/// line, its values divided by `scale`.
fn over(
    c: &Columns,
    (x, x_label): (Vec<f64>, String),
    title: String,
    y_label: &str,
    lines: &[(String, String)],
    scale: f64,
) -> Result<Chart, Error> {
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
    over(
        c,
        time_axis(c)?,
        format!("{run}: energy evolution (E_0 = {e0:.4e} J)"),
        "energy / E_0 (-)",
        &lines,
        e0,
    )
}

/// The front's leading edge along the bed over time, from `front.csv`.
pub fn front(run: &str, c: &Columns) -> Result<Chart, Error> {
    over(
        c,
        time_axis(c)?,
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
    over(
        c,
        time_axis(c)?,
        format!("{run}: force on the dam along the flow"),
        "force (N)",
        &lines,
        1.0,
    )
}

/// The deposit's surface over the distance from the back wall, from `profile.csv`.
pub fn profile(run: &str, c: &Columns) -> Result<Chart, Error> {
    over(
        c,
        (c.column("x_m")?, "distance from the back wall x (m)".into()),
        format!("{run}: deposit profile"),
        "surface height above the bed (m)",
        &[("height_m".into(), "deposit surface".into())],
        1.0,
    )
}

/// Samples of a curve drawn over a range.
const CURVE_SAMPLES: usize = 100;

/// `(x, f(x))` at `CURVE_SAMPLES + 1` points from `lo` to `hi`.
fn curve(lo: f64, hi: f64, f: impl Fn(f64) -> f64) -> Vec<(f64, f64)> {
    (0..=CURVE_SAMPLES)
        .map(|k| {
            let x = lo + (hi - lo) * k as f64 / CURVE_SAMPLES as f64;
            (x, f(x))
        })
        .collect()
}

/// Paper Fig. 2: normalised runout [L] against aspect ratio a, a colour per shape, with the
/// two laws of Lube et al. (2005) over the ranges they were measured in.
pub fn runout(points: &ShapePoints) -> Chart {
    let top = points
        .values()
        .flatten()
        .map(|p| p.0)
        .fold(3.0_f64, f64::max);
    let mut series: Vec<Series> = points
        .iter()
        .enumerate()
        .map(|(i, (shape, pts))| Series {
            name: format!("{shape} measured"),
            points: pts.clone(),
            mark: Mark::Dots,
            colour: i,
        })
        .collect();
    let colour = points.len();
    series.push(Series {
        name: "Lube et al. (2005): 1.2 a".into(),
        points: curve(0.0, 1.8, |a| 1.2 * a),
        mark: Mark::Dashed,
        colour,
    });
    series.push(Series {
        name: "Lube et al. (2005): 1.9 a^(2/3)".into(),
        points: curve(2.8, top, |a| 1.9 * a.powf(2.0 / 3.0)),
        mark: Mark::Dashed,
        colour: colour + 1,
    });
    Chart {
        title: "Normalised runout of the column collapse (paper Fig. 2)".into(),
        x_label: "aspect ratio a = H_i / L_i (-)".into(),
        y_label: "[L] = (L_f - L_i) / L_i (-)".into(),
        series,
    }
}

/// Fig. 8: trapping efficiency against b/d_max, a colour per shape, with the fit of Eq. 13
/// where a shape has three spacings or more.
pub fn trapping(points: &ShapePoints) -> Chart {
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
            let curve = curve(0.0, top, |x| f.a1 * (-f.a2 * x).exp() + f.a3);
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
