//! A 2000-body collapse of spheres and clumps (alpha 1 and 1.5) with the paper's law (engine
//! issue, test 5): the energy budget closes to 1 % of E_0 at every output time, and a settled
//! bed then stays at rest: no energy gain, no creep.

use crate::common::{column, scenario};
use slitflow::run::{run, RunOptions};

#[test]
fn collapse_closes_the_energy_budget_at_every_output() {
    let s = scenario(&column(0.62, 1.0));
    let outcome = run(&s, "<test>", &RunOptions::default()).expect("the collapse runs");
    let series = &outcome.series.rows;
    for r in series {
        assert!(
            r.closure_error.abs() < 0.01,
            "closure error {} at t = {} s",
            r.closure_error,
            r.time
        );
    }
    let (first, last) = (&series[0], series.last().unwrap());
    assert!(
        last.potential < 0.8 * first.potential,
        "the column did not collapse"
    );
    let lost = last.damping_pp + last.damping_pc + last.friction_pp + last.friction_pc;
    assert!(
        lost > 0.1 * outcome.summary.e0_j,
        "almost nothing was dissipated"
    );
}

#[test]
fn settled_bed_stays_at_rest() {
    let s = scenario(&column(0.31, 1.3));
    let outcome = run(&s, "<test>", &RunOptions::default()).expect("the settling runs");
    let e0 = outcome.summary.e0_j;
    let last = *outcome.series.rows.last().unwrap();
    assert!(
        last.kinetic < 1e-6 * e0,
        "not settled: E_k / E_0 = {}",
        last.kinetic / e0
    );
    let mut sim = outcome.simulation;
    let start = sim.sample();
    let mechanical = |r: &slitflow::energy::EnergySample| r.potential + r.kinetic + r.elastic;
    let x0 = sim.scenario_bodies().position.clone();
    for _ in 0..10_000 {
        sim.advance().expect("stable");
        let r = sim.sample();
        assert!(
            mechanical(&r) <= mechanical(&start) + 1e-9 * e0,
            "the bed gained energy: {} J above the start",
            mechanical(&r) - mechanical(&start)
        );
        assert!(
            r.kinetic < 1e-6 * e0,
            "the bed woke up: E_k / E_0 = {}",
            r.kinetic / e0
        );
    }
    // Spheres roll without resistance in this model, so a surface grain may still settle
    // into a hollow; the bed itself must not creep.
    let crept = sim
        .scenario_bodies()
        .position
        .iter()
        .zip(&x0)
        .filter(|(x, x0)| (*x - *x0).norm() > 1e-5)
        .count();
    assert!(
        crept * 100 < sim.bodies.len(),
        "{crept} of {} bodies moved more than 10 um in 0.1 s",
        sim.bodies.len()
    );
}
