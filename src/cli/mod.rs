//! The command line: `slitflow run`, `check`, `bench` and `compare`.

use crate::bench;
use crate::compare::{self, ToleranceKind, Tolerances, DEFAULT_TOLERANCES};
use crate::error::Error;
use crate::parallel;
use crate::run::{self, RunOptions};
use crate::scenario::{self, EngineKind, Scenario, DEFAULT_SCENARIO, DEFAULT_SCENARIO_NAME};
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
    /// Run a scenario (the embedded column collapse when none is given) and write
    /// summary.json, energy.csv and bodies.csv.
    Run {
        /// Scenario file (TOML).
        scenario: Option<PathBuf>,
        /// Output folder.
        #[arg(long, default_value = "out")]
        out: PathBuf,
        /// No progress bar.
        #[arg(long)]
        quiet: bool,
        /// Threads for the step (0: one per core); results do not depend on it.
        #[arg(long, default_value_t = 0)]
        threads: usize,
        /// Print the wall-clock time of each stage of the step.
        #[arg(long)]
        profile: bool,
        /// Changes to the scenario.
        #[command(flatten)]
        overrides: Overrides,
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
        /// Benchmark another scenario instead of the embedded one.
        #[arg(long)]
        scenario: Option<PathBuf>,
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
        /// Tolerance table (TOML) instead of the repository's `tolerances.toml`.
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

/// Runs the command line; returns the process exit code (0 success, 2 bad input, 1 failure).
pub fn main() -> i32 {
    let cli = Cli::parse();
    let threads = match &cli.command {
        Command::Run { threads, .. } | Command::Bench { threads, .. } => *threads,
        Command::Check { .. } | Command::Compare { .. } => 1,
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

/// Runs one command; `Ok(false)` when it ran but found a disagreement (`compare`).
fn execute(command: Command) -> Result<bool, Error> {
    match command {
        Command::Run {
            scenario,
            out,
            quiet,
            threads: _,
            profile,
            overrides,
        } => {
            let (s, source) = load(
                scenario.as_deref(),
                DEFAULT_SCENARIO,
                DEFAULT_SCENARIO_NAME,
                &overrides,
            )?;
            let options = RunOptions {
                out_dir: Some(out.clone()),
                progress: !quiet && std::io::stderr().is_terminal(),
                overrides: overrides.set,
            };
            let outcome = run::run(&s, &source, &options)?;
            let m = &outcome.summary;
            let e = &m.energy;
            println!(
                "ran {} steps ({:.4} s simulated) of {} bodies in {:.1} s: {:.3e} particle-steps/s",
                m.steps, m.sim_time_s, m.bodies, m.wall_time_s, m.particle_steps_per_second
            );
            println!(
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
            if profile {
                print!("stage times:\n{}", outcome.simulation.times);
            }
            println!(
                "wrote {}/summary.json, energy.csv, bodies.csv",
                out.display()
            );
            Ok(true)
        }
        Command::Check {
            scenario,
            overrides,
        } => {
            let (s, _) = load(Some(&scenario), "", "", &overrides)?;
            let (_, contact) = run::prepare(&s)?;
            print!(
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
            threads: _,
            profile,
            overrides,
        } => {
            let (s, _) = load(
                scenario.as_deref(),
                bench::BENCH_SCENARIO,
                bench::BENCH_SCENARIO_NAME,
                &overrides,
            )?;
            let r = bench::run(&s, steps)?;
            if json {
                println!(
                    "{}",
                    serde_json::to_string(&r).expect("a result serialises")
                );
            } else {
                println!(
                    "{:.3e} particle-steps/s ({} bodies, {} steps in {:.2} s, {} threads, \
                     {} contacts, {} rebuilds)",
                    r.particle_steps_per_second,
                    r.bodies,
                    r.steps,
                    r.wall_time_s,
                    r.threads,
                    r.contacts,
                    r.rebuilds
                );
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
                None => Tolerances::parse(DEFAULT_TOLERANCES, "tolerances.toml")?,
            };
            let rows = compare::compare(&run_a, &run_b, &table)?;
            println!(
                "{:<28} {:>14} {:>14} {:>12} {:>12}  verdict",
                "quantity", "A", "B", "difference", "tolerance"
            );
            for r in &rows {
                let kind = match r.tolerance.kind {
                    ToleranceKind::Absolute => "abs",
                    ToleranceKind::Relative => "rel",
                };
                println!(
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
