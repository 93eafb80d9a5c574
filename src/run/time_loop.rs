//! The time loop shared by every kind of run. Before each step of the simulation (detect,
//! forces, integrate: [`crate::simulation::step`]) it runs, in this order:
//!
//! 1. **measure**: the flume's measurements, every `measure.interval`;
//! 2. **sample**: an energy sample, every `output.interval`, and the rest criterion on it;
//! 3. **record**: the samples and measurements just taken, and a frame of the bodies every
//!    `output.record_interval`, into the recording.
//!
//! After the last step all three run once more on the final state, then progress is shown.
//! Between two steps, when one is due or a signal has come, the recording is flushed and a
//! checkpoint written ([`crate::checkpoint`]); after a signal the loop then stops.

use crate::bench::host::{probe, PROBE_BYTES};
use crate::checkpoint::Writer;
use crate::energy::EnergySample;
use crate::error::Error;
use crate::measure::{FlumeMonitor, RestDetector};
use crate::output::TimeSeries;
use crate::record::Recorder;
use crate::simulation::Simulation;
use indicatif::{ProgressBar, ProgressStyle};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::{Duration, Instant};

/// When a run counts as at rest: a detector and the ratio it watches.
pub struct Rest<'a> {
    /// The detector.
    pub detector: RestDetector,
    /// The watched ratio of the state, its sample and E_0 (J), for example E_k / E_0.
    pub ratio: &'a dyn Fn(&Simulation, &EnergySample, f64) -> f64,
}

/// What to do while stepping.
pub struct Plan<'a> {
    /// Largest number of steps.
    pub steps: u64,
    /// Steps between two energy samples.
    pub every: u64,
    /// How to show progress.
    pub progress: Progress,
    /// Probe the host's read latency with each progress line, and as often even without
    /// them ([`crate::bench::host::probe`]; `slitflow run --profile`).
    pub watch_host: bool,
    /// Wall-clock time between two progress lines and probes ([`LINE_EVERY`]).
    pub line_every: Duration,
    /// Stop early at rest.
    pub rest: Option<Rest<'a>>,
    /// The flume's measure stage and the steps between two calls.
    pub monitor: Option<(&'a mut FlumeMonitor, u64)>,
    /// The recording.
    pub recorder: Option<&'a mut Recorder>,
    /// The checkpoints.
    pub checkpoint: Option<&'a mut Writer>,
    /// The number of the signal that asks the run to stop (0 while none has come), set by a
    /// signal handler.
    pub stop: Option<&'a AtomicUsize>,
    /// The energy samples taken before the first step (those of a resumed run).
    pub series: TimeSeries,
}

impl Plan<'_> {
    /// The measure, sample and record stages before step `n` (`None` after the last step:
    /// everything is taken, whatever the intervals). Returns true when the run is at rest.
    fn stages(
        &mut self,
        sim: &mut Simulation,
        n: Option<u64>,
        series: &mut TimeSeries,
    ) -> Result<bool, Error> {
        let due = |every: u64| n.is_none_or(|n| n % every == 0);
        if let Some((monitor, every)) = self.monitor.as_mut() {
            if due(*every) {
                let t = sim.time();
                monitor.observe(sim, t);
                if let Some(r) = self.recorder.as_deref() {
                    r.flume(sim.step, monitor)?;
                }
            }
        }
        let mut at_rest = false;
        if due(self.every) {
            let row = sim.sample();
            series.rows.push(row);
            let e0 = sim.ledger.e0.unwrap_or(row.total());
            if let Some(r) = self.recorder.as_deref() {
                r.energy(&row, e0)?;
            }
            if let (Some(rest), Some(_)) = (self.rest.as_mut(), n) {
                at_rest = rest.detector.at_rest(row.time, (rest.ratio)(sim, &row, e0));
            }
        }
        if let Some(r) = self.recorder.as_deref_mut() {
            if due(r.every()) || at_rest {
                let portions = self.monitor.as_ref().and_then(|(m, _)| m.portions());
                r.frame(sim, portions)?;
            }
        }
        Ok(at_rest)
    }

    /// Writes a checkpoint before step `n` when one is due or a signal has come; after a
    /// signal, returns [`Error::Interrupted`].
    fn checkpoint(&mut self, sim: &Simulation, n: u64, series: &TimeSeries) -> Result<(), Error> {
        let signal = self.stop.map_or(0, |s| s.load(Ordering::Relaxed));
        let written = match self.checkpoint.as_deref_mut() {
            Some(w) if signal != 0 || w.due(n) => {
                if let Some(r) = self.recorder.as_deref() {
                    r.flush()?;
                }
                let rest = self.rest.as_ref().map(|r| &r.detector);
                let monitor = self.monitor.as_ref().map(|(m, _)| &**m);
                Some(w.write(sim, &series.rows, rest, monitor)?)
            }
            _ => None,
        };
        match signal {
            0 => Ok(()),
            s => Err(Error::Interrupted {
                signal: s as i32,
                step: n,
                checkpoint: written,
            }),
        }
    }
}

