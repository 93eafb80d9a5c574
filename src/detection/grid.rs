//! Candidate search with slitflow's own grids (the custom core engine): no parry, no Rapier.
//! Spheres are counting-sorted into the cells of a dense lattice over their bounds, a third
//! as wide as the widest reach of a pair ([`SphereCells`]); each sphere searched looks at the
//! cells its reach overlaps. Bounded walls are entered in every cell, as wide as the largest
//! sphere diameter plus the skin, their bounds reach ([`WallCells`], kept while the walls
//! stay). The spheres are searched on all threads, their pairs kept in sphere order (the
//! lists sort them anyway), so the candidates are the same on any number of threads.

use super::sphere_cells::SphereCells;
use super::wall_cells::WallCells;
use super::{near_pair, near_wall, plane_pairs, Candidates, Scope};
use crate::body::SphereSet;
use crate::geometry::Wall;
use rayon::prelude::*;

/// Sphere cells across the widest reach h of a pair. A sphere's search, of reach rho <= h,
/// then proposes the spheres of about (2 rho + h / 3)^3 around it, 8-13 h^3, against 27 h^3
/// for the 27 cells of width h around its own.
const CELLS_PER_REACH: f64 = 3.0;

/// Cell-grid search.
#[derive(Debug, Default)]
pub struct GridSearch {
    spheres: SphereCells,
    walls: Option<WallCells>,
}

impl GridSearch {
    /// The candidates of the spheres of `scope` at the current positions. A pair's reach (the
    /// centre distance below which it is listed) is at most h = 2 r_max + skin + the scope's
    /// largest slack, m.
    pub fn find(
        &mut self,
        spheres: &SphereSet,
        walls: &[Wall],
        present: &[bool],
        skin: f64,
        scope: Scope,
    ) -> Candidates {
        let r_max = spheres.radius.iter().copied().fold(0.0, f64::max);
        let h = 2.0 * r_max + skin + scope.widest();
        self.spheres.sort(&spheres.position, h / CELLS_PER_REACH);

        let mut out = Candidates::default();
        let searched = || {
            (spheres.position.par_iter())
                .enumerate()
                .filter(|(s, _)| scope.searches(*s))
        };
        let cells = &self.spheres;
        out.sphere_pairs
            .par_extend(searched().flat_map_iter(|(s, x)| {
                let reach = spheres.radius[s] + r_max + skin + scope.widest();
                (cells.near(x, reach))
                    .filter(move |&t| {
                        scope.lists(s, t) && near_pair(spheres, s, t, skin + scope.slack(t))
                    })
                    .map(move |t| (s.min(t) as u32, s.max(t) as u32))
            }));

        plane_pairs(spheres, walls, (present, scope), skin, &mut out.wall_pairs);
        let (kept, width) = (self.walls.take(), 2.0 * r_max + skin);
        let made = WallCells::new(kept, walls, present, width, r_max + skin);
        let wall_cells = &*self.walls.insert(made);
        out.wall_pairs
            .par_extend(searched().flat_map_iter(|(s, x)| {
                (wall_cells.near(x))
                    .filter(move |&w| near_wall(spheres, s, &walls[w as usize], skin))
                    .map(move |w| (s as u32, w))
            }));
        out
    }
}
