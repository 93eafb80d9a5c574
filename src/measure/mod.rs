//! What a flume run measures beyond the energy ledger (REFERENCE.md section 4): trapping,
//! the front and the flow at the gauge, the force on each dam post, portions P1-P5, and rest.
//! [`FlumeMonitor::observe`] is the measure stage of a flume run, called every
//! `flume.measure.interval` at the state whose forces were just computed.

pub mod deposit;
pub mod front;
pub mod mass_balance;
pub mod portions;
pub mod rest;
pub mod runout;
pub mod trapping;

pub use front::{Gauge, GaugeReading};
pub use mass_balance::MassBalance;
pub use rest::RestDetector;
pub use trapping::{Trapping, TrappingFractions};

use crate::flume::{BedPosition, Dam, Flume};
use crate::output::TimeSeries;
use crate::scenario::MeasureSpec;
use crate::simulation::Simulation;
use serde::{Deserialize, Serialize};

/// One row of `front.csv`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FrontRow {
    /// Time since the start of the release run, s.
    pub time: f64,
    /// Bed coordinate of the front's leading edge, m.
    pub front_s: f64,
    /// The gauge at this instant (zero without a dam).
    pub gauge: GaugeReading,
    /// Trapping fractions so far (`None` without a dam).
    pub trapping: Option<TrappingFractions>,
}

/// One row of `dam_force.csv`: the force of the flow on each post along the flow, N.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ForceRow {
    /// Time, s.
    pub time: f64,
    /// Force on each post along the flow (the component normal to its upstream face), N.
    pub posts: Vec<f64>,
}

/// The flow as the front reached the dam.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FrontArrival {
    /// [t] at which the front reached the dam: the instant at which `front_mass_fraction` of
    /// the mass has come (at some time) within the arrival gap of the dam's upstream face.
    pub arrival_t_star: f64,
    /// The same in seconds after release.
    pub arrival_time_s: f64,
    /// Flow velocity at the gauge, m/s.
    pub velocity: f64,
    /// Speed of the front over the 0.05 s before arrival, m/s.
    pub front_speed: f64,
    /// Flow depth at the gauge, m.
    pub depth: f64,
    /// F_r = v / sqrt(g h cos theta) (REFERENCE.md section 4).
    pub froude: f64,
    /// h / d.
    pub h_over_d: f64,
    /// I = F_r d / h.
    pub inertial_number: f64,
    /// Bodies in the gauge window.
    pub gauge_bodies: usize,
}

/// How the flow numbers were measured, written beside them.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FrontMethod {
    /// The front is the leading edge of the body at which the mass ahead reaches this
    /// fraction.
    pub front_mass_fraction: f64,
    /// The front has arrived within this distance of the dam's face, m.
    pub arrival_gap_m: f64,
    /// Gauge window along the bed (from, to), m.
    pub gauge_window_s_m: (f64, f64),
    /// Depth is the q-quantile of the bodies' centre heights above the roughness layer over q.
    pub depth_quantile: f64,
    /// Mean constituent diameter d, m.
    pub mean_diameter_m: f64,
    /// Bed inclination at the gauge, deg.
    pub gauge_angle_deg: f64,
}

/// The flume results of `summary.json`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FlumeResults {
    /// `full_width`, or `half_width` (the channel cut at its centre line).
    pub model: &'static str,
    /// H_i, the height of the channel top above the plain, m.
    pub drop_height_m: f64,
    /// The time unit sqrt(H_i / g) of [t], s.
    pub time_unit_s: f64,
    /// The dam as built (every derived length).
    pub dam: Option<Dam>,
    /// Final trapping fractions.
    #[serde(flatten)]
    pub trapping: Option<TrappingFractions>,
    /// The flow at the dam (`None` when the front never reached it).
    pub front: Option<FrontArrival>,
    /// How the flow was measured.
    pub front_method: FrontMethod,
    /// [t] of the kinetic energy peak.
    pub kinetic_peak_t_star: f64,
    /// Peak over time of the total force of the flow on the dam along the flow, N (of the
    /// modelled width).
    pub dam_force_peak_n: Option<f64>,
    /// Peak force on each post, N.
    pub post_force_peak_n: Vec<f64>,
    /// Fraction of each portion's mass (P1 first) downstream of the dam at the end; `None`
    /// when the run ended before the portions were cut.
    pub portions_passed: Option<Vec<f64>>,
}

