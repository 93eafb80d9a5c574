//! The command line: `slitflow run`, `check`, `bench` and `compare`.

mod resume;
#[macro_use]
mod say;

use crate::bench;
use crate::checkpoint::Checkpoint;
use crate::compare::{self, ToleranceKind, Tolerances};
use crate::error::Error;
use crate::parallel;
use crate::run::{self, Progress, RunOptions};
use crate::scenario::{self, EngineKind, Scenario, DEFAULT_SCENARIO, DEFAULT_SCENARIO_NAME};
use crate::study::{fit, report, slurm, status, sweep, table};
use clap::{Parser, Subcommand};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};

/// slitflow: discrete element simulation of dry granular flows against slit dams.
#[derive(Debug, Parser)]
#[command(name = "slitflow", version, about)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Run a scenario (the embedded quick flume when none is given) and write summary.json,
    /// energy.csv, bodies.csv and recording.rrd (and, for a flume, front.csv and
    /// dam_force.csv).
    Run {
        /// Scenario file (TOML).
        scenario: Option<PathBuf>,
        /// Output folder.
        #[arg(long, default_value = "out")]
        out: PathBuf,
        /// Write no recording (recording.rrd).
        #[arg(long)]
        no_record: bool,
        /// No progress (else a bar on a terminal, a line a minute in a log).
        #[arg(long)]
        quiet: bool,
        /// Threads for the step (0: one per core); results do not depend on it.
        #[arg(long, default_value_t = 0)]
        threads: usize,
        /// Print the wall-clock time of each stage of the step.
        #[arg(long)]
        profile: bool,
        /// Continue the run in DIR from its newest checkpoint (its scenario, overrides and
        /// seed are the checkpoint's; the outputs go to DIR).
        #[arg(long, value_name = "DIR", conflicts_with_all = ["scenario", "restart"])]
        resume: Option<PathBuf>,
        /// Start over when the output folder holds a checkpoint (removing it), instead of
        /// resuming a checkpoint of the same scenario or refusing one of another.
        #[arg(long)]
        restart: bool,
        /// Changes to the scenario.
        #[command(flatten)]
        overrides: Overrides,
    },
    /// Pour a flume scenario's assembly into its tank, settle it with the gate closed and
    /// write the settled tank (to `assembly.settled`, or `--out`) for its runs to reuse.
    Settle {
        /// Scenario file (TOML) with a [flume] and an [assembly].
        scenario: PathBuf,
        /// File to write instead of `assembly.settled`.
        #[arg(long)]
        out: Option<PathBuf>,
        /// Start over when the file's checkpoint folder (`<file>.checkpoints`) holds a
        /// checkpoint, instead of continuing it.
        #[arg(long)]
        restart: bool,
        /// No progress (else a bar on a terminal, a line a minute in a log).
        #[arg(long)]
        quiet: bool,
        /// Threads for the step (0: one per core); results do not depend on it.
        #[arg(long, default_value_t = 0)]
        threads: usize,
        /// Changes to the scenario.
        #[command(flatten)]
        overrides: Overrides,
    },
    /// Run many scenarios (files, or folders of *.toml), one process each, and write
    /// OUT/sweep.csv with a row per case.
    Sweep {
        /// Scenario files or folders.
        #[arg(required_unless_present_any = ["status", "task", "settle_task"])]
        scenarios: Vec<PathBuf>,
        /// Output folder: a folder per case, the table and the logs.
        #[arg(long, default_value = "sweep")]
        out: PathBuf,
        /// Cases run at once (one thread each).
        #[arg(long, default_value_t = 1)]
        jobs: usize,
        /// Override a field of every scenario, `key.path=value` (repeatable).
        #[arg(long = "set", value_name = "KEY=VALUE")]
        set: Vec<String>,
        /// Write the sweep as job arrays (OUT/run.slurm, settle.slurm, submit.sh) with its
        /// manifest, instead of running it here.
        #[arg(long, value_enum, conflicts_with_all = ["status", "task", "settle_task"])]
        emit: Option<Emit>,
        /// Run job N of the manifest in OUT (a Slurm array task); a case already done ends at
        /// once, one with a checkpoint resumes.
        #[arg(long, value_name = "N", conflicts_with_all = ["scenarios", "status", "settle_task"])]
        task: Option<usize>,
        /// Settle tank N of the manifest in OUT (a Slurm array task).
        #[arg(long, value_name = "N", conflicts_with_all = ["scenarios", "status"])]
        settle_task: Option<usize>,
        /// Print where each job of the sweep in DIR stands: done, stopped (resumable),
        /// running, failed or missing.
        #[arg(long, value_name = "DIR", conflicts_with = "scenarios")]
        status: Option<PathBuf>,
    },
    /// Fit T = a1 exp(-a2 b/d_max) + a3 (paper Eq. 13) per shape to finished flume runs.
    Fit {
        /// Run folders, or folders of run folders (a sweep's output).
        #[arg(required = true)]
        runs: Vec<PathBuf>,
    },
    /// Draw the figures of finished runs as PNG and SVG: energy evolution (paper Fig. 7),
    /// front position and force on the dam per run; trapping efficiency against b/d_max per
    /// shape with the fits of Eq. 13 (Fig. 8) over all runs with a dam.
    Plot {
        /// Run folders, or folders of run folders (a sweep's output).
        #[arg(required = true)]
        runs: Vec<PathBuf>,
        /// Folder for the figures.
        #[arg(long, default_value = "plots")]
        out: PathBuf,
    },
    /// Print the paper's results (REFERENCE.md section 5) beside the measured ones.
    Report {
        /// Run folders, or folders of run folders (a sweep's output).
        #[arg(required = true)]
        runs: Vec<PathBuf>,
    },
    /// Validate a scenario and print it with every default filled in.
    Check {
        /// Scenario file (TOML).
        scenario: PathBuf,
        /// Changes to the scenario.
        #[command(flatten)]
        overrides: Overrides,
    },
    /// Time the common collapse benchmark and print particle-steps per second.
    Bench {
        /// Print one JSON object.
        #[arg(long)]
        json: bool,
        /// Timed steps after settling.
        #[arg(long, default_value_t = 10_000)]
        steps: u64,
        /// Benchmark another scenario instead of the embedded one (a flume is timed from
        /// the release of its settled tank, `assembly.settled`, as `run` starts it).
        #[arg(long)]
        scenario: Option<PathBuf>,
        /// Simulated seconds run untimed before the timed steps (default: until the
        /// scenario's last wall removal), for example to time a flume's flowing phase.
        #[arg(long, value_name = "SECONDS", allow_negative_numbers = true)]
        after: Option<f64>,
        /// Threads for the step (0: one per core).
        #[arg(long, default_value_t = 1)]
        threads: usize,
        /// Print the wall-clock time of each stage of the timed steps.
        #[arg(long)]
        profile: bool,
        /// Changes to the scenario.
        #[command(flatten)]
        overrides: Overrides,
    },
    /// Compare two runs' outputs quantity by quantity against a tolerance table; exit code 0
    /// when all agree, 1 when any does not.
    Compare {
        /// First run's output folder.
        run_a: PathBuf,
        /// Second run's output folder.
        run_b: PathBuf,
        /// Tolerance table (TOML) instead of the repository's (`tolerances-flume.toml` for
        /// flume runs, else `tolerances.toml`).
        #[arg(long)]
        tolerances: Option<PathBuf>,
    },
}

