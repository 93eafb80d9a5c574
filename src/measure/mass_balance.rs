//! Mass balance of a run (issue 7): where the bodies' mass is at the end, checked against
//! the mass the run started with.

use crate::body::BodySet;
use serde::Serialize;

/// Largest relative difference between the mass at the start and the sum of its parts
/// before the balance counts as broken (round-off of summing 10^5 masses is near 1e-14).
pub const TOLERANCE: f64 = 1e-9;

/// The mass balance of `summary.json`, kg.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct MassBalance {
    /// Mass of the bodies at the start.
    pub total_kg: f64,
    /// Mass of the bodies still in the domain.
    pub in_domain_kg: f64,
    /// Mass of the bodies that left the domain (frozen where they left).
    pub escaped_kg: f64,
    /// Number of bodies that left the domain.
    pub escaped_bodies: usize,
    /// Flume runs: mass upstream of the dam's upstream face (REFERENCE.md section 4).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub retained_kg: Option<f64>,
    /// Flume runs: mass that crossed the face below the top of the posts.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub passed_through_slits_kg: Option<f64>,
    /// Flume runs: mass that crossed the face above the top of the posts.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub overtopped_kg: Option<f64>,
    /// Largest of |total - (in domain + escaped)| / total and, for a flume,
    /// |total - (retained + through + over + escaped)| / total and the difference between
    /// the escaped mass the dam's bookkeeping saw and the bodies' over the total.
    pub closure_error: f64,
}

impl MassBalance {
    /// The balance of `bodies` that started with `total` kg, with the flume's masses by side
    /// of the dam (upstream, through, over, escaped; kg) where there is a dam.
    pub fn new(bodies: &BodySet, total: f64, by_side: Option<[f64; 4]>) -> Self {
        let (mut in_domain, mut escaped, mut escaped_bodies) = (0.0, 0.0, 0);
        for (&m, &frozen) in bodies.mass.iter().zip(&bodies.frozen) {
            if frozen {
                escaped += m;
                escaped_bodies += 1;
            } else {
                in_domain += m;
            }
        }
        let off = |a: f64, b: f64| ((a - b) / total).abs();
        let mut closure_error = off(total, in_domain + escaped);
        if let Some(by) = by_side {
            closure_error = closure_error
                .max(off(total, by.iter().sum()))
                .max(off(by[3], escaped));
        }
        Self {
            total_kg: total,
            in_domain_kg: in_domain,
            escaped_kg: escaped,
            escaped_bodies,
            retained_kg: by_side.map(|b| b[0]),
            passed_through_slits_kg: by_side.map(|b| b[1]),
            overtopped_kg: by_side.map(|b| b[2]),
            closure_error,
        }
    }

    /// True when the parts add up to the total within [`TOLERANCE`].
    pub fn holds(&self) -> bool {
        self.closure_error <= TOLERANCE
    }
}
