//! The measured pace of each thread of the force pass, from which the next cut
//! ([`super::partition::Partition`]) gives each thread its share of the work.
//!
//! On a virtual machine one core at a time runs a third to half slower for stretches of a few
//! hundred steps (measured on the common benchmark: a thread's piece of the force pass took
//! 490 us for a while, then 750 us, then 490 us again, each core in its own stretches); with
//! a cut fixed by the work model alone every step then waits for the slowed thread. Each
//! piece's pass is timed, and every [`WINDOW`] passes the pace of each thread (work per
//! second) is measured afresh; when the pieces' times differ by more than [`TOLERANCE`] the
//! pass is cut again by the measured paces. No cut changes a result (the partition's module
//! says why), so the balance is free to follow the clock.

/// Passes over which a pace is measured.
pub const WINDOW: u32 = 16;
/// The slowest piece's time over the mean of the pieces' times, minus one, above which the
/// pass is cut again.
pub const TOLERANCE: f64 = 0.05;
/// Bound on a thread's pace over the mean pace, both ways: a thread stopped for a moment by
/// the host keeps some work, and comes back into the measurement at the next window.
pub const PACE_BOUND: f64 = 3.0;

/// The pace of each thread and the times of the pieces of the current cut.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Balance {
    /// Pace of each piece's thread, work units per second over the mean of them; empty
    /// until measured (every thread alike).
    pace: Vec<f64>,
    /// Wall-clock time each piece took over the window's passes, s.
    busy: Vec<f64>,
    /// Passes of the window so far.
    passes: u32,
}

impl Balance {
    /// The share of the work for each of `pieces` pieces, summing to 1: by the measured
    /// paces, or even before they are measured.
    pub fn shares(&self, pieces: usize) -> Vec<f64> {
        let even = vec![1.0; pieces];
        let pace = if self.pace.len() == pieces {
            &self.pace
        } else {
            &even
        };
        let total: f64 = pace.iter().sum();
        pace.iter().map(|p| p / total).collect()
    }

    /// Starts timing a new cut of `pieces` pieces.
    pub fn start(&mut self, pieces: usize) {
        self.busy = vec![0.0; pieces];
        self.passes = 0;
    }

    /// Books the wall-clock `seconds` each piece of the current cut took in one pass.
    pub fn record(&mut self, seconds: impl IntoIterator<Item = f64>) {
        for (busy, s) in self.busy.iter_mut().zip(seconds) {
            *busy += s;
        }
        self.passes += 1;
    }

    /// At the end of a window: measures the paces afresh from the `work` of each piece of
    /// the current cut (work-model units, [`super::partition::Partition::work`]), starts the
    /// next window and returns true when the pieces' times differed by more than
    /// [`TOLERANCE`], so that the pass should be cut again by [`Balance::shares`]. False
    /// within a window, on one piece, and for a cut other than the one timed.
    pub fn rebalance(&mut self, work: &[f64]) -> bool {
        if self.busy.len() < 2
            || self.busy.len() != work.len()
            || self.passes < WINDOW
            || self.busy.iter().any(|&b| b <= 0.0)
        {
            return false;
        }
        let n = self.busy.len() as f64;
        let mean_busy = self.busy.iter().sum::<f64>() / n;
        let slowest = self.busy.iter().copied().fold(0.0, f64::max);
        let measured: Vec<f64> = work.iter().zip(&self.busy).map(|(w, b)| w / b).collect();
        let mean_pace = measured.iter().sum::<f64>() / n;
        self.pace = measured
            .iter()
            .map(|p| (p / mean_pace).clamp(1.0 / PACE_BOUND, PACE_BOUND))
            .collect();
        self.busy.iter_mut().for_each(|b| *b = 0.0);
        self.passes = 0;
        slowest > mean_busy * (1.0 + TOLERANCE)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A balance whose two pieces of equal work took `a` and `b` seconds in every pass of
    /// a window.
    fn measured(a: f64, b: f64) -> (Balance, bool) {
        let work = [100.0, 100.0];
        let mut balance = Balance::default();
        balance.start(work.len());
        for _ in 0..WINDOW {
            assert!(!balance.rebalance(&work), "judged within the window");
            balance.record([a, b]);
        }
        let again = balance.rebalance(&work);
        (balance, again)
    }

    #[test]
    fn even_until_measured() {
        assert_eq!(Balance::default().shares(2), vec![0.5, 0.5]);
    }

    #[test]
    fn a_slowed_thread_gets_less_work() {
        // The second thread took 1.5 times as long for the same work: its pace is 2/3 of the
        // first's, so it gets 2/5 of the work.
        let (balance, again) = measured(1e-3, 1.5e-3);
        assert!(again);
        let shares = balance.shares(2);
        assert!((shares[0] - 0.6).abs() < 1e-12, "{shares:?}");
        assert!((shares[1] - 0.4).abs() < 1e-12, "{shares:?}");
    }

    #[test]
    fn within_tolerance_the_cut_stays() {
        let (balance, again) = measured(1e-3, 1.04e-3);
        assert!(!again);
        assert_eq!(balance.passes, 0, "a new window starts either way");
    }

    #[test]
    fn a_stopped_thread_keeps_some_work() {
        let (balance, again) = measured(1e-3, 1.0);
        assert!(again);
        let shares = balance.shares(2);
        // Paces bounded to 1/3 and 3 of their mean (about 1/2 here): at least 1/10.
        assert!(shares[1] >= 0.09, "{shares:?}");
    }
}
