//! Torque-free rotation of a clump spinning off its principal axes (engine issue, test 3):
//! kinetic energy and angular momentum conserved to 1e-6 over 1e5 steps, while the angular
//! velocity itself wanders (the body tumbles); and a single sphere left unturned
//! (`simulation.sphere_orientation = false`) moves as one turned.

use crate::common::{rel, single_body};
use slitflow::body::BodySet;
use slitflow::math::Vec3;
use slitflow::scenario::{parse_str, COLUMN_COLLAPSE};
use slitflow::simulation::Simulation;

/// Angular momentum from the angular velocity and orientation alone: L = R I R^T omega.
fn momentum(b: &BodySet) -> Vec3 {
    let q = b.orientation[0];
    q * (q.inverse() * b.angular_velocity[0]).component_mul(&b.inertia[0])
}

/// Rotational kinetic energy 0.5 omega . I omega, J.
fn energy(b: &BodySet) -> f64 {
    let w = b.orientation[0].inverse() * b.angular_velocity[0];
    0.5 * w.dot(&w.component_mul(&b.inertia[0]))
}

#[test]
fn torque_free_clump_keeps_energy_and_angular_momentum() {
    let s = single_body(
        "radius = 0.015\nalpha = 1.5\naxis = [1.0, 2.0, 0.5]\nposition = [0.0, 0.0, 0.0]\n\
         angular_velocity = [53.2, 17.0, 8.7]",
    );
    let mut sim = Simulation::new(&s);
    let (l0, e0, w0) = (
        momentum(&sim.bodies),
        energy(&sim.bodies),
        sim.bodies.angular_velocity[0],
    );
    let mut wander: f64 = 0.0;
    for _ in 0..100_000 {
        sim.advance().expect("stable");
        let b = &sim.bodies;
        let (l, e) = (momentum(b), energy(b));
        assert!(
            (l - l0).norm() / l0.norm() < 1e-6,
            "angular momentum {l} against {l0}"
        );
        assert!(rel(e, e0) < 1e-6, "kinetic energy {e} J against {e0} J");
        wander = wander.max(b.angular_velocity[0].angle(&w0));
    }
    assert!(
        wander > 0.3,
        "the angular velocity turned by at most {wander} rad: the clump did not tumble"
    );
}

/// `simulation.sphere_orientation = false` leaves each single sphere's orientation as it was
/// placed and changes no bit of any motion (a centred sphere with equal moments spins as
/// omega = L / I whatever its orientation, paper Eq. 2), nor the orientation of a clump.
#[test]
fn spheres_left_unturned_move_to_the_same_bits() {
    let text = format!("{COLUMN_COLLAPSE}\n[detection]\nrenumber_interval = 0.0\n");
    let turned = parse_str(&text, "<test>").unwrap();
    let mut unturned = turned.clone();
    unturned.simulation.sphere_orientation = false;
    let after = |s| {
        let mut sim = Simulation::new(s);
        let placed = sim.bodies.orientation.clone();
        for _ in 0..15_000 {
            sim.advance().expect("stable");
        }
        (sim, placed)
    };
    let ((a, placed), (b, placed_b)) = (after(&turned), after(&unturned));
    assert_eq!(placed, placed_b);
    let (x, y) = (&a.bodies, &b.bodies);
    assert_eq!(x.position, y.position, "positions differ");
    assert_eq!(x.velocity, y.velocity, "velocities differ");
    assert_eq!(
        x.angular_momentum, y.angular_momentum,
        "angular momenta differ"
    );
    assert_eq!(
        x.angular_velocity, y.angular_velocity,
        "angular velocities differ"
    );
    let mut spheres_per_body = vec![0; x.len()];
    a.spheres
        .body
        .iter()
        .for_each(|&i| spheres_per_body[i as usize] += 1);
    let (mut spheres, mut turned_spheres) = (0, 0);
    for (i, &n) in spheres_per_body.iter().enumerate() {
        if n == 1 {
            spheres += 1;
            assert_eq!(y.orientation[i], placed[i], "sphere {i} turned");
            turned_spheres += usize::from(x.orientation[i].angle_to(&placed[i]) > 1e-3);
        } else {
            assert_eq!(
                x.orientation[i], y.orientation[i],
                "clump {i} turned otherwise"
            );
        }
    }
    assert!(
        spheres > 50 && spheres < x.len(),
        "{spheres} spheres of {}",
        x.len()
    );
    assert!(
        turned_spheres > spheres / 10,
        "only {turned_spheres} of {spheres} spheres turned with their orientation followed"
    );
}

/// What settling watches of a clump (`BodySet::centre_kinetic_energy`): nothing of a spin
/// about its axis, which moves neither sphere's centre, and 0.5 m w^2 d^2 of a spin about a
/// perpendicular axis, with each sphere's centre d = r (alpha - 1) = 0.005 m from the
/// clump's (alpha = 2, R = 0.01 m).
#[test]
fn a_clump_spinning_about_its_axis_moves_no_sphere_centre() {
    let centre = |w: &str| {
        let s = single_body(&format!(
            "radius = 0.01\nalpha = 2.0\naxis = [1.0, 0.0, 0.0]\nposition = [0.0, 0.0, 0.0]\n\
             angular_velocity = {w}"
        ));
        let sim = Simulation::new(&s);
        let b = &sim.bodies;
        (
            b.centre_kinetic_energy(&sim.spheres, &sim.gravity, sim.dt),
            energy(b),
            b.mass[0],
        )
    };
    let (about_axis, spin, _) = centre("[30.0, 0.0, 0.0]");
    assert!(
        spin > 0.0 && about_axis < 1e-12 * spin,
        "E_k,c {about_axis} J"
    );
    let (across, _, m) = centre("[0.0, 0.0, 30.0]");
    let exact = 0.5 * m * (30.0f64 * 0.005).powi(2);
    assert!(
        rel(across, exact) < 1e-9,
        "E_k,c {across} J, 0.5 m (w d)^2 = {exact} J"
    );
}
