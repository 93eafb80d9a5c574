//! Numbering along a space-filling curve (Morton, or Z, order). Bodies numbered so sit near
//! their neighbours in memory: the contact pass reads a body's partners from a few cache
//! lines instead of from anywhere in the arrays, and the cut of the bodies among threads
//! ([`crate::contact::partition::Partition`]) is a cut in space, so few bodies are touched
//! from two threads' pieces. An assembly poured at random places is numbered so before it
//! settles and again when it is written as a settled tank.

use crate::math::Vec3;

/// Bits of each coordinate in a key (3 x 21 = 63 bits of a `u64`).
const BITS: u32 = 21;

/// The order of `points` (m) along the Morton curve of the cube around them: `order[k]` is
/// the index of the k-th point. Points in the same cell of the curve keep their index order.
pub fn morton_order(points: &[Vec3]) -> Vec<usize> {
    let Some(first) = points.first() else {
        return Vec::new();
    };
    let (lo, hi) = points
        .iter()
        .fold((*first, *first), |(lo, hi), p| (lo.inf(p), hi.sup(p)));
    let extent = (hi - lo).max();
    let scale = if extent > 0.0 {
        ((1u64 << BITS) - 1) as f64 / extent
    } else {
        0.0
    };
    let key = |p: &Vec3| {
        let q = (p - lo) * scale;
        spread(q.x as u64) | spread(q.y as u64) << 1 | spread(q.z as u64) << 2
    };
    let mut order: Vec<usize> = (0..points.len()).collect();
    order.sort_by_cached_key(|&i| (key(&points[i]), i));
    order
}

/// Renumbers `items` along the Morton curve of their `position`s (m).
pub fn sort_along_curve<T: Clone>(items: &mut [T], position: impl Fn(&T) -> Vec3) {
    let points: Vec<Vec3> = items.iter().map(position).collect();
    let sorted: Vec<T> = morton_order(&points)
        .into_iter()
        .map(|i| items[i].clone())
        .collect();
    items.clone_from_slice(&sorted);
}

/// The low 21 bits of `v`, moved to every third bit (bit i to bit 3 i).
fn spread(v: u64) -> u64 {
    let mut x = v & ((1 << BITS) - 1);
    x = (x | x << 32) & 0x001f_0000_0000_ffff;
    x = (x | x << 16) & 0x001f_0000_ff00_00ff;
    x = (x | x << 8) & 0x100f_00f0_0f00_f00f;
    x = (x | x << 4) & 0x10c3_0c30_c30c_30c3;
    x = (x | x << 2) & 0x1249_2492_4924_9249;
    x
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spread_moves_each_bit_to_three_times_its_place() {
        for i in 0..BITS {
            assert_eq!(spread(1 << i), 1 << (3 * i), "bit {i}");
        }
        assert_eq!(spread((1 << BITS) - 1), 0x1249_2492_4924_9249);
        assert_eq!(spread(1 << BITS), 0, "bits above the 21st are dropped");
    }

    #[test]
    fn the_corners_of_a_cube_follow_the_z_curve() {
        let corner = |k: usize| Vec3::new((k & 1) as f64, (k >> 1 & 1) as f64, (k >> 2) as f64);
        let points: Vec<Vec3> = [6, 1, 7, 0, 3, 5, 2, 4].map(corner).to_vec();
        let visited: Vec<Vec3> = morton_order(&points).iter().map(|&i| points[i]).collect();
        assert_eq!(visited, (0..8).map(corner).collect::<Vec<_>>());
    }

    #[test]
    fn every_octant_of_a_shuffled_lattice_is_numbered_in_one_run() {
        let n = 8;
        let mut points: Vec<Vec3> = (0..n * n * n)
            .map(|k| Vec3::new((k % n) as f64, (k / n % n) as f64, (k / (n * n)) as f64))
            .collect();
        // A fixed shuffle (multiplying by a unit of Z / 512).
        points = (0..points.len()).map(|k| points[k * 301 % 512]).collect();
        sort_along_curve(&mut points, |p| *p);
        let octant = |p: &Vec3| p.map(|c| (c >= 4.0) as usize);
        for run in points.chunks(64) {
            assert!(
                run.iter().all(|p| octant(p) == octant(&run[0])),
                "one octant per 64 points"
            );
        }
        assert_eq!(points[0], Vec3::zeros());
        assert_eq!(points[511], Vec3::new(7.0, 7.0, 7.0));
    }

    #[test]
    fn no_points_and_one_point_are_ordered() {
        assert!(morton_order(&[]).is_empty());
        assert_eq!(morton_order(&[Vec3::new(1.0, 2.0, 3.0)]), vec![0]);
    }
}