/// Changes to a scenario given on the command line.
#[derive(Debug, Clone, Default, clap::Args)]
pub struct Overrides {
    /// Engine, overriding `simulation.engine` of the scenario.
    #[arg(long, value_enum)]
    engine: Option<EngineKind>,
    /// Override a scenario field, `key.path=value` (repeatable), validated like the file.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    set: Vec<String>,
}

/// Where `slitflow sweep --emit` writes the sweep for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Emit {
    /// Slurm job arrays.
    Slurm,
}

/// Runs the command line; returns the process exit code (0 success, 2 bad input, 1 failure).
pub fn main() -> i32 {
    let cli = Cli::parse();
    let threads = match &cli.command {
        Command::Run { threads, .. }
        | Command::Bench { threads, .. }
        | Command::Settle { threads, .. } => *threads,
        Command::Check { .. }
        | Command::Compare { .. }
        | Command::Sweep { .. }
        | Command::Fit { .. }
        | Command::Plot { .. }
        | Command::Report { .. } => 1,
    };
    let result = parallel::with_threads(threads, || execute(cli.command))
        .map_err(Error::Usage)
        .and_then(|r| r);
    match result {
        Ok(true) => 0,
        Ok(false) => 1,
        Err(e) => {
            eprintln!("slitflow: error: {e}");
            e.exit_code()
        }
    }
}

