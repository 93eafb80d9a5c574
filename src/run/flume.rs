//! A flume run (REFERENCE.md sections 2-4): the settled tank (read from its file, or poured
//! and settled now and written there), then the release: the gate goes, the flow runs down to
//! the dam and the run ends at rest or at the scenario's duration.

use super::time_loop::{self, Plan, Rest};
use super::{
    announce, checked, restore, resumed_layout, Context, FlumeEnd, RunOptions, RunOutcome,
};
use crate::assembly::{self, pour, shape, SettledTank};
use crate::body::BodyTemplate;
use crate::checkpoint::Stage;
use crate::error::Error;
use crate::flume::Flume;
use crate::material::MaterialTable;
use crate::math::Vec3;
use crate::measure::deposit::{self, Grains, Profile};
use crate::measure::{FlumeMonitor, RestDetector};
use crate::output::Provenance;
use crate::record::Scene;
use crate::scenario::{AssemblySpec, ColumnSpec, FlumeSpec, Scenario, WallSpec};
use crate::simulation::Simulation;
use std::borrow::Cow;
use std::path::{Path, PathBuf};

/// What a flume run is built from.
pub struct Layout {
    /// The bodies.
    pub templates: Vec<BodyTemplate>,
    /// The scenario's walls, then the flume's.
    pub walls: Vec<WallSpec>,
    /// Indices of the dam posts among the walls.
    pub posts: Vec<usize>,
}

/// The bodies and walls of a flume scenario. With a settled `tank` (or without an
/// `[assembly]`) the gate goes at `flume.tank.gate_removed_at`; without one, the assembly is
/// poured into the tank and the gate stays.
pub fn layout(scenario: &Scenario, tank: Option<&SettledTank>) -> Result<Layout, Error> {
    let spec = spec_of(scenario);
    let flume = Flume::new(&spec);
    let materials = MaterialTable::from_scenario(scenario);
    let mut templates = assembly::templates(scenario, &materials);
    let pouring = tank.is_none() && scenario.assembly.is_some();
    if let Some(t) = tank {
        templates.extend(t.templates(&materials, &flume.point(0.0, 0.0, 0.0)));
    } else if let Some(a) = &scenario.assembly {
        let material = materials.id(&a.material);
        let density = materials.get(material).density;
        let poured = pour(&flume, a, material, density, scenario.simulation.seed)
            .map_err(|e| Error::Usage(format!("assembly: {e}")))?;
        templates.extend(poured);
    }
    let built = flume.walls((!pouring).then_some(spec.tank.gate_removed_at));
    let offset = scenario.walls.len();
    let mut walls = scenario.walls.clone();
    walls.extend(built.specs);
    Ok(Layout {
        templates,
        walls,
        posts: built.posts.iter().map(|p| p + offset).collect(),
    })
}

/// The flume of a flume or column scenario (an assembly comes with one: validated).
fn spec_of(scenario: &Scenario) -> Cow<'_, FlumeSpec> {
    scenario.flume_spec().expect("a flume or column scenario")
}

/// What settling watches: E_k,c / E_p, the kinetic energy of the motion of the spheres'
/// centres ([`crate::body::BodySet::centre_kinetic_energy`], J) over the potential energy of
/// `sample` (paper Eq. 8, J). Not E_k (paper Eq. 9): the model has no twisting or rolling
/// resistance, so a sphere spinning about the normal of its only frictional contact keeps its
/// spin for ever and held a quick column's tank above the threshold with everything else
/// still.
fn settled_ratio(sim: &Simulation, sample: &crate::energy::EnergySample) -> f64 {
    sim.bodies
        .centre_kinetic_energy(&sim.spheres, &sim.gravity, sim.dt)
        / sample.potential
}

