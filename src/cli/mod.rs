//! The command line: `slitflow run`, `check` and `bench`.

use crate::bench;
use crate::error::Error;
use crate::run::{self, RunOptions};
use crate::scenario::{self, Scenario, DEFAULT_SCENARIO, DEFAULT_SCENARIO_NAME};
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
    },
    /// Validate a scenario and print it with every default filled in.
    Check {
        /// Scenario file (TOML).
        scenario: PathBuf,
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
    },
}

/// Runs the command line; returns the process exit code (0 success, 2 bad input, 1 failure).
pub fn main() -> i32 {
    let cli = Cli::parse();
    match execute(cli.command) {
        Ok(()) => 0,
        Err(e) => {
            eprintln!("slitflow: error: {e}");
            e.exit_code()
        }
    }
}

fn load(path: Option<&Path>, embedded: &str, name: &str) -> Result<(Scenario, String), Error> {
    Ok(match path {
        Some(p) => (scenario::load_file(p)?, p.display().to_string()),
        None => (scenario::parse_str(embedded, name)?, name.to_owned()),
    })
}

fn execute(command: Command) -> Result<(), Error> {
    match command {
        Command::Run {
            scenario,
            out,
            quiet,
        } => {
            let (s, source) = load(scenario.as_deref(), DEFAULT_SCENARIO, DEFAULT_SCENARIO_NAME)?;
            let options = RunOptions {
                out_dir: Some(out.clone()),
                progress: !quiet && std::io::stderr().is_terminal(),
            };
            let outcome = run::run(&s, &source, &options)?;
            let m = &outcome.summary;
            let e = &m.energy;
            println!(
                "ran {} steps ({} s simulated) of {} bodies in {:.1} s: {:.3e} particle-steps/s",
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
            println!("wrote {}/summary.json, energy.csv, bodies.csv", out.display());
            Ok(())
        }
        Command::Check { scenario } => {
            let s = scenario::load_file(&scenario)?;
            let (_, contact) = run::prepare(&s)?;
            print!("{}", toml::to_string_pretty(&s).expect("a scenario serialises"));
            eprintln!(
                "{}: valid; shortest contact t_c = {:.3e} s, dt / t_c = {:.4} ({})",
                scenario.display(),
                contact.t_c,
                contact.dt_over_tc,
                contact.pair
            );
            Ok(())
        }
        Command::Bench {
            json,
            steps,
            scenario,
        } => {
            let (s, _) = load(
                scenario.as_deref(),
                bench::BENCH_SCENARIO,
                bench::BENCH_SCENARIO_NAME,
            )?;
            let r = bench::run(&s, steps)?;
            if json {
                println!("{}", serde_json::to_string(&r).expect("a result serialises"));
            } else {
                println!(
                    "{:.3e} particle-steps/s ({} bodies, {} steps in {:.2} s, {} thread, \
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
            Ok(())
        }
    }
}
