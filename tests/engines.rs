//! The Rapier engine against the custom core (second-engine issue): deterministic cases agree
//! to 1e-9 relative at every step, and a chaotic collapse agrees in its statistics within the
//! repository's tolerance table.

use crate::common::{column, paper_materials, scenario, scratch};
use slitflow::compare::{compare, Tolerances, DEFAULT_TOLERANCES};
use slitflow::math::Vec3;
use slitflow::run::{run, RunOptions};
use slitflow::scenario::EngineKind;
use slitflow::simulation::Simulation;

/// |a - b| <= 1e-9 max(|a|, |b|, floor), for every body.
fn close(a: &[Vec3], b: &[Vec3], floor: f64, what: &str, step: u64) {
    for (i, (x, y)) in a.iter().zip(b).enumerate() {
        let scale = x.norm().max(y.norm()).max(floor);
        assert!(
            (x - y).norm() <= 1e-9 * scale,
            "step {step}, body {i}: {what} {x} (Rapier) against {y} (core)"
        );
    }
}

/// Runs `text` on both engines for `steps` steps, comparing positions, velocities and angular
/// momenta at every step; `floor` scales of m, m/s and kg m^2/s below which differences
/// count as absolute. Returns the number of contact-steps seen.
fn agree(text: &str, steps: u64, floor: [f64; 3]) -> usize {
    let mut s = scenario(text);
    s.simulation.engine = EngineKind::Rapier;
    let mut a = Simulation::new(&s);
    s.simulation.engine = EngineKind::Core;
    let mut b = Simulation::new(&s);
    let mut contact_steps = 0;
    for _ in 0..steps {
        let (sa, sb) = (a.sample(), b.sample());
        assert_eq!(
            sa.contacts, sb.contacts,
            "step {}: contact counts differ",
            a.step
        );
        contact_steps += sa.contacts;
        a.advance().unwrap();
        b.advance().unwrap();
        let (p, q) = (&a.bodies, &b.bodies);
        close(&p.position, &q.position, floor[0], "position", a.step);
        close(&p.velocity, &q.velocity, floor[1], "velocity", a.step);
        close(
            &p.angular_momentum,
            &q.angular_momentum,
            floor[2],
            "angular momentum",
            a.step,
        );
    }
    contact_steps
}

fn header(gravity: [f64; 3], dt: f64) -> String {
    format!(
        "[simulation]\ndt = {dt}\nduration = 1.0\ngravity = [{}, {}, {}]\n{}",
        gravity[0],
        gravity[1],
        gravity[2],
        paper_materials(0.577, 0.577, 0.01)
    )
}

const FLOOR: &str = "[[walls]]\nshape = \"plane\"\npoint = [0.0, 0.0, 0.0]\nnormal = [0.0, 0.0, 1.0]\nmaterial = \"wall\"\n";

fn body(radius: f64, alpha: f64, position: [f64; 3], velocity: [f64; 3], extra: &str) -> String {
    format!(
        "[[bodies]]\nradius = {radius}\nalpha = {alpha}\nposition = {position:?}\nvelocity = {velocity:?}\n{extra}material = \"grain\"\n"
    )
}

/// Position, velocity and angular momentum scales of these cases: 1 mm, 1 mm/s and
/// m v r of a 10 mm sphere at 1 cm/s.
const SCALES: [f64; 3] = [1e-3, 1e-3, 1e-6];

/// Height of the centre of a body of replaced radius `big_r` resting on `n` spheres of
/// radius `r` on a plane at their static overlap m g cos(theta) / (n K_n).
fn resting(big_r: f64, r: f64, theta: f64, n: f64) -> f64 {
    let m = 2650.0 * 4.0 / 3.0 * std::f64::consts::PI * big_r.powi(3);
    let kn = std::f64::consts::PI * 1e8 * r / 2.0;
    r - m * 9.81 * theta.cos() / (n * kn)
}

#[test]
fn two_sphere_collision_agrees() {
    let text = format!(
        "{}{}{}",
        header([0.0, 0.0, 0.0], 1e-6),
        body(0.01, 1.0, [-0.0101, 0.0, 0.0], [0.5, 0.0, 0.0], ""),
        body(0.012, 1.0, [0.0121, 0.001, 0.0], [-0.5, 0.0, 0.0], "")
    );
    assert!(agree(&text, 3_000, SCALES) > 100);
}

#[test]
fn sphere_rolling_on_an_incline_agrees() {
    let t = 20f64.to_radians();
    let text = format!(
        "{}{}{FLOOR}",
        header([9.81 * t.sin(), 0.0, -9.81 * t.cos()], 1e-5),
        body(
            0.01,
            1.0,
            [0.0, 0.0, resting(0.01, 0.01, t, 1.0)],
            [0.0, 0.0, 0.0],
            ""
        )
    );
    assert!(agree(&text, 20_000, SCALES) > 10_000);
}

