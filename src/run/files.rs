//! The files of a run: `summary.json`, `energy.csv`, `bodies.csv` (the final state), for a
//! flume run `front.csv` and `dam_force.csv`, for a column run `profile.csv`. Each carries
//! the provenance and is written whole or not at all.

use crate::error::Error;
use crate::math::{from_glam, quat_from_glam, Quat, Vec3};
use crate::measure::deposit::Profile;
use crate::measure::FlumeMonitor;
use crate::output::{write_atomically, Summary, TimeSeries};
use crate::simulation::Simulation;
use std::fmt::Write;
use std::path::Path;

/// Writes every file of the run into `dir`.
pub(super) fn write(
    dir: &Path,
    summary: &Summary,
    series: &TimeSeries,
    sim: &mut Simulation,
    (monitor, profile): (Option<&FlumeMonitor>, Option<&Profile>),
) -> Result<(), Error> {
    std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
    let time_unit = monitor
        .map(FlumeMonitor::time_unit)
        .or(summary.column.as_ref().map(|c| c.time_unit_s));
    series.write_csv(&dir.join("energy.csv"), &summary.provenance, time_unit)?;
    let portions = monitor.and_then(FlumeMonitor::portions);
    write_atomically(
        &dir.join("bodies.csv"),
        final_state_csv(summary, sim, portions).as_bytes(),
    )?;
    if let Some(m) = monitor {
        write_atomically(&dir.join("front.csv"), front_csv(summary, m).as_bytes())?;
        write_atomically(&dir.join("dam_force.csv"), force_csv(summary, m).as_bytes())?;
    }
    if let Some(p) = profile {
        write_atomically(&dir.join("profile.csv"), profile_csv(summary, p).as_bytes())?;
    }
    let json = serde_json::to_string_pretty(summary).expect("a summary serialises");
    write_atomically(&dir.join("summary.json"), json.as_bytes())
}

/// The final state of every body: pose of the body frame (the clump axis is its x axis),
/// velocities and mass, read from the Rapier model of record on the Rapier engine and from
/// the flat state on the core (whose body frame is the principal frame); with the portion
/// P1-P5 of each body (0: not cut yet) when the run has them.
fn final_state_csv(summary: &Summary, sim: &mut Simulation, portions: Option<&[u8]>) -> String {
    let numbering = sim.numbering().clone();
    let rows: Vec<(Vec3, Quat, Vec3, Vec3, f64)> = match sim.rapier_model() {
        Some(model) => numbering
            .in_scenario_order(&model.handles)
            .iter()
            .map(|&h| {
                let rb = &model.bodies[h];
                (
                    from_glam(rb.translation()),
                    quat_from_glam(*rb.rotation()),
                    from_glam(rb.linvel()),
                    from_glam(rb.angvel()),
                    rb.mass(),
                )
            })
            .collect(),
        None => {
            let b = sim.scenario_bodies();
            (0..b.len())
                .map(|i| {
                    (
                        b.position[i],
                        b.orientation[i],
                        b.velocity[i],
                        b.angular_velocity[i],
                        b.mass[i],
                    )
                })
                .collect()
        }
    };
    let mut out = summary.provenance.csv_header();
    out.push_str(
        "body,x_m,y_m,z_m,qw,qx,qy,qz,vx_m_s,vy_m_s,vz_m_s,wx_rad_s,wy_rad_s,wz_rad_s,mass_kg",
    );
    out.push_str(if portions.is_some() {
        ",portion\n"
    } else {
        "\n"
    });
    for (i, (p, q, v, w, m)) in rows.iter().enumerate() {
        write!(
            out,
            "{i},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{m:e}",
            p.x, p.y, p.z, q.w, q.i, q.j, q.k, v.x, v.y, v.z, w.x, w.y, w.z
        )
        .expect("writing to a String cannot fail");
        if let Some(p) = portions {
            write!(out, ",{}", p[i]).expect("writing to a String cannot fail");
        }
        out.push('\n');
    }
    out
}

/// `front.csv`: front position, gauge readings and trapping so far at every measurement.
fn front_csv(summary: &Summary, m: &FlumeMonitor) -> String {
    let mut out = summary.provenance.csv_header();
    out.push_str(
        "time_s,t_star,front_s_m,gauge_velocity_m_s,gauge_depth_m,gauge_bodies,\
         trapping_efficiency,passed_through_slits,overtopped\n",
    );
    for r in &m.front_rows {
        let t = r.trapping.map_or([f64::NAN; 3], |t| {
            [t.trapping_efficiency, t.passed_through_slits, t.overtopped]
        });
        writeln!(
            out,
            "{:e},{:e},{:e},{:e},{:e},{},{:e},{:e},{:e}",
            r.time,
            r.time / m.time_unit(),
            r.front_s,
            r.gauge.velocity,
            r.gauge.depth,
            r.gauge.bodies,
            t[0],
            t[1],
            t[2]
        )
        .expect("writing to a String cannot fail");
    }
    out
}

/// `profile.csv`: the deposit's surface height above the bed against the distance from the
/// column's back wall, m.
fn profile_csv(summary: &Summary, p: &Profile) -> String {
    let mut out = summary.provenance.csv_header();
    out.push_str("x_m,height_m\n");
    for (x, h) in p.x.iter().zip(&p.height) {
        writeln!(out, "{x:e},{h:e}").expect("writing to a String cannot fail");
    }
    out
}

/// `dam_force.csv`: the force of the flow on each post along the flow, and their sum, N.
fn force_csv(summary: &Summary, m: &FlumeMonitor) -> String {
    let mut out = summary.provenance.csv_header();
    let posts = m.force_rows.first().map_or(0, |r| r.posts.len());
    out.push_str("time_s,t_star");
    for i in 0..posts {
        write!(out, ",post_{i}_n").expect("writing to a String cannot fail");
    }
    out.push_str(",total_n\n");
    for r in &m.force_rows {
        write!(out, "{:e},{:e}", r.time, r.time / m.time_unit())
            .expect("writing to a String cannot fail");
        for f in &r.posts {
            write!(out, ",{f:e}").expect("writing to a String cannot fail");
        }
        writeln!(out, ",{:e}", r.posts.iter().sum::<f64>())
            .expect("writing to a String cannot fail");
    }
    out
}
