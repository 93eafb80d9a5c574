//! The deposit of a column collapse at rest (paper Fig. 2 and the angles of repose,
//! REFERENCE.md section 5): its surface profile, the runout of its continuous part, its final
//! height and its angle of repose.
//!
//! - Profile: the deposit's surface height above the base, m, in bins of width `bin` along
//!   +x from the back wall at x = 0: the channel's width is cut into lanes about `bin` wide,
//!   the surface of a cell (bin by lane) is the highest sphere top (centre height plus
//!   radius) of the spheres whose centres lie in it (0 when empty), and a bin's height is the
//!   mean over its lanes. Its integral times the width is the deposit's bulk volume: a lone
//!   grain on the bed counts for its lane only, not for the whole width.
//! - Continuous deposit: the bins from the back wall up to the first run of empty bins longer
//!   than `gap`; spheres beyond it are stragglers, left out of the runout and counted apart.
//! - Runout L_f: the furthest sphere front (x + r) of the continuous deposit, m;
//!   normalised runout [L] = (L_f - L_i) / L_i.
//! - Final height H_f: the highest point of the profile, m.
//! - Angle of repose: the steepest descent of the final deposit (the paper's definition,
//!   Sect. 2), deg: the profile's slope fitted by Theil-Sen (the median of the slopes between
//!   every pair of bins, robust to single grains standing proud) over each stretch of
//!   `window` length of the continuous deposit, the steepest falling stretch taken. Taking
//!   the steepest of many fits reads some of the surface's roughness as slope; averaging the
//!   lanes smooths the surface, and the window (8 d_max by default) is long enough that a
//!   straight pile of 4 lanes of grains with heights scattered by +-2 mm reads within 1 deg
//!   of its slope (tests/column.rs).

use crate::scenario::ColumnSpec;
use serde::Serialize;

/// The profile of a deposit: bin centres and surface heights, m.
#[derive(Debug, Clone, PartialEq)]
pub struct Profile {
    /// Centre of each bin along x, m.
    pub x: Vec<f64>,
    /// Surface height above the base in each bin, m.
    pub height: Vec<f64>,
}

/// The spheres of a deposit: centre x, y and z (m) and radius (m); z above the base.
pub struct Grains<'a> {
    /// Centre along the flow, m.
    pub x: &'a [f64],
    /// Centre across the channel from one side wall, m.
    pub y: &'a [f64],
    /// Centre height above the base, m.
    pub z: &'a [f64],
    /// Radius, m.
    pub r: &'a [f64],
}

impl Profile {
    /// The profile of `grains` in a channel `width` wide (m), in bins of width `bin` (m) from
    /// x = 0.
    pub fn of(grains: &Grains, bin: f64, width: f64) -> Self {
        let reach = grains.x.iter().fold(0.0_f64, |m, &x| m.max(x));
        let n = (reach / bin).floor() as usize + 1;
        let lanes = ((width / bin).round() as usize).max(1);
        let mut top = vec![0.0_f64; n * lanes];
        for k in 0..grains.x.len() {
            if grains.x[k] < 0.0 {
                continue;
            }
            let i = ((grains.x[k] / bin).floor() as usize).min(n - 1);
            let lane =
                ((grains.y[k] / width * lanes as f64).floor().max(0.0) as usize).min(lanes - 1);
            let cell = &mut top[i * lanes + lane];
            *cell = cell.max(grains.z[k] + grains.r[k]);
        }
        Self {
            x: (0..n).map(|i| (i as f64 + 0.5) * bin).collect(),
            height: top
                .chunks(lanes)
                .map(|c| c.iter().sum::<f64>() / lanes as f64)
                .collect(),
        }
    }

    /// Number of bins of the continuous deposit: up to the first run of empty bins longer
    /// than `gap` (m).
    pub fn continuous_bins(&self, gap: f64) -> usize {
        let bin = self.bin();
        let mut empty = 0;
        for (i, &h) in self.height.iter().enumerate() {
            if h > 0.0 {
                empty = 0;
            } else {
                empty += 1;
                if empty as f64 * bin > gap {
                    return i + 1 - empty;
                }
            }
        }
        self.height.len() - empty
    }

    /// Width of a bin, m.
    fn bin(&self) -> f64 {
        match self.x.as_slice() {
            [a, b, ..] => b - a,
            [a] => 2.0 * a,
            [] => 0.0,
        }
    }

    /// The highest point of the profile, m.
    pub fn final_height(&self) -> f64 {
        self.height.iter().fold(0.0, |m: f64, &h| m.max(h))
    }

