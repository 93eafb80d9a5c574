//! The trapping law of paper Eq. 13, T = a1 exp(-a2 b/d_max) + a3, fitted per shape by least
//! squares: for a given a2 the model is linear in a1 and a3, so a2 is found by a golden-section
//! search of the residual with a1, a3 solved exactly at each a2.

use super::table::RunRow;
use serde::Serialize;
use std::collections::BTreeMap;

/// Points (x, y) of runs by shape (the assembly's name): (b/d_max, T), (a, [L]).
pub type ShapePoints = BTreeMap<String, Vec<(f64, f64)>>;

/// The trapping efficiency of every run of `rows` with a built dam, by shape.
pub fn trapping_points(rows: &[RunRow]) -> ShapePoints {
    let mut by_shape = ShapePoints::new();
    let built = |r: &&RunRow| r.get("dam.built") == Some(&serde_json::Value::Bool(true));
    for r in rows.iter().filter(built) {
        if let (Some(b), Some(t)) = (r.number("dam.b_over_dmax"), r.number("trapping_efficiency")) {
            by_shape.entry(r.shape()).or_default().push((b, t));
        }
    }
    by_shape
}

/// Fitted coefficients of Eq. 13.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct TrappingFit {
    /// a1.
    pub a1: f64,
    /// a2.
    pub a2: f64,
    /// a3.
    pub a3: f64,
    /// Root-mean-square residual.
    pub rms: f64,
    /// Number of points.
    pub points: usize,
}

/// Largest a2 searched.
const A2_MAX: f64 = 10.0;

/// (a1, a3, sum of squared residuals) of the linear fit at fixed `a2`.
fn linear(points: &[(f64, f64)], a2: f64) -> (f64, f64, f64) {
    let n = points.len() as f64;
    let (mut su, mut suu, mut st, mut sut) = (0.0, 0.0, 0.0, 0.0);
    for &(x, t) in points {
        let u = (-a2 * x).exp();
        su += u;
        suu += u * u;
        st += t;
        sut += u * t;
    }
    let det = n * suu - su * su;
    let (a1, a3) = if det.abs() < 1e-300 {
        (0.0, st / n)
    } else {
        ((n * sut - su * st) / det, (suu * st - su * sut) / det)
    };
    let sse = points
        .iter()
        .map(|&(x, t)| (a1 * (-a2 * x).exp() + a3 - t).powi(2))
        .sum();
    (a1, a3, sse)
}

/// Fits Eq. 13 to `points` (b/d_max, T); `None` with fewer than three distinct spacings.
pub fn fit(points: &[(f64, f64)]) -> Option<TrappingFit> {
    let mut xs: Vec<f64> = points.iter().map(|p| p.0).collect();
    xs.sort_by(f64::total_cmp);
    xs.dedup();
    if xs.len() < 3 {
        return None;
    }
    let golden = (5f64.sqrt() - 1.0) / 2.0;
    let (mut lo, mut hi) = (0.0, A2_MAX);
    for _ in 0..200 {
        let (c, d) = (hi - golden * (hi - lo), lo + golden * (hi - lo));
        if linear(points, c).2 < linear(points, d).2 {
            hi = d;
        } else {
            lo = c;
        }
    }
    let a2 = 0.5 * (lo + hi);
    let (a1, a3, sse) = linear(points, a2);
    Some(TrappingFit {
        a1,
        a2,
        a3,
        rms: (sse / points.len() as f64).sqrt(),
        points: points.len(),
    })
}
