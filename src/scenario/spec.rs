//! The typed scenario. Units: m, s, kg, Pa, rad.

use super::column::ColumnSpec;
use super::flume::{AssemblySpec, FlumeSpec};
use serde::{Deserialize, Serialize};
use std::borrow::Cow;

/// A whole run: time stepping, materials and their pair coefficients, bodies, static geometry
/// and outputs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Time stepping, gravity and the random seed.
    pub simulation: SimulationSpec,
    /// Candidate-pair search.
    #[serde(default)]
    pub detection: DetectionSpec,
    /// Energy bookkeeping (paper Eq. 8-12).
    #[serde(default)]
    pub energy: EnergySpec,
    /// Time series and summaries.
    #[serde(default)]
    pub output: OutputSpec,
    /// Limits past which a run is unstable and stops.
    #[serde(default)]
    pub guards: GuardSpec,
    /// Materials, referenced by name from bodies and walls.
    pub materials: Vec<MaterialSpec>,
    /// Pair coefficients (friction, damping) for every pair of materials that can touch.
    #[serde(default)]
    pub interactions: Vec<InteractionSpec>,
    /// Bodies placed one by one.
    #[serde(default)]
    pub bodies: Vec<BodySpec>,
    /// Bodies placed on a lattice with seeded random sizes, shapes and jitter.
    #[serde(default)]
    pub lattices: Vec<LatticeSpec>,
    /// Static geometry: planes, boxes and fixed spheres.
    #[serde(default)]
    pub walls: Vec<WallSpec>,
    /// The paper's flume, built as walls beside `walls` (REFERENCE.md section 3).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub flume: Option<FlumeSpec>,
    /// A column collapse (the paper's calibration): the assembly poured as a column behind
    /// a gate on a level bed, released at once (REFERENCE.md section 5).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub column: Option<ColumnSpec>,
    /// A granular assembly poured into the flume's tank or the column, settled, then
    /// released (REFERENCE.md section 2).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub assembly: Option<AssemblySpec>,
}

impl Scenario {
    /// The flume the run is built on: the `[flume]`, or the level flume of a `[column]`.
    pub fn flume_spec(&self) -> Option<Cow<'_, FlumeSpec>> {
        match (&self.flume, &self.column) {
            (Some(f), _) => Some(Cow::Borrowed(f)),
            (None, Some(c)) => Some(Cow::Owned(c.flume())),
            (None, None) => None,
        }
    }
}

/// Time stepping.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SimulationSpec {
    /// Time step, s (paper Table 1: 1e-5).
    pub dt: f64,
    /// Simulated time to run, s.
    pub duration: f64,
    /// Gravitational acceleration, m/s^2 (paper Table 1: 9.81).
    #[serde(default = "default_gravity")]
    pub gravity: [f64; 3],
    /// Seed of every random choice of the run (lattice sizes, shapes, jitter, orientations).
    #[serde(default)]
    pub seed: u64,
    /// Largest accepted dt / t_c, t_c the shortest contact duration of the run (1 / 5 by
    /// default).
    #[serde(default = "default_max_dt_over_tc")]
    pub max_dt_over_tc: f64,
    /// Run even when dt / t_c exceeds `max_dt_over_tc`.
    #[serde(default)]
    pub allow_large_dt: bool,
    /// The engine: `rapier` (Rapier bodies, parry BVH search) or `core` (slitflow's own
    /// mass properties and cell grid, no Rapier or parry). Both share the contact law, the
    /// integrator and the measurements.
    #[serde(default)]
    pub engine: EngineKind,
    /// Follow the orientation of every single-sphere body (true, the default). A sphere at
    /// its centre of mass with equal principal moments touches, moves and spins the same
    /// whatever its orientation (paper Eq. 2: omega = L / I), so with false its orientation
    /// stays as it was placed, as in LAMMPS's `atom_style sphere`, which keeps none, and a
    /// step over spheres costs less (`bench/HISTORY.md`); `bodies.csv` then writes the
    /// placed orientation. Clumps always turn.
    #[serde(default = "yes")]
    pub sphere_orientation: bool,
}

/// Which engine runs a scenario.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "lowercase")]
pub enum EngineKind {
    /// Rapier bodies and colliders as the model of record, parry's BVH for the search.
    #[default]
    Rapier,
    /// slitflow's own flat arrays, mass properties and uniform cell grid.
    Core,
}

/// Candidate-pair search (parry BVH with a Verlet skin).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DetectionSpec {
    /// Skin, m: pairs closer than the sum of their radii plus the skin are candidates; the list
    /// is rebuilt when the spheres' moves may have closed a gap of a whole skin: a sphere gone
    /// a skin, or two gone farther apart than a skin (`src/detection/moves.rs`).
    #[serde(default = "default_skin")]
    pub skin: f64,
    /// Simulated time between two renumberings of the bodies along the Morton curve of where
    /// they are, s (the lists are rebuilt then; 0: never). Only the order of the sums
    /// changes: outputs are in the scenario's numbering.
    #[serde(default = "default_renumber_interval")]
    pub renumber_interval: f64,
    /// When the lists are stale because at most one sphere in eight has gone more than a
    /// quarter of the skin since it was last searched, search only those spheres again and
    /// keep the rest of the lists (`src/detection/movers.rs`); false: rebuild them whole.
    /// Either way the lists hold every contact, and the motion is the same to the bit.
    #[serde(default = "yes")]
    pub partial_rebuilds: bool,
}

