//! The paper's contact law (REFERENCE.md section 1), made of three parts, each in its own
//! module with its pair-coefficient mixing and the history it keeps:
//!
//! - [`normal`]: linear spring K_n = pi E Rbar / 2 (paper Eq. 6); no history.
//! - [`damping`]: normal dashpot -2 beta sqrt(0.5 (m_A + m_B) K_n) v_n (paper Eq. 6); no
//!   history.
//! - [`tangential`]: incremental spring K_s = K_n / (2 (1 + nu)) (paper Eq. 7) with the Coulomb
//!   limit mu |F_n elastic|; keeps the tangential force of each contact, reset on separation.
//!
//! A pair's coefficients come in two parts: [`SizedParams`] (K_n and the dashpot, set by the
//! spheres' radii and the bodies' masses), mixed once and kept with the candidate pair, and
//! [`MaterialParams`] (what K_s is mixed with, and mu), set by the materials and looked up
//! when the pair touches; [`PairParams::of`] joins them.
//!
//! [`evaluate`] composes them for one contact and reports its losses of this step (paper
//! Eq. 11-12); [`elastic_energy`] gives the energy it stores (paper Eq. 10), which is a state
//! and so is asked for only when the energy is sampled.

pub mod damping;
pub mod normal;
pub mod tangential;

use super::kernel::ContactGeometry;
use crate::math::Vec3;

/// Coefficients of one contact, as the law reads them.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PairParams {
    /// Normal stiffness K_n, N/m.
    pub kn: f64,
    /// Tangential stiffness K_s, N/m.
    pub ks: f64,
    /// Damping coefficient 2 beta sqrt(0.5 (m_A + m_B) K_n), N s/m.
    pub damping: f64,
    /// Friction coefficient mu.
    pub friction: f64,
}

/// The coefficients of a pair that depend on its spheres' radii and its bodies' masses,
/// mixed once when the pair becomes a candidate and kept beside it in the candidate list:
/// 16 bytes a pair, which the force pass streams every step.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct SizedParams {
    /// Normal stiffness K_n, N/m (paper Eq. 6).
    pub kn: f64,
    /// Damping coefficient 2 beta sqrt(0.5 (m_A + m_B) K_n), N s/m (paper Eq. 6).
    pub damping: f64,
}

/// The coefficients of a pair that depend on its materials alone, looked up for each
/// touching pair instead of being kept in the list.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MaterialParams {
    /// Poisson's ratio K_s is mixed with (paper Eq. 7).
    pub poisson_ratio: f64,
    /// Friction coefficient mu.
    pub friction: f64,
}

impl MaterialParams {
    /// The material part of a pair of a sphere of Poisson's ratio `nu_a` with a partner of
    /// ratio `nu_b` (`None` for a wall, which takes the particle's: REFERENCE.md section 1,
    /// wall stiffness) and pair friction `friction`.
    #[inline]
    pub fn new(nu_a: f64, nu_b: Option<f64>, friction: f64) -> Self {
        Self {
            poisson_ratio: nu_b.map_or(nu_a, |nu_b| tangential::mixed_poisson_ratio(nu_a, nu_b)),
            friction,
        }
    }
}

/// One side of a contact: what the law needs to know of it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Side {
    /// Radius of the sphere, m (of the fixed sphere for a bed sphere; unused for flat walls).
    pub radius: f64,
    /// Mass of the body the sphere belongs to, kg.
    pub mass: f64,
    /// Young's modulus, Pa.
    pub youngs_modulus: f64,
    /// Poisson's ratio.
    pub poisson_ratio: f64,
}

/// The partner of a contact.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Partner {
    /// Another moving sphere.
    Sphere(Side),
    /// A fixed sphere of radius (m).
    FixedSphere(f64),
    /// A flat wall (plane or box face).
    Flat,
}

impl PairParams {
    /// Mixes the coefficients of sphere `a` against `partner` with pair friction `mu` and
    /// damping coefficient `beta`. Walls take the particle's E and nu and behave as the
    /// particle's mirror image (REFERENCE.md section 1, wall stiffness).
    pub fn mix(a: &Side, partner: &Partner, friction: f64, beta: f64) -> Self {
        let nu_b = match partner {
            Partner::Sphere(b) => Some(b.poisson_ratio),
            Partner::FixedSphere(_) | Partner::Flat => None,
        };
        Self::of(
            &SizedParams::mix(a, partner, beta),
            &MaterialParams::new(a.poisson_ratio, nu_b, friction),
        )
    }

    /// The coefficients of a pair from its two parts: K_s = K_n / (2 (1 + nu)) (paper Eq. 7).
    #[inline]
    pub fn of(sized: &SizedParams, material: &MaterialParams) -> Self {
        Self {
            kn: sized.kn,
            ks: tangential::stiffness(sized.kn, material.poisson_ratio),
            damping: sized.damping,
            friction: material.friction,
        }
    }
}

