//! The end of a run at rest: the kinetic energy over a reference energy stays below a
//! threshold for a hold time (paper: the system is static when E_k is about 0).

/// Watches E_k / E_ref over time.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct RestDetector {
    threshold: f64,
    hold: f64,
    moved: bool,
    below_since: Option<f64>,
}

impl RestDetector {
    /// Rest is the ratio below `threshold` for `hold` seconds.
    pub fn new(threshold: f64, hold: f64) -> Self {
        Self {
            threshold,
            hold,
            moved: false,
            below_since: None,
        }
    }

    /// True once the ratio at time `t` (s) has stayed below the threshold for the hold time,
    /// counted only after it has once been above it (bodies that start at rest have not yet
    /// come to rest).
    pub fn at_rest(&mut self, t: f64, ratio: f64) -> bool {
        if ratio >= self.threshold {
            self.moved = true;
            self.below_since = None;
            return false;
        }
        if !self.moved {
            return false;
        }
        let since = *self.below_since.get_or_insert(t);
        t - since >= self.hold
    }
}
