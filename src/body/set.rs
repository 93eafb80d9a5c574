//! Rigid-body state of every body, as flat arrays (structure of arrays).

use super::permutation::gathered;
use super::SphereSet;
use crate::dynamics::Rotor;
use crate::math::{Quat, Vec3};
use crate::parallel;

/// State of all bodies. Orientations map the body's principal frame to the world, so the
/// inertia tensor is diagonal in the body frame.
#[derive(Debug, Clone, Default, serde::Serialize, serde::Deserialize)]
pub struct BodySet {
    /// Centre of mass, m.
    pub position: Vec<Vec3>,
    /// Velocity of the centre of mass, m/s.
    pub velocity: Vec<Vec3>,
    /// Principal frame to world.
    pub orientation: Vec<Quat>,
    /// Angular momentum about the centre of mass, world frame, kg m^2/s.
    pub angular_momentum: Vec<Vec3>,
    /// Angular velocity, world frame, rad/s (derived from the angular momentum).
    pub angular_velocity: Vec<Vec3>,
    /// Mass, kg.
    pub mass: Vec<f64>,
    /// 1 / mass, 1/kg (the integrator multiplies by it).
    pub inverse_mass: Vec<f64>,
    /// Principal moments of inertia, kg m^2.
    pub inertia: Vec<Vec3>,
    /// The constants of the torque-free rotation, from the principal moments.
    pub rotor: Vec<Rotor>,
    /// Force accumulated this step, N.
    pub force: Vec<Vec3>,
    /// Torque about the centre of mass accumulated this step, N m.
    pub torque: Vec<Vec3>,
    /// True for a body frozen where it left the domain (issue 7): it no longer moves and
    /// carries no kinetic energy.
    pub frozen: Vec<bool>,
}

impl BodySet {
    /// An empty set with room for `n` bodies.
    pub fn with_capacity(n: usize) -> Self {
        Self {
            position: Vec::with_capacity(n),
            velocity: Vec::with_capacity(n),
            orientation: Vec::with_capacity(n),
            angular_momentum: Vec::with_capacity(n),
            angular_velocity: Vec::with_capacity(n),
            mass: Vec::with_capacity(n),
            inverse_mass: Vec::with_capacity(n),
            inertia: Vec::with_capacity(n),
            rotor: Vec::with_capacity(n),
            force: Vec::with_capacity(n),
            torque: Vec::with_capacity(n),
            frozen: Vec::with_capacity(n),
        }
    }

    /// Number of bodies.
    pub fn len(&self) -> usize {
        self.position.len()
    }

    /// True when there is no body.
    pub fn is_empty(&self) -> bool {
        self.position.is_empty()
    }

    /// Adds a body; `angular_velocity` is in the world frame.
    pub fn push(
        &mut self,
        position: Vec3,
        velocity: Vec3,
        orientation: Quat,
        angular_velocity: Vec3,
        mass: f64,
        inertia: Vec3,
    ) {
        let body_omega = orientation.inverse() * angular_velocity;
        let momentum = orientation * body_omega.component_mul(&inertia);
        self.position.push(position);
        self.velocity.push(velocity);
        self.orientation.push(orientation);
        self.angular_momentum.push(momentum);
        self.angular_velocity.push(angular_velocity);
        self.mass.push(mass);
        self.inverse_mass.push(mass.recip());
        self.inertia.push(inertia);
        self.rotor.push(Rotor::new(&inertia));
        self.force.push(Vec3::zeros());
        self.torque.push(Vec3::zeros());
        self.frozen.push(false);
    }

    /// Leaves the orientation of every body whose spheres all sit at its centre of mass (a
    /// single sphere) as it was placed, from the next step on
    /// ([`Rotor::without_sphere_orientation`]; `simulation.sphere_orientation = false`).
    pub fn keep_sphere_orientations(&mut self, spheres: &SphereSet) {
        let mut centred = vec![true; self.len()];
        for (&b, offset) in spheres.body.iter().zip(&spheres.offset) {
            centred[b as usize] &= *offset == Vec3::zeros();
        }
        for (rotor, centred) in self.rotor.iter_mut().zip(centred) {
            if centred {
                *rotor = rotor.without_sphere_orientation();
            }
        }
    }

    /// Kinetic energy, J (paper Eq. 9, with the full inertia tensor: 0.5 m v^2 +
    /// 0.5 omega . I omega), at the instant of the positions
    /// (`momenta_at_positions`), with `gravity` g in m/s^2 and the step `dt` in s.
    /// A frozen body counts for nothing.
    pub fn kinetic_energy(&self, gravity: &Vec3, dt: f64) -> f64 {
        parallel::sum(self.len(), |i| {
            if self.frozen[i] {
                0.0
            } else {
                self.kinetic_energy_of(i, gravity, dt)
            }
        })
    }