/// Runs job `n` of `jobs` (the runs of the manifest in `out`, or its settlings when
/// `settle`) in place of this process; a job already done ends at once.
fn sweep_task(jobs: &[sweep::Job], n: usize, out: &Path, settle: bool) -> Result<bool, Error> {
    let job = jobs.get(n).ok_or_else(|| {
        Error::Usage(format!(
            "{}: has {} such jobs, no job {n}",
            out.join(sweep::MANIFEST).display(),
            jobs.len()
        ))
    })?;
    if let status::State::Done(reason) = status::of(job, settle)? {
        eprintln!("sweep: {} is done ({reason})", job.label);
        return Ok(true);
    }
    Err(sweep::exec(job))
}

/// Loads the scenario at `path` (or the embedded one) with the `--set` and `--engine`
/// overrides.
fn load(
    path: Option<&Path>,
    embedded: &str,
    name: &str,
    overrides: &Overrides,
) -> Result<(Scenario, String), Error> {
    let (text, source) = match path {
        Some(p) => (scenario::read_file(p)?, p.display().to_string()),
        None => (embedded.to_owned(), name.to_owned()),
    };
    let text = scenario::with_overrides(&text, &source, &overrides.set)?;
    let mut s = scenario::parse_str(&text, &source)?;
    if let Some(e) = overrides.engine {
        s.simulation.engine = e;
    }
    Ok((s, source))
}

/// A bar on a terminal, a line a minute elsewhere (a log file), nothing with `--quiet`.
fn progress(quiet: bool) -> Progress {
    if quiet {
        Progress::Quiet
    } else if std::io::stderr().is_terminal() {
        Progress::Bar
    } else {
        Progress::Lines
    }
}

/// The folder relative paths of a scenario file are taken from.
fn base_dir(scenario: Option<&Path>) -> PathBuf {
    scenario
        .and_then(Path::parent)
        .map_or_else(|| PathBuf::from("."), Path::to_path_buf)
}

/// Prints what a flume run measured.
fn print_flume(stop_reason: &str, f: &crate::measure::FlumeResults) {
    sayln!(
        "flume ({}, H_i = {:.3} m, [t] unit {:.4} s): stopped {stop_reason}; kinetic peak at [t] = {:.2}",
        f.model, f.drop_height_m, f.time_unit_s, f.kinetic_peak_t_star
    );
    if let (Some(d), Some(t)) = (&f.dam, &f.trapping) {
        sayln!(
            "dam b = {:.3} m (b/d_max = {:.2}{}): trapping efficiency {:.3}, through slits {:.3}, \
             overtopped {:.3}",
            d.b,
            d.b_over_dmax,
            if d.built { "" } else { ", not built" },
            t.trapping_efficiency,
            t.passed_through_slits,
            t.overtopped
        );
    }
    match &f.front {
        Some(a) => sayln!(
            "front at the dam at [t] = {:.2}: v {:.2} m/s, h {:.3} m, F_r {:.2}, h/d {:.2}, I {:.2}",
            a.arrival_t_star, a.velocity, a.depth, a.froude, a.h_over_d, a.inertial_number
        ),
        None => sayln!("the front did not reach the dam"),
    }
    if let Some(p) = f.dam_force_peak_n {
        sayln!("peak force on the dam {p:.1} N");
    }
}

