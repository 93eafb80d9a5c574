//! Finding candidate contact pairs: Verlet lists with a skin, rebuilt when the spheres' moves
//! may have closed a gap of a whole skin (`moves.rs`) or a wall has gone. Two searches propose
//! the pairs: parry's bounding volume hierarchy ([`BvhSearch`], the Rapier engine) and
//! slitflow's own uniform cell grid ([`GridSearch`], the custom core); the gap itself decides
//! ([`near_pair`], [`near_wall`]). When only a few spheres have moved, only they are
//! searched again (`movers.rs`).

mod bvh;
mod grid;
mod movers;
mod moves;
mod skin;
mod sphere_cells;
mod wall_cells;

pub use bvh::BvhSearch;
pub use grid::GridSearch;
pub use movers::{Movers, Scope};
pub use skin::{SkinTracker, Staleness};

use crate::body::SphereSet;
use crate::contact::ContactList;
use crate::geometry::Wall;
use rayon::prelude::*;

/// Candidate pairs found by one rebuild.
#[derive(Debug, Clone, Default)]
pub struct Candidates {
    /// (sphere, sphere) pairs of different bodies, lower index first.
    pub sphere_pairs: Vec<(u32, u32)>,
    /// (sphere, wall) pairs.
    pub wall_pairs: Vec<(u32, u32)>,
}

impl Candidates {
    /// Adds the pairs of the lists `spheres` and `walls` that no mover is in: those a partial
    /// rebuild keeps (`movers.rs`).
    pub fn keep(&mut self, spheres: &ContactList, walls: &ContactList, movers: &Movers) {
        let still = |s: u32| !movers.is_mover[s as usize];
        let kept = |pairs: &mut Vec<(u32, u32)>, list: &ContactList, both: bool| {
            pairs.par_extend(
                (list.pairs.par_iter())
                    .filter(|&&(a, b)| still(a) && (!both || still(b)))
                    .copied(),
            )
        };
        kept(&mut self.sphere_pairs, spheres, true);
        kept(&mut self.wall_pairs, walls, false);
    }
}

/// The search that proposes candidate pairs.
pub enum Search {
    /// parry's BVH (boxed: it keeps its tree between rebuilds).
    Bvh(Box<BvhSearch>),
    /// slitflow's cell grid (boxed: it keeps its walls' cells between rebuilds).
    Grid(Box<GridSearch>),
}

/// Verlet-list detection: when to rebuild, and the search that rebuilds.
pub struct Detector {
    /// When the lists are stale.
    pub tracker: SkinTracker,
    /// Who finds the pairs.
    pub search: Search,
}

impl Search {
    /// Forgets what the search kept of the spheres (they were renumbered).
    pub fn forget_spheres(&mut self) {
        if let Search::Bvh(s) = self {
            s.forget_spheres();
        }
    }
}

impl Detector {
    /// Lists every pair of spheres of different bodies whose gap is below the skin (plus the
    /// partner's slack) with a sphere of `scope`, lower index first, and every pair of a sphere
    /// of `scope` and a wall present (`present[w]`) whose gap is below the skin.
    pub fn rebuild(
        &mut self,
        spheres: &SphereSet,
        walls: &[Wall],
        present: &[bool],
        scope: Scope,
    ) -> Candidates {
        let skin = self.tracker.skin();
        match &mut self.search {
            Search::Bvh(s) => s.find(spheres, walls, present, skin, scope),
            Search::Grid(s) => s.find(spheres, walls, present, skin, scope),
        }
    }
}

/// True when spheres `i` and `j` belong to different bodies and their gap is below `skin`.
#[inline]
pub fn near_pair(spheres: &SphereSet, i: usize, j: usize, skin: f64) -> bool {
    let reach = spheres.radius[i] + spheres.radius[j] + skin;
    spheres.body[i] != spheres.body[j]
        && (spheres.position[i] - spheres.position[j]).norm_squared() < reach * reach
}

/// True when sphere `s` is closer than `skin` to `wall`.
#[inline]
pub fn near_wall(spheres: &SphereSet, s: usize, wall: &Wall, skin: f64) -> bool {
    wall.contact(&spheres.position[s], spheres.radius[s] + skin)
        .is_some()
}

/// Every (sphere, plane) pair closer than `skin`, for the planes present and the spheres of
/// `scope`: unbounded walls, tested against every such sphere by both searches, on all
/// threads, in sphere order.
fn plane_pairs(
    spheres: &SphereSet,
    walls: &[Wall],
    (present, scope): (&[bool], Scope),
    skin: f64,
    out: &mut Vec<(u32, u32)>,
) {
    for (w, wall) in walls.iter().enumerate() {
        if present[w] && wall.bounds().is_none() {
            out.par_extend(
                (0..spheres.len())
                    .into_par_iter()
                    .filter(|&s| scope.searches(s) && near_wall(spheres, s, wall, skin))
                    .map(|s| (s as u32, w as u32)),
            );
        }
    }
}