#[test]
fn clump_sliding_agrees() {
    let t = 35f64.to_radians();
    let text = format!(
        "{}{}{FLOOR}",
        header([9.81 * t.sin(), 0.0, -9.81 * t.cos()], 1e-5),
        body(
            0.01,
            2.0,
            [0.0, 0.0, resting(0.01, 0.005, t, 2.0)],
            [0.0, 0.0, 0.0],
            "axis = [1.0, 0.0, 0.0]\n"
        )
    );
    assert!(agree(&text, 20_000, SCALES) > 10_000);
}

#[test]
fn clump_tumbling_onto_a_plane_agrees() {
    let text = format!(
        "{}{}{FLOOR}",
        header([0.0, 0.0, -9.81], 1e-5),
        body(
            0.015,
            1.5,
            [0.0, 0.0, 0.03],
            [0.3, 0.1, -0.5],
            "axis = [1.0, 0.5, 2.0]\nangular_velocity = [20.0, -35.0, 10.0]\n"
        )
    );
    // About six impacts of some 25 steps each.
    let n = agree(&text, 30_000, SCALES);
    assert!(n > 100, "{n} contact-steps");
}

#[test]
fn newtons_cradle_agrees() {
    let mut text = header([0.0, 0.0, 0.0], 1e-6);
    text += &body(0.01, 1.0, [-0.0001, 0.0, 0.0], [1.0, 0.0, 0.0], "");
    for i in 1..5 {
        text += &body(0.01, 1.0, [0.02 * i as f64, 0.0, 0.0], [0.0, 0.0, 0.0], "");
    }
    assert!(agree(&text, 5_000, SCALES) > 1_000);
}

#[test]
fn sphere_against_a_box_edge_agrees() {
    let text = format!(
        "{}{}[[walls]]\nshape = \"box\"\ncenter = [0.0, 0.0, 0.0]\nhalf_extents = [0.1, 0.1, 0.1]\n\
         rotation = [0.0, 0.0, 0.3]\nmaterial = \"wall\"\n",
        header([0.0, 0.0, 0.0], 1e-6),
        body(0.01, 1.0, [0.2, 0.0, 0.115], [-0.8, 0.1, -0.1], "")
    );
    assert!(agree(&text, 150_000, SCALES) > 100);
}

#[test]
fn sphere_running_over_roughness_on_a_tilted_base_agrees() {
    // The flume's bed: a base box tilted 0.5 rad about y under a row of fixed 10 mm spheres.
    let (sin, cos) = 0.5f64.sin_cos();
    let at = |u: f64, h: f64| [u * cos + h * sin, 0.0, -u * sin + h * cos];
    // Damping ratio 0.3, so the grains keep touching the bed instead of bouncing off it.
    let mut text = format!(
        "[simulation]\ndt = 1e-5\nduration = 1.0\n{}",
        paper_materials(0.577, 0.577, 0.3)
    );
    text += &format!(
        "[[walls]]\nshape = \"box\"\ncenter = {:?}\nhalf_extents = [0.5, 0.2, 0.05]\n\
         rotation = [0.0, 0.5, 0.0]\nmaterial = \"wall\"\n",
        at(0.0, -0.05)
    );
    for i in 0..20 {
        text += &format!(
            "[[walls]]\nshape = \"sphere\"\ncenter = {:?}\nradius = 0.01\nmaterial = \"wall\"\n",
            at(-0.2 + 0.02 * i as f64, 0.01)
        );
    }
    text += &body(0.012, 1.0, at(-0.25, 0.01199), [0.0, 0.0, 0.0], "");
    text += &body(
        0.012,
        1.5,
        at(-0.3, 0.012),
        [0.0, 0.0, 0.0],
        "axis = [1.0, 0.3, 0.2]\n",
    );
    // Each impact on a roughness sphere amplifies rounding differences (the grain's path is
    // chaotic); over 15,000 steps they stay below 1e-9.
    let n = agree(&text, 15_000, SCALES);
    assert!(n > 5_000, "{n} contact-steps");
}

/// The 2000-body collapse of `tests/collapse.rs` (seed 11) in a box 1.5 m long, so that the
/// runout is the flow's and not the box's, on one engine, into `dir`.
fn collapse(engine: EngineKind, dir: &std::path::Path) {
    let mut s = scenario(&column(1.5, 1.0));
    s.simulation.engine = engine;
    let options = RunOptions {
        out_dir: Some(dir.to_path_buf()),
        ..RunOptions::default()
    };
    run(&s, "<test>", &options).unwrap();
}

#[test]
fn collapse_statistics_agree_between_engines() {
    let dir = scratch("engines");
    let (a, b) = (dir.join("rapier"), dir.join("core"));
    collapse(EngineKind::Rapier, &a);
    collapse(EngineKind::Core, &b);
    let table = Tolerances::parse(DEFAULT_TOLERANCES, "tolerances.toml").unwrap();
    let rows = compare(&a, &b, &table).unwrap();
    assert!(rows.iter().any(|r| r.quantity == "runout_m"));
    for r in &rows {
        assert!(r.agrees, "{}: {} against {}", r.quantity, r.a, r.b);
    }
}
