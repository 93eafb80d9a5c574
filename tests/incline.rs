//! Rolling and sliding on an incline (engine issue, test 2). The incline is the plane z = 0
//! with gravity tilted by theta, so "down the slope" is +x.

use crate::common::{paper_materials, rel, scenario};
use slitflow::simulation::Simulation;
use std::f64::consts::PI;

const G: f64 = 9.81;

/// A body resting on the incline of `theta_deg` with friction 0.577, run for 0.2 s; returns
/// the final velocity and displacement along the slope.
fn slide(theta_deg: f64, body: &str) -> (f64, f64) {
    let theta = theta_deg.to_radians();
    let s = scenario(&format!(
        r#"
[simulation]
dt = 1e-5
duration = 0.2
gravity = [{gx}, 0.0, {gz}]
{materials}
{body}
[[walls]]
shape = "plane"
point = [0.0, 0.0, 0.0]
normal = [0.0, 0.0, 1.0]
material = "wall"
"#,
        gx = G * theta.sin(),
        gz = -G * theta.cos(),
        materials = paper_materials(0.577, 0.577, 0.01)
    ));
    let mut sim = Simulation::new(&s);
    let x0 = sim.bodies.position[0].x;
    for _ in 0..20_000 {
        sim.advance().expect("stable");
    }
    (sim.bodies.velocity[0].x, sim.bodies.position[0].x - x0)
}

/// A sphere of radius 0.01 m at its static overlap m g cos(theta) / K_n.
fn sphere(theta_deg: f64) -> String {
    let (r, m) = (0.01, 2650.0 * 4.0 / 3.0 * PI * 1e-6);
    let kn = PI * 1e8 * r / 2.0;
    let z = r - m * G * theta_deg.to_radians().cos() / kn;
    format!("[[bodies]]\nradius = {r}\nposition = [0.0, 0.0, {z}]\nmaterial = \"grain\"\n")
}

/// An alpha = 2 clump replacing a sphere of radius 0.01 m, axis down the slope, both spheres
/// at their static overlap.
fn clump(theta_deg: f64) -> String {
    let (big_r, r) = (0.01, 0.005);
    let m = 2650.0 * 4.0 / 3.0 * PI * big_r * big_r * big_r;
    let kn = PI * 1e8 * r / 2.0;
    let z = r - 0.5 * m * G * theta_deg.to_radians().cos() / kn;
    format!(
        "[[bodies]]\nradius = {big_r}\nalpha = 2.0\naxis = [1.0, 0.0, 0.0]\n\
         position = [0.0, 0.0, {z}]\nmaterial = \"grain\"\n"
    )
}

fn rolls(theta_deg: f64) {
    let (v, _) = slide(theta_deg, &sphere(theta_deg));
    let exact = 5.0 / 7.0 * G * theta_deg.to_radians().sin() * 0.2;
    assert!(
        rel(v, exact) < 0.002,
        "{theta_deg} deg: v(0.2 s) = {v} m/s, rolling without slip gives {exact}"
    );
}

#[test]
fn sphere_rolls_without_slip_at_20_degrees() {
    rolls(20.0);
}

#[test]
fn sphere_rolls_without_slip_at_35_degrees() {
    rolls(35.0);
}

#[test]
fn clump_sticks_at_20_degrees() {
    let (_, dx) = slide(20.0, &clump(20.0));
    assert!(dx.abs() < 1e-5, "the clump moved {dx} m in 0.2 s");
}

#[test]
fn clump_slides_at_35_degrees_with_kinetic_friction() {
    let theta = 35f64.to_radians();
    let (v, _) = slide(35.0, &clump(35.0));
    let a = G * (theta.sin() - 0.577 * theta.cos());
    assert!(
        rel(v / 0.2, a) < 0.01,
        "mean acceleration {} m/s^2, g (sin - mu cos) = {a}",
        v / 0.2
    );
}