/// Measures a flume run.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct FlumeMonitor {
    flume: Flume,
    spec: MeasureSpec,
    time_unit: f64,
    gravity: f64,
    posts: Vec<usize>,
    radius: Vec<f64>,
    mean_diameter: f64,
    trapping: Option<Trapping>,
    gauge: Option<Gauge>,
    arrival: Option<FrontArrival>,
    reached: Vec<bool>,
    reached_mass: f64,
    reached_fraction: f64,
    portions: Option<Vec<u8>>,
    /// Rows of `front.csv`.
    pub front_rows: Vec<FrontRow>,
    /// Rows of `dam_force.csv`.
    pub force_rows: Vec<ForceRow>,
}

impl FlumeMonitor {
    /// Measures `flume` in a run of bodies of bounding radii `radius` (m: the radius of the
    /// sphere a clump replaces) with constituent
    /// diameters between `diameters` (m), under gravity of magnitude `gravity` (m/s^2); the
    /// dam posts are walls `posts` of the run.
    pub fn new(
        flume: Flume,
        radius: Vec<f64>,
        diameters: (f64, f64),
        gravity: f64,
        posts: Vec<usize>,
    ) -> Self {
        let spec = flume.spec.measure.clone();
        let bodies = radius.len();
        let time_unit = (flume.profile.drop_height() / gravity).sqrt();
        let trapping = flume.dam.as_ref().map(|d| {
            Trapping::new(
                bodies,
                d.face_s,
                if d.built { d.height } else { f64::INFINITY },
            )
        });
        let gauge = flume.dam.as_ref().map(|d| {
            let centre = d.face_s - spec.gauge_offset;
            Gauge {
                s_lo: centre - spec.gauge_length / 2.0,
                s_hi: centre + spec.gauge_length / 2.0,
                depth_quantile: spec.depth_quantile,
            }
        });
        Self {
            mean_diameter: spec
                .mean_diameter
                .unwrap_or(0.5 * (diameters.0 + diameters.1)),
            flume,
            spec,
            time_unit,
            radius,
            gravity,
            posts,
            trapping,
            gauge,
            arrival: None,
            reached: vec![false; bodies],
            reached_mass: 0.0,
            reached_fraction: 0.0,
            portions: None,
            front_rows: Vec::new(),
            force_rows: Vec::new(),
        }
    }

    /// The time unit sqrt(H_i / g) of [t], s.
    pub fn time_unit(&self) -> f64 {
        self.time_unit
    }

    /// The mass upstream of the dam, through the slits, over the posts and escaped (kg) of
    /// bodies weighing `mass` (kg); `None` without a dam.
    pub fn masses_by_side(&self, mass: &[f64]) -> Option<[f64; 4]> {
        self.trapping.as_ref().map(|t| t.masses(mass))
    }

    /// The portion (1-5, P1 at the front; 0 before they are cut) of every body.
    pub fn portions(&self) -> Option<&[u8]> {
        self.portions.as_deref()
    }

    /// The measure stage at the current state of `sim`, `time` s after release.
    pub fn observe(&mut self, sim: &mut Simulation, time: f64) {
        let loads = sim.wall_loads(&self.posts);
        let bodies = sim.scenario_bodies();
        let beds: Vec<BedPosition> = bodies
            .position
            .iter()
            .map(|p| self.flume.locate(p))
            .collect();
        if let Some(t) = &mut self.trapping {
            t.update(&beds, &bodies.frozen);
        }
        let edges: Vec<f64> = beds
            .iter()
            .zip(&self.radius)
            .map(|(b, r)| b.s + r)
            .collect();
        let front_s = front::leading_edge(&edges, &bodies.mass, self.spec.front_mass_fraction);
        let gauge = self.gauge.map_or_else(GaugeReading::default, |g| {
            g.read(&self.flume, &beds, &bodies.velocity, &bodies.mass)
        });
        if let (None, Some(dam)) = (self.arrival, &self.flume.dam) {
            let line = dam.face_s - self.spec.arrival_gap;
            for (i, &edge) in edges.iter().enumerate() {
                if !self.reached[i] && edge >= line {
                    self.reached[i] = true;
                    self.reached_mass += bodies.mass[i];
                }
            }
            let fraction = self.reached_mass / bodies.total_mass();
            if fraction >= self.spec.front_mass_fraction {
                self.arrival = Some(self.arrive(time, fraction, front_s, gauge));
            }
            self.reached_fraction = fraction;
        }
        if self.portions.is_none() && time / self.time_unit >= self.spec.portions_t_star {
            self.portions = Some(portions::assign(&beds));
        }
        self.front_rows.push(FrontRow {
            time,
            front_s,
            gauge,
            trapping: self.trapping.as_ref().map(|t| t.fractions(&bodies.mass)),
        });
        if let Some(dam) = &self.flume.dam {
            let along = self.flume.tangent(dam.face_s);
            self.force_rows.push(ForceRow {
                time,
                posts: loads.iter().map(|f| f.dot(&along)).collect(),
            });
        }
    }

