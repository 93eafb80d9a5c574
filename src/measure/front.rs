//! The flow front and the gauge upstream of the dam (REFERENCE.md section 4): front position,
//! and the velocity and depth of the flow at the gauge, from which F_r = v / sqrt(g h cos
//! theta) and I = F_r d / h.

use crate::flume::{BedPosition, Flume};
use crate::math::Vec3;

/// The front, m: of the bodies' leading edges `edges` (m, along some direction), the one of
/// the body at which the mass ahead (`mass`, kg) reaches `fraction` of the total. The flume's
/// front takes edges along the bed, a collapse's runout along x.
pub fn leading_edge(edges: &[f64], mass: &[f64], fraction: f64) -> f64 {
    let mut order: Vec<usize> = (0..edges.len()).collect();
    order.sort_by(|&a, &b| edges[b].total_cmp(&edges[a]));
    let target = fraction * mass.iter().sum::<f64>();
    let mut ahead = 0.0;
    for &i in &order {
        ahead += mass[i];
        if ahead >= target {
            return edges[i];
        }
    }
    order.last().map_or(0.0, |&i| edges[i])
}

/// The flow in the gauge window at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct GaugeReading {
    /// Mass-weighted mean velocity along the bed of the bodies in the window, m/s.
    pub velocity: f64,
    /// Flow depth h, m: the q-quantile of the heights of the bodies' centres above the
    /// roughness layer, over q (for a layer of uniform density, the q-quantile of the heights
    /// in it is q h; q = 0.5 reads twice the median, which a few bouncing grains do not move).
    pub depth: f64,
    /// Bodies in the window.
    pub bodies: usize,
}

/// The window [s_lo, s_hi] (m) of the gauge and how depth is read in it.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Gauge {
    /// Upstream end, m.
    pub s_lo: f64,
    /// Downstream end, m.
    pub s_hi: f64,
    /// Quantile q of the bodies' centre heights that is q h (see [`GaugeReading::depth`]).
    pub depth_quantile: f64,
}

impl Gauge {
    /// Reads the flow of bodies at `beds` with velocities `velocity` (m/s) and masses `mass`
    /// (kg).
    pub fn read(
        &self,
        flume: &Flume,
        beds: &[BedPosition],
        velocity: &[Vec3],
        mass: &[f64],
    ) -> GaugeReading {
        let tangent = flume.tangent(0.5 * (self.s_lo + self.s_hi));
        let (mut momentum, mut total) = (0.0, 0.0);
        let mut heights = Vec::new();
        for (i, b) in beds.iter().enumerate() {
            if b.s >= self.s_lo && b.s <= self.s_hi {
                momentum += mass[i] * velocity[i].dot(&tangent);
                total += mass[i];
                heights.push(b.h - flume.roughness_top(b.section));
            }
        }
        if heights.is_empty() {
            return GaugeReading::default();
        }
        heights.sort_by(f64::total_cmp);
        let q = self.depth_quantile;
        let k = ((q * heights.len() as f64).ceil() as usize).clamp(1, heights.len());
        GaugeReading {
            velocity: momentum / total,
            depth: heights[k - 1].max(0.0) / q,
            bodies: heights.len(),
        }
    }
}
