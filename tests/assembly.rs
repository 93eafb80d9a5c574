//! The paper's assemblies (REFERENCE.md section 2): the power law that fills the tank, the
//! count and mass poured, no overlaps, and shape replacement that keeps every mass.

use slitflow::assembly::{pour, power_law, shape, PowerLaw};
use slitflow::flume::Flume;
use slitflow::scenario::{AssemblySpec, FlumeSpec};

fn paper() -> (Flume, AssemblySpec) {
    let flume: FlumeSpec = toml::from_str("").unwrap();
    let assembly: AssemblySpec = toml::from_str("count = 60090\nmaterial = \"grain\"\n").unwrap();
    (Flume::new(&flume), assembly)
}

#[test]
fn exponent_that_fills_the_tank_is_fines_rich() {
    // REFERENCE.md section 2: 60,090 spheres of 10-30 mm fill the 0.8 x 0.6 x 0.4 m tank only
    // with n(d) ~ d^-3.5 to d^-3.9; about 305 kg at 2650 kg/m^3.
    let (flume, a) = paper();
    let law = power_law(&a, &flume).unwrap();
    assert!(
        law.exponent > 3.5 && law.exponent < 3.9,
        "exponent {}",
        law.exponent
    );
    let mass = 60090.0 * law.mean_volume() * 2650.0;
    assert!((mass - 305.0).abs() < 3.0, "total mass {mass} kg");
    // Uniform by number gives about 22,000 spheres.
    let uniform = PowerLaw {
        exponent: 0.0,
        ..law
    };
    let n = 0.6 * 0.192 / uniform.mean_volume();
    assert!((n - 22_000.0).abs() < 1500.0, "uniform by number: {n}");
}

#[test]
fn poured_tank_has_the_count_the_mass_and_no_overlap() {
    let (mut flume, mut a) = paper();
    // A slice of the paper's tank, 0.1 m wide, with the matching share of the bodies.
    let mut spec = flume.spec.clone();
    spec.width = 0.1;
    flume = Flume::new(&spec);
    a.count = 10015;
    let law = power_law(&a, &flume).unwrap();
    let bodies = pour(&flume, &a, 0, 2650.0, 3).unwrap();
    assert_eq!(bodies.len(), 10015);
    let mass: f64 = bodies.iter().map(|b| b.shape.mass()).sum();
    let expected = 10015.0 * law.mean_volume() * 2650.0;
    assert!(
        (mass / expected - 1.0).abs() < 0.03,
        "mass {mass} against {expected}"
    );
    for (i, p) in bodies.iter().enumerate() {
        let r = p.shape.replaced_radius;
        assert!(
            p.position.y - r >= flume.lateral.0 - 1e-12
                && p.position.y + r <= flume.lateral.1 + 1e-12
        );
        let bed = flume.locate(&p.position);
        assert!(
            bed.h - r >= flume.roughness_top(0) - 1e-9,
            "body {i} above the roughness"
        );
        assert!(
            bed.s - r >= -1e-9 && bed.s + r <= flume.spec.tank.length + 1e-9,
            "body {i} in the tank"
        );
    }
    // Numbered along a space-filling curve: consecutive bodies are neighbours, mostly.
    let steps: f64 = bodies
        .windows(2)
        .map(|w| (w[1].position - w[0].position).norm())
        .sum();
    let mean_step = steps / (bodies.len() - 1) as f64;
    assert!(mean_step < 0.06, "{mean_step} m from one body to the next");
    let mut order: Vec<usize> = (0..bodies.len()).collect();
    order.sort_by(|&i, &j| bodies[i].position.x.total_cmp(&bodies[j].position.x));
    for (k, &i) in order.iter().enumerate() {
        for &j in &order[k + 1..] {
            if bodies[j].position.x - bodies[i].position.x > 0.03 {
                break;
            }
            let reach = bodies[i].shape.replaced_radius + bodies[j].shape.replaced_radius;
            assert!(
                (bodies[i].position - bodies[j].position).norm() >= reach - 1e-12,
                "{i} and {j} overlap"
            );
        }
    }
}

#[test]
fn shape_replacement_keeps_every_mass_and_shares_the_mixture_in_thirds() {
    let (mut flume, mut a) = paper();
    let mut spec = flume.spec.clone();
    spec.width = 0.05;
    flume = Flume::new(&spec);
    a.count = 5007;
    let spheres = pour(&flume, &a, 0, 2650.0, 9).unwrap();
    for alphas in [vec![1.5], vec![2.0], vec![1.0, 1.5, 2.0]] {
        let mut clumps = spheres.clone();
        shape(&mut clumps, &alphas, 9);
        for (s, c) in spheres.iter().zip(&clumps) {
            assert_eq!(s.position, c.position, "replaced in place");
            assert!(
                (s.shape.mass() / c.shape.mass() - 1.0).abs() < 1e-12,
                "mass kept"
            );
        }
        for &alpha in &alphas {
            let n = clumps.iter().filter(|c| c.shape.alpha == alpha).count();
            assert!(
                n.abs_diff(5007 / alphas.len()) <= 1,
                "alpha {alpha}: {n} bodies"
            );
        }
    }
}