impl SizedParams {
    /// Mixes K_n and the dashpot of sphere `a` against `partner` with damping coefficient
    /// `beta` (paper Eq. 6); walls as in [`PairParams::mix`].
    pub fn mix(a: &Side, partner: &Partner, beta: f64) -> Self {
        let (rbar, youngs, mass_b) = match partner {
            Partner::Sphere(b) => (
                normal::mean_radius(a.radius, b.radius),
                normal::mixed_modulus(a.youngs_modulus, b.youngs_modulus),
                b.mass,
            ),
            Partner::FixedSphere(r) => (
                normal::mean_radius(a.radius, *r),
                a.youngs_modulus,
                damping::wall_partner_mass(a.mass),
            ),
            Partner::Flat => (
                normal::flat_face_radius(a.radius),
                a.youngs_modulus,
                damping::wall_partner_mass(a.mass),
            ),
        };
        let kn = normal::stiffness(youngs, rbar);
        Self {
            kn,
            damping: damping::coefficient(beta, a.mass, mass_b, kn),
        }
    }
}

/// Force on sphere `A` of one contact and the energy it loses this step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactForce {
    /// Total force on `A`, N (the partner receives the opposite).
    pub force: Vec3,
    /// Energy taken by the dashpot this step, J (paper Eq. 11).
    pub damping_loss: f64,
    /// Energy taken by sliding this step, J (paper Eq. 12).
    pub friction_loss: f64,
}

/// Evaluates the law for a contact of geometry `g`, relative velocity `v_rel` of `A`'s
/// material point at the contact with respect to the partner's (m/s), time step `dt` (s),
/// and the contact's tangential history.
#[inline]
pub fn evaluate(
    p: &PairParams,
    g: &ContactGeometry,
    v_rel: &Vec3,
    dt: f64,
    history: &mut tangential::History,
) -> ContactForce {
    let vn = v_rel.dot(&g.normal);
    let elastic = normal::force(p.kn, g.overlap);
    let dashpot = damping::force(p.damping, vn);
    let ds = (v_rel - g.normal * vn) * dt;
    let friction_loss =
        tangential::update(history, &g.normal, &ds, p.ks, p.friction * elastic.abs());
    ContactForce {
        force: g.normal * (elastic + dashpot) + history.force,
        damping_loss: damping::dissipation(p.damping, vn, dt),
        friction_loss,
    }
}

/// Elastic energy stored in a contact of overlap `overlap` (m) whose tangential spring is
/// `history` (as [`evaluate`] left it), J: 0.5 K_n U_n^2 + F_t^2 / (2 K_s) (paper Eq. 10).
#[inline]
pub fn elastic_energy(p: &PairParams, overlap: f64, history: &tangential::History) -> f64 {
    normal::energy(p.kn, overlap) + tangential::energy(history, p.ks)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A grain of radius 10 mm, mass 11 g, Young's modulus 1e8 Pa and Poisson's ratio
    /// `poisson_ratio`.
    fn grain(poisson_ratio: f64) -> Side {
        Side {
            radius: 0.01,
            mass: 0.011,
            youngs_modulus: 1e8,
            poisson_ratio,
        }
    }

    #[test]
    fn walls_mirror_the_particle() {
        let a = grain(0.25);
        let flat = PairParams::mix(&a, &Partner::Flat, 0.176, 0.01);
        let twin = PairParams::mix(&a, &Partner::Sphere(a), 0.176, 0.01);
        assert_eq!(flat, twin, "a flat wall is the particle's mirror image");
        let kn = std::f64::consts::PI * 1e8 * 0.01 / 2.0;
        assert!((flat.kn - kn).abs() < 1e-9 * kn);
        assert!((flat.ks - kn / 2.5).abs() < 1e-9 * kn);
        assert!((flat.damping - 2.0 * 0.01 * (0.011 * kn).sqrt()).abs() < 1e-15);
    }

    /// K_s of a sphere pair takes the mean of the two Poisson's ratios, that of a wall
    /// pair the particle's, and the friction is the pair's: looked up apart from K_n, they
    /// give the coefficients the whole mixing gives.
    #[test]
    fn the_shear_stiffness_mixes_the_poisson_ratios_of_spheres_and_not_of_walls() {
        let (a, b) = (grain(0.2), grain(0.3));
        let pair = PairParams::mix(&a, &Partner::Sphere(b), 0.5, 0.01);
        assert!((pair.ks - pair.kn / 2.5).abs() < 1e-12 * pair.kn);
        assert_eq!(pair.friction, 0.5);
        let wall = PairParams::mix(&a, &Partner::Flat, 0.2, 0.01);
        assert!((wall.ks - wall.kn / 2.4).abs() < 1e-12 * wall.kn);
        let sized = SizedParams::mix(&a, &Partner::Sphere(b), 0.01);
        let looked_up = MaterialParams::new(0.2, Some(0.3), 0.5);
        assert_eq!(PairParams::of(&sized, &looked_up), pair);
    }

    #[test]
    fn the_coulomb_limit_uses_the_elastic_normal_force_only() {
        let p = PairParams {
            kn: 1000.0,
            ks: 400.0,
            damping: 5.0,
            friction: 0.5,
        };
        let g = ContactGeometry {
            normal: Vec3::z(),
            overlap: 1e-3,
            point: Vec3::zeros(),
        };
        let mut h = tangential::History::default();
        // Approaching fast: the dashpot adds to the normal force but not to the limit.
        let f = evaluate(&p, &g, &Vec3::new(10.0, 0.0, -1.0), 1e-3, &mut h);
        assert!((f.force.z - (1.0 + 5.0)).abs() < 1e-12);
        assert!((f.force.x + 0.5).abs() < 1e-12);
        assert!((f.damping_loss - 5.0 * 1e-3).abs() < 1e-15);
    }
}
