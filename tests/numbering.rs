//! The simulation's own numbering of the bodies (`detection.renumber_interval`): renumbering
//! changes the order of the sums and nothing else, and what is read out is in the
//! scenario's numbering.

use crate::common;

use slitflow::scenario::{parse_str, EngineKind, Scenario, COLUMN_COLLAPSE};
use slitflow::simulation::Simulation;

/// The collapse (672 spheres and clumps) renumbered every `interval` s (0: never).
fn collapse(interval: f64) -> Scenario {
    let mut s = parse_str(COLUMN_COLLAPSE, "<test>").unwrap();
    s.detection.renumber_interval = interval;
    s
}

/// The largest distance between the same body of `a` and `b`, m.
fn largest_gap(a: &Simulation, b: &Simulation) -> f64 {
    let (a, b) = (a.scenario_bodies(), b.scenario_bodies());
    a.position
        .iter()
        .zip(&b.position)
        .map(|(x, y)| (x - y).norm())
        .fold(0.0, f64::max)
}

/// Renumbered every 100 steps, the collapse follows the run that never renumbers as closely
/// as a run whose one body started 1e-15 m away does: only roundings differ. (This flow
/// multiplies a difference by about 1000 every 2000 steps once grains touch: at step 12,000
/// the renumbered run is 2e-12 m away, the displaced one 4e-14 m. A pair's history turned
/// the wrong way, or a sphere given to the wrong body, would put it millimetres away.)
#[test]
fn renumbering_changes_only_the_roundings() {
    for engine in [EngineKind::Rapier, EngineKind::Core] {
        let on = |interval| {
            let mut s = collapse(interval);
            s.simulation.engine = engine;
            Simulation::new(&s)
        };
        follows_as_closely(on(0.0), on(1e-3));
    }
}

fn follows_as_closely(mut never: Simulation, mut often: Simulation) {
    for _ in 0..12_000 {
        never.advance().unwrap();
        often.advance().unwrap();
    }
    assert!(!often.numbering().is_identity());
    assert!(never.numbering().is_identity());
    assert!(
        often.sphere_contacts.len() > 300,
        "{} candidates: too few contacts to tell",
        often.sphere_contacts.len()
    );
    let gap = largest_gap(&never, &often);
    assert!(gap < 1e-9, "the renumbered run is {gap:e} m away");
    let (a, b) = (never.scenario_bodies(), often.scenario_bodies());
    assert_eq!(
        a.mass, b.mass,
        "the masses read out in the scenario's numbering"
    );
    assert_eq!(never.sample().contacts, often.sample().contacts);
}

/// A run's files are in the scenario's numbering: the final bodies of a renumbered run have
/// the masses, in order, of the run that never renumbers.
#[test]
fn a_renumbered_run_writes_its_bodies_in_the_scenario_numbering() {
    let dir = common::scratch("numbering");
    let masses = |interval: f64, name: &str| {
        let mut s = collapse(interval);
        s.simulation.duration = 0.05;
        let out = dir.join(name);
        let o = common::run_into(&s, &out);
        let text = std::fs::read_to_string(out.join("bodies.csv")).unwrap();
        let column = text
            .lines()
            .find(|l| l.starts_with("body,"))
            .unwrap()
            .split(',')
            .position(|c| c == "mass_kg")
            .unwrap();
        let masses: Vec<String> = text
            .lines()
            .filter(|l| l.starts_with(|c: char| c.is_ascii_digit()))
            .map(|l| l.split(',').nth(column).unwrap().to_owned())
            .collect();
        (o.simulation.numbering().is_identity(), masses)
    };
    let (identity, never) = masses(0.0, "never");
    assert!(identity);
    let (identity, often) = masses(1e-3, "often");
    assert!(!identity, "the run renumbered its bodies");
    assert_eq!(never.len(), 672);
    assert_eq!(never, often);
}
