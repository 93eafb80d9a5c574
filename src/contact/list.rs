//! Candidate contact pairs with their coefficients and history, kept beside each other in
//! flat arrays. The list is rebuilt by the broad phase; history carries over to the pairs that
//! stay candidates.

use super::law::{tangential::History, SizedParams};
use crate::body::SphereIndex;
use crate::parallel::piece;
use rayon::prelude::*;

/// Candidate pairs of a sphere (first) with a partner (second: another sphere of higher index,
/// or a wall), sorted, with per-pair coefficients and tangential history.
#[derive(Debug, Clone, Default, serde::Serialize, serde::Deserialize)]
pub struct ContactList {
    /// (sphere, partner) pairs, sorted.
    pub pairs: Vec<(SphereIndex, u32)>,
    /// The coefficients of each pair that its spheres' sizes and bodies' masses set (those
    /// its materials set are looked up when it touches).
    pub params: Vec<SizedParams>,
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
        let mut moved: Vec<((SphereIndex, u32), SizedParams, History)> = self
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

    /// Replaces the candidates by `pairs` (any order; repeats are dropped), keeping the
    /// coefficients and the history of every pair that was already a candidate and mixing
    /// coefficients with `params` for the others (a pair's coefficients are mixed from its
    /// spheres' radii, bodies' masses and materials, none of which changes during a run).
    /// The new list is merged with the old one, and the new pairs mixed, on the pool's
    /// threads, one stretch of the list each; the list is the same on any number of them.
    pub fn replace(
        &mut self,
        pairs: Vec<(SphereIndex, u32)>,
        params: impl Fn(SphereIndex, u32) -> SizedParams + Sync,
    ) {
        let pairs = sorted_without_repeats(pairs);
        let old = (&self.pairs[..], &self.params[..], &self.history[..]);
        let stretches: Vec<(Vec<SizedParams>, Vec<History>)> = pairs
            .par_chunks(piece(pairs.len()))
            .map(|stretch| {
                let mut k = old.0.partition_point(|p| *p < stretch[0]);
                let mut kept = (
                    Vec::with_capacity(stretch.len()),
                    Vec::with_capacity(stretch.len()),
                );
                for pair in stretch {
                    while k < old.0.len() && old.0[k] < *pair {
                        k += 1;
                    }
                    let (p, h) = if k < old.0.len() && old.0[k] == *pair {
                        (old.1[k], old.2[k])
                    } else {
                        (params(pair.0, pair.1), History::default())
                    };
                    kept.0.push(p);
                    kept.1.push(h);
                }
                kept
            })
            .collect();
        let (mut params, mut history) = (
            Vec::with_capacity(pairs.len()),
            Vec::with_capacity(pairs.len()),
        );
        for (p, h) in stretches {
            params.extend(p);
            history.extend(h);
        }
        self.params = params;
        self.history = history;
        self.pairs = pairs;
    }
}

