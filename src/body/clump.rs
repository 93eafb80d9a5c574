//! Geometry, mass and inertia of a two-sphere clump (REFERENCE.md section 2; paper Fig. 1).

use std::f64::consts::PI;

/// A clump of two equal spheres replacing a sphere of radius `R` in place.
///
/// alpha = l / r with l the distance from the clump centre to its far edge and r the
/// constituent radius; the clump keeps the replaced sphere's length, l = R, so r = R / alpha
/// and the centres are s = 2 r (alpha - 1) apart. alpha = 1 is the sphere itself.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ClumpGeometry {
    /// Radius R of the replaced sphere, m.
    pub replaced_radius: f64,
    /// Aspect ratio alpha.
    pub alpha: f64,
    /// Bulk density rho_1 of the replaced sphere, kg/m^3.
    pub bulk_density: f64,
}

impl ClumpGeometry {
    /// Constituent sphere radius r = R / alpha, m.
    pub fn sphere_radius(&self) -> f64 {
        self.replaced_radius / self.alpha
    }

    /// Distance between the two centres s = 2 r (alpha - 1), m.
    pub fn spacing(&self) -> f64 {
        2.0 * self.sphere_radius() * (self.alpha - 1.0)
    }

    /// Density of each constituent sphere, rho_1 alpha^3 / 2, kg/m^3 (paper Table 1: 4472 and
    /// 10600 for alpha 1.5 and 2), so that two full spheres weigh what the replaced one did.
    /// A sphere (alpha = 1) is one body of density rho_1.
    pub fn sphere_density(&self) -> f64 {
        if self.is_sphere() {
            self.bulk_density
        } else {
            self.bulk_density * self.alpha.powi(3) / 2.0
        }
    }

    /// True for alpha = 1: a single sphere, not a clump.
    pub fn is_sphere(&self) -> bool {
        self.alpha == 1.0
    }

    /// Mass of one constituent sphere, kg: rho 4/3 pi r^3 (evaluated in the order parry uses
    /// for a ball, so that the two engines agree to the bit).
    fn sphere_mass(&self) -> f64 {
        let r = self.sphere_radius();
        PI * r * r * r * 4.0 / 3.0 * self.sphere_density()
    }

    /// Mass, kg: the sum of the two full constituent spheres (overlap counted twice), which
    /// equals rho_1 4/3 pi R^3, the replaced sphere's mass.
    pub fn mass(&self) -> f64 {
        let m_s = self.sphere_mass();
        if self.is_sphere() {
            m_s
        } else {
            m_s + m_s
        }
    }

    /// Principal moments of inertia, kg m^2: (about the axis, across the axis). Each sphere
    /// contributes 2/5 m_s r^2, plus the parallel-axis term m_s (s/2)^2 across the axis.
    pub fn principal_inertia(&self) -> (f64, f64) {
        let (r, m_s) = (self.sphere_radius(), self.sphere_mass());
        let own = r * r * 2.0 / 5.0 * m_s;
        if self.is_sphere() {
            return (own, own);
        }
        let half = self.spacing() / 2.0;
        let across = own + m_s * half * half;
        (own + own, across + across)
    }
}
