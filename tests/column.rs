//! The column collapse (REFERENCE.md section 5): the deposit's measurements on synthetic
//! profiles, and the quick columns of spheres and of alpha = 2 clumps end to end.

use slitflow::measure::deposit::{theil_sen, ColumnResults, Grains, Profile};
use slitflow::parallel::with_threads;
use slitflow::run::{run, RunOptions};
use slitflow::scenario::{self, Scenario};

/// A pile in a channel 0.04 m wide: flat at `top` (m) up to x = 0.1 m, then falling in
/// `flanks` of (angle in deg, drop in m) to the bed; in each of 4 lanes a grain of 5 mm
/// radius every 5 mm along x, its height scattered by a seeded +-2 mm; and a straggler 0.3 m
/// beyond the toe. Returns the grains' x, y, z, r and the toe's x.
fn pile(top: f64, flanks: &[(f64, f64)]) -> ([Vec<f64>; 4], f64) {
    let surface = |x: f64| {
        let (mut at, mut h) = (0.1, top);
        for &(angle, drop) in flanks {
            let run = drop / angle.to_radians().tan();
            if x < at + run {
                return h - drop * ((x - at) / run).max(0.0);
            }
            (at, h) = (at + run, h - drop);
        }
        0.0
    };
    let toe = 0.1
        + flanks
            .iter()
            .map(|&(a, d)| d / a.to_radians().tan())
            .sum::<f64>();
    let [mut x, mut y, mut z] = [Vec::new(), Vec::new(), Vec::new()];
    let mut noise = 0x2545_f491_u64;
    for lane in 0..4 {
        let mut k = 0.0025;
        while k < toe {
            noise = noise
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1);
            let jitter = ((noise >> 33) as f64 / (1u64 << 31) as f64 - 0.5) * 0.004;
            x.push(k);
            y.push(0.005 + 0.01 * lane as f64);
            z.push((surface(k) - 0.005 + jitter).max(0.005));
            k += 0.005;
        }
    }
    x.push(toe + 0.3);
    y.push(0.005);
    z.push(0.005);
    let r = vec![0.005; x.len()];
    ([x, y, z, r], toe)
}

/// The steepest angle of `pile` (deg) and where it was fitted (m).
fn steepest(grains: &[Vec<f64>; 4], toe: f64) -> (f64, (f64, f64)) {
    let [x, y, z, r] = grains;
    let profile = Profile::of(&Grains { x, y, z, r }, 0.01, 0.04);
    let bins = profile.continuous_bins(0.02);
    assert!(
        (bins as f64 * 0.01 - toe).abs() < 0.011,
        "the continuous deposit ends at the toe {toe}, not at the straggler"
    );
    profile.angle_of_repose(bins, 0.08).unwrap()
}

#[test]
fn theil_sen_returns_the_slope_of_a_line_despite_an_outlier() {
    let x: Vec<f64> = (0..11).map(|i| i as f64 * 0.1).collect();
    let mut y: Vec<f64> = x.iter().map(|x| 0.3 - 0.5 * x).collect();
    y[4] += 1.0;
    assert!((theil_sen(&x, &y) + 0.5).abs() < 1e-12);
}

#[test]
fn angle_of_repose_of_a_synthetic_pile_is_its_slope() {
    for angle in [16.0, 25.0, 35.0] {
        let (grains, toe) = pile(0.1, &[(angle, 0.1)]);
        let (fitted, (from, to)) = steepest(&grains, toe);
        assert!(
            (fitted - angle).abs() < 1.0,
            "{angle} deg pile fitted as {fitted} deg"
        );
        assert!(
            from >= 0.1 && to <= toe,
            "{angle} deg: fitted over {from}..{to}, not on the slope"
        );
        let [x, y, z, r] = &grains;
        let profile = Profile::of(&Grains { x, y, z, r }, 0.01, 0.04);
        assert!((profile.final_height() - 0.1).abs() < 0.0025);
    }
}

#[test]
fn angle_of_repose_of_a_bent_pile_is_its_steepest_part() {
    // 25 deg over the upper 0.06 m, 10 deg over the lower 0.04 m: the mean is about 14 deg.
    let (grains, toe) = pile(0.1, &[(25.0, 0.06), (10.0, 0.04)]);
    let (fitted, (from, to)) = steepest(&grains, toe);
    let knee = 0.1 + 0.06 / 25f64.to_radians().tan();
    assert!((fitted - 25.0).abs() < 1.0, "fitted as {fitted} deg");
    assert!(from >= 0.1 && to <= knee + 0.01, "fitted over {from}..{to}");
}

