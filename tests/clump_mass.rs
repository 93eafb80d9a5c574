//! Clump mass and inertia (engine issue, test 6): Rapier's density-based mass properties of
//! the two-ball compound against REFERENCE.md section 2, and the clump's mass against the
//! mass of the sphere it replaces.

use crate::common::{rel, single_body};
use slitflow::body::ClumpGeometry;
use slitflow::simulation::Simulation;
use std::f64::consts::PI;

fn check(alpha: f64, density: f64) {
    let big_r = 0.012;
    let s = single_body(&format!(
        "radius = {big_r}\nalpha = {alpha}\naxis = [0.3, -0.4, 0.8]\nposition = [0.0, 0.0, 0.0]"
    ));
    let sim = Simulation::new(&s);
    let g = ClumpGeometry {
        replaced_radius: big_r,
        alpha,
        bulk_density: 2650.0,
    };
    assert!(
        rel(g.sphere_density(), density) < 1e-3,
        "sphere density {}",
        g.sphere_density()
    );

    let replaced = 2650.0 * 4.0 / 3.0 * PI * big_r.powi(3);
    let r = big_r / alpha;
    // Paper Table 1 rounds the constituent density; the exact value is rho_1 alpha^3 / 2.
    let m_s = 2650.0 * alpha.powi(3) / 2.0 * 4.0 / 3.0 * PI * r.powi(3);
    let half = r * (alpha - 1.0);
    let axial = 2.0 * 0.4 * m_s * r * r;
    let across = 2.0 * (0.4 * m_s * r * r + m_s * half * half);

    let rapier_mass = sim.bodies.mass[0];
    assert!(
        rel(rapier_mass, 2.0 * m_s) < 1e-12,
        "Rapier mass {rapier_mass} kg"
    );
    assert!(
        rel(rapier_mass, replaced) < 1e-12,
        "mass {rapier_mass} against {replaced}"
    );
    assert!(rel(g.mass(), rapier_mass) < 1e-12);

    let mut moments: Vec<f64> = sim.bodies.inertia[0].iter().copied().collect();
    moments.sort_by(f64::total_cmp);
    assert!(
        rel(moments[0], axial) < 1e-9,
        "axial moment {} against {axial}",
        moments[0]
    );
    assert!(
        rel(moments[1], across) < 1e-9,
        "moment {} against {across}",
        moments[1]
    );
    assert!(
        rel(moments[2], across) < 1e-9,
        "moment {} against {across}",
        moments[2]
    );
    let (ga, gc) = g.principal_inertia();
    assert!(rel(ga, axial) < 1e-12 && rel(gc, across) < 1e-12);

    // The two spheres lie on the requested axis, s = 2 r (alpha - 1) apart, and never touch
    // each other.
    let p = &sim.spheres.position;
    let axis = slitflow::math::Vec3::new(0.3, -0.4, 0.8).normalize();
    assert!(rel((p[0] - p[1]).norm(), 2.0 * r * (alpha - 1.0)) < 1e-12);
    assert!((p[0] - p[1]).normalize().cross(&axis).norm() < 1e-12);
    assert_eq!(sim.spheres.len(), 2);
}

#[test]
fn clump_of_alpha_1_5_matches_the_formulas() {
    check(1.5, 4472.0);
}

#[test]
fn clump_of_alpha_2_matches_the_formulas() {
    check(2.0, 10600.0);
}

#[test]
fn spheres_of_one_clump_never_make_a_contact() {
    let s = single_body("radius = 0.01\nalpha = 1.5\nposition = [0.0, 0.0, 0.0]");
    let mut sim = Simulation::new(&s);
    let r = sim.sample();
    assert_eq!(r.contacts, 0);
    assert_eq!(sim.sphere_contacts.len(), 0);
}