    /// Kinetic energy of body `i`, J, as in [`BodySet::kinetic_energy`].
    #[inline]
    pub fn kinetic_energy_of(&self, i: usize, gravity: &Vec3, dt: f64) -> f64 {
        let (v, l) = self.momenta_at_positions(i, gravity, dt);
        let body = self.orientation[i].inverse() * l;
        0.5 * self.mass[i] * v.norm_squared()
            + 0.5 * body.component_div(&self.inertia[i]).dot(&body)
    }

    /// Kinetic energy of the motion of the spheres' centres, J: the sum over `spheres` of
    /// 0.5 (m_b / n_b) |v_b + omega_b x (x_s - x_b)|^2, each sphere carrying an equal share of
    /// the mass m_b of its body of n_b spheres, with the velocities of
    /// [`BodySet::kinetic_energy`] (m/s, rad/s). It is zero exactly when no sphere's centre
    /// moves, so a sphere spinning about its centre, or a two-sphere clump about its axis,
    /// counts for nothing: slitflow's own measure of a still packing, watched when a tank
    /// settles (the paper does not say how its tank was settled). A frozen body counts for
    /// nothing.
    pub fn centre_kinetic_energy(&self, spheres: &SphereSet, gravity: &Vec3, dt: f64) -> f64 {
        let mut count = vec![0u32; self.len()];
        for &b in &spheres.body {
            count[b as usize] += 1;
        }
        parallel::sum(spheres.len(), |s| {
            let b = spheres.body[s] as usize;
            if self.frozen[b] {
                return 0.0;
            }
            let (v, l) = self.momenta_at_positions(b, gravity, dt);
            let w = self.orientation[b]
                * (self.orientation[b].inverse() * l).component_div(&self.inertia[b]);
            let u = v + w.cross(&(spheres.position[s] - self.position[b]));
            0.5 * self.mass[b] / f64::from(count[b]) * u.norm_squared()
        })
    }

    /// The velocity (m/s) and angular momentum (world frame, kg m^2/s) of body `i` at the
    /// instant of the positions: symplectic Euler's lie half a step behind (it is leapfrog),
    /// so they are v + (F / m + g) dt / 2 and L + M dt / 2, with the force F and torque M of
    /// this step and `gravity` g in m/s^2.
    #[inline]
    fn momenta_at_positions(&self, i: usize, gravity: &Vec3, dt: f64) -> (Vec3, Vec3) {
        let half = 0.5 * dt;
        (
            self.velocity[i] + (self.force[i] / self.mass[i] + gravity) * half,
            self.angular_momentum[i] + self.torque[i] * half,
        )
    }

    /// Potential energy, J (paper Eq. 8): sum of m g h with h the height of the centre of mass
    /// above `datum`, measured against `gravity`.
    pub fn potential_energy(&self, gravity: &Vec3, datum: f64) -> f64 {
        let g = gravity.norm();
        if g == 0.0 {
            return 0.0;
        }
        let up = -gravity / g;
        parallel::sum(self.len(), |i| {
            self.mass[i] * g * (up.dot(&self.position[i]) - datum)
        })
    }

    /// Total mass, kg.
    pub fn total_mass(&self) -> f64 {
        self.mass.iter().sum()
    }

    /// The bodies renumbered: body `k` is body `from[k]` of this set.
    pub fn gathered(&self, from: &[u32]) -> Self {
        Self {
            position: gathered(&self.position, from),
            velocity: gathered(&self.velocity, from),
            orientation: gathered(&self.orientation, from),
            angular_momentum: gathered(&self.angular_momentum, from),
            angular_velocity: gathered(&self.angular_velocity, from),
            mass: gathered(&self.mass, from),
            inverse_mass: gathered(&self.inverse_mass, from),
            inertia: gathered(&self.inertia, from),
            rotor: gathered(&self.rotor, from),
            force: gathered(&self.force, from),
            torque: gathered(&self.torque, from),
            frozen: gathered(&self.frozen, from),
        }
    }

    /// Freezes body `i` where it is, returning the kinetic energy it had (J, as in
    /// [`BodySet::kinetic_energy`], with this step's force and torque).
    pub fn freeze(&mut self, i: usize, gravity: &Vec3, dt: f64) -> f64 {
        let kinetic = self.kinetic_energy_of(i, gravity, dt);
        self.frozen[i] = true;
        self.velocity[i] = Vec3::zeros();
        self.angular_momentum[i] = Vec3::zeros();
        self.angular_velocity[i] = Vec3::zeros();
        kinetic
    }
}
