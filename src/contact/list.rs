//! Candidate contact pairs with their coefficients and history, kept beside each other in
//! flat arrays. The list is rebuilt by the broad phase; history carries over to the pairs that
//! stay candidates.

use super::law::{tangential::History, PairParams};
use crate::body::SphereIndex;
use rayon::prelude::*;

/// Candidate pairs of a sphere (first) with a partner (second: another sphere of higher index,
/// or a wall), sorted, with per-pair coefficients and tangential history.
#[derive(Debug, Clone, Default, serde::Serialize, serde::Deserialize)]
pub struct ContactList {
    /// (sphere, partner) pairs, sorted.
    pub pairs: Vec<(SphereIndex, u32)>,
    /// Mixed coefficients of each pair.
    pub params: Vec<PairParams>,
    /// Tangential history of each pair.
    pub history: Vec<History>,
}

impl ContactList {
    /// Number of candidate pairs.
    pub fn len(&self) -> usize {
        self.pairs.len()
    }

    /// True when there is no candidate pair.
    pub fn is_empty(&self) -> bool {
        self.pairs.is_empty()
    }

    /// Replaces the candidates by `pairs` (any order; repeats are dropped), mixing
    /// coefficients with `params` and keeping the history of every pair that was already a
    /// candidate. Sorting and mixing run on the pool's threads; the list is the same on any
    /// number of them.
    pub fn replace(
        &mut self,
        mut pairs: Vec<(SphereIndex, u32)>,
        params: impl Fn(SphereIndex, u32) -> PairParams + Sync,
    ) {
        pairs.par_sort_unstable();
        pairs.dedup();
        let mut history = Vec::with_capacity(pairs.len());
        let mut old = 0;
        for pair in &pairs {
            while old < self.pairs.len() && self.pairs[old] < *pair {
                old += 1;
            }
            let kept = old < self.pairs.len() && self.pairs[old] == *pair;
            history.push(if kept {
                self.history[old]
            } else {
                History::default()
            });
        }
        self.params = pairs.par_iter().map(|&(a, b)| params(a, b)).collect();
        self.history = history;
        self.pairs = pairs;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Vec3;

    #[test]
    fn history_follows_pairs_across_a_rebuild() {
        let mut list = ContactList::default();
        list.replace(vec![(3, 4), (0, 1), (1, 2)], |_, _| PairParams::default());
        assert_eq!(list.pairs, vec![(0, 1), (1, 2), (3, 4)]);
        list.history[1].force = Vec3::new(1.0, 2.0, 3.0);
        list.history[2].force = Vec3::new(4.0, 5.0, 6.0);
        list.replace(vec![(3, 4), (0, 2), (1, 2)], |_, _| PairParams::default());
        assert_eq!(list.pairs, vec![(0, 2), (1, 2), (3, 4)]);
        assert_eq!(list.history[0].force, Vec3::zeros());
        assert_eq!(list.history[1].force, Vec3::new(1.0, 2.0, 3.0));
        assert_eq!(list.history[2].force, Vec3::new(4.0, 5.0, 6.0));
    }
}
