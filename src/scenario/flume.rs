//! The flume of the paper (REFERENCE.md section 3) and its granular assembly (section 2), as
//! scenario sections. Lengths in m, angles in degrees, times in s. Every default is the
//! paper's value or the REFERENCE.md default derived from its numbers.

use serde::{Deserialize, Serialize};

/// The paper's flume: a storage tank on the upper flume, two inclined flumes, a level outflow
/// plain, two smooth lateral walls, a rough bed and an optional slit dam.
///
/// Frame: x horizontal along the flow, z up, y across the channel; the plain's surface is
/// z = 0 (the datum of paper Eq. 8) and begins at x = 0, the toe of the downstream flume.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FlumeSpec {
    /// Channel width W between the lateral walls, m (paper: 0.6).
    #[serde(default = "default_width")]
    pub width: f64,
    /// Model only half of the channel, y in [0, W/2], with a frictionless wall on the centre
    /// line (through the middle post) as the symmetry plane.
    #[serde(default)]
    pub half_width: bool,
    /// The steep upper flume; the tank sits on its top end (paper: 30 deg; 3.0 m derived).
    #[serde(default = "default_upstream")]
    pub upstream: SectionSpec,
    /// The gentle lower flume carrying the dam (paper: 7.6 deg; 3.85 m derived).
    #[serde(default = "default_downstream")]
    pub downstream: SectionSpec,
    /// Length of the level outflow plain, m; a smooth end wall closes it.
    #[serde(default = "default_plain_length")]
    pub plain_length: f64,
    /// Thickness of the solid base under the roughness spheres, m.
    #[serde(default = "default_base_thickness")]
    pub base_thickness: f64,
    /// Material of the bed: base and roughness spheres (paper: friction tan 10 deg).
    #[serde(default = "default_bed_material")]
    pub bed_material: String,
    /// Material of the lateral walls, the tank, the gate, the plain's end wall and the dam
    /// (paper: frictionless).
    #[serde(default = "default_wall_material")]
    pub wall_material: String,
    /// The storage tank.
    #[serde(default)]
    pub tank: TankSpec,
    /// Bed roughness: one layer of fixed spheres.
    #[serde(default)]
    pub roughness: RoughnessSpec,
    /// The slit dam; no dam when absent.
    #[serde(default)]
    pub dam: Option<DamSpec>,
    /// How flow, trapping and force are measured.
    #[serde(default)]
    pub measure: MeasureSpec,
    /// When the run counts as at rest and stops.
    #[serde(default)]
    pub rest: RestSpec,
}

/// A straight inclined flume section.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SectionSpec {
    /// Inclination to the horizontal, degrees.
    pub angle_deg: f64,
    /// Length along the slope, m.
    pub length: f64,
}

/// The storage tank: the top `length` of the upper flume between a back wall and the gate,
/// both normal to the bed (its floor is the inclined bed).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TankSpec {
    /// Length along the bed, m (paper: 0.8).
    #[serde(default = "default_tank_length")]
    pub length: f64,
    /// Height normal to the bed, m (paper: 0.4); sets the volume the assembly fills.
    #[serde(default = "default_tank_height")]
    pub height: f64,
    /// Time after the start of the release run at which the gate is removed, s.
    #[serde(default)]
    pub gate_removed_at: f64,
}

/// One layer of fixed spheres on the bed (paper: radius 10 mm on the flumes, 25 mm on the
/// plain), on a square lattice.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RoughnessSpec {
    /// Radius of the roughness spheres on both flumes, m (paper: 0.010; 0: a smooth base).
    #[serde(default = "default_flume_roughness")]
    pub flume_radius: f64,
    /// Radius of the roughness spheres on the plain, m (paper: 0.025; 0: a smooth base).
    #[serde(default = "default_plain_roughness")]
    pub plain_radius: f64,
    /// Lattice spacing over the sphere diameter (1: touching).
    #[serde(default = "one")]
    pub spacing_ratio: f64,
}

/// The slit dam: rigid smooth prisms normal to the bed; three posts of width (W - 2b)/3, two
/// against the walls and one in the middle, leaving two slits of width b (REFERENCE.md
/// section 3). b = 0 is a closed wall.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DamSpec {
    /// Slit width b, m. Give this or `b_over_dmax`.
    #[serde(default)]
    pub b: Option<f64>,
    /// Slit width over the largest particle diameter, b / d_max (paper: 0, 1, 3, 5, 7).
    #[serde(default)]
    pub b_over_dmax: Option<f64>,
    /// Largest particle diameter d_max, m (paper: 0.03 for every assembly).
    #[serde(default = "default_d_max")]
    pub d_max: f64,
    /// Post height normal to the bed, m (paper: 0.3).
    #[serde(default = "default_dam_height")]
    pub height: f64,
    /// Post thickness along the flow, m (not given by the paper; 0.05-0.1 is reasonable).
    #[serde(default = "default_dam_thickness")]
    pub thickness: f64,
    /// Distance along the bed from `measured_from` up to the dam's upstream face, m (paper:
    /// 2.85).
    #[serde(default = "default_dam_distance")]
    pub distance: f64,
    /// Which "slope toe" the distance is measured from.
    #[serde(default)]
    pub measured_from: Toe,
    /// Build the posts; `false` keeps only the dam's place as the measuring section (the
    /// no-dam case: trapping then counts the mass that stopped upstream of it).
    #[serde(default = "yes")]
    pub built: bool,
}

