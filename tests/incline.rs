//! Rolling and sliding on an incline (engine issue, test 2). The incline is the plane z = 0
//! with gravity tilted by theta, so "down the slope" is +x.

use crate::common::{paper_materials, rel, scenario};
use slitflow::math::Vec3;
use slitflow::simulation::Simulation;
use std::f64::consts::PI;

const G: f64 = 9.81;

/// A body resting on the incline of `theta_deg` with friction 0.577, run for 0.2 s; returns
/// the simulation then and the body's starting position, m.
fn on_incline(theta_deg: f64, body: &str) -> (Simulation, Vec3) {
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
    let start = sim.bodies.position[0];
    for _ in 0..20_000 {
        sim.advance().expect("stable");
    }
    (sim, start)
}

/// The final velocity and displacement along the slope of [`on_incline`], m/s and m.
fn slide(theta_deg: f64, body: &str) -> (f64, f64) {
    let (sim, start) = on_incline(theta_deg, body);
    (sim.bodies.velocity[0].x, sim.bodies.position[0].x - start.x)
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

/// A sphere of radius 0.01 m resting on the level plane and spinning at 40 rad/s about
/// `axis`, over 0.02 s after 0.2 s: its mean angular velocity (rad/s), its kinetic energy
/// at the end (paper Eq. 9, J) and the mean kinetic energy of its centre's motion that
/// settling watches (J). The means span 44 periods of the tangential spring: undamped in the
/// paper's model, it rings at about 1 % of a rolling sphere's speed once slip has ended.
fn spinning(axis: Vec3) -> (Vec3, f64, f64) {
    let w = axis * 40.0;
    let body = format!(
        "{}angular_velocity = [{}, {}, {}]\n",
        sphere(0.0),
        w.x,
        w.y,
        w.z
    );
    let (mut sim, _) = on_incline(0.0, &body);
    let (mut spin, mut centre) = (Vec3::zeros(), 0.0);
    let steps = 2_000;
    for _ in 0..steps {
        sim.advance().expect("stable");
        spin += sim.bodies.angular_velocity[0] / f64::from(steps);
        centre += sim
            .bodies
            .centre_kinetic_energy(&sim.spheres, &sim.gravity, sim.dt)
            / f64::from(steps);
    }
    (spin, sim.sample().kinetic, centre)
}

/// The contact law has no twisting resistance (paper Eq. 6-7, REFERENCE.md section 1): a
/// sphere spinning about the normal of its only contact keeps its spin and its energy, with
/// its centre still. Such a sphere at the top of the quick A-1 column's tank held E_k / E_p
/// at 2.3e-5 for seconds with all else still, so the tank never settled; settling watches
/// the motion of the spheres' centres, which sees it at rest.
#[test]
fn a_sphere_spinning_about_its_only_contact_normal_does_not_keep_a_tank_from_settling() {
    let (w, kinetic, centre) = spinning(Vec3::z());
    let (r, m) = (0.01, 2650.0 * 4.0 / 3.0 * PI * 1e-6);
    let spin = 0.5 * 0.4 * m * r * r * 40.0 * 40.0;
    assert!(rel(w.z, 40.0) < 1e-9, "spin {w:?} rad/s");
    assert!(
        rel(kinetic, spin) < 1e-6,
        "E_k {kinetic} J, 0.5 I w^2 = {spin} J"
    );
    assert!(centre < 1e-12 * spin, "E_k,c {centre} J");
}

/// Spun about a horizontal axis, friction turns the same sphere's spin into rolling: the
/// angular momentum about the contact point, I w_0 = (I + m r^2) w, leaves w = 2/7 w_0
/// rolling at v = w r, whose energy 0.5 m v^2 is what settling sees of the centre.
#[test]
fn a_sphere_spinning_about_a_level_axis_rolls_off_at_two_sevenths_of_its_spin() {
    let (w, _, centre) = spinning(Vec3::y());
    let (r, m) = (0.01, 2650.0 * 4.0 / 3.0 * PI * 1e-6);
    let rolling = 2.0 / 7.0 * 40.0;
    assert!(
        rel(w.y, rolling) < 2e-4,
        "w {w:?} rad/s, 2/7 w_0 = {rolling}"
    );
    let v = rolling * r;
    assert!(
        rel(centre, 0.5 * m * v * v) < 2e-4,
        "E_k,c {centre} J, 0.5 m (w r)^2 = {} J",
        0.5 * m * v * v
    );
}
