//! Materials resolved from the scenario, and the coefficients of every pair of them.

use crate::scenario::Scenario;

/// Index of a material in the [`MaterialTable`].
pub type MaterialId = u16;

/// Elastic properties of a material (paper Table 1).
#[derive(Debug, Clone, PartialEq)]
pub struct Material {
    /// Name from the scenario.
    pub name: String,
    /// Young's modulus E, Pa.
    pub youngs_modulus: f64,
    /// Poisson's ratio nu.
    pub poisson_ratio: f64,
    /// Bulk density rho_1, kg/m^3.
    pub density: f64,
}

/// Friction and damping of one pair of materials.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PairCoefficients {
    /// Coulomb friction coefficient mu.
    pub friction: f64,
    /// Damping coefficient beta (paper Eq. 6).
    pub damping: f64,
}

/// All materials of a run and their pair coefficients.
#[derive(Debug, Clone)]
pub struct MaterialTable {
    materials: Vec<Material>,
    pairs: Vec<PairCoefficients>,
}

impl MaterialTable {
    /// Resolves the materials and interactions of a validated scenario.
    pub fn from_scenario(s: &Scenario) -> Self {
        let materials: Vec<Material> = s
            .materials
            .iter()
            .map(|m| Material {
                name: m.name.clone(),
                youngs_modulus: m.youngs_modulus,
                poisson_ratio: m.poisson_ratio,
                density: m.density,
            })
            .collect();
        let n = materials.len();
        let mut table = Self {
            materials,
            pairs: vec![PairCoefficients::default(); n * n],
        };
        for p in &s.interactions {
            let (a, b) = (table.id(&p.materials[0]), table.id(&p.materials[1]));
            let c = PairCoefficients {
                friction: p.friction,
                damping: p.damping,
            };
            table.pairs[a as usize * n + b as usize] = c;
            table.pairs[b as usize * n + a as usize] = c;
        }
        table
    }

    /// The id of material `name`; the scenario was validated, so it exists.
    pub fn id(&self, name: &str) -> MaterialId {
        self.materials
            .iter()
            .position(|m| m.name == name)
            .expect("material names are validated on load") as MaterialId
    }

    /// The material with id `id`.
    pub fn get(&self, id: MaterialId) -> &Material {
        &self.materials[id as usize]
    }

    /// Coefficients of the pair (`a`, `b`).
    pub fn pair(&self, a: MaterialId, b: MaterialId) -> PairCoefficients {
        self.pairs[a as usize * self.materials.len() + b as usize]
    }
}
