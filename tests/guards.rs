//! The guards of issue 7 that depend on the geometry. A body leaving the domain: by default
//! the run stops naming it; with `guards.on_escape = "continue"` it is frozen where it left,
//! its kinetic energy booked as escaped and its mass counted as escaped in the mass balance,
//! and the run goes on. The default speed limit: five free-fall speeds over the domain's
//! height, or five times the fastest body at the start.

use crate::common;

use common::{paper_materials, plane, scenario};
use slitflow::error::Error;
use slitflow::run::{run, RunOptions};

/// Radius of both spheres, m.
const R: f64 = 0.01;
/// Launch speed of the thrown sphere along +x, m/s.
const V: f64 = 5.0;
/// Launch height of the thrown sphere, m.
const Z0: f64 = 0.3;
/// Domain margin, m.
const MARGIN: f64 = 0.2;

/// A sphere at rest on a floor plane at the origin and one thrown along +x from
/// (0.5, 0, 0.3) m; the domain is the box of the two spheres (the floor bounds z only) plus
/// 0.2 m, so the thrown one leaves it through x = 0.7 + R after about 0.04 s.
fn thrown(on_escape: &str) -> slitflow::scenario::Scenario {
    scenario(&format!(
        r#"
[simulation]
dt = 1e-5
duration = 0.08

[guards]
domain_margin = {MARGIN}
on_escape = "{on_escape}"

{floor}
[[bodies]]
radius = {R}
position = [0.0, 0.0, {R}]
material = "grain"

[[bodies]]
radius = {R}
position = [0.5, 0.0, {Z0}]
velocity = [{V}, 0.0, 0.0]
material = "grain"
{materials}"#,
        floor = plane([0.0, 0.0, 0.0], [0.0, 0.0, 1.0]),
        materials = paper_materials(0.577, 0.577, 0.01)
    ))
}

#[test]
fn a_body_leaving_the_domain_stops_the_run_naming_it() {
    let dir = common::scratch("escape");
    let options = RunOptions {
        out_dir: Some(dir.to_path_buf()),
        ..RunOptions::default()
    };
    let err = match run(&thrown("stop"), "<test>", &options) {
        Err(e) => e,
        Ok(_) => panic!("the run went on after a body left the domain"),
    };
    let Error::Unstable { step, body, what } = &err else {
        panic!("not an instability: {err}");
    };
    assert_eq!(*body, 1, "{err}");
    assert!(what.contains("left the domain"), "{err}");
    let t = *step as f64 * 1e-5;
    let flight = (0.7 + R - 0.5) / V;
    assert!(
        (t - flight).abs() < 2e-5,
        "left at t = {t} s, free flight says {flight} s"
    );
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    let reason = summary["stop_reason"].as_str().unwrap();
    assert!(
        reason.contains("body 1") && reason.contains("left the domain"),
        "{reason}"
    );
    assert_eq!(summary["mass_balance"]["escaped_bodies"], 0);
}

#[test]
fn with_continue_a_body_leaving_is_frozen_and_counted_as_escaped() {
    let outcome = run(&thrown("continue"), "<test>", &RunOptions::default())
        .expect("the run goes on past the escape");
    let s = &outcome.summary;
    let bodies = &outcome.simulation.bodies;
    let mass = bodies.mass[1];
    let b = s.mass_balance;
    assert_eq!(b.escaped_bodies, 1);
    assert_eq!(b.escaped_kg, mass);
    assert_eq!(b.in_domain_kg, bodies.mass[0]);
    assert!(b.closure_error < 1e-15, "{b:?}");
    assert!(b.retained_kg.is_none(), "no dam, no retained mass");
    // Frozen on the step it crossed x = 0.7 + R: within one step's travel of the boundary.
    let x = bodies.position[1];
    let boundary = 0.7 + R;
    assert!(
        x.x > boundary && x.x < boundary + V * 1e-5 * 1.01,
        "the escaped body is at x = {} m, not where it left",
        x.x
    );
    assert!(bodies.frozen[1] && !bodies.frozen[0]);
    // The kinetic energy it carried out is the free flight's at its height:
    // 0.5 m V^2 + m g (Z0 - z).
    let g = 9.81;
    let carried = 0.5 * mass * V * V + mass * g * (Z0 - x.z);
    let booked = s.energy.escaped * s.e0_j;
    assert!(
        (booked - carried).abs() < 1e-4 * carried,
        "booked {booked} J as escaped, free flight gives {carried} J"
    );
    assert!(
        s.energy.max_abs_closure_error < 1e-6,
        "the budget does not close with the escaped term: {}",
        s.energy.max_abs_closure_error
    );
    assert!(
        s.energy.kinetic * s.e0_j < 1e-9,
        "the frozen body still moves"
    );
}

