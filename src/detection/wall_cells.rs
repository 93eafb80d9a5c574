//! The custom core's bounded walls by cell: each wall present is entered in every cubic cell
//! its bounds, grown by the reach of a sphere, overlap (cells keyed by their packed
//! coordinates in a hash map, the walls' cells being few and scattered). Walls do not move:
//! the cells are kept from one rebuild to the next while the walls present and the cells'
//! width and reach stay the same (the flume's thousands of roughness spheres fill some
//! 185,000 cells of the half-width A-1 case, which were made again at every rebuild).

use crate::geometry::Wall;
use crate::math::Vec3;
use foldhash::fast::FixedState;
use nalgebra::Vector3;
use rayon::prelude::*;
use std::collections::HashMap;

/// Cells per axis are packed in 21 bits; coordinates are clamped to this range (a sphere so
/// far away only shares a cell with other strays, and the gap still decides).
const HALF_RANGE: i64 = 1 << 20;
/// A wall whose bounds cover more cells than this is proposed to every sphere instead.
const MAX_WALL_CELLS: i64 = 1 << 20;

/// Bounded walls by cell.
#[derive(Debug)]
pub struct WallCells {
    /// The walls present, the cell width (m) and the reach (m) the cells were made for.
    made_for: (Vec<bool>, f64, f64),
    /// (cell key, wall), sorted.
    entries: Vec<(u64, u32)>,
    /// Where each cell's entries lie in `entries` (start, end), by cell key (foldhash, for
    /// speed: std's SipHash is made to resist attacks on the table).
    runs: HashMap<u64, (usize, usize), FixedState>,
    /// The walls that cover more than [`MAX_WALL_CELLS`] cells, proposed to every sphere.
    large: Vec<u32>,
}

impl WallCells {
    /// The cells `width` m wide of the bounded walls present (`present[w]`) among `walls`,
    /// reached by spheres whose surface lies within `reach` m of the wall's bounds; `kept`
    /// when it was made for the same.
    pub fn new(
        kept: Option<Self>,
        walls: &[Wall],
        present: &[bool],
        width: f64,
        reach: f64,
    ) -> Self {
        let made_for = (present.to_vec(), width, reach);
        if let Some(kept) = kept.filter(|k| k.made_for == made_for) {
            return kept;
        }
        let grow = Vec3::repeat(reach);
        let (mut entries, mut large) = (Vec::new(), Vec::new());
        for (w, wall) in walls.iter().enumerate() {
            let Some((lo, hi)) = wall.bounds().filter(|_| present[w]) else {
                continue;
            };
            let (a, b) = (cell(&(lo - grow), width), cell(&(hi + grow), width));
            let span = b - a + Vector3::repeat(1);
            if span.x.saturating_mul(span.y).saturating_mul(span.z) > MAX_WALL_CELLS {
                large.push(w as u32);
                continue;
            }
            for i in a.x..=b.x {
                for j in a.y..=b.y {
                    entries.extend((a.z..=b.z).map(|k| (key(&Vector3::new(i, j, k)), w as u32)));
                }
            }
        }
        entries.par_sort_unstable();
        let mut runs = HashMap::with_capacity_and_hasher(entries.len(), FixedState::default());
        let mut start = 0;
        for (i, e) in entries.iter().enumerate() {
            if i + 1 == entries.len() || entries[i + 1].0 != e.0 {
                runs.insert(e.0, (start, i + 1));
                start = i + 1;
            }
        }
        Self {
            made_for,
            entries,
            runs,
            large,
        }
    }

    /// The walls entered in the cell of point `x` (m), and the large ones.
    pub fn near(&self, x: &Vec3) -> impl Iterator<Item = u32> + '_ {
        let run = self.runs.get(&key(&cell(x, self.made_for.1)));
        (run.into_iter())
            .flat_map(|&(start, end)| &self.entries[start..end])
            .map(|&(_, w)| w)
            .chain(self.large.iter().copied())
    }
}

/// The clamped coordinates of the cell `width` m wide of point `x` (m).
fn cell(x: &Vec3, width: f64) -> Vector3<i64> {
    x.map(|c| ((c / width).floor() as i64).clamp(-HALF_RANGE, HALF_RANGE - 1))
}

/// Packs clamped cell coordinates into one key (21 bits per axis).
fn key(c: &Vector3<i64>) -> u64 {
    let f = |v: i64| (v.clamp(-HALF_RANGE, HALF_RANGE - 1) + HALF_RANGE) as u64;
    (f(c.x) << 42) | (f(c.y) << 21) | f(c.z)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::WallShape;

    fn sphere(x: f64, radius: f64) -> Wall {
        Wall {
            shape: WallShape::Sphere {
                center: Vec3::new(x, 0.0, 0.0),
                radius,
            },
            material: 0,
            remove_at: None,
        }
    }

    /// A wall is proposed in the cells its bounds grown by the reach overlap, and not beyond;
    /// kept cells serve the same walls present, a wall gone is proposed no more, and a wall
    /// wider than the cells' range is proposed to every sphere.
    ///
    /// Regression pinned here: the number of cells of a wall as wide as the range (2^21 per
    /// axis) overflowed, and its 2^63 cells were entered one by one until memory ran out.
    #[test]
    fn a_wall_wider_than_the_cells_range_is_proposed_everywhere_and_others_within_reach() {
        let walls = [sphere(0.0, 0.01), sphere(1.0, 0.01), sphere(0.0, 1e6)];
        let (width, reach) = (0.05, 0.02);
        let near = |cells: &WallCells, x: f64| {
            let mut w: Vec<u32> = cells.near(&Vec3::new(x, 0.0, 0.0)).collect();
            w.sort_unstable();
            w
        };
        let all = WallCells::new(None, &walls, &[true, true, false], width, reach);
        assert_eq!(near(&all, 0.025), vec![0]);
        assert_eq!(near(&all, 0.975), vec![1]);
        assert_eq!(near(&all, 0.5), Vec::<u32>::new());
        let kept = WallCells::new(Some(all), &walls, &[true, true, false], width, reach);
        assert_eq!(near(&kept, 0.975), vec![1]);
        let gone = WallCells::new(Some(kept), &walls, &[true, false, true], width, reach);
        assert_eq!(near(&gone, 0.975), vec![2], "the large wall, everywhere");
        assert_eq!(near(&gone, 0.025), vec![0, 2]);
    }
}
