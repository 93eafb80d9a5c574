//! Wall-clock time spent in each stage of the step (`--profile`).

use std::fmt;
use std::time::{Duration, Instant};

/// Accumulated wall-clock time per stage.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct StageTimes {
    /// Stage 1: staleness check and candidate-list rebuilds.
    pub detect: Duration,
    /// Of stage 1: the search's trees or cells and the pairs they propose.
    pub search: Duration,
    /// Of stage 1: the lists' sorting, history carried over, coefficients mixed.
    pub lists: Duration,
    /// Stage 2: contact forces and their gathering onto bodies.
    pub forces: Duration,
    /// Of stage 2: the cut of the pass among threads, made after a rebuild and when the
    /// threads' paces drift apart.
    pub cut: Duration,
    /// Stage 3: energy samples.
    pub measure: Duration,
    /// Stage 4: the guards' checks of the state (deepest overlap, bodies outside the
    /// domain), integration and sphere placement.
    pub integrate: Duration,
}

impl StageTimes {
    /// Adds the time since `start` to `stage` and returns now.
    pub fn lap(stage: &mut Duration, start: Instant) -> Instant {
        let now = Instant::now();
        *stage += now - start;
        now
    }

    fn total(&self) -> Duration {
        self.detect + self.forces + self.measure + self.integrate
    }
}

impl fmt::Display for StageTimes {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let total = self.total().as_secs_f64().max(1e-12);
        let detect = [("search", self.search), ("lists", self.lists)];
        let forces = [("cut", self.cut)];
        for (name, d, parts) in [
            ("detect", self.detect, &detect[..]),
            ("forces", self.forces, &forces[..]),
            ("measure", self.measure, &[]),
            ("integrate", self.integrate, &[]),
        ] {
            let s = d.as_secs_f64();
            writeln!(f, "  {name:<10} {s:9.3} s  {:5.1} %", 100.0 * s / total)?;
            for (part, d) in parts {
                let s = d.as_secs_f64();
                writeln!(f, "    {part:<8} {s:9.3} s  {:5.1} %", 100.0 * s / total)?;
            }
        }
        Ok(())
    }
}
