//! Normal viscous damping (paper Eq. 6, added by the paper's authors to ESyS-Particle). Keeps
//! no history.

/// Damping coefficient c = 2 beta sqrt(0.5 (m_A + m_B) K_n), N s/m (paper Eq. 6), with the
/// body masses in kg and K_n in N/m. For two equal bodies the damping ratio is sqrt(2) beta.
#[inline]
pub fn coefficient(beta: f64, mass_a: f64, mass_b: f64, kn: f64) -> f64 {
    2.0 * beta * (0.5 * (mass_a + mass_b) * kn).sqrt()
}

/// The mass that stands for a wall in [`coefficient`], kg: the particle's own, the wall
/// acting as its mirror image (the convention of the wall stiffness, REFERENCE.md section 1),
/// which makes the damping ratio of a wall contact beta.
#[inline]
pub fn wall_partner_mass(particle_mass: f64) -> f64 {
    particle_mass
}

/// Damping force F_n^d = -c v_n along the normal, N, with v_n the normal relative velocity in
/// m/s (positive when separating).
#[inline]
pub fn force(c: f64, vn: f64) -> f64 {
    -c * vn
}

/// Energy taken by the dashpot over one step, J: minus the work F_n^d du_n of the damping
/// force over the normal displacement du_n = v_n dt (paper Eq. 11), that is c v_n^2 dt.
#[inline]
pub fn dissipation(c: f64, vn: f64, dt: f64) -> f64 {
    c * vn * vn * dt
}