/// Runs one command; `Ok(false)` when it ran but found a disagreement (`compare`).
fn execute(command: Command) -> Result<bool, Error> {
    match command {
        Command::Run {
            scenario,
            out,
            no_record,
            quiet,
            threads: _,
            profile,
            resume,
            restart,
            overrides,
        } => {
            let (s, source, set, checkpoint, out, base) = match resume {
                Some(dir) => {
                    if overrides.engine.is_some() || !overrides.set.is_empty() {
                        return Err(Error::Usage(
                            "--resume continues a run as it was: no --set or --engine".into(),
                        ));
                    }
                    let (c, p) = resume::resumed(&dir)?;
                    let base = dir.clone();
                    (
                        p.scenario,
                        p.scenario_source,
                        p.overrides,
                        Some(c),
                        dir,
                        base,
                    )
                }
                None => {
                    let (s, source) = load(
                        scenario.as_deref(),
                        DEFAULT_SCENARIO,
                        DEFAULT_SCENARIO_NAME,
                        &overrides,
                    )?;
                    let c = resume::checkpoint_for(&s, &out, restart)?;
                    let base = scenario
                        .as_deref()
                        .map_or_else(|| out.clone(), |p| base_dir(Some(p)));
                    (s, source, overrides.set, c, out, base)
                }
            };
            let options = RunOptions {
                out_dir: Some(out.clone()),
                record: !no_record,
                progress: progress(quiet),
                overrides: set,
                base_dir: base,
                resume: checkpoint,
                stop: Some(resume::stop_on_signals()?),
                profile,
            };
            let outcome = run::run(&s, &source, &options)?;
            let m = &outcome.summary;
            let e = &m.energy;
            sayln!(
                "ran to step {} ({:.4} s simulated) with {} bodies; {:.1} s in this process: \
                 {:.3e} particle-steps/s",
                m.steps,
                m.sim_time_s,
                m.bodies,
                m.wall_time_s,
                m.particle_steps_per_second
            );
            sayln!(
                "energy / E_0 (E_0 = {:.4e} J): potential {:.4}, kinetic {:.4}, elastic {:.2e}, \
                 damping pp {:.4} pc {:.4}, friction pp {:.4} pc {:.4}, closure error {:.2e} \
                 (worst {:.2e})",
                m.e0_j,
                e.potential,
                e.kinetic,
                e.elastic,
                e.damping_pp,
                e.damping_pc,
                e.friction_pp,
                e.friction_pc,
                e.closure_error,
                e.max_abs_closure_error
            );
            let b = &m.mass_balance;
            if b.escaped_bodies > 0 {
                sayln!(
                    "mass balance: {:.4} kg at the start, {:.4} kg in the domain, {:.4} kg in {} \
                     bodies escaped (kinetic energy carried out {:.4} of E_0)",
                    b.total_kg,
                    b.in_domain_kg,
                    b.escaped_kg,
                    b.escaped_bodies,
                    e.escaped
                );
            }
            if let Some(f) = &m.flume {
                print_flume(&m.stop_reason, f);
            }
            if let Some(c) = &m.column {
                sayln!(
                    "column (a = {:.2}, L_i = {:.3} m, H_i = {:.3} m): stopped {}; runout L_f = \
                     {:.3} m, [L] = {:.2}, final height {:.3} m, angle of repose {}, stragglers \
                     {:.2} % of the mass",
                    c.aspect_ratio,
                    c.initial_length_m,
                    c.initial_height_m,
                    m.stop_reason,
                    m.runout_m,
                    c.runout_normalized,
                    c.final_height_m,
                    c.angle_of_repose_deg.map_or_else(
                        || "- (deposit shorter than the window)".into(),
                        |a| format!("{a:.1} deg")
                    ),
                    100.0 * c.stragglers_mass_fraction
                );
            }
            sayln!(
                "wrote {}/summary.json, energy.csv, bodies.csv{}{}",
                out.display(),
                match (&m.flume, &m.column) {
                    (Some(_), _) => ", front.csv, dam_force.csv",
                    (None, Some(_)) => ", profile.csv",
                    (None, None) => "",
                },
                if no_record { "" } else { ", recording.rrd" }
            );
            Ok(true)
        }
        Command::Settle {
            scenario,
            out,
            restart,
            quiet,
            threads: _,
            overrides,
        } => {
            let (s, source) = load(Some(&scenario), "", "", &overrides)?;
            let base = base_dir(Some(&scenario));
            let target = out
                .or_else(|| {
                    s.assembly
                        .as_ref()
                        .and_then(|a| a.settled.as_ref())
                        .map(|p| base.join(p))
                })
                .ok_or_else(|| {
                    Error::Usage(format!(
                        "{source}: give --out FILE or assembly.settled for the settled tank"
                    ))
                })?;
            let checkpoints = target.with_extension("checkpoints");
            let options = RunOptions {
                out_dir: Some(checkpoints.clone()),
                record: false,
                progress: progress(quiet),
                overrides: overrides.set,
                base_dir: base,
                resume: resume::checkpoint_for(&s, &checkpoints, restart)?,
                stop: Some(resume::stop_on_signals()?),
                profile: false,
            };
            let tank = run::settle(&s, &source, &options)?;
            tank.write(&target)?;
            if checkpoints.exists() {
                Checkpoint::remove_all(&checkpoints)?;
                // The folder goes too, unless something else was put in it.
                std::fs::remove_dir(&checkpoints).ok();
            }
            sayln!(
                "settled {} bodies in {:.3} s simulated; wrote {}",
                tank.bodies.len(),
                tank.settle_time_s,
                target.display()
            );
            Ok(true)
        }
        Command::Sweep {
            status: Some(dir), ..
        } => {
            for (label, state) in status::status(&dir)? {
                sayln!("{state:<48} {label}");
            }
            Ok(true)
        }
        Command::Sweep {
            out, task: Some(n), ..
        } => sweep_task(&sweep::Manifest::read(&out)?.runs, n, &out, false),
        Command::Sweep {
            out,
            settle_task: Some(n),
            ..
        } => sweep_task(&sweep::Manifest::read(&out)?.settles, n, &out, true),
        Command::Sweep {
            scenarios,
            out,
            jobs,
            set,
            emit,
            ..
        } => {
            let files = sweep::scenario_files(&scenarios)?;
            let manifest = sweep::Manifest::new(&files, &out, &set)?;
            if let Some(Emit::Slurm) = emit {
                let written = slurm::emit(&manifest, &out)?;
                eprintln!(
                    "sweep: wrote {} in {} ({} runs, {} settlings); submit with {}/submit.sh",
                    written.join(", "),
                    out.display(),
                    manifest.runs.len(),
                    manifest.settles.len(),
                    out.display()
                );
                return Ok(true);
            }
            let (rows, failed) = sweep::sweep(&manifest, &out, jobs)?;
            say!("{}", table::csv(&rows));
            eprintln!(
                "sweep: {} of {} cases finished; wrote {}",
                rows.len(),
                files.len(),
                out.join("sweep.csv").display()
            );
            for f in &failed {
                eprintln!("sweep: failed: {f} (see its log in {})", out.display());
            }
            Ok(failed.is_empty())
        }
        Command::Fit { runs } => {
            let by_shape = fit::trapping_points(&table::read_runs(&runs)?);
            if by_shape.is_empty() {
                return Err(Error::Usage(
                    "no flume run with a dam among the runs given".into(),
                ));
            }
            sayln!("T = a1 exp(-a2 b/d_max) + a3 (paper Eq. 13)");
            for (shape, points) in &by_shape {
                match fit::fit(points) {
                    Some(f) => sayln!(
                        "{shape}: a1 = {:.4}, a2 = {:.4}, a3 = {:.4} (rms {:.4}, {} runs)",
                        f.a1,
                        f.a2,
                        f.a3,
                        f.rms,
                        f.points
                    ),
                    None => sayln!(
                        "{shape}: {} runs; a fit needs three or more spacings",
                        points.len()
                    ),
                }
            }
            Ok(true)
        }
        Command::Plot { runs, out } => {
            let files = crate::plot::plot(&runs, &out)?;
            sayln!("wrote {} figures into {}", files.len() / 2, out.display());
            for f in files {
                sayln!("  {}", f.display());
            }
            Ok(true)
        }
        Command::Report { runs } => {
            say!("{}", report::report(&table::read_runs(&runs)?));
            Ok(true)
        }
        Command::Check {
            scenario,
            overrides,
        } => {
            let (s, source) = load(Some(&scenario), "", "", &overrides)?;
            let (_, contact) = run::prepare(&s, &source, None)?;
            say!(
                "{}",
                toml::to_string_pretty(&s).expect("a scenario serialises")
            );
            eprintln!(
                "{}: valid; shortest contact t_c = {:.3e} s, dt / t_c = {:.4} ({})",
                scenario.display(),
                contact.t_c,
                contact.dt_over_tc,
                contact.pair
            );
            Ok(true)
        }
        Command::Bench {
            json,
            steps,
            scenario,
            after,
            threads: _,
            profile,
            overrides,
        } => {
            let (s, source) = load(
                scenario.as_deref(),
                bench::BENCH_SCENARIO,
                bench::BENCH_SCENARIO_NAME,
                &overrides,
            )?;
            let r = bench::run(&s, &source, &base_dir(scenario.as_deref()), steps, after)?;
            if json {
                sayln!(
                    "{}",
                    serde_json::to_string(&r).expect("a result serialises")
                );
            } else {
                sayln!(
                    "{:.3e} particle-steps/s ({} bodies, {} steps in {:.2} s, {} thread{}, \
                     {} contacts of {} candidates, {} rebuilds, {} of them partial)",
                    r.particle_steps_per_second,
                    r.bodies,
                    r.steps,
                    r.wall_time_s,
                    r.threads,
                    if r.threads == 1 { "" } else { "s" },
                    r.contacts,
                    r.candidates,
                    r.rebuilds,
                    r.partial_rebuilds
                );
                if let Some(bytes) = r.peak_memory_bytes {
                    sayln!(
                        "peak memory {:.1} MB ({:.2} kB per body)",
                        bytes as f64 / 1e6,
                        bytes as f64 / 1e3 / r.bodies as f64
                    );
                }
                sayln!("{}", r.host);
            }
            if profile {
                eprint!("stage times:\n{}", r.stage_times);
            }
            Ok(true)
        }
        Command::Compare {
            run_a,
            run_b,
            tolerances,
        } => {
            let table = match &tolerances {
                Some(p) => {
                    let text = std::fs::read_to_string(p).map_err(|e| Error::io(p, e))?;
                    Tolerances::parse(&text, &p.display().to_string())?
                }
                None => {
                    let (name, text) = compare::repository_table(&run_a);
                    Tolerances::parse(text, name)?
                }
            };
            let rows = compare::compare(&run_a, &run_b, &table)?;
            sayln!(
                "{:<28} {:>14} {:>14} {:>12} {:>12}  verdict",
                "quantity",
                "A",
                "B",
                "difference",
                "tolerance"
            );
            for r in &rows {
                let kind = match r.tolerance.kind {
                    ToleranceKind::Absolute => "abs",
                    ToleranceKind::Relative => "rel",
                };
                sayln!(
                    "{:<28} {:>14.6e} {:>14.6e} {:>12.3e} {:>8.1e} {kind}  {}",
                    r.quantity,
                    r.a,
                    r.b,
                    r.difference,
                    r.tolerance.tolerance,
                    if r.agrees { "agrees" } else { "DIFFERS" }
                );
            }
            Ok(rows.iter().all(|r| r.agrees))
        }
    }
}
