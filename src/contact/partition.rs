//! How the force pass is cut among threads: the bodies into one contiguous piece per thread,
//! balanced by the work of their pairs and of their integration (so it is not quite the even
//! cut of [`crate::parallel::piece`] that the other passes use), each candidate list at the
//! whole chunk below where the bodies are cut. A thread evaluates its pieces of the two lists
//! in pair order and adds each force straight onto the bodies that only its pairs touch; a
//! body touched by pairs of two pieces is *shared*: the pieces keep the forces of their
//! touching pairs on shared bodies, in pair order, and the shared bodies add them once the
//! pieces are done, the pieces' sphere pairs in piece order, then their wall pairs. Either way
//! every body adds its sphere pairs in pair order, then its wall pairs: one thread or many,
//! and any cut, give the same bits. On one thread nothing is shared. Each piece's share of the
//! work is given by the threads' measured paces ([`super::balance::Balance`]).

use super::ContactList;
use crate::math::Vec3;
use crate::parallel::{piece, CHUNK};
use rayon::prelude::*;

/// The work of integrating a body, in units of the work of a candidate pair that does not
/// touch (measured on the common benchmark).
const BODY_WORK: f64 = 0.7;
/// The work of a touching pair (one that kept a tangential force), same units.
const TOUCHING_WORK: f64 = 3.0;
use std::ops::Range;

/// The cut of one step's force pass among the threads of the pool.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Partition {
    /// Threads it was cut for.
    threads: usize,
    /// First body of each piece, and the number of bodies at the end.
    bodies: Vec<usize>,
    /// First sphere-sphere pair of each piece, and the number of pairs at the end.
    sphere_pairs: Vec<usize>,
    /// First sphere-wall pair of each piece, and the number of pairs at the end.
    wall_pairs: Vec<usize>,
    /// Per body: touched by the pairs of more than one piece; `None` when no body is.
    shared: Option<Vec<bool>>,
    /// The work of each piece's bodies, in the units of [`BODY_WORK`] and [`TOUCHING_WORK`].
    work: Vec<f64>,
}

/// The pairs and bodies of one piece.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Piece {
    /// Its bodies.
    pub bodies: Range<usize>,
    /// Its sphere-sphere pairs.
    pub sphere_pairs: Range<usize>,
    /// Its sphere-wall pairs.
    pub wall_pairs: Range<usize>,
}

impl Partition {
    /// Cuts `bodies` bodies and the candidate lists (pairs of spheres owned by `owner`)
    /// among the threads of the current pool, piece k taking about `shares(pieces)[k]` of
    /// the work (the shares sum to 1).
    pub fn new(
        bodies: usize,
        owner: &[u32],
        (sphere_list, wall_list): (&ContactList, &ContactList),
        shares: impl FnOnce(usize) -> Vec<f64>,
    ) -> Self {
        let (sphere_pairs, wall_pairs) = (&sphere_list.pairs[..], &wall_list.pairs[..]);
        let body = |s: u32| owner[s as usize] as usize;
        let pieces = rayon::current_num_threads().min(bodies).max(1);
        let shares = shares(pieces);
        let work = body_work(bodies, owner, [sphere_list, wall_list]);
        let total: f64 = work.iter().sum();
        let mut body_cuts = vec![0];
        let (mut done, mut due) = (0.0, total * shares[0]);
        for (b, w) in work.iter().enumerate() {
            if done >= due && body_cuts.len() < pieces {
                due += total * shares[body_cuts.len()];
                body_cuts.push(b);
            }
            done += w;
        }
        body_cuts.push(bodies);
        let pieces = body_cuts.len() - 1;
        let cut = |pairs: &[(u32, u32)]| -> Vec<usize> {
            let mut cuts: Vec<usize> = body_cuts[..pieces]
                .iter()
                .map(|&b| pairs.partition_point(|p| body(p.0) < b) / CHUNK * CHUNK)
                .collect();
            cuts[0] = 0;
            cuts.push(pairs.len());
            cuts
        };
        let (sphere_cuts, wall_cuts) = (cut(sphere_pairs), cut(wall_pairs));
        let strangers: Vec<usize> = (0..pieces)
            .into_par_iter()
            .flat_map_iter(|t| {
                let own = body_cuts[t]..body_cuts[t + 1];
                let mut outside = Vec::new();
                for (pairs, cuts, both) in [
                    (sphere_pairs, &sphere_cuts, true),
                    (wall_pairs, &wall_cuts, false),
                ] {
                    for &(a, b) in &pairs[cuts[t]..cuts[t + 1]] {
                        for x in [Some(body(a)), both.then(|| body(b))].into_iter().flatten() {
                            if !own.contains(&x) {
                                outside.push(x);
                            }
                        }
                    }
                }
                outside
            })
            .collect();
        let mut shared = vec![false; bodies];
        for x in strangers {
            shared[x] = true;
        }
        Self {
            threads: rayon::current_num_threads(),
            sphere_pairs: sphere_cuts,
            wall_pairs: wall_cuts,
            shared: shared.contains(&true).then_some(shared),
            work: body_cuts
                .windows(2)
                .map(|c| work[c[0]..c[1]].iter().sum())
                .collect(),
            bodies: body_cuts,
        }
    }

    /// True when it was cut for the current pool and `bodies` bodies.
    pub fn fits(&self, bodies: usize) -> bool {
        self.threads == rayon::current_num_threads() && self.bodies.last() == Some(&bodies)
    }