impl Default for DetectionSpec {
    fn default() -> Self {
        Self {
            skin: default_skin(),
            renumber_interval: default_renumber_interval(),
            partial_rebuilds: yes(),
        }
    }
}

/// Energy bookkeeping.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EnergySpec {
    /// Height of the zero of potential energy, m, measured against gravity (paper Eq. 8: the
    /// outflow plain).
    #[serde(default)]
    pub datum: f64,
}

impl Default for EnergySpec {
    fn default() -> Self {
        Self { datum: 0.0 }
    }
}

/// Outputs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OutputSpec {
    /// Simulated time between two rows of the time series, s.
    #[serde(default = "default_output_interval")]
    pub interval: f64,
    /// The summary's `runout_m` is the leading edge along +x of the body at which the mass
    /// ahead reaches this fraction of the total.
    #[serde(default = "default_runout_fraction")]
    pub runout_mass_fraction: f64,
    /// Simulated time between two frames of the recording (`recording.rrd`), s.
    #[serde(default = "default_record_interval")]
    pub record_interval: f64,
    /// Simulated time between two checkpoints, s; none when absent (see `crate::checkpoint`).
    #[serde(default)]
    pub checkpoint_interval: Option<f64>,
    /// Wall-clock minutes between two checkpoints; 0 for none.
    #[serde(default = "default_checkpoint_minutes")]
    pub checkpoint_minutes: f64,
}

impl Default for OutputSpec {
    fn default() -> Self {
        Self {
            interval: default_output_interval(),
            runout_mass_fraction: default_runout_fraction(),
            record_interval: default_record_interval(),
            checkpoint_interval: None,
            checkpoint_minutes: default_checkpoint_minutes(),
        }
    }
}

/// Instability guards: a run stops at the first step that breaks one, naming the body and
/// the step, and writes what it has so far.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GuardSpec {
    /// Largest overlap of a contact as a fraction of its smaller radius (0.5 by default; the
    /// paper's contacts stay near 1e-3).
    #[serde(default = "default_max_overlap")]
    pub max_overlap: f64,
    /// Largest overlap of a contact at the start, as a fraction of its smaller radius (0.01
    /// by default): bodies placed deeper into each other or into a wall are bad input.
    #[serde(default = "default_max_initial_overlap")]
    pub max_initial_overlap: f64,
    /// Largest speed of a body, m/s. By default five times the larger of the free-fall
    /// speed over the domain's height, sqrt(2 g H) (H: the scene's height at the start plus
    /// twice `domain_margin`), and the fastest body's speed at the start.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_speed: Option<f64>,
    /// How far the domain reaches beyond the scene's bounds at the start (every finite wall
    /// and every sphere), m (1 by default); it has no top (no bound against gravity: a body
    /// thrown up falls back). A body whose centre leaves it has gone through a wall or off
    /// the geometry.
    #[serde(default = "default_domain_margin")]
    pub domain_margin: f64,
    /// What a body leaving the domain does to the run.
    #[serde(default)]
    pub on_escape: EscapePolicy,
}

impl Default for GuardSpec {
    fn default() -> Self {
        Self {
            max_overlap: default_max_overlap(),
            max_initial_overlap: default_max_initial_overlap(),
            max_speed: None,
            domain_margin: default_domain_margin(),
            on_escape: EscapePolicy::default(),
        }
    }
}

/// What a body leaving the domain does to the run.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum EscapePolicy {
    /// The run stops there as unstable, naming the body and the step.
    #[default]
    Stop,
    /// The body is frozen where it left (its kinetic energy booked as escaped) and its mass
    /// counted as escaped in every mass balance; the run goes on.
    Continue,
}

/// A material (paper Table 1).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MaterialSpec {
    /// Name, referenced by bodies, walls and interactions.
    pub name: String,
    /// Young's modulus E, Pa (paper: 1e8).
    pub youngs_modulus: f64,
    /// Poisson's ratio nu (paper: 0.25).
    pub poisson_ratio: f64,
    /// Bulk density rho_1 of the solid, kg/m^3 (paper: 2650). A clump's two spheres take
    /// rho_1 alpha^3 / 2 so that the clump keeps the mass of the sphere it replaces
    /// (REFERENCE.md section 2). Unused for walls.
    pub density: f64,
}

/// Coefficients of one pair of materials.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InteractionSpec {
    /// The two materials (order does not matter; a material may pair with itself).
    pub materials: [String; 2],
    /// Coulomb friction coefficient mu (paper: 0.577 particle-particle, tan 10 deg
    /// particle-channel, 0 for smooth walls and dam posts).
    pub friction: f64,
    /// Damping coefficient beta of paper Eq. 6 (paper: 0.01).
    pub damping: f64,
}

