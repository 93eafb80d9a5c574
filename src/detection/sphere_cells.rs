//! The custom core's spheres by cell: a dense lattice of cubic cells over the bounds of the
//! sphere centres, numbered with z fastest so that the cells of a column are numbered one
//! after another, and the spheres counting-sorted into them (in sphere order within a cell).

use crate::math::Vec3;
use rayon::prelude::*;

/// The lattice has at most this many cells a sphere; its cells are made wider when the
/// spheres' bounds would need more.
const MAX_CELLS_PER_SPHERE: usize = 16;

/// Spheres sorted by cell. Sorted ([`SphereCells::sort`]) before it is searched.
#[derive(Debug, Default)]
pub struct SphereCells {
    lattice: Lattice,
    /// Each sphere's cell (scratch of the sort).
    cell_of: Vec<u32>,
    /// The spheres, cell by cell.
    sorted: Vec<u32>,
    /// Where cell c's spheres begin in `sorted`, for c = 0..=len (the last: the number of
    /// spheres), and one entry more the counting sort uses.
    starts: Vec<u32>,
}

impl SphereCells {
    /// Sorts the spheres centred at `centres` (m) into cells `width` m wide, or wider when
    /// their bounds would otherwise need more cells than [`MAX_CELLS_PER_SPHERE`] allows.
    pub fn sort(&mut self, centres: &[Vec3], width: f64) {
        let lattice = Lattice::around(centres, width);
        self.cell_of.clear();
        self.cell_of
            .par_extend((centres.par_iter()).map(|x| lattice.index(lattice.cell(x)) as u32));
        // Counting sort: cell c's count goes to starts[c + 2], so that after the running sum
        // starts[c + 1] is where cell c begins; placing a sphere moves it on, and at the end
        // it is where cell c ends, which is where cell c + 1 begins.
        self.starts.clear();
        self.starts.resize(lattice.len() + 2, 0);
        for &c in &self.cell_of {
            self.starts[c as usize + 2] += 1;
        }
        for c in 1..self.starts.len() {
            self.starts[c] += self.starts[c - 1];
        }
        self.sorted.resize(centres.len(), 0);
        for (s, &c) in self.cell_of.iter().enumerate() {
            let next = &mut self.starts[c as usize + 1];
            self.sorted[*next as usize] = s as u32;
            *next += 1;
        }
        self.lattice = lattice;
    }

    /// The spheres of the cells that the cube of half side `reach` (m) around `x` (m)
    /// overlaps: every sphere whose centre lies in the cube, and some beyond.
    pub fn near(&self, x: &Vec3, reach: f64) -> impl Iterator<Item = usize> + '_ {
        let l = &self.lattice;
        let (a, b) = (l.cell(&x.add_scalar(-reach)), l.cell(&x.add_scalar(reach)));
        (a[0]..=b[0])
            .flat_map(move |i| (a[1]..=b[1]).map(move |j| (i, j)))
            .flat_map(move |(i, j)| {
                let first = self.starts[l.index([i, j, a[2]])] as usize;
                let end = self.starts[l.index([i, j, b[2]]) + 1] as usize;
                &self.sorted[first..end]
            })
            .map(|&s| s as usize)
    }
}

/// Cubic cells over a box, numbered with z fastest.
#[derive(Debug, Default)]
struct Lattice {
    /// The box's lower corner, m.
    lo: Vec3,
    /// Cell width, m.
    width: f64,
    /// Cells along x, y and z.
    dims: [usize; 3],
}

impl Lattice {
    /// The cells `width` m wide, or wider when more than [`MAX_CELLS_PER_SPHERE`] allows
    /// would be needed, over the bounds of `centres` (m).
    fn around(centres: &[Vec3], width: f64) -> Self {
        let empty = || (Vec3::repeat(f64::INFINITY), Vec3::repeat(f64::NEG_INFINITY));
        let (lo, hi) = (centres.par_iter())
            .fold(empty, |(lo, hi), x| (lo.inf(x), hi.sup(x)))
            .reduce(empty, |(a, b), (c, d)| (a.inf(&c), b.sup(&d)));
        let extent = (hi - lo).map(|e| e.max(0.0));
        let most = (MAX_CELLS_PER_SPHERE * centres.len()).clamp(1, u32::MAX as usize / 2);
        let dims = |w: f64| extent.map(|e| ((e / w) as usize).saturating_add(1));
        let volume: f64 = extent.iter().product();
        let mut width = width.max((volume / most as f64).cbrt());
        while dims(width).iter().map(|&n| n as f64).product::<f64>() > most as f64 {
            width *= 1.25;
        }
        let n = dims(width);
        Self {
            lo: lo.map(|c| if c.is_finite() { c } else { 0.0 }),
            width,
            dims: [n.x, n.y, n.z],
        }
    }

    /// Number of cells.
    fn len(&self) -> usize {
        self.dims.iter().product()
    }

    /// The cell of point `x` (m), the nearest one when `x` lies outside.
    fn cell(&self, x: &Vec3) -> [usize; 3] {
        let along = |a: usize| {
            let c = ((x[a] - self.lo[a]) / self.width).floor().max(0.0) as usize;
            c.min(self.dims[a] - 1)
        };
        [along(0), along(1), along(2)]
    }

    /// The number of cell `c`.
    fn index(&self, c: [usize; 3]) -> usize {
        (c[0] * self.dims[1] + c[1]) * self.dims[2] + c[2]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every sphere whose centre lies within the cube is proposed, once, and the cells hold
    /// each sphere once, in sphere order, on a lattice made coarser than asked.
    #[test]
    fn near_proposes_every_sphere_in_the_cube_once() {
        let centres: Vec<Vec3> = (0..2000)
            .map(|n| {
                let f = |k: u64| ((n as u64 * k) % 1009) as f64 / 1009.0;
                Vec3::new(40.0 * f(7), 3.0 * f(13), 0.5 * f(31))
            })
            .collect();
        let mut cells = SphereCells::default();
        cells.sort(&centres, 0.01);
        assert!(cells.lattice.width > 0.01, "{:?}", cells.lattice);
        assert!(cells.lattice.len() <= MAX_CELLS_PER_SPHERE * centres.len());
        let mut all = cells.sorted.clone();
        all.sort_unstable();
        assert_eq!(all, (0..2000).collect::<Vec<u32>>());
        let reach = 0.2;
        for x in &centres[..50] {
            let near: Vec<usize> = cells.near(x, reach).collect();
            let mut once = near.clone();
            once.sort_unstable();
            once.dedup();
            assert_eq!(once.len(), near.len(), "a sphere proposed twice");
            for (t, y) in centres.iter().enumerate() {
                if (x - y).amax() <= reach {
                    assert!(near.contains(&t), "sphere {t} at {y:?} missed from {x:?}");
                }
            }
        }
    }
}
