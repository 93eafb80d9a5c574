//! How the particles of a frame are coloured: by portion P1-P5 once a flume run has cut them
//! (REFERENCE.md section 4), else by speed on a fixed scale.

use crate::simulation::Simulation;
use rerun::Color;

/// The colour of each portion, P1 (the front) to P5 (the tail).
const PORTION_COLOURS: [[u8; 3]; 5] = [
    [228, 26, 28],
    [255, 127, 0],
    [77, 175, 74],
    [55, 126, 184],
    [152, 78, 163],
];

/// Stops of the speed scale, slow to fast (viridis).
const SPEED_STOPS: [[u8; 3]; 5] = [
    [68, 1, 84],
    [59, 82, 139],
    [33, 145, 140],
    [94, 201, 98],
    [253, 231, 37],
];

/// Which scheme the last frame used.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Scheme {
    Speed,
    Portion,
}

/// The colouring of a run's frames.
#[derive(Debug, Clone)]
pub struct Colouring {
    /// Speed shown at the top of the scale, m/s: sqrt(2 g dz), dz the height from the
    /// lowest sphere or wall to the highest sphere at the start (the free-fall speed over the
    /// scene).
    top_speed: f64,
    last: Option<Scheme>,
}

impl Colouring {
    /// The colouring for the scene of `sim` at its start.
    pub fn for_scene(sim: &Simulation) -> Self {
        let z = sim.spheres.position.iter().map(|p| p.z);
        let top = z.clone().fold(f64::NEG_INFINITY, f64::max);
        let bottom = sim
            .walls
            .iter()
            .filter_map(|w| w.bounds().map(|(lo, _)| lo.z))
            .chain(z)
            .fold(f64::INFINITY, f64::min);
        let drop = if top > bottom { top - bottom } else { 1.0 };
        Self {
            top_speed: (2.0 * sim.gravity.norm().max(1.0) * drop).sqrt(),
            last: None,
        }
    }

    /// The colour of every sphere of `sim`, and the legend when the scheme changed.
    pub fn colours(
        &mut self,
        sim: &Simulation,
        portions: Option<&[u8]>,
    ) -> (Vec<Color>, Option<String>) {
        let (spheres, bodies) = (sim.scenario_spheres(), sim.scenario_bodies());
        let body = &spheres.body;
        let (scheme, colours): (Scheme, Vec<Color>) = match portions {
            Some(p) => (
                Scheme::Portion,
                body.iter()
                    .map(|&b| match p[b as usize] {
                        k @ 1..=5 => rgb(PORTION_COLOURS[k as usize - 1]),
                        _ => Color::from_rgb(128, 128, 128),
                    })
                    .collect(),
            ),
            None => (
                Scheme::Speed,
                body.iter()
                    .map(|&b| speed_colour(bodies.velocity[b as usize].norm() / self.top_speed))
                    .collect(),
            ),
        };
        let legend = (self.last != Some(scheme)).then(|| self.legend(scheme));
        self.last = Some(scheme);
        (colours, legend)
    }

    fn legend(&self, scheme: Scheme) -> String {
        match scheme {
            Scheme::Speed => format!(
                "**Colour: speed**, 0 m/s (violet) to {:.2} m/s and above (yellow), \
                 through blue, teal and green.",
                self.top_speed
            ),
            Scheme::Portion => {
                "**Colour: portion** at [t] = the flume's `measure.portions_t_star`: \
                 P1 (the front) red, P2 orange, P3 green, P4 blue, P5 (the tail) purple."
                    .to_owned()
            }
        }
    }
}

fn rgb(c: [u8; 3]) -> Color {
    Color::from_rgb(c[0], c[1], c[2])
}

/// The colour of speed fraction `f` of the scale top (clamped to [0, 1]), linear between
/// the stops.
fn speed_colour(f: f64) -> Color {
    let x = f.clamp(0.0, 1.0) * (SPEED_STOPS.len() - 1) as f64;
    let i = (x.floor() as usize).min(SPEED_STOPS.len() - 2);
    let w = x - i as f64;
    let (a, b) = (SPEED_STOPS[i], SPEED_STOPS[i + 1]);
    let mix = |k: usize| (a[k] as f64 + w * (b[k] as f64 - a[k] as f64)).round() as u8;
    Color::from_rgb(mix(0), mix(1), mix(2))
}