/// Pours the scenario's assembly into the tank and settles it with the gate closed, until
/// E_k,c / E_p ([`settled_ratio`]) stays below `assembly.settle.threshold` for
/// `assembly.settle.hold`. Clumps are made as the paper made them (REFERENCE.md section 2):
/// the spheres settle first, then each is replaced in place by its clump and the tank
/// settles again. With an output folder in `options`, each phase writes checkpoints there
/// like a run, and a settling checkpoint in `options.resume` continues its phase.
pub fn settle(
    scenario: &Scenario,
    source: &str,
    options: &RunOptions,
) -> Result<SettledTank, Error> {
    let a = scenario
        .assembly
        .as_ref()
        .ok_or_else(|| Error::Usage(format!("{source}: has no [assembly] to settle")))?;
    // Settling prints no profile, so it keeps no watch on the host.
    let cx = Context {
        scenario,
        source,
        options,
        host: None,
    };
    let Layout {
        mut templates,
        walls,
        ..
    } = layout(scenario, None)?;
    let own = templates.len() - assembly::modelled_count(a, &Flume::new(&spec_of(scenario)));
    let phases = if a.alphas.iter().all(|&x| x == 1.0) {
        1
    } else {
        2
    };
    let dt = scenario.simulation.dt;
    let resume = options.resume.as_ref().and_then(|c| match c.stage {
        Stage::Settling { phase, time_before } => Some((c, phase, time_before)),
        Stage::Run => None,
    });
    let (first, mut time) = resume.map_or((0, 0.0), |(_, p, t)| (p, t));
    if let Some((c, ..)) = resume {
        templates.clone_from(&c.origin.templates);
    }
    for phase in first..phases {
        let resumed = resume.filter(|r| r.1 == phase).map(|r| r.0);
        if phase == 1 && resumed.is_none() {
            shape(&mut templates[own..], &a.alphas, scenario.simulation.seed);
        }
        let mut sim = Simulation::with_layout(scenario, templates.clone(), walls.clone());
        let contact = checked(&mut sim, scenario, source)?;
        announce(&sim, &contact);
        let built = Layout {
            templates: templates.clone(),
            walls: walls.clone(),
            posts: Vec::new(),
        };
        let stage = Stage::Settling {
            phase,
            time_before: time,
        };
        let mut writer = cx.checkpoints(stage, &built, None);
        let series = restore(&mut sim, resumed);
        eprintln!(
            "slitflow: settling {}{} in the tank, gate closed",
            if a.name.is_empty() {
                "the assembly"
            } else {
                &a.name
            },
            match (phases, phase) {
                (1, _) => "",
                (_, 0) => " as spheres first",
                _ => " with its clumps in place of the spheres",
            }
        );
        let ratio =
            |sim: &Simulation, r: &crate::energy::EnergySample, _: f64| settled_ratio(sim, r);
        let end = time_loop::run(
            &mut sim,
            Plan {
                steps: (a.settle.max_time / dt).round() as u64,
                every: ((scenario.output.interval / dt).round() as u64).max(1),
                progress: options.progress,
                watch_host: false,
                line_every: time_loop::LINE_EVERY,
                rest: Some(Rest {
                    detector: resumed
                        .and_then(|c| c.rest.clone())
                        .unwrap_or_else(|| RestDetector::new(a.settle.threshold, a.settle.hold)),
                    ratio: &ratio,
                }),
                monitor: None,
                recorder: None,
                checkpoint: writer.as_mut(),
                stop: options.stop.as_deref(),
                series,
            },
        );
        if let Some(e) = end.failure {
            return Err(e);
        }
        let last = end
            .series
            .rows
            .last()
            .expect("the loop samples the final state");
        if !end.at_rest {
            return Err(Error::Settle(format!(
                "the tank did not settle within assembly.settle.max_time = {} s: E_k,c / E_p = \
                 {:.2e} at the end, above assembly.settle.threshold = {}",
                a.settle.max_time,
                settled_ratio(&sim, last),
                a.settle.threshold
            )));
        }
        time += sim.time();
        let (bodies, spheres) = (sim.scenario_bodies(), sim.scenario_spheres());
        for (t, i) in templates.iter_mut().zip(0..) {
            t.position = bodies.position[i];
            t.velocity = Vec3::zeros();
            t.angular_velocity = Vec3::zeros();
        }
        if phase + 1 == phases {
            let materials = MaterialTable::from_scenario(scenario);
            let provenance = Provenance::new(scenario, source, &options.overrides);
            return Ok(SettledTank::new(
                &provenance,
                (&templates[own..], own),
                &bodies,
                &spheres,
                &materials,
                &Flume::new(&spec_of(scenario)).point(0.0, 0.0, 0.0),
                time,
            ));
        }
    }
    unreachable!("the last phase returns")
}

/// The file of the settled tank of `assembly`: `assembly.settled` taken relative to
/// `base_dir` (the scenario file's folder); `None` when not given.
pub fn settled_path(assembly: &AssemblySpec, base_dir: &Path) -> Option<PathBuf> {
    assembly.settled.as_ref().map(|p| base_dir.join(p))
}

/// The settled tank of the scenario's assembly: read from `assembly.settled` when that file
/// exists, else settled now (and written there when a path is given).
fn settled_tank(cx: &Context) -> Result<SettledTank, Error> {
    let a = cx
        .scenario
        .assembly
        .as_ref()
        .expect("called with an assembly");
    let path = settled_path(a, &cx.options.base_dir);
    if let Some(p) = path.as_ref().filter(|p| p.exists()) {
        eprintln!("slitflow: settled tank from {}", p.display());
        return SettledTank::read(p, cx.scenario);
    }
    let tank = settle(cx.scenario, cx.source, cx.options)?;
    if let Some(p) = &path {
        tank.write(p)?;
        eprintln!("slitflow: wrote the settled tank to {}", p.display());
    }
    Ok(tank)
}