    /// The arrival of the front, first seen at `time` with `fraction` of the mass having come
    /// within the arrival gap of the dam's face and the front at `front_s`; the instant is
    /// interpolated between this measurement and the last.
    fn arrive(&self, time: f64, fraction: f64, front_s: f64, gauge: GaugeReading) -> FrontArrival {
        let (t_prev, f_prev) = self
            .front_rows
            .last()
            .map_or((time, 0.0), |r| (r.time, self.reached_fraction));
        let target = self.spec.front_mass_fraction;
        let at = t_prev + (target - f_prev) / (fraction - f_prev) * (time - t_prev);
        let earlier = self
            .front_rows
            .iter()
            .rev()
            .find(|r| r.time <= time - 0.05)
            .or(self.front_rows.first());
        let front_speed = earlier.map_or(0.0, |r| {
            (front_s - r.front_s) / (time - r.time).max(f64::MIN_POSITIVE)
        });
        let at_gauge = self.gauge.map_or(front_s, |g| 0.5 * (g.s_lo + g.s_hi));
        let angle = self.flume.profile.section_at(at_gauge).angle;
        let (v, h, d) = (gauge.velocity, gauge.depth, self.mean_diameter);
        let froude = v / (self.gravity * h * angle.cos()).sqrt();
        FrontArrival {
            arrival_t_star: at / self.time_unit,
            arrival_time_s: at,
            velocity: v,
            front_speed,
            depth: h,
            froude,
            h_over_d: h / d,
            inertial_number: froude * d / h,
            gauge_bodies: gauge.bodies,
        }
    }

    /// The results at the end of the run, with the energy `series` for the kinetic peak and
    /// the bodies' masses `mass` (kg).
    pub fn results(&self, series: &TimeSeries, mass: &[f64]) -> FlumeResults {
        let peak = series
            .rows
            .iter()
            .max_by(|a, b| a.kinetic.total_cmp(&b.kinetic))
            .map_or(0.0, |r| r.time);
        let post_peaks: Vec<f64> = (0..self.posts.len())
            .map(|i| {
                self.force_rows
                    .iter()
                    .map(|r| r.posts[i])
                    .fold(0.0, f64::max)
            })
            .collect();
        let total_peak = self
            .force_rows
            .iter()
            .map(|r| r.posts.iter().sum::<f64>())
            .fold(0.0, f64::max);
        let portions_passed = match (&self.portions, &self.trapping) {
            (Some(p), Some(t)) => {
                let mut by = [(0.0, 0.0); portions::PORTIONS];
                for ((&k, passed), &m) in p.iter().zip(t.passed()).zip(mass) {
                    let e = &mut by[k as usize - 1];
                    e.0 += m;
                    if passed {
                        e.1 += m;
                    }
                }
                Some(by.iter().map(|(all, passed)| passed / all).collect())
            }
            _ => None,
        };
        let (s_lo, s_hi) = self.gauge.map_or((0.0, 0.0), |g| (g.s_lo, g.s_hi));
        FlumeResults {
            model: if self.flume.spec.half_width {
                "half_width"
            } else {
                "full_width"
            },
            drop_height_m: self.flume.profile.drop_height(),
            time_unit_s: self.time_unit,
            dam: self.flume.dam.clone(),
            trapping: self.trapping.as_ref().map(|t| t.fractions(mass)),
            front: self.arrival,
            front_method: FrontMethod {
                front_mass_fraction: self.spec.front_mass_fraction,
                arrival_gap_m: self.spec.arrival_gap,
                gauge_window_s_m: (s_lo, s_hi),
                depth_quantile: self.spec.depth_quantile,
                mean_diameter_m: self.mean_diameter,
                gauge_angle_deg: self
                    .flume
                    .profile
                    .section_at(0.5 * (s_lo + s_hi))
                    .angle
                    .to_degrees(),
            },
            kinetic_peak_t_star: peak / self.time_unit,
            dam_force_peak_n: (!self.posts.is_empty()).then_some(total_peak),
            post_force_peak_n: post_peaks,
            portions_passed,
        }
    }
}
