//! Candidate search with slitflow's own uniform grid of cells (the custom core engine): no
//! parry, no Rapier. Spheres are sorted by cell; each sphere searched looks at its own and
//! the 26 neighbouring cells. Bounded walls are entered in every cell their bounds reach.
//! The spheres are searched on all threads, their pairs kept in sphere order (the lists
//! sort them anyway), so the candidates are the same on any number of threads.

use super::{near_pair, near_wall, plane_pairs, Candidates, Scope};
use crate::body::SphereSet;
use crate::geometry::Wall;
use crate::math::Vec3;
use foldhash::fast::FixedState;
use rayon::prelude::*;
use std::collections::HashMap;

/// Cells per axis are packed in 21 bits; coordinates are clamped to this range (a sphere so
/// far away only shares a cell with other strays, and the gap still decides).
const HALF_RANGE: i64 = 1 << 20;
/// A wall whose bounds cover more cells than this is tested against every sphere instead.
const MAX_WALL_CELLS: i64 = 1 << 20;

/// Uniform cell-grid search.
#[derive(Debug, Default)]
pub struct GridSearch {
    cells: Vec<(u64, u32)>,
    wall_cells: Vec<(u64, u32)>,
}

impl GridSearch {
    /// The candidates of the spheres of `scope` at the current positions, with cells as wide
    /// as the largest sphere diameter plus the skin and the scope's largest slack.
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
        let cell =
            |x: &Vec3| x.map(|c| ((c / h).floor() as i64).clamp(-HALF_RANGE, HALF_RANGE - 1));
        self.cells.clear();
        self.cells.par_extend(
            (spheres.position.par_iter())
                .enumerate()
                .map(|(s, x)| (key(&cell(x)), s as u32)),
        );
        self.cells.par_sort_unstable();
        let sphere_runs = &runs(&self.cells);

        let mut out = Candidates::default();
        let searched = || {
            (spheres.position.par_iter())
                .enumerate()
                .filter(|(s, _)| scope.searches(*s))
        };
        let cells = &self.cells;
        out.sphere_pairs
            .par_extend(searched().flat_map_iter(|(s, x)| {
                let c = cell(x);
                neighbourhood()
                    .filter_map(move |d| sphere_runs.get(&key(&(c + d))))
                    .flat_map(|&(start, end)| &cells[start..end])
                    .map(|&(_, t)| t as usize)
                    .filter(move |&t| {
                        scope.lists(s, t) && near_pair(spheres, s, t, skin + scope.slack(t))
                    })
                    .map(move |t| (s.min(t) as u32, s.max(t) as u32))
            }));

        plane_pairs(spheres, walls, (present, scope), skin, &mut out.wall_pairs);
        self.wall_cells.clear();
        let reach = Vec3::repeat(r_max + skin);
        for (w, wall) in walls.iter().enumerate() {
            let Some((lo, hi)) = wall.bounds().filter(|_| present[w]) else {
                continue;
            };
            let (a, b) = (cell(&(lo - reach)), cell(&(hi + reach)));
            let span = b - a + nalgebra::Vector3::repeat(1);
            if span.x * span.y * span.z > MAX_WALL_CELLS {
                out.wall_pairs.extend(
                    (0..spheres.len())
                        .filter(|&s| scope.searches(s) && near_wall(spheres, s, wall, skin))
                        .map(|s| (s as u32, w as u32)),
                );
                continue;
            }
            for i in a.x..=b.x {
                for j in a.y..=b.y {
                    for k in a.z..=b.z {
                        self.wall_cells
                            .push((key(&nalgebra::Vector3::new(i, j, k)), w as u32));
                    }
                }
            }
        }
        self.wall_cells.par_sort_unstable();
        if !self.wall_cells.is_empty() {
            let (wall_cells, wall_runs) = (&self.wall_cells, runs(&self.wall_cells));
            out.wall_pairs
                .par_extend(searched().flat_map_iter(|(s, x)| {
                    let run = wall_runs.get(&key(&cell(x)));
                    run.into_iter()
                        .flat_map(|&(start, end)| &wall_cells[start..end])
                        .filter(move |&&(_, w)| near_wall(spheres, s, &walls[w as usize], skin))
                        .map(move |&(_, w)| (s as u32, w))
                }));
        }
        out
    }
}

/// The 27 cell offsets of a cell's neighbourhood, itself included.
fn neighbourhood() -> impl Iterator<Item = nalgebra::Vector3<i64>> {
    (0..27).map(|n| nalgebra::Vector3::new(n % 3 - 1, (n / 3) % 3 - 1, n / 9 - 1))
}

/// Where each cell's entries lie in `sorted` (start, end), by cell key (foldhash: a search
/// looks up 27 cells a sphere, and std's SipHash took about a quarter of it).
fn runs(sorted: &[(u64, u32)]) -> HashMap<u64, (usize, usize), FixedState> {
    let mut runs = HashMap::with_capacity_and_hasher(sorted.len(), FixedState::default());
    let mut start = 0;
    for (i, e) in sorted.iter().enumerate() {
        if i + 1 == sorted.len() || sorted[i + 1].0 != e.0 {
            runs.insert(e.0, (start, i + 1));
            start = i + 1;
        }
    }
    runs
}

/// Packs clamped cell coordinates into one sortable key (21 bits per axis).
fn key(c: &nalgebra::Vector3<i64>) -> u64 {
    let f = |v: i64| (v.clamp(-HALF_RANGE, HALF_RANGE - 1) + HALF_RANGE) as u64;
    (f(c.x) << 42) | (f(c.y) << 21) | f(c.z)
}
