//! Portions P1-P5 (REFERENCE.md section 4; paper Fig. 6): five groups of equal body count
//! along the flow at one instant, P1 at the front.

use crate::flume::BedPosition;

/// Number of portions.
pub const PORTIONS: usize = 5;

/// The portion (1 to 5, P1 at the front) of every body, by bed coordinate.
pub fn assign(beds: &[BedPosition]) -> Vec<u8> {
    let mut order: Vec<usize> = (0..beds.len()).collect();
    order.sort_by(|&a, &b| beds[b].s.total_cmp(&beds[a].s).then(a.cmp(&b)));
    let mut portion = vec![0; beds.len()];
    for (rank, &i) in order.iter().enumerate() {
        portion[i] = (1 + rank * PORTIONS / beds.len()) as u8;
    }
    portion
}