    /// The pieces, in order.
    pub fn pieces(&self) -> impl Iterator<Item = Piece> + '_ {
        (0..self.bodies.len() - 1).map(|t| Piece {
            bodies: self.bodies[t]..self.bodies[t + 1],
            sphere_pairs: self.sphere_pairs[t]..self.sphere_pairs[t + 1],
            wall_pairs: self.wall_pairs[t]..self.wall_pairs[t + 1],
        })
    }

    /// Per body, true when it is shared between pieces; `None` when no body is (one thread).
    pub fn shared(&self) -> Option<&[bool]> {
        self.shared.as_deref()
    }

    /// The work of each piece, in the units of the work model.
    pub fn work(&self) -> &[f64] {
        &self.work
    }
}

/// The work of each of `bodies` bodies in the units of the work model: its integration, and
/// the candidate pairs of `lists` whose first sphere (owned by `owner`) it owns. The pairs are
/// sorted by their first sphere and a body's spheres are consecutive, so each thread's range
/// of bodies reads its own range of pairs, in order.
fn body_work(bodies: usize, owner: &[u32], lists: [&ContactList; 2]) -> Vec<f64> {
    let body = |s: u32| owner[s as usize] as usize;
    let mut work = vec![BODY_WORK; bodies];
    let span = piece(bodies);
    work.par_chunks_mut(span).enumerate().for_each(|(c, work)| {
        let first = c * span;
        let range = first..first + work.len();
        for list in lists {
            let from = list.pairs.partition_point(|p| body(p.0) < range.start);
            let to = list.pairs.partition_point(|p| body(p.0) < range.end);
            for (&(s, _), h) in list.pairs[from..to].iter().zip(&list.history[from..to]) {
                let touching = h.force != Vec3::zeros();
                work[body(s) - first] += if touching { TOUCHING_WORK } else { 1.0 };
            }
        }
    });
    work
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::law::SizedParams;

    /// A candidate list of `pairs`, none touching.
    fn list(pairs: Vec<(u32, u32)>) -> ContactList {
        let mut l = ContactList::default();
        l.replace(pairs, |_, _| SizedParams::default());
        l
    }

    /// Equal shares for `n` pieces.
    fn even(n: usize) -> Vec<f64> {
        vec![1.0 / n as f64; n]
    }

    #[test]
    fn one_thread_shares_nothing() {
        let owner: Vec<u32> = (0..10).collect();
        let (pairs, walls) = (list(vec![(0, 9), (1, 2), (3, 8)]), list(vec![(4, 0)]));
        let p =
            crate::parallel::with_threads(1, || Partition::new(10, &owner, (&pairs, &walls), even))
                .unwrap();
        assert!(p.shared().is_none());
        let pieces: Vec<Piece> = p.pieces().collect();
        assert_eq!(
            pieces,
            vec![Piece {
                bodies: 0..10,
                sphere_pairs: 0..3,
                wall_pairs: 0..1
            }]
        );
    }

    #[test]
    fn two_threads_share_the_bodies_touched_across_the_cut() {
        let owner: Vec<u32> = (0..600).collect();
        let chain = list((0..599).map(|i| (i, i + 1)).collect());
        let walls = list(vec![(0, 0), (100, 0), (511, 0), (513, 0)]);
        let p = crate::parallel::with_threads(2, || {
            Partition::new(600, &owner, (&chain, &walls), even)
        })
        .unwrap();
        let pieces: Vec<Piece> = p.pieces().collect();
        // Each body integrates (0.7) and owns one pair (1), bodies 0 and 100 also a wall
        // pair: of the work of 1023, half (511.5) is done by body 300 (512; 510.3 by 299);
        // the chain is cut at the whole chunk below, 256.
        assert_eq!(pieces[0].bodies, 0..300);
        assert_eq!(pieces[1].bodies, 300..600);
        assert_eq!(pieces[0].sphere_pairs, 0..256);
        assert_eq!(pieces[1].sphere_pairs, 256..599);
        // The wall list is shorter than a chunk: all of it goes to the last piece, so bodies
        // 0 and 100 of the first are shared, and so are 256..300, whose pairs the second
        // piece has.
        assert_eq!(pieces[1].wall_pairs, 0..4);
        let mut shared = vec![0, 100];
        shared.extend(256..300);
        let flags = p.shared().expect("bodies are shared");
        let found: Vec<usize> = (0..600).filter(|&b| flags[b]).collect();
        assert_eq!(found, shared);
    }

    #[test]
    fn a_piece_takes_its_share_of_the_work() {
        let owner: Vec<u32> = (0..1000).collect();
        let chain = list((0..999).map(|i| (i, i + 1)).collect());
        let walls = list(Vec::new());
        let p = crate::parallel::with_threads(2, || {
            Partition::new(1000, &owner, (&chain, &walls), |_| vec![0.75, 0.25])
        })
        .unwrap();
        // Each body's work is 1.7 (0.7 and its pair), the last's 0.7: three quarters of 1699
        // (1274.25) are done by body 750 (1275.0 by 750, 1273.3 by 749).
        let pieces: Vec<Piece> = p.pieces().collect();
        assert_eq!(pieces[0].bodies, 0..750);
        assert_eq!(pieces[1].bodies, 750..1000);
        assert_eq!(
            pieces[0].sphere_pairs,
            0..512,
            "cut at the whole chunk below pair 750"
        );
        let work = p.work();
        assert!((work[0] - 750.0 * 1.7).abs() < 1e-9, "{work:?}");
        assert!((work[0] + work[1] - 1699.0).abs() < 1e-9, "{work:?}");
    }
}
