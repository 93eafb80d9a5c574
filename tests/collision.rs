//! Head-on collision of two spheres against the analytic linear spring-dashpot solution:
//! restitution e = exp(-pi z / sqrt(1 - z^2)) and contact duration
//! t_c = pi / (omega_0 sqrt(1 - z^2)) (engine issue, test 1).

use crate::common::{paper_materials, rel, scenario};
use slitflow::simulation::Simulation;
use std::f64::consts::PI;

/// Runs the collision with damping ratio `z` and returns (restitution, contact duration).
fn collide(z: f64) -> (f64, f64) {
    // Two equal bodies: 0.5 (m_A + m_B) = m, reduced mass m / 2, so z = sqrt(2) beta.
    let beta = z / 2f64.sqrt();
    let s = scenario(&format!(
        r#"
[simulation]
dt = 1e-7
duration = 1.0
gravity = [0.0, 0.0, 0.0]
{materials}
[[bodies]]
radius = 0.01
position = [-0.0101, 0.0, 0.0]
velocity = [0.5, 0.0, 0.0]
material = "grain"

[[bodies]]
radius = 0.01
position = [0.0101, 0.0, 0.0]
velocity = [-0.5, 0.0, 0.0]
material = "grain"
"#,
        materials = paper_materials(0.577, 0.0, beta)
    ));
    let mut sim = Simulation::new(&s);
    let mut touching_steps = 0u64;
    let mut touched = false;
    loop {
        let sample = sim.sample();
        sim.advance().expect("stable");
        if sample.contacts > 0 {
            touched = true;
            touching_steps += 1;
        } else if touched {
            break;
        }
        assert!(sim.step < 100_000, "the spheres never separated");
    }
    let v = &sim.scenario_bodies().velocity;
    let e = (v[1].x - v[0].x) / 1.0;
    (e, touching_steps as f64 * 1e-7)
}

fn check(z: f64) {
    let m = 2650.0 * 4.0 / 3.0 * PI * 0.01f64.powi(3);
    let kn = PI * 1e8 * 0.01 / 2.0;
    let omega0 = (kn / (m / 2.0)).sqrt();
    let e_exact = (-PI * z / (1.0 - z * z).sqrt()).exp();
    let tc_exact = PI / (omega0 * (1.0 - z * z).sqrt());
    let (e, tc) = collide(z);
    assert!(
        rel(e, e_exact) < 0.005,
        "z = {z}: restitution {e} against {e_exact}"
    );
    assert!(
        rel(tc, tc_exact) < 0.005,
        "z = {z}: contact duration {tc} s against {tc_exact} s"
    );
}

#[test]
fn restitution_and_duration_at_damping_ratio_0_01() {
    check(0.01);
}

#[test]
fn restitution_and_duration_at_damping_ratio_0_1() {
    check(0.1);
}

#[test]
fn restitution_and_duration_at_damping_ratio_0_3() {
    check(0.3);
}
