//! The paper's flume as walls (REFERENCE.md section 3): the base of each section under one
//! layer of fixed roughness spheres, two smooth lateral walls (or one and the symmetry plane
//! of the half-width model), the tank's back wall and gate, the plain's end wall and the
//! posts of the slit dam.

pub mod dam;
pub mod profile;
pub mod roughness;

pub use dam::Dam;
pub use profile::{BedPosition, Profile, Section};

use crate::math::Vec3;
use crate::scenario::{FlumeSpec, WallSpec};

/// The flume of a scenario: its profile, lateral extent, dam and walls.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Flume {
    /// The scenario section it was built from.
    pub spec: FlumeSpec,
    /// The bed profile.
    pub profile: Profile,
    /// Lateral extent of the modelled channel (y_min, y_max), m.
    pub lateral: (f64, f64),
    /// The dam, or its place when not built; `None` without a `[flume.dam]`.
    pub dam: Option<Dam>,
}

/// The walls of a flume, and where the gate and the dam posts are among them.
#[derive(Debug, Clone, PartialEq)]
pub struct FlumeWalls {
    /// Every wall.
    pub specs: Vec<WallSpec>,
    /// Index of the gate.
    pub gate: usize,
    /// Indices of the dam posts, in lateral order.
    pub posts: Vec<usize>,
}

impl Flume {
    /// The flume of a validated `spec`.
    pub fn new(spec: &FlumeSpec) -> Self {
        let profile = Profile::new(spec);
        let half = spec.width / 2.0;
        let lateral = if spec.half_width {
            (0.0, half)
        } else {
            (-half, half)
        };
        let dam = spec.dam.as_ref().map(|d| Dam::new(d, spec.width, &profile));
        Self {
            spec: spec.clone(),
            profile,
            lateral,
            dam,
        }
    }

    /// Width of the modelled channel, m (W, or W / 2 for the half-width model).
    pub fn modelled_width(&self) -> f64 {
        self.lateral.1 - self.lateral.0
    }

    /// Top of the roughness layer above the base of `section`, m: the bed level flow depths
    /// are measured from.
    pub fn roughness_top(&self, section: usize) -> f64 {
        2.0 * self.roughness_radius(section)
    }

    fn roughness_radius(&self, section: usize) -> f64 {
        if section == 2 {
            self.spec.roughness.plain_radius
        } else {
            self.spec.roughness.flume_radius
        }
    }

    /// The world point at bed coordinate `s`, height `h` above the base and lateral `y`, m.
    pub fn point(&self, s: f64, h: f64, y: f64) -> Vec3 {
        let [x, z] = self.profile.point(s, h);
        Vec3::new(x, y, z)
    }

    /// Where world point `p` is relative to the bed.
    pub fn locate(&self, p: &Vec3) -> BedPosition {
        self.profile.locate([p.x, p.z])
    }

    /// The unit vector along the flow at bed coordinate `s`.
    pub fn tangent(&self, s: f64) -> Vec3 {
        let t = self.profile.section_at(s).tangent;
        Vec3::new(t[0], 0.0, t[1])
    }

    /// Every wall; the gate disappears at `gate_removed_at` (s), or never when `None`.
    pub fn walls(&self, gate_removed_at: Option<f64>) -> FlumeWalls {
        let s = &self.spec;
        let (y_lo, y_hi) = self.lateral;
        let y_mid = (y_lo + y_hi) / 2.0;
        let tank = &self.profile.sections[0];
        let v = |p: Vec3| [p.x, p.y, p.z];
        let along = |c: &Section| [c.tangent[0], 0.0, c.tangent[1]];
        let neg = |a: [f64; 3]| [-a[0], -a[1], -a[2]];
        let plane = |point: Vec3, normal: [f64; 3], remove_at| WallSpec::Plane {
            point: v(point),
            normal,
            material: s.wall_material.clone(),
            remove_at,
        };
        let mut specs = Vec::new();
        for c in &self.profile.sections {
            specs.push(WallSpec::Box {
                center: v(self.point(c.s0 + c.length / 2.0, -s.base_thickness / 2.0, y_mid)),
                half_extents: [c.length / 2.0, (y_hi - y_lo) / 2.0, s.base_thickness / 2.0],
                rotation: [0.0, c.angle, 0.0],
                material: s.bed_material.clone(),
                remove_at: None,
            });
        }
        specs.push(plane(Vec3::new(0.0, y_lo, 0.0), [0.0, 1.0, 0.0], None));
        specs.push(plane(Vec3::new(0.0, y_hi, 0.0), [0.0, -1.0, 0.0], None));
        specs.push(plane(self.point(0.0, 0.0, y_mid), along(tank), None));
        let gate = specs.len();
        specs.push(plane(
            self.point(s.tank.length, 0.0, y_mid),
            neg(along(tank)),
            gate_removed_at,
        ));
        let end = self.profile.sections[2].s0 + s.plain_length;
        specs.push(plane(self.point(end, 0.0, y_mid), [-1.0, 0.0, 0.0], None));

        let mut posts = Vec::new();
        if let Some(dam) = self.dam.as_ref().filter(|d| d.built) {
            let c = self.profile.section_at(dam.face_s);
            for &(lo, hi) in &dam.posts {
                let (lo, hi) = (lo.max(y_lo), hi.min(y_hi));
                if hi <= lo {
                    continue;
                }
                posts.push(specs.len());
                specs.push(WallSpec::Box {
                    center: v(self.point(
                        dam.face_s + dam.thickness / 2.0,
                        dam.height / 2.0,
                        (lo + hi) / 2.0,
                    )),
                    half_extents: [dam.thickness / 2.0, (hi - lo) / 2.0, dam.height / 2.0],
                    rotation: [0.0, c.angle, 0.0],
                    material: s.wall_material.clone(),
                    remove_at: None,
                });
            }
        }

        for (i, c) in self.profile.sections.iter().enumerate() {
            let r = self.roughness_radius(i);
            let spacing = 2.0 * r * s.roughness.spacing_ratio;
            for (u, y) in roughness::lattice(c, r, spacing, self.lateral, self.dam.as_ref()) {
                specs.push(WallSpec::Sphere {
                    center: v(self.point(c.s0 + u, r, y)),
                    radius: r,
                    material: s.bed_material.clone(),
                    remove_at: None,
                });
            }
        }
        FlumeWalls { specs, gate, posts }
    }
}
