//! When the candidate lists must be rebuilt.

use crate::body::SphereSet;
use crate::geometry::Wall;
use crate::math::Vec3;
use crate::parallel::piece;
use rayon::prelude::*;

/// Positions and walls at the last rebuild, and the skin, m.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct SkinTracker {
    skin: f64,
    reference: Vec<Vec3>,
    present: Vec<bool>,
    rebuilds: u64,
}

impl SkinTracker {
    /// A tracker for a skin of `skin` m, stale until the first rebuild.
    pub fn new(skin: f64) -> Self {
        Self {
            skin,
            reference: Vec::new(),
            present: Vec::new(),
            rebuilds: 0,
        }
    }

    /// The skin, m.
    pub fn skin(&self) -> f64 {
        self.skin
    }

    /// Number of rebuilds so far.
    pub fn rebuilds(&self) -> u64 {
        self.rebuilds
    }

    /// The walls present at the last rebuild.
    pub fn present(&self) -> &[bool] {
        &self.present
    }

    /// True when the lists must be rebuilt: never built, a sphere has moved more than half
    /// the skin since the last build (so a pair may have closed a gap of a whole skin), or the
    /// set of walls present at `t` changed.
    pub fn is_stale(&self, spheres: &SphereSet, walls: &[Wall], t: f64) -> bool {
        if self.reference.len() != spheres.len()
            || walls
                .iter()
                .zip(&self.present)
                .any(|(w, &p)| w.is_present(t) != p)
        {
            return true;
        }
        let limit = 0.25 * self.skin * self.skin;
        let span = piece(spheres.len());
        spheres
            .position
            .par_chunks(span)
            .zip(self.reference.par_chunks(span))
            .any(|(x, x0)| {
                x.iter()
                    .zip(x0)
                    .any(|(x, x0)| (x - x0).norm_squared() > limit)
            })
    }

    /// Records a rebuild at the current positions and time `t`.
    pub fn mark(&mut self, spheres: &SphereSet, walls: &[Wall], t: f64) {
        self.rebuilds += 1;
        self.reference.clone_from(&spheres.position);
        self.present = walls.iter().map(|w| w.is_present(t)).collect();
    }
}