/// One body: a sphere (alpha = 1) or a two-sphere clump (1 < alpha <= 2) that replaces a
/// sphere of `radius` in place (REFERENCE.md section 2).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BodySpec {
    /// Radius R of the sphere, or of the sphere the clump replaces, m.
    pub radius: f64,
    /// Clump aspect ratio alpha = l / r (paper Fig. 1); 1 is a sphere.
    #[serde(default = "one")]
    pub alpha: f64,
    /// Centre of mass, m.
    pub position: [f64; 3],
    /// Direction of the clump's axis (the line through its two centres), any length.
    #[serde(default = "x_axis")]
    pub axis: [f64; 3],
    /// Velocity, m/s.
    #[serde(default)]
    pub velocity: [f64; 3],
    /// Angular velocity, rad/s.
    #[serde(default)]
    pub angular_velocity: [f64; 3],
    /// Material name.
    pub material: String,
}

/// Bodies on a cubic lattice with seeded random diameters, shapes, jitter and orientations.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LatticeSpec {
    /// Centre of the first site, m.
    pub origin: [f64; 3],
    /// Number of sites along x, y, z.
    pub count: [u32; 3],
    /// Distance between neighbouring sites, m.
    pub spacing: f64,
    /// Smallest and largest diameter of the (replaced) sphere, m; uniform in between.
    pub diameter: [f64; 2],
    /// Largest shift of a site along x, y, z, m; each shift uniform in [-jitter, jitter].
    #[serde(default)]
    pub jitter: [f64; 3],
    /// Clump aspect ratios to draw from with equal probability (1 is a sphere).
    #[serde(default = "sphere_only")]
    pub alphas: Vec<f64>,
    /// Give each clump a uniformly random orientation (else its axis is along x).
    #[serde(default = "yes")]
    pub random_orientation: bool,
    /// Initial velocity of every body, m/s.
    #[serde(default)]
    pub velocity: [f64; 3],
    /// Material name.
    pub material: String,
}

impl LatticeSpec {
    /// Number of bodies the lattice places.
    pub fn len(&self) -> usize {
        self.count.iter().map(|&c| c as usize).product()
    }

    /// True when the lattice places no body.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// A piece of static, rigid geometry. Walls use the particles' contact law with the wall's
/// material for the pair coefficients (REFERENCE.md section 1).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "shape", rename_all = "snake_case", deny_unknown_fields)]
pub enum WallSpec {
    /// An infinite plane; bodies stay on the side the normal points to.
    Plane {
        /// A point of the plane, m.
        point: [f64; 3],
        /// Normal pointing into the domain, any length.
        normal: [f64; 3],
        /// Material name.
        material: String,
        /// Time at which the wall disappears, s (never when absent).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        remove_at: Option<f64>,
    },
    /// A solid box (cuboid).
    Box {
        /// Centre, m.
        center: [f64; 3],
        /// Half extents along the box's own axes, m.
        half_extents: [f64; 3],
        /// Rotation of the box as an axis-angle vector, rad.
        #[serde(default)]
        rotation: [f64; 3],
        /// Material name.
        material: String,
        /// Time at which the wall disappears, s (never when absent).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        remove_at: Option<f64>,
    },
    /// A fixed sphere (bed roughness).
    Sphere {
        /// Centre, m.
        center: [f64; 3],
        /// Radius, m.
        radius: f64,
        /// Material name.
        material: String,
        /// Time at which the wall disappears, s (never when absent).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        remove_at: Option<f64>,
    },
}

impl WallSpec {
    /// The wall's material name.
    pub fn material(&self) -> &str {
        match self {
            WallSpec::Plane { material, .. }
            | WallSpec::Box { material, .. }
            | WallSpec::Sphere { material, .. } => material,
        }
    }

    /// When the wall disappears, s.
    pub fn remove_at(&self) -> Option<f64> {
        match self {
            WallSpec::Plane { remove_at, .. }
            | WallSpec::Box { remove_at, .. }
            | WallSpec::Sphere { remove_at, .. } => *remove_at,
        }
    }
}

fn default_gravity() -> [f64; 3] {
    [0.0, 0.0, -9.81]
}

fn default_max_dt_over_tc() -> f64 {
    0.2
}

fn default_skin() -> f64 {
    0.003
}

fn default_renumber_interval() -> f64 {
    0.05
}

fn default_max_overlap() -> f64 {
    0.5
}

fn default_max_initial_overlap() -> f64 {
    0.01
}

fn default_domain_margin() -> f64 {
    1.0
}

fn default_output_interval() -> f64 {
    0.01
}

fn default_checkpoint_minutes() -> f64 {
    15.0
}

fn default_record_interval() -> f64 {
    0.01
}

fn default_runout_fraction() -> f64 {
    0.005
}

fn one() -> f64 {
    1.0
}

fn x_axis() -> [f64; 3] {
    [1.0, 0.0, 0.0]
}

fn sphere_only() -> Vec<f64> {
    vec![1.0]
}

fn yes() -> bool {
    true
}
