//! Finding candidate contact pairs: Verlet lists with a skin, rebuilt when the spheres' moves
//! may have closed a gap of a whole skin (`moves.rs`) or a wall has gone. Two searches propose
//! the pairs: parry's bounding volume hierarchy ([`BvhSearch`], the Rapier engine) and
//! slitflow's own uniform cell grid ([`GridSearch`], the custom core); the gap itself decides
//! ([`near_pair`], [`near_wall`]).

mod bvh;
mod grid;
mod moves;
mod skin;

pub use bvh::BvhSearch;
pub use grid::GridSearch;
pub use skin::SkinTracker;

use crate::body::SphereSet;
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

/// The search that proposes candidate pairs.
pub enum Search {
    /// parry's BVH (boxed: it keeps its tree between rebuilds).
    Bvh(Box<BvhSearch>),
    /// slitflow's cell grid.
    Grid(GridSearch),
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
    /// Lists every pair of spheres of different bodies whose gap is below the skin, and every
    /// sphere-wall pair likewise, for the walls present (`present[w]`).
    pub fn rebuild(&mut self, spheres: &SphereSet, walls: &[Wall], present: &[bool]) -> Candidates {
        let skin = self.tracker.skin();
        match &mut self.search {
            Search::Bvh(s) => s.find(spheres, walls, present, skin),
            Search::Grid(s) => s.find(spheres, walls, present, skin),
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

/// Every (sphere, plane) pair closer than `skin`, for the planes present: unbounded walls,
/// tested against every sphere by both searches, on all threads, in sphere order.
fn plane_pairs(
    spheres: &SphereSet,
    walls: &[Wall],
    present: &[bool],
    skin: f64,
    out: &mut Vec<(u32, u32)>,
) {
    for (w, wall) in walls.iter().enumerate() {
        if present[w] && wall.bounds().is_none() {
            out.par_extend(
                (0..spheres.len())
                    .into_par_iter()
                    .filter(|&s| near_wall(spheres, s, wall, skin))
                    .map(|s| (s as u32, w as u32)),
            );
        }
    }
}