#[test]
fn an_escaped_body_counts_as_escaped_not_as_passed_in_the_dam_balance() {
    use slitflow::flume::BedPosition;
    use slitflow::measure::Trapping;
    let at = |s: f64, h: f64| BedPosition { s, h, section: 2 };
    let mass = [1.0, 2.0, 3.0, 4.0];
    let mut t = Trapping::new(4, 5.0, 0.3);
    // Upstream, through the slits, over the posts, and one that passed and then escaped.
    t.update(
        &[at(4.0, 0.1), at(5.5, 0.1), at(5.5, 0.4), at(5.5, 0.1)],
        &[false; 4],
    );
    t.update(
        &[at(4.0, 0.1), at(5.5, 0.1), at(5.5, 0.4), at(9.0, 3.0)],
        &[false, false, false, true],
    );
    assert_eq!(t.masses(&mass), [1.0, 2.0, 3.0, 4.0]);
    let f = t.fractions(&mass);
    assert_eq!(
        (
            f.trapping_efficiency,
            f.passed_through_slits,
            f.overtopped,
            f.escaped
        ),
        (0.1, 0.2, 0.3, 0.4)
    );
    assert_eq!(t.passed().collect::<Vec<_>>(), [false, true, true, false]);
    // Escaped is for good, even if the frozen body sits upstream of the face.
    t.update(
        &[at(4.0, 0.1), at(5.5, 0.1), at(5.5, 0.4), at(1.0, 0.0)],
        &[false, false, false, true],
    );
    assert_eq!(t.masses(&mass)[3], 4.0);
}

/// Regression: the elastic gas of `tests/conservation.rs` threw a sphere 1 m above the box
/// and the first domain (closed at the top) stopped the run. The domain has no top under
/// gravity: a sphere shot up 5 m (above the 0.2 m margin) falls back, and nothing escapes.
#[test]
fn regression_a_body_thrown_higher_than_the_margin_has_not_escaped() {
    let mut s = thrown("stop");
    s.bodies[1].velocity = [0.0, 0.0, 10.0];
    s.simulation.duration = 1.2;
    let outcome = run(&s, "<test>", &RunOptions::default()).expect("nothing leaves");
    assert_eq!(outcome.summary.mass_balance.escaped_bodies, 0);
    let top = outcome.simulation.scenario_bodies().position[1].z;
    // 10 m/s up from 0.3 m, 1.2 s later: 0.3 + 12 - 0.5 g 1.44 = 5.24 m, on its way down.
    assert!((top - 5.237).abs() < 0.01, "at z = {top} m");
}

#[test]
fn the_default_speed_limit_follows_the_domain_height_and_the_fastest_start() {
    let limit = |s: &slitflow::scenario::Scenario| {
        run(s, "<test>", &RunOptions::default())
            .unwrap()
            .summary
            .guards
            .max_speed_m_s
    };
    // The domain: the spheres' box (z from 0, the floor, to Z0 + R) and the margin below and
    // above: H = 0.31 + 0.4 m.
    let fall = (2.0 * 9.81 * (Z0 + R + 2.0 * MARGIN)).sqrt();
    let mut slow = thrown("continue");
    slow.simulation.duration = 0.001;
    slow.bodies[1].velocity = [1.0, 0.0, 0.0];
    assert!(
        (limit(&slow) - 5.0 * fall).abs() < 1e-9 * fall,
        "{}",
        limit(&slow)
    );
    // Thrown at 5 m/s, faster than the fall (3.7 m/s): five times its speed.
    let mut fast = thrown("continue");
    fast.simulation.duration = 0.001;
    assert_eq!(limit(&fast), 5.0 * V);
    // Given in the scenario, it is used as given.
    fast.guards.max_speed = Some(7.5);
    assert_eq!(limit(&fast), 7.5);
}

/// Regression: the collapse of `tests/engines.rs` runs in a box of planes 1.5 m long, and
/// the first domain (planes left out) stopped a grain 1.31 m along it. The domain reaches
/// out to planes square to an axis: a sphere rolling 2 m down a 3 m box of planes stays in.
#[test]
fn regression_a_body_crossing_a_long_box_of_planes_has_not_escaped() {
    let s = scenario(&format!(
        r#"
[simulation]
dt = 1e-5
duration = 0.5

[guards]
domain_margin = {MARGIN}

[[bodies]]
radius = {R}
position = [0.1, 0.2, {R}]
velocity = [4.0, 0.0, 0.0]
material = "grain"
{walls}{materials}"#,
        walls = common::box_walls([3.0, 0.4, 1.0]),
        materials = paper_materials(0.0, 0.0, 0.01)
    ));
    let outcome = run(&s, "<test>", &RunOptions::default()).expect("nothing leaves");
    let x = outcome.simulation.bodies.position[0].x;
    assert!(x > 2.0, "the sphere is at x = {x} m");
    assert_eq!(outcome.summary.guards.domain_max_m[0], 3.0 + MARGIN);
}
