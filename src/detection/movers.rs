//! Partial rebuilds: when the lists are stale because a few spheres have moved (no wall has
//! gone, no renumbering is due), only those spheres are searched again and the rest of the
//! lists is kept.
//!
//! Each sphere i keeps the place X_i where it was last searched, and D_i = x_i - X_i is its
//! displacement since (m). A partial rebuild searches again the spheres with |D_i| > s / 4,
//! the movers, and puts their X_i where they are. A mover i lists every sphere j whose gap
//! is below s + |D_j| (D_j as it stands then, 0 for another mover) and every wall whose gap
//! is below s. Take a pair (i, j) that is not listed, last searched at t' from i's side
//! (D_i(t') = 0): since then its centres' distance has changed by at most
//! |D_i(t) - D_j(t) + D_j(t')| <= |D_i(t) - D_j(t)| + |D_j(t')|, so its gap is at least
//! s - |D_i(t) - D_j(t)|. A sphere and a wall likewise keep a gap of at least s - |D_i|. The
//! lists therefore hold every contact under the very conditions of [`super::moves`], with
//! each sphere's D measured from its own place; a whole rebuild is the case where every
//! sphere is a mover.
//!
//! Spheres that are not movers stay within s / 4 of their places, so a mover's search reaches
//! at most 1.25 s. More than one sphere in [`MAX_SHARE`] a mover, and a whole rebuild costs
//! hardly more.

use crate::math::Vec3;
use rayon::prelude::*;

/// A sphere farther than this fraction of the skin from its place is searched again.
const THRESHOLD: f64 = 0.25;
/// A partial rebuild is made when at most one sphere in this many is a mover.
pub const MAX_SHARE: usize = 8;

/// The spheres a partial rebuild searches again, and how far the others lie from their
/// places.
#[derive(Debug, Clone, PartialEq)]
pub struct Movers {
    /// The movers, ascending.
    pub list: Vec<u32>,
    /// True for a mover, by sphere.
    pub is_mover: Vec<bool>,
    /// |D_j| of every sphere j after the movers' places are put where they are, m (0 for a
    /// mover).
    pub slack: Vec<f64>,
    /// The largest slack, m.
    pub widest: f64,
}

impl Movers {
    /// The movers of spheres at `positions` (m) last searched at `reference` (m) with a skin
    /// of `skin` m; `None` when more than one sphere in [`MAX_SHARE`] is one.
    pub fn find(positions: &[Vec3], reference: &[Vec3], skin: f64) -> Option<Self> {
        let threshold = THRESHOLD * skin;
        let slack: Vec<f64> = positions
            .par_iter()
            .zip(reference)
            .map(|(x, x0)| (x - x0).norm())
            .collect();
        let is_mover: Vec<bool> = slack.par_iter().map(|&d| d > threshold).collect();
        let list: Vec<u32> = (0..positions.len() as u32)
            .filter(|&s| is_mover[s as usize])
            .collect();
        if list.len() * MAX_SHARE > positions.len() {
            return None;
        }
        let slack: Vec<f64> = slack
            .into_iter()
            .zip(&is_mover)
            .map(|(d, &m)| if m { 0.0 } else { d })
            .collect();
        let widest = slack.iter().copied().fold(0.0, f64::max);
        Some(Self {
            list,
            is_mover,
            slack,
            widest,
        })
    }
}

/// Which spheres a rebuild searches, and how far their searches reach.
#[derive(Debug, Clone, Copy)]
pub enum Scope<'a> {
    /// Every sphere (a whole rebuild).
    All,
    /// The movers (a partial rebuild).
    Movers(&'a Movers),
}

