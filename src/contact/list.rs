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

    /// Renumbers the spheres of the pairs, sphere `s` becoming `sphere_to[s]`; the partners
    /// too when they are spheres (`partners_are_spheres`, else walls). A sphere pair keeps
    /// the lower index first, its tangential force then turned to act on the new first
    /// sphere; the list is sorted again, each pair with its coefficients and history.
    pub fn renumber(&mut self, sphere_to: &[u32], partners_are_spheres: bool) {
        let mut moved: Vec<((SphereIndex, u32), PairParams, History)> = self
            .pairs
            .iter()
            .zip(&self.params)
            .zip(&self.history)
            .map(|((&(a, b), &p), &h)| {
                let a = sphere_to[a as usize];
                if !partners_are_spheres {
                    return ((a, b), p, h);
                }
                let b = sphere_to[b as usize];
                if a < b {
                    ((a, b), p, h)
                } else {
                    ((b, a), p, History { force: -h.force })
                }
            })
            .collect();
        moved.par_sort_unstable_by_key(|m| m.0);
        let (pairs, rest): (Vec<_>, Vec<_>) =
            moved.into_iter().map(|(a, p, h)| (a, (p, h))).unzip();
        (self.params, self.history) = rest.into_iter().unzip();
        self.pairs = pairs;
    }

    /// Replaces the candidates by `pairs` (any order; repeats are dropped), mixing
    /// coefficients with `params` and keeping the history of every pair that was already a
    /// candidate. Mixing runs on the pool's threads; the list is the same on any number of
    /// them.
    pub fn replace(
        &mut self,
        pairs: Vec<(SphereIndex, u32)>,
        params: impl Fn(SphereIndex, u32) -> PairParams + Sync,
    ) {
        let pairs = sorted_without_repeats(pairs);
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

/// `pairs` sorted, each once: counted into one bucket per first sphere, then each bucket
/// (a sphere's few partners) sorted. Linear in the pairs where a comparison sort of the
/// whole list was a tenth of a rebuild's time in the flume.
fn sorted_without_repeats(pairs: Vec<(SphereIndex, u32)>) -> Vec<(SphereIndex, u32)> {
    let firsts = pairs.iter().map(|p| p.0 as usize + 1).max().unwrap_or(0);
    let mut start = vec![0usize; firsts + 1];
    for &(a, _) in &pairs {
        start[a as usize + 1] += 1;
    }
    for i in 1..start.len() {
        start[i] += start[i - 1];
    }
    let mut next = start.clone();
    let mut sorted = vec![(0, 0); pairs.len()];
    for p in pairs {
        let slot = &mut next[p.0 as usize];
        sorted[*slot] = p;
        *slot += 1;
    }
    for bucket in start.windows(2) {
        sorted[bucket[0]..bucket[1]].sort_unstable();
    }
    sorted.dedup();
    sorted
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Vec3;

    #[test]
    fn pairs_are_sorted_and_kept_once() {
        let pairs = vec![
            (5, 9),
            (0, 3),
            (5, 2),
            (0, 3),
            (2, 2),
            (5, 9),
            (0, 1),
            (7, 0),
        ];
        let mut expected = pairs.clone();
        expected.sort_unstable();
        expected.dedup();
        assert_eq!(sorted_without_repeats(pairs), expected);
        assert_eq!(sorted_without_repeats(Vec::new()), Vec::new());
    }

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

    #[test]
    fn renumbered_pairs_keep_their_history_on_the_new_first_sphere() {
        let params = |a: u32, b: u32| PairParams {
            kn: (10 * a + b) as f64,
            ..PairParams::default()
        };
        let mut list = ContactList::default();
        list.replace(vec![(0, 1), (1, 2), (0, 3)], params);
        for (h, f) in list.history.iter_mut().zip([1.0, 2.0, 3.0]) {
            h.force = Vec3::new(f, 0.0, 0.0);
        }
        // Sphere 0 becomes 3, 1 becomes 0, 2 stays, 3 becomes 1.
        list.renumber(&[3, 0, 2, 1], true);
        assert_eq!(list.pairs, vec![(0, 2), (0, 3), (1, 3)]);
        let forces: Vec<f64> = list.history.iter().map(|h| h.force.x).collect();
        assert_eq!(
            forces,
            [3.0, -1.0, -2.0],
            "a swapped pair's force acts on its new first"
        );
        let kn: Vec<f64> = list.params.iter().map(|p| p.kn).collect();
        assert_eq!(kn, [12.0, 1.0, 3.0], "each pair keeps its coefficients");
        let mut walls = ContactList::default();
        walls.replace(vec![(0, 7), (1, 5)], params);
        walls.history[0].force = Vec3::new(1.0, 0.0, 0.0);
        walls.renumber(&[3, 0, 2, 1], false);
        assert_eq!(walls.pairs, vec![(0, 5), (3, 7)]);
        assert_eq!(
            walls.history[1].force.x, 1.0,
            "a wall stays the second side"
        );
    }
}