    /// The steepest falling slope (deg) of the first `bins` bins, fitted by Theil-Sen over
    /// every stretch of `window` (m), and where that stretch lies along x (m, its first and
    /// last bin centres); `None` when the deposit is shorter than the window.
    pub fn angle_of_repose(&self, bins: usize, window: f64) -> Option<(f64, (f64, f64))> {
        let per = ((window / self.bin()).round() as usize).max(2);
        if bins < per {
            return None;
        }
        (0..=bins - per)
            .map(|start| {
                let stretch = start..start + per;
                let slope = theil_sen(&self.x[stretch.clone()], &self.height[stretch]);
                (
                    (-slope).atan().to_degrees(),
                    (self.x[start], self.x[start + per - 1]),
                )
            })
            .reduce(|a, b| if b.0 > a.0 { b } else { a })
    }
}

/// The Theil-Sen slope of (x, y): the median of the slopes between every pair of points.
pub fn theil_sen(x: &[f64], y: &[f64]) -> f64 {
    let mut slopes: Vec<f64> = (0..x.len())
        .flat_map(|i| (i + 1..x.len()).map(move |j| (i, j)))
        .filter(|&(i, j)| x[j] != x[i])
        .map(|(i, j)| (y[j] - y[i]) / (x[j] - x[i]))
        .collect();
    slopes.sort_by(f64::total_cmp);
    let n = slopes.len();
    match n {
        0 => 0.0,
        _ if n % 2 == 1 => slopes[n / 2],
        _ => 0.5 * (slopes[n / 2 - 1] + slopes[n / 2]),
    }
}

/// The runout of the continuous deposit of `grains`, m: the furthest sphere front among the
/// spheres whose centres lie in the first `bins` bins of width `bin`.
pub fn runout(grains: &Grains, bin: f64, bins: usize) -> f64 {
    let end = bins as f64 * bin;
    (0..grains.x.len())
        .filter(|&k| grains.x[k] < end)
        .map(|k| grains.x[k] + grains.r[k])
        .fold(0.0, f64::max)
}

/// What `summary.json` of a column run adds (REFERENCE.md section 5); the top-level
/// `runout_m` of a column run is L_f of the continuous deposit from the back wall.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ColumnResults {
    /// Aspect ratio a = H_i / L_i of the settled column.
    pub aspect_ratio: f64,
    /// Initial length L_i, m.
    pub initial_length_m: f64,
    /// Initial height H_i of the settled column, m: the median surface height over its
    /// length before the release.
    pub initial_height_m: f64,
    /// The unit of [t], sqrt(H_i / g), s.
    pub time_unit_s: f64,
    /// Normalised runout [L] = (L_f - L_i) / L_i.
    pub runout_normalized: f64,
    /// Highest point of the deposit's surface above the bed, m.
    pub final_height_m: f64,
    /// Steepest descent of the deposit's surface, deg; `None` when the deposit is shorter
    /// than the fitting window.
    pub angle_of_repose_deg: Option<f64>,
    /// Where along x the steepest stretch begins and ends, m (bin centres).
    pub repose_fit_m: Option<(f64, f64)>,
    /// Mass of the bodies beyond the continuous deposit over the total.
    pub stragglers_mass_fraction: f64,
    /// Width of the profile's bins, m.
    pub deposit_bin_m: f64,
    /// Empty length that ends the continuous deposit, m.
    pub deposit_gap_m: f64,
    /// Length of the stretches the angle of repose is fitted over, m.
    pub repose_window_m: f64,
}

/// The deposit of a column run: its results, L_f (m) and its profile, from the sphere
/// centres `x`, `y`, `z` (m, x from the back wall, y from a side wall, z above the bed) and
/// radii of `grains`, the
/// bodies' centres along x and masses, the assembly's largest diameter and the height of
/// the settled column before the release (m), which sets a and [t].
pub fn measure(
    column: &ColumnSpec,
    (d_max, settled_height): (f64, f64),
    gravity: f64,
    grains: &Grains,
    (body_x, mass): (&[f64], &[f64]),
) -> (ColumnResults, f64, Profile) {
    let bin = column.deposit.bin.unwrap_or(d_max);
    let gap = column.deposit.gap.unwrap_or(2.0 * d_max);
    let window = column.deposit.window.unwrap_or(8.0 * d_max);
    let profile = Profile::of(grains, bin, column.width);
    let bins = profile.continuous_bins(gap);
    let l_f = runout(grains, bin, bins);
    let end = bins as f64 * bin;
    let total: f64 = mass.iter().sum();
    let stray = body_x
        .iter()
        .zip(mass)
        .filter(|(&x, _)| x >= end)
        .fold(0.0, |s, (_, m)| s + m);
    let repose = profile.angle_of_repose(bins, window);
    let results = ColumnResults {
        aspect_ratio: settled_height / column.length,
        initial_length_m: column.length,
        initial_height_m: settled_height,
        time_unit_s: (settled_height / gravity).sqrt(),
        runout_normalized: (l_f - column.length) / column.length,
        final_height_m: profile.final_height(),
        angle_of_repose_deg: repose.map(|r| r.0),
        repose_fit_m: repose.map(|r| r.1),
        stragglers_mass_fraction: stray / total,
        deposit_bin_m: bin,
        deposit_gap_m: gap,
        repose_window_m: window,
    };
    (results, l_f, profile)
}
