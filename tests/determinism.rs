//! Same scenario and seed twice: identical results, bit for bit (engine issue, test 7).

use crate::common;

use slitflow::run::{run, RunOptions};
use slitflow::scenario::{parse_str, COLUMN_COLLAPSE};

#[test]
fn same_scenario_and_seed_give_identical_summaries() {
    let text = COLUMN_COLLAPSE.replace("duration = 1.5", "duration = 0.05");
    let s = parse_str(&text, "<test>").unwrap();
    let dir = common::scratch("determinism");
    let read = |sub: &str| {
        let out = dir.join(sub);
        common::run_into(&s, &out);
        let mut summary: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap())
                .unwrap();
        let m = summary.as_object_mut().unwrap();
        m.remove("wall_time_s");
        m.remove("particle_steps_per_second");
        let csv = std::fs::read_to_string(out.join("energy.csv")).unwrap();
        let bodies = std::fs::read_to_string(out.join("bodies.csv")).unwrap();
        (summary, csv, bodies)
    };
    let a = read("a");
    let b = read("b");
    assert!(a.0["steps"].as_u64().unwrap() > 0);
    assert_eq!(a.0, b.0, "summaries differ");
    assert_eq!(a.1, b.1, "energy series differ");
    assert_eq!(a.2, b.2, "final states differ");
}

#[test]
fn another_seed_gives_another_assembly() {
    let a = parse_str(COLUMN_COLLAPSE, "<test>").unwrap();
    let mut b = a.clone();
    b.simulation.seed += 1;
    let (sa, sb) = (
        slitflow::simulation::Simulation::new(&a),
        slitflow::simulation::Simulation::new(&b),
    );
    assert_ne!(sa.bodies.mass, sb.bodies.mass);
}

#[test]
fn one_two_and_three_threads_give_the_same_bits() {
    let text = COLUMN_COLLAPSE.replace("duration = 1.5", "duration = 0.45");
    let s = parse_str(&text, "<test>").unwrap();
    let on = |threads| {
        slitflow::parallel::with_threads(threads, || {
            let o = run(&s, "<test>", &RunOptions::default()).unwrap();
            (
                o.series.rows,
                o.simulation.bodies.position,
                o.simulation.bodies.angular_momentum,
            )
        })
        .unwrap()
    };
    let (one, two, three) = (on(1), on(2), on(3));
    assert!(
        one.0.last().unwrap().contacts > 100,
        "too few contacts to tell"
    );
    assert_eq!(one, two);
    assert_eq!(one, three, "three pieces, two of them cut unevenly");
}