/// `pairs` sorted, each once. The first spheres are cut into one range per thread of the
/// pool; each thread takes its range's pairs, counts them into one bucket per first sphere,
/// sorts each bucket (a sphere's few partners) and drops repeats (a repeat has the same first
/// sphere), and the ranges are joined in order. Linear in the pairs where a comparison sort
/// of the whole list was a tenth of a rebuild's time in the flume, and the same on any
/// number of threads.
fn sorted_without_repeats(pairs: Vec<(SphereIndex, u32)>) -> Vec<(SphereIndex, u32)> {
    let firsts = pairs.iter().map(|p| p.0 as usize + 1).max().unwrap_or(0);
    let span = piece(firsts);
    let mut ranges: Vec<Vec<(SphereIndex, u32)>> = (0..firsts.div_ceil(span))
        .into_par_iter()
        .map(|c| {
            let range = c * span..((c + 1) * span).min(firsts);
            let mine = || {
                pairs
                    .iter()
                    .filter(|p| range.contains(&(p.0 as usize)))
                    .map(|&p| (p.0 as usize - range.start, p))
            };
            let mut start = vec![0usize; range.len() + 1];
            for (a, _) in mine() {
                start[a + 1] += 1;
            }
            for i in 1..start.len() {
                start[i] += start[i - 1];
            }
            let mut next = start.clone();
            let mut sorted = vec![(0, 0); start[range.len()]];
            for (a, p) in mine() {
                sorted[next[a]] = p;
                next[a] += 1;
            }
            for bucket in start.windows(2) {
                sorted[bucket[0]..bucket[1]].sort_unstable();
            }
            sorted.dedup();
            sorted
        })
        .collect();
    if ranges.len() == 1 {
        ranges.pop().expect("one range")
    } else {
        ranges.concat()
    }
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
        let many: Vec<(u32, u32)> = (0..5000).map(|i| ((i * 7919) % 1500, i % 3)).collect();
        let mut expected = many.clone();
        expected.sort_unstable();
        expected.dedup();
        assert!(expected.len() < many.len(), "the list has repeats");
        for threads in [1, 2, 3] {
            let sorted =
                crate::parallel::with_threads(threads, || sorted_without_repeats(many.clone()));
            assert_eq!(sorted.unwrap(), expected, "{threads} threads");
        }
    }

    #[test]
    fn history_follows_pairs_across_a_rebuild() {
        let mut list = ContactList::default();
        list.replace(vec![(3, 4), (0, 1), (1, 2)], |_, _| SizedParams::default());
        assert_eq!(list.pairs, vec![(0, 1), (1, 2), (3, 4)]);
        list.history[1].force = Vec3::new(1.0, 2.0, 3.0);
        list.history[2].force = Vec3::new(4.0, 5.0, 6.0);
        list.replace(vec![(3, 4), (0, 2), (1, 2)], |_, _| SizedParams::default());
        assert_eq!(list.pairs, vec![(0, 2), (1, 2), (3, 4)]);
        assert_eq!(list.history[0].force, Vec3::zeros());
        assert_eq!(list.history[1].force, Vec3::new(1.0, 2.0, 3.0));
        assert_eq!(list.history[2].force, Vec3::new(4.0, 5.0, 6.0));
    }

    #[test]
    fn a_pair_kept_across_a_rebuild_keeps_its_coefficients_and_a_new_one_is_mixed() {
        let mixed = |kn: f64| {
            move |a: u32, b: u32| SizedParams {
                kn,
                damping: (10 * a + b) as f64,
            }
        };
        let old: Vec<(u32, u32)> = (0..3000).map(|i| (i / 3, i % 3 + 1000)).collect();
        let new: Vec<(u32, u32)> = (0..3000).map(|i| (i / 2, i % 2 + 1000)).collect();
        for threads in [1, 2, 3] {
            let list = crate::parallel::with_threads(threads, || {
                let mut list = ContactList::default();
                list.replace(old.clone(), mixed(1.0));
                for (k, h) in list.history.iter_mut().enumerate() {
                    h.force = Vec3::new(k as f64, 0.0, 0.0);
                }
                list.replace(new.clone(), mixed(2.0));
                list
            })
            .unwrap();
            assert_eq!(list.pairs, new, "{threads} threads");
            for (k, &(a, b)) in list.pairs.iter().enumerate() {
                let was = old.iter().position(|&p| p == (a, b));
                let (kn, force) = match was {
                    Some(i) => (1.0, i as f64),
                    None => (2.0, 0.0),
                };
                let p = &list.params[k];
                assert_eq!(
                    (p.kn, p.damping),
                    (kn, (10 * a + b) as f64),
                    "pair {k}, {threads} threads"
                );
                assert_eq!(
                    list.history[k].force.x, force,
                    "pair {k}, {threads} threads"
                );
            }
        }
    }

    #[test]
    fn renumbered_pairs_keep_their_history_on_the_new_first_sphere() {
        let params = |a: u32, b: u32| SizedParams {
            kn: (10 * a + b) as f64,
            ..SizedParams::default()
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
