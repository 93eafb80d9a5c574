//! Without dissipation the total energy is conserved (engine issue, test 4): 1000 spheres
//! falling and bouncing in a box with beta = 0 and mu = 0.

use crate::common::{box_walls, paper_materials, scenario};
use slitflow::simulation::Simulation;

#[test]
fn energy_drift_without_dissipation_stays_under_half_a_percent() {
    let s = scenario(&format!(
        r#"
[simulation]
dt = 1e-5
duration = 0.5
seed = 4
{materials}
{walls}
[[lattices]]
origin = [0.02, 0.02, 0.05]
count = [10, 10, 10]
spacing = 0.035
diameter = [0.02, 0.03]
jitter = [0.002, 0.002, 0.002]
velocity = [0.8, -0.5, 0.0]
material = "grain"
"#,
        materials = paper_materials(0.0, 0.0, 0.0),
        walls = box_walls([0.4, 0.4, 1.0])
    ));
    let mut sim = Simulation::new(&s);
    let e0 = sim.sample().total();
    let mut worst: f64 = 0.0;
    let mut contact_steps = 0;
    for _ in 0..50_000 {
        sim.advance().expect("stable");
        let sample = sim.sample();
        assert_eq!(sample.damping_pp + sample.damping_pc, 0.0);
        assert_eq!(sample.friction_pp + sample.friction_pc, 0.0);
        worst = worst.max((sample.total() - e0).abs() / e0);
        contact_steps += sample.contacts;
    }
    // A collision lasts about 25 steps here: ask for a few thousand of them.
    assert!(
        contact_steps > 50_000,
        "only {contact_steps} contact-steps: little collided"
    );
    assert!(worst < 0.005, "energy drifted by {worst} of E_0");
}
