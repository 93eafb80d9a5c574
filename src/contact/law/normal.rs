//! Normal elastic part: a linear spring (paper Eq. 6; ESyS-Particle's linear elastic
//! interaction). Keeps no history.

use std::f64::consts::PI;

/// Normal stiffness K_n = pi E Rbar / 2, N/m (paper Eq. 6), with E in Pa and the mean radius
/// Rbar in m.
#[inline]
pub fn stiffness(youngs_modulus: f64, mean_radius: f64) -> f64 {
    PI * youngs_modulus * mean_radius / 2.0
}

/// Mean radius Rbar = (r_1 + r_2) / 2 of two spheres, m (paper Eq. 6).
#[inline]
pub fn mean_radius(r1: f64, r2: f64) -> f64 {
    0.5 * (r1 + r2)
}

/// Mean radius of a sphere against a flat face, m: the face acts as the sphere's mirror
/// image, so Rbar = r (REFERENCE.md section 1, wall stiffness).
#[inline]
pub fn flat_face_radius(r: f64) -> f64 {
    r
}

/// Young's modulus of a pair of materials, Pa: the harmonic mean 2 E_1 E_2 / (E_1 + E_2)
/// (two half-springs in series; equal moduli give E, the paper's case).
#[inline]
pub fn mixed_modulus(e1: f64, e2: f64) -> f64 {
    2.0 * e1 * e2 / (e1 + e2)
}

/// Elastic normal force K_n U_n, N (positive: repulsive), for overlap U_n in m.
#[inline]
pub fn force(kn: f64, overlap: f64) -> f64 {
    kn * overlap
}

/// Elastic energy of the normal spring F_n^2 / (2 K_n) = K_n U_n^2 / 2, J (paper Eq. 10).
#[inline]
pub fn energy(kn: f64, overlap: f64) -> f64 {
    0.5 * kn * overlap * overlap
}