/// The reading of the paper's "2.85 m upstream of the channel slope toe".
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Toe {
    /// The foot of the downstream flume, where it meets the plain (REFERENCE.md default).
    #[default]
    PlainToe,
    /// The break between the upstream and downstream flumes.
    SlopeBreak,
}

/// How the flow is measured (REFERENCE.md section 4).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MeasureSpec {
    /// Simulated time between two measurements of dam crossings and dam force, s.
    #[serde(default = "default_measure_interval")]
    pub interval: f64,
    /// The front is the leading edge (bed coordinate of centre plus radius) of the body at
    /// which the mass ahead reaches this fraction of the total.
    #[serde(default = "default_front_fraction")]
    pub front_mass_fraction: f64,
    /// The front has reached the dam when `front_mass_fraction` of the mass has come, at some
    /// time, this close to the upstream face with its leading edge, m (a grain bouncing off
    /// the face touches it for well under a measurement interval, and a grain that bounced
    /// back still arrived).
    #[serde(default = "default_arrival_gap")]
    pub arrival_gap: f64,
    /// Distance from the gauge's centre up to the dam's upstream face, along the bed, m.
    #[serde(default = "default_gauge_offset")]
    pub gauge_offset: f64,
    /// Length of the gauge window along the bed, m.
    #[serde(default = "default_gauge_length")]
    pub gauge_length: f64,
    /// Flow depth at the gauge: the q-quantile of the heights of the bodies' centres above the
    /// roughness layer, among the bodies in the window, over q (a layer of uniform density
    /// h deep has q h there; 0.5: twice the median height).
    #[serde(default = "default_depth_quantile")]
    pub depth_quantile: f64,
    /// [t] at which the bodies are cut into five portions P1-P5 of equal count along the flow,
    /// P1 at the front (paper: 1.4).
    #[serde(default = "default_portions_t_star")]
    pub portions_t_star: f64,
    /// Mean constituent diameter d of the inertial number I = F_r d / h, m; when absent, the
    /// mean of the smallest and largest constituent diameters (REFERENCE.md section 4: 20,
    /// 13.3 and 10 mm).
    #[serde(default)]
    pub mean_diameter: Option<f64>,
}

/// When a release run is at rest.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RestSpec {
    /// Rest is E_k / E_0 below this (paper: E_k about 0).
    #[serde(default = "default_rest_threshold")]
    pub threshold: f64,
    /// ... for this long, s.
    #[serde(default = "default_rest_hold")]
    pub hold: f64,
}

/// A granular assembly poured into the flume's tank and settled behind the gate (REFERENCE.md
/// section 2: ).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AssemblySpec {
    /// Label (for example `A-1`).
    #[serde(default)]
    pub name: String,
    /// Number of bodies in the full channel (paper: 60,090); the half-width model pours half
    /// of them (rounded up).
    pub count: usize,
    /// Smallest and largest diameter of the spheres (of the sphere a clump replaces), m
    /// (paper: 0.01, 0.03).
    #[serde(default = "default_diameters")]
    pub diameter: [f64; 2],
    /// Exponent k of the truncated power law n(d) ~ d^-k of the number of spheres by
    /// diameter; when absent, solved so that `count` spheres fill the tank at
    /// `solid_fraction` (REFERENCE.md section 2: 3.5 to 3.9).
    #[serde(default)]
    pub exponent: Option<f64>,
    /// Solid fraction of the filled tank used to solve the exponent (0.6: 305 kg of A-1).
    #[serde(default = "default_solid_fraction")]
    pub solid_fraction: f64,
    /// Aspect ratios, each given to an equal share of the spheres at random (A-1 `[1.0]`,
    /// A-2 `[1.5]`, A-3 `[2.0]`, A-4 `[1.0, 1.5, 2.0]`). Each clump replaces its sphere in
    /// place with a random orientation.
    #[serde(default = "sphere_only")]
    pub alphas: Vec<f64>,
    /// Material of the grains.
    pub material: String,
    /// File of the settled tank, relative to the scenario file: read when it exists (it must
    /// come from the same tank, assembly and seed), else settled now and written there.
    #[serde(default)]
    pub settled: Option<String>,
    /// Pouring and settling.
    #[serde(default)]
    pub settle: SettleSpec,
}