#[test]
fn a_lone_grain_counts_for_its_lane_only() {
    // A bed 0.04 m wide cut into four lanes of 0.01 m: in the first bin a grain in every lane,
    // in the second a single grain.
    let x = [0.005, 0.005, 0.005, 0.005, 0.015];
    let y = [0.005, 0.015, 0.025, 0.035, 0.025];
    let z = [0.005; 5];
    let r = [0.005; 5];
    let grains = Grains {
        x: &x,
        y: &y,
        z: &z,
        r: &r,
    };
    let profile = Profile::of(&grains, 0.01, 0.04);
    assert_eq!(profile.height, vec![0.01, 0.0025]);
}

fn quick(name: &str) -> Scenario {
    let path = format!("scenarios/quick/{name}.toml");
    scenario::load_file(std::path::Path::new(&path)).unwrap()
}

/// Runs the quick column `name` into a folder of `dir` and checks it: at rest, every body
/// in the channel, few stragglers, a deposit at the packing of a random pile, collapsed.
fn quick_column(name: &str, dir: &std::path::Path) -> ColumnResults {
    let s = quick(name);
    let out = dir.join(name);
    let outcome = run(
        &s,
        name,
        &RunOptions {
            out_dir: Some(out.clone()),
            ..RunOptions::default()
        },
    )
    .unwrap();
    let m = &outcome.summary;
    let c = m.column.clone().unwrap();
    eprintln!(
        "{name}: {} at {:.2} s, E_k/E_0 {:.1e}, L_f {:.3} m, [L] {:.2}, H_f {:.3} m, \
         phi {:?} deg, stragglers {:.4}, closure {:.2e}",
        m.stop_reason,
        m.sim_time_s,
        m.energy.kinetic,
        m.runout_m,
        c.runout_normalized,
        c.final_height_m,
        c.angle_of_repose_deg,
        c.stragglers_mass_fraction,
        m.energy.max_abs_closure_error
    );
    assert_eq!(m.stop_reason, "at_rest", "{name} comes to rest");
    let sim = &outcome.simulation;
    let col = s.column.as_ref().unwrap();
    // Every body is still in the channel: the bodies span no more than the column and the
    // bed beyond the gate (a body through the back or the end wall would stretch it).
    let (back, front) = sim
        .bodies
        .position
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
            (lo.min(p.x), hi.max(p.x))
        });
    assert!(
        front - back < col.length + col.runout_length(),
        "{name}: all in the channel"
    );
    assert!(c.stragglers_mass_fraction < 0.05, "{name}: {c:?}");
    // The profile's area times the width holds the grains' volume at a packing fraction
    // of a random pile.
    let text = std::fs::read_to_string(out.join("profile.csv")).unwrap();
    let bulk: f64 = text
        .lines()
        .filter(|l| !l.starts_with('#'))
        .skip(1)
        .map(|l| l.split(',').nth(1).unwrap().parse::<f64>().unwrap())
        .sum::<f64>()
        * c.deposit_bin_m
        * col.width;
    // The spheres of a clump of alpha 2 touch, so the solid volume is the spheres'.
    let solid: f64 = sim
        .spheres
        .radius
        .iter()
        .map(|r| 4.0 / 3.0 * std::f64::consts::PI * r.powi(3))
        .sum();
    let packing = solid * (1.0 - c.stragglers_mass_fraction) / bulk;
    eprintln!("{name}: packing of the deposit {packing:.3}");
    assert!(
        packing > 0.45 && packing < 0.7,
        "{name}: solid {solid:.5} m^3 in a deposit of {bulk:.5} m^3: packing {packing:.3}"
    );
    assert!(
        c.final_height_m < col.height,
        "{name}: the column has collapsed"
    );
    c
}

#[test]
fn quick_columns_come_to_rest_and_spheres_spread_flatter_than_clumps() {
    let dir = crate::common::scratch("column");
    // Both at once, one thread each (the results do not depend on the thread count).
    let results: Vec<ColumnResults> = std::thread::scope(|scope| {
        let runs: Vec<_> = ["column-a1", "column-a3"]
            .map(|name| {
                let dir = &dir;
                scope.spawn(move || with_threads(1, || quick_column(name, dir)).unwrap())
            })
            .into_iter()
            .collect();
        runs.into_iter().map(|r| r.join().unwrap()).collect()
    });
    let (spheres, clumps) = (&results[0], &results[1]);
    assert!(
        spheres.angle_of_repose_deg.unwrap() < clumps.angle_of_repose_deg.unwrap(),
        "spheres pile flatter: {spheres:?} {clumps:?}"
    );
    assert!(spheres.runout_normalized > clumps.runout_normalized);
}
