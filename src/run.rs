//! Running a scenario to its end: the time loop, progress, and the files of a run.

use crate::error::Error;
use crate::math::{from_glam, quat_from_glam, Quat, Vec3};
use crate::output::{write_atomically, EnergyFractions, Provenance, Summary, TimeSeries};
use crate::scenario::Scenario;
use crate::simulation::Simulation;
use crate::timestep::{self, ContactTime};
use indicatif::{ProgressBar, ProgressStyle};
use std::fmt::Write;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// How to run.
#[derive(Debug, Clone, Default)]
pub struct RunOptions {
    /// Folder for `summary.json`, `energy.csv` and `bodies.csv`; nothing is written if `None`.
    pub out_dir: Option<PathBuf>,
    /// Show a progress bar on a terminal once the run has taken a few seconds.
    pub progress: bool,
    /// The `--set` overrides applied to the scenario, recorded in the provenance.
    pub overrides: Vec<String>,
}

/// A finished run.
pub struct RunOutcome {
    /// The summary (as written to `summary.json`).
    pub summary: Summary,
    /// The energy time series (as written to `energy.csv`).
    pub series: TimeSeries,
    /// The final state.
    pub simulation: Simulation,
}

/// Builds the simulation of a validated scenario and checks its time step against the
/// shortest contact (printed to stderr).
pub fn prepare(scenario: &Scenario) -> Result<(Simulation, ContactTime), Error> {
    let sim = Simulation::new(scenario);
    let contact = timestep::shortest_contact(&sim)
        .ok_or_else(|| Error::Usage("the scenario has no spheres".into()))?;
    timestep::check(&scenario.simulation, &contact)?;
    Ok((sim, contact))
}

/// Runs `scenario` (read from `source`) for its duration. A run that goes unstable stops
/// there, still writes its outputs (the summary's `stop_reason` says why, `bodies.csv` holds
/// the state at that step) and returns the error.
pub fn run(scenario: &Scenario, source: &str, options: &RunOptions) -> Result<RunOutcome, Error> {
    let (mut sim, contact) = prepare(scenario)?;
    eprintln!(
        "slitflow: {} bodies, {} spheres; shortest contact t_c = {:.3e} s, dt / t_c = {:.4} ({})",
        sim.bodies.len(),
        sim.spheres.len(),
        contact.t_c,
        contact.dt_over_tc,
        contact.pair
    );
    let dt = scenario.simulation.dt;
    let steps = (scenario.simulation.duration / dt).round() as u64;
    let every = ((scenario.output.interval / dt).round() as u64).max(1);
    let mut series = TimeSeries::default();
    let start = Instant::now();
    let mut bar: Option<ProgressBar> = None;
    let mut failure = None;
    for n in 0..steps {
        if n % every == 0 {
            series.rows.push(sim.sample());
        }
        if let Err(e) = sim.advance() {
            failure = Some(e);
            break;
        }
        if options.progress && n % 200 == 0 {
            update_progress(&mut bar, start, n, steps, sim.time());
        }
    }
    let last = sim.sample();
    series.rows.push(last);
    let wall = start.elapsed().as_secs_f64();
    if let Some(b) = bar {
        b.finish_and_clear();
    }

    let e0 = sim.ledger.e0.unwrap_or(last.total());
    let worst = series
        .rows
        .iter()
        .map(|r| r.closure_error.abs())
        .fold(0.0, f64::max);
    let provenance = Provenance::new(scenario, source, &options.overrides);
    let summary = Summary {
        provenance,
        stop_reason: failure
            .as_ref()
            .map_or_else(|| "completed".to_owned(), |e| e.to_string()),
        steps: sim.step,
        sim_time_s: sim.time(),
        bodies: sim.bodies.len(),
        spheres: sim.spheres.len(),
        total_mass_kg: sim.bodies.total_mass(),
        e0_j: e0,
        energy: EnergyFractions::new(&last, e0, worst),
        contact_duration_s: contact.t_c,
        dt_over_contact_duration: contact.dt_over_tc,
        contacts: last.contacts,
        candidate_pairs: sim.sphere_contacts.len() + sim.wall_contacts.len(),
        neighbour_rebuilds: sim.rebuilds(),
        wall_time_s: wall,
        particle_steps_per_second: sim.bodies.len() as f64 * sim.step as f64 / wall.max(1e-9),
    };
    if let Some(dir) = &options.out_dir {
        write_outputs(dir, &summary, &series, &mut sim)?;
    }
    if let Some(e) = failure {
        return Err(e);
    }
    Ok(RunOutcome {
        summary,
        series,
        simulation: sim,
    })
}

fn update_progress(bar: &mut Option<ProgressBar>, start: Instant, n: u64, steps: u64, t: f64) {
    if bar.is_none() && start.elapsed() > Duration::from_secs(3) {
        let b = ProgressBar::new(steps);
        b.set_style(
            ProgressStyle::with_template("{bar:30} step {pos}/{len}  {msg}  ETA {eta}")
                .expect("the template is valid"),
        );
        *bar = Some(b);
    }
    if let Some(b) = bar {
        b.set_position(n);
        let rate = n as f64 / start.elapsed().as_secs_f64().max(1e-9);
        b.set_message(format!("t = {t:.4} s  {rate:.0} steps/s"));
    }
}

/// Writes `summary.json`, `energy.csv` and the final state `bodies.csv` into `dir`.
fn write_outputs(
    dir: &Path,
    summary: &Summary,
    series: &TimeSeries,
    sim: &mut Simulation,
) -> Result<(), Error> {
    std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
    series.write_csv(&dir.join("energy.csv"), &summary.provenance)?;
    write_atomically(
        &dir.join("bodies.csv"),
        final_state_csv(summary, sim).as_bytes(),
    )?;
    let json = serde_json::to_string_pretty(summary).expect("a summary serialises");
    write_atomically(&dir.join("summary.json"), json.as_bytes())
}

/// The final state of every body: pose of the body frame (the clump axis is its x axis),
/// velocities and mass, read from the Rapier model of record on the Rapier engine and from
/// the flat state on the core (whose body frame is the principal frame).
fn final_state_csv(summary: &Summary, sim: &mut Simulation) -> String {
    let rows: Vec<(Vec3, Quat, Vec3, Vec3, f64)> = match sim.rapier_model() {
        Some(model) => model
            .handles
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
            let b = &sim.bodies;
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
        "body,x_m,y_m,z_m,qw,qx,qy,qz,vx_m_s,vy_m_s,vz_m_s,wx_rad_s,wy_rad_s,wz_rad_s,mass_kg\n",
    );
    for (i, (p, q, v, w, m)) in rows.iter().enumerate() {
        writeln!(
            out,
            "{i},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{m:e}",
            p.x, p.y, p.z, q.w, q.i, q.j, q.k, v.x, v.y, v.z, w.x, w.y, w.z
        )
        .expect("writing to a String cannot fail");
    }
    out
}