/// Pouring the assembly into the tank and settling it with the gate closed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SettleSpec {
    /// Solid fraction of the loose column the bodies are placed in, without overlaps, before
    /// they fall.
    #[serde(default = "default_loose_fraction")]
    pub loose_fraction: f64,
    /// Settled is E_k,c / E_p below this (E_k,c: the kinetic energy of the motion of the
    /// spheres' centres, so a sphere's spin about its centre does not count; E_p: paper
    /// Eq. 8)...
    #[serde(default = "default_settle_threshold")]
    pub threshold: f64,
    /// ... for this long, s.
    #[serde(default = "default_settle_hold")]
    pub hold: f64,
    /// Longest settling time, s; a tank not settled by then is an error.
    #[serde(default = "default_settle_max_time")]
    pub max_time: f64,
}

macro_rules! defaults {
    ($($name:ident: $ty:ty = $value:expr;)*) => {
        $(pub(super) fn $name() -> $ty { $value })*
    };
}

defaults! {
    default_width: f64 = 0.6;
    default_upstream: SectionSpec = SectionSpec { angle_deg: 30.0, length: 3.0 };
    default_downstream: SectionSpec = SectionSpec { angle_deg: 7.6, length: 3.85 };
    default_plain_length: f64 = 3.0;
    default_base_thickness: f64 = 0.05;
    default_bed_material: String = "channel".into();
    default_wall_material: String = "smooth".into();
    default_tank_length: f64 = 0.8;
    default_tank_height: f64 = 0.4;
    default_flume_roughness: f64 = 0.010;
    default_plain_roughness: f64 = 0.025;
    one: f64 = 1.0;
    yes: bool = true;
    default_d_max: f64 = 0.03;
    default_dam_height: f64 = 0.3;
    default_dam_thickness: f64 = 0.05;
    default_dam_distance: f64 = 2.85;
    default_measure_interval: f64 = 1e-3;
    default_front_fraction: f64 = 0.005;
    default_gauge_offset: f64 = 0.1;
    default_arrival_gap: f64 = 0.01;
    default_gauge_length: f64 = 0.1;
    default_depth_quantile: f64 = 0.5;
    default_portions_t_star: f64 = 1.4;
    default_rest_threshold: f64 = 1e-4;
    default_rest_hold: f64 = 0.2;
    default_diameters: [f64; 2] = [0.01, 0.03];
    default_solid_fraction: f64 = 0.6;
    sphere_only: Vec<f64> = vec![1.0];
    default_loose_fraction: f64 = 0.3;
    default_settle_threshold: f64 = 1e-5;
    default_settle_hold: f64 = 0.05;
    default_settle_max_time: f64 = 3.0;
}

impl Default for FlumeSpec {
    fn default() -> Self {
        Self {
            width: default_width(),
            half_width: false,
            upstream: default_upstream(),
            downstream: default_downstream(),
            plain_length: default_plain_length(),
            base_thickness: default_base_thickness(),
            bed_material: default_bed_material(),
            wall_material: default_wall_material(),
            tank: TankSpec::default(),
            roughness: RoughnessSpec::default(),
            dam: None,
            measure: MeasureSpec::default(),
            rest: RestSpec::default(),
        }
    }
}

impl Default for TankSpec {
    fn default() -> Self {
        Self {
            length: default_tank_length(),
            height: default_tank_height(),
            gate_removed_at: 0.0,
        }
    }
}

impl Default for RoughnessSpec {
    fn default() -> Self {
        Self {
            flume_radius: default_flume_roughness(),
            plain_radius: default_plain_roughness(),
            spacing_ratio: one(),
        }
    }
}

impl Default for MeasureSpec {
    fn default() -> Self {
        Self {
            interval: default_measure_interval(),
            front_mass_fraction: default_front_fraction(),
            arrival_gap: default_arrival_gap(),
            gauge_offset: default_gauge_offset(),
            gauge_length: default_gauge_length(),
            depth_quantile: default_depth_quantile(),
            portions_t_star: default_portions_t_star(),
            mean_diameter: None,
        }
    }
}

impl Default for RestSpec {
    fn default() -> Self {
        Self {
            threshold: default_rest_threshold(),
            hold: default_rest_hold(),
        }
    }
}

impl Default for SettleSpec {
    fn default() -> Self {
        Self {
            loose_fraction: default_loose_fraction(),
            threshold: default_settle_threshold(),
            hold: default_settle_hold(),
            max_time: default_settle_max_time(),
        }
    }
}