/// How a run shows its progress on stderr.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Progress {
    /// Not at all.
    #[default]
    Quiet,
    /// A progress bar once the run has taken a few seconds (a terminal).
    Bar,
    /// A line a minute (a log file, a cluster job).
    Lines,
}

/// Time between two progress lines, and between two probes of the host: a minute.
pub const LINE_EVERY: Duration = Duration::from_secs(60);

/// How the loop ended.
pub struct LoopEnd {
    /// The energy samples, the last at the final state.
    pub series: TimeSeries,
    /// The instability that stopped the run, if any.
    pub failure: Option<Error>,
    /// True when the rest criterion stopped it.
    pub at_rest: bool,
    /// Wall-clock time of the loop, s.
    pub wall_time: f64,
    /// Steps the loop took (those of this process: a resumed run counts from its
    /// checkpoint).
    pub steps_taken: u64,
    /// The host's read latency, probed with each progress line or, as often, when the plan
    /// watches the host, ns.
    pub read_latencies: Vec<f64>,
}

/// Steps `sim` from its current step to `plan.steps` by `plan`.
pub fn run(sim: &mut Simulation, mut plan: Plan) -> LoopEnd {
    let mut series = std::mem::take(&mut plan.series);
    let start = Instant::now();
    let first = sim.step;
    let mut bar: Option<ProgressBar> = None;
    let mut last_line = 0.0;
    let line_every = plan.line_every.as_secs_f64();
    let (mut failure, mut at_rest) = (None, false);
    let mut read_latencies = Vec::new();
    for n in first..plan.steps {
        if n > first {
            if let Err(e) = plan.checkpoint(sim, n, &series) {
                failure = Some(e);
                break;
            }
        }
        match plan.stages(sim, Some(n), &mut series) {
            Ok(true) => {
                at_rest = true;
                break;
            }
            Ok(false) => {}
            Err(e) => {
                failure = Some(e);
                break;
            }
        }
        if let Err(e) = sim.advance() {
            failure = Some(e);
            break;
        }
        if n % 200 == 0 {
            if plan.progress == Progress::Bar {
                update_progress(&mut bar, start, (first, n), plan.steps, sim.time());
            }
            let elapsed = start.elapsed().as_secs_f64();
            let lines = plan.progress == Progress::Lines;
            if (lines || plan.watch_host) && elapsed - last_line >= line_every {
                last_line = elapsed;
                let latency = probe();
                read_latencies.push(latency);
                if lines {
                    let rate = (n - first) as f64 / elapsed.max(1e-9);
                    eprintln!(
                        "slitflow: step {n}/{}, t = {:.4} s, {rate:.0} steps/s, at most {:.0} s \
                         to go; a random read in {} MiB took {latency:.1} ns",
                        plan.steps,
                        sim.time(),
                        (plan.steps - n) as f64 / rate.max(1e-9),
                        PROBE_BYTES >> 20,
                    );
                }
            }
        }
    }
    if !at_rest {
        if let Err(e) = plan.stages(sim, None, &mut series) {
            failure.get_or_insert(e);
        }
    }
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    LoopEnd {
        series,
        failure,
        at_rest,
        wall_time: start.elapsed().as_secs_f64(),
        steps_taken: sim.step - first,
        read_latencies,
    }
}

fn update_progress(
    bar: &mut Option<ProgressBar>,
    start: Instant,
    (first, n): (u64, u64),
    steps: u64,
    t: f64,
) {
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
        let rate = (n - first) as f64 / start.elapsed().as_secs_f64().max(1e-9);
        b.set_message(format!("t = {t:.4} s  {rate:.0} steps/s"));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::{parse_str, COLUMN_COLLAPSE};

    /// The read latencies a quiet run of 1,000 steps of the default column probed, watching
    /// the host or not, a probe due whenever the loop looks (every 200 steps).
    fn probes(watch_host: bool) -> Vec<f64> {
        let s = parse_str(COLUMN_COLLAPSE, "<test>").unwrap();
        let mut sim = Simulation::new(&s);
        let plan = Plan {
            steps: 1000,
            every: 100,
            progress: Progress::Quiet,
            watch_host,
            line_every: Duration::ZERO,
            rest: None,
            monitor: None,
            recorder: None,
            checkpoint: None,
            stop: None,
            series: TimeSeries::default(),
        };
        let end = run(&mut sim, plan);
        assert!(end.failure.is_none() && end.steps_taken == 1000);
        end.read_latencies
    }

    #[test]
    fn a_watched_run_probes_the_host_as_often_as_it_would_print_a_line() {
        let watched = probes(true);
        assert_eq!(watched.len(), 5, "{watched:?}");
        assert!(
            watched.iter().all(|&ns| ns > 0.0 && ns.is_finite()),
            "{watched:?}"
        );
        assert!(
            probes(false).is_empty(),
            "a quiet run that is not watched probes"
        );
    }
}
