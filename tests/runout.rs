//! The runout of a deposit: the leading edge along +x of the body at which the mass ahead
//! reaches the fraction, a clump's edge being the far side of its leading sphere.

use crate::common::{paper_materials, scenario};
use slitflow::measure::runout::runout;
use slitflow::simulation::Simulation;

#[test]
fn runout_is_the_leading_edge_at_the_mass_fraction() {
    let mut text = format!(
        "[simulation]\ndt = 1e-5\nduration = 0.1\n{}",
        paper_materials(0.5, 0.5, 0.01)
    );
    for x in [0.0, 0.5, 1.0] {
        text += &format!(
            "[[bodies]]\nradius = 0.01\nposition = [{x}, 0.0, 0.0]\nmaterial = \"grain\"\n"
        );
    }
    let sim = Simulation::new(&scenario(&text));
    assert!((runout(&sim.bodies, &sim.spheres, 0.005) - 1.01).abs() < 1e-12);
    assert!((runout(&sim.bodies, &sim.spheres, 0.5) - 0.51).abs() < 1e-12);
    // A clump of alpha 2 along x replacing a sphere of 10 mm reaches as far as that sphere;
    // turned across x it reaches half as far.
    text += "[[bodies]]\nradius = 0.01\nalpha = 2.0\nposition = [2.0, 0.0, 0.0]\naxis = [1.0, 0.0, 0.0]\nmaterial = \"grain\"\n";
    let sim = Simulation::new(&scenario(&text));
    assert!((runout(&sim.bodies, &sim.spheres, 0.005) - 2.01).abs() < 1e-12);
    let across = text.replace("axis = [1.0, 0.0, 0.0]", "axis = [0.0, 1.0, 0.0]");
    let sim = Simulation::new(&scenario(&across));
    assert!((runout(&sim.bodies, &sim.spheres, 0.005) - 2.005).abs() < 1e-12);
}