impl Scope<'_> {
    /// True when sphere `s` is searched.
    #[inline]
    pub fn searches(&self, s: usize) -> bool {
        match self {
            Scope::All => true,
            Scope::Movers(m) => m.is_mover[s],
        }
    }

    /// True when the search of sphere `s` lists its pair with sphere `t`: each pair once, from
    /// the lower of two searched spheres.
    #[inline]
    pub fn lists(&self, s: usize, t: usize) -> bool {
        t != s && (t > s || !self.searches(t))
    }

    /// How much farther than the skin a searched sphere lists sphere `t`, m: its slack.
    #[inline]
    pub fn slack(&self, t: usize) -> f64 {
        match self {
            Scope::All => 0.0,
            Scope::Movers(m) => m.slack[t],
        }
    }

    /// The largest slack, m.
    pub fn widest(&self) -> f64 {
        match self {
            Scope::All => 0.0,
            Scope::Movers(m) => m.widest,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::body::SphereSet;
    use crate::detection::{Detector, Search, SkinTracker, Staleness};

    const SKIN: f64 = 0.004;

    /// Sphere 1 has gone 0.2 skins away from sphere 0, which has gone 0.6 skins across (and
    /// a sphere far away as far the other way, so that the lists are stale): a partial
    /// rebuild searches those two again and lists sphere 1 at a gap of 1.17 skins,
    /// under the skin plus sphere 1's slack (sphere 1 may come back 0.7 skins and sphere 0
    /// go 0.5 towards it before the lists are stale again), on both searches.
    #[test]
    fn a_mover_lists_a_sphere_out_to_the_skin_plus_its_slack() {
        let r = 0.01;
        for search in [Search::Bvh(Box::default()), Search::Grid(Box::default())] {
            let mut spheres = SphereSet::default();
            for b in 0..16 {
                spheres.push(b, Vec3::zeros(), r, 0);
                spheres.position[b as usize] = Vec3::new(0.0, 0.0, 0.1 * b as f64);
            }
            spheres.position[1] = Vec3::new(2.0 * r + 0.95 * SKIN, 0.0, 0.0);
            let mut detector = Detector {
                tracker: SkinTracker::new(SKIN),
                search,
            };
            detector.tracker.mark(&spheres, &[], 0.0);
            spheres.position[1].x += 0.2 * SKIN;
            spheres.position[0].y = 0.6 * SKIN;
            spheres.position[15].y = -0.6 * SKIN;
            let reference = detector.tracker.reference();
            let farthest = crate::detection::moves::farthest(&spheres.position, reference);
            detector.tracker.moved(farthest);
            let stale = detector.tracker.staleness(&spheres, &[], 0.0);
            assert_eq!(stale, Staleness::Moved);
            let movers = detector.tracker.movers(&spheres).expect("two movers of 16");
            assert_eq!(movers.list, vec![0, 15]);
            let gap = (spheres.position[1] - spheres.position[0]).norm() - 2.0 * r;
            assert!((1.15 * SKIN..1.2 * SKIN).contains(&gap), "gap {gap}");
            let found = detector.rebuild(&spheres, &[], &[], Scope::Movers(&movers));
            assert_eq!(found.sphere_pairs, vec![(0, 1)]);
        }
    }

    #[test]
    fn movers_are_the_spheres_past_a_quarter_skin_and_lose_their_slack() {
        let reference = vec![Vec3::zeros(); 16];
        let mut positions = reference.clone();
        positions[3].x = 0.26 * SKIN;
        positions[7].y = -0.24 * SKIN;
        positions[9].z = 2.0 * SKIN;
        let m = Movers::find(&positions, &reference, SKIN).unwrap();
        assert_eq!(m.list, vec![3, 9]);
        assert!(m.is_mover[3] && m.is_mover[9] && !m.is_mover[7]);
        assert_eq!((m.slack[3], m.slack[9]), (0.0, 0.0));
        assert!((m.slack[7] - 0.24 * SKIN).abs() < 1e-15);
        assert_eq!(m.widest, m.slack[7]);
        let scope = Scope::Movers(&m);
        assert!(scope.lists(3, 1) && scope.lists(1, 3) && scope.lists(3, 9));
        assert!(!scope.lists(9, 3) && !scope.lists(3, 3));
    }

    #[test]
    fn too_many_movers_make_a_whole_rebuild() {
        let reference = vec![Vec3::zeros(); 16];
        let mut positions = reference.clone();
        positions[0].x = SKIN;
        positions[1].x = SKIN;
        assert!(Movers::find(&positions, &reference, SKIN).is_some());
        positions[2].x = SKIN;
        assert_eq!(Movers::find(&positions, &reference, SKIN), None);
    }
}