/// Releases the flow and runs it to rest (or the scenario's duration), measuring it.
pub(super) fn run(cx: &Context) -> Result<RunOutcome, Error> {
    let scenario = cx.scenario;
    let spec = spec_of(scenario);
    let built = match cx.resumed_run() {
        Some(c) => resumed_layout(c)?,
        None => {
            let tank = match &scenario.assembly {
                Some(_) => Some(settled_tank(cx)?),
                None => None,
            };
            layout(scenario, tank.as_ref())?
        }
    };
    let radius = built
        .templates
        .iter()
        .map(|t| t.shape.replaced_radius)
        .collect();
    let mut sim = Simulation::with_layout(scenario, built.templates.clone(), built.walls.clone());
    let contact = checked(&mut sim, scenario, cx.source)?;
    announce(&sim, &contact);
    let posts = &built.posts;
    let diameters = sim
        .spheres
        .radius
        .iter()
        .fold((f64::INFINITY, 0.0_f64), |(lo, hi), &r| {
            (lo.min(2.0 * r), hi.max(2.0 * r))
        });
    let gravity = Vec3::from(scenario.simulation.gravity).norm();
    let flume = Flume::new(&spec);
    let resume = cx.resumed_run();
    let mut monitor = match resume {
        Some(c) => c.monitor.clone(),
        None => scenario
            .column
            .is_none()
            .then(|| FlumeMonitor::new(flume.clone(), radius, diameters, gravity, posts.clone())),
    };
    let d_max = scenario
        .assembly
        .as_ref()
        .map_or(diameters.1, |a| a.diameter[1]);
    let settled_height = match resume {
        Some(c) => c.origin.settled_height,
        None => scenario
            .column
            .as_ref()
            .map(|c| column_height(c, &flume, &sim, d_max)),
    };
    let mut writer = cx.checkpoints(Stage::Run, &built, settled_height);
    let series = restore(&mut sim, resume);
    let time_unit = match (settled_height, &monitor) {
        (Some(h), _) => (h / gravity).sqrt(),
        (None, m) => m.as_ref().expect("a flume run has a monitor").time_unit(),
    };
    let mut recorder = cx.recorder(
        &sim,
        &Scene {
            posts,
            time_unit: Some(time_unit),
        },
    )?;
    let dt = scenario.simulation.dt;
    let ratio = |_: &Simulation, r: &crate::energy::EnergySample, e0: f64| r.kinetic / e0;
    let mut plan = super::plan(scenario, cx.options);
    plan.rest = Some(Rest {
        detector: resume
            .and_then(|c| c.rest.clone())
            .unwrap_or_else(|| RestDetector::new(spec.rest.threshold, spec.rest.hold)),
        ratio: &ratio,
    });
    let every = ((spec.measure.interval / dt).round() as u64).max(1);
    plan.monitor = monitor.as_mut().map(|m| (m, every));
    plan.recorder = recorder.as_mut();
    plan.checkpoint = writer.as_mut();
    plan.series = series;
    let end = time_loop::run(&mut sim, plan);
    let stop_reason = if end.at_rest { "at_rest" } else { "max_time" };
    let mass = sim.scenario_bodies().mass.clone();
    let measured = FlumeEnd {
        stop_reason,
        flume: monitor.as_ref().map(|m| (m.results(&end.series, &mass), m)),
        column: scenario.column.as_ref().zip(settled_height).map(|(c, h)| {
            let frame = ColumnFrame::of(&flume, &sim);
            deposit::measure(
                c,
                (d_max, h),
                gravity,
                &frame.grains(),
                (&frame.body_x, &mass),
            )
        }),
    };
    cx.finish(sim, &contact, (end, recorder), Some(measured))
}

/// The sphere centres of a column run (x from the back wall, y from the side wall at
/// y_min, z above the bed) and radii, and the bodies' centres along x, m.
struct ColumnFrame {
    x: Vec<f64>,
    y: Vec<f64>,
    z: Vec<f64>,
    r: Vec<f64>,
    body_x: Vec<f64>,
}

impl ColumnFrame {
    fn of(flume: &Flume, sim: &Simulation) -> Self {
        let origin = flume.point(0.0, flume.roughness_top(0), 0.0);
        let spheres = sim.scenario_spheres();
        let p = &spheres.position;
        Self {
            x: p.iter().map(|p| p.x - origin.x).collect(),
            y: p.iter().map(|p| p.y - flume.lateral.0).collect(),
            z: p.iter().map(|p| p.z - origin.z).collect(),
            r: spheres.radius.clone(),
            body_x: sim
                .scenario_bodies()
                .position
                .iter()
                .map(|p| p.x - origin.x)
                .collect(),
        }
    }

    fn grains(&self) -> Grains<'_> {
        Grains {
            x: &self.x,
            y: &self.y,
            z: &self.z,
            r: &self.r,
        }
    }
}

/// The height H_i of the settled column before the release, m: the median surface height
/// over the column's length (a column of clumps settles lower than its container: a clump
/// of alpha 2 keeps its sphere's mass in a quarter of its volume).
fn column_height(column: &ColumnSpec, flume: &Flume, sim: &Simulation, d_max: f64) -> f64 {
    let frame = ColumnFrame::of(flume, sim);
    let bin = column.deposit.bin.unwrap_or(d_max);
    let profile = Profile::of(&frame.grains(), bin, column.width);
    let mut inside: Vec<f64> = profile
        .x
        .iter()
        .zip(&profile.height)
        .filter(|(&x, _)| x < column.length)
        .map(|(_, &h)| h)
        .collect();
    inside.sort_by(f64::total_cmp);
    inside
        .get(inside.len() / 2)
        .copied()
        .unwrap_or(column.height)
}
