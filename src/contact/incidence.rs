//! Which contacts act on which body: a compressed table from each body to the candidate
//! pairs it takes part in, in ascending pair order, so that forces are summed per body in an
//! order that does not depend on the number of threads. Only the bodies shared between the
//! force pass's pieces read it ([`super::partition::Partition`]), so only theirs are listed.

use crate::parallel::CHUNK;
use rayon::prelude::*;

/// The contacts acting on each listed body.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Incidence {
    offsets: Vec<u32>,
    entries: Vec<u32>,
}

/// One contact acting on a body.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Incident {
    /// The pair is in the sphere-wall list (else the sphere-sphere list).
    pub wall: bool,
    /// Index of the pair in its list.
    pub pair: usize,
    /// The body is the pair's second side and receives the opposite force.
    pub second: bool,
}

const SECOND: u32 = 1 << 31;
const WALL: u32 = 1 << 30;

impl Incidence {
    /// The table of the bodies `listed[b]` (the others act on no contact here), from the two
    /// candidate lists of spheres owned by `owner`. The lists are read on all threads, chunk
    /// by chunk in order, so the table is the same on any number of them.
    pub fn new(
        listed: &[bool],
        owner: &[u32],
        sphere_pairs: &[(u32, u32)],
        wall_pairs: &[(u32, u32)],
    ) -> Self {
        assert!(sphere_pairs.len().max(wall_pairs.len()) < WALL as usize);
        let body = |s: u32| owner[s as usize];
        let listed_entries = |pairs: &[(u32, u32)], flag: u32, both: bool| {
            pairs
                .par_chunks(CHUNK)
                .enumerate()
                .flat_map_iter(move |(c, chunk)| {
                    chunk.iter().enumerate().flat_map(move |(j, &(a, b))| {
                        let k = (c * CHUNK + j) as u32 | flag;
                        let second = both.then(|| (body(b), k | SECOND));
                        [Some((body(a), k)), second]
                            .into_iter()
                            .flatten()
                            .filter(|&(x, _)| listed[x as usize])
                    })
                })
                .collect::<Vec<(u32, u32)>>()
        };
        let mut entries_of = listed_entries(sphere_pairs, 0, true);
        entries_of.extend(listed_entries(wall_pairs, WALL, false));
        let bodies = listed.len();
        let mut offsets = vec![0u32; bodies + 1];
        for &(b, _) in &entries_of {
            offsets[b as usize + 1] += 1;
        }
        for i in 0..bodies {
            offsets[i + 1] += offsets[i];
        }
        let mut next: Vec<u32> = offsets[..bodies].to_vec();
        let mut entries = vec![0; entries_of.len()];
        for &(b, e) in &entries_of {
            entries[next[b as usize] as usize] = e;
            next[b as usize] += 1;
        }
        Self { offsets, entries }
    }

    /// The contacts acting on body `b`, sphere-sphere pairs first, each list in pair order.
    pub fn of(&self, b: usize) -> impl Iterator<Item = Incident> + '_ {
        let range = self.offsets[b] as usize..self.offsets[b + 1] as usize;
        self.entries[range].iter().map(|&e| Incident {
            wall: e & WALL != 0,
            pair: (e & !(SECOND | WALL)) as usize,
            second: e & SECOND != 0,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_the_listed_bodies_have_contacts_sphere_pairs_first_in_pair_order() {
        // Bodies 0..4, one sphere each but body 1 (spheres 1 and 2); bodies 3 and 4 have
        // contacts but are not listed.
        let owner = [0, 1, 1, 2, 3, 4];
        let listed = [true, true, true, false, false];
        let pairs = [(0, 1), (0, 3), (2, 3), (2, 5), (4, 5)];
        let walls = [(1, 0), (3, 7)];
        let table = Incidence::new(&listed, &owner, &pairs, &walls);
        let of = |b| table.of(b).collect::<Vec<_>>();
        let sphere = |pair, second| Incident {
            wall: false,
            pair,
            second,
        };
        let wall = |pair| Incident {
            wall: true,
            pair,
            second: false,
        };
        assert_eq!(of(0), [sphere(0, false), sphere(1, false)]);
        assert_eq!(
            of(1),
            [sphere(0, true), sphere(2, false), sphere(3, false), wall(0)]
        );
        assert_eq!(of(2), [sphere(1, true), sphere(2, true), wall(1)]);
        assert_eq!(of(3), [], "not listed");
        assert_eq!(of(4), [], "not listed");
    }

    #[test]
    fn the_table_is_the_same_on_any_number_of_threads() {
        let owner: Vec<u32> = (0..2000).map(|s| s / 2).collect();
        let listed: Vec<bool> = (0..1000).map(|b| b % 7 < 3).collect();
        let pairs: Vec<(u32, u32)> = (0..1999).map(|s| (s, (s * 37 + 11) % 2000)).collect();
        let walls: Vec<(u32, u32)> = (0..2000).step_by(3).map(|s| (s, s % 5)).collect();
        let table = |threads| {
            crate::parallel::with_threads(threads, || {
                Incidence::new(&listed, &owner, &pairs, &walls)
            })
            .unwrap()
        };
        let one = table(1);
        assert!(one.entries.len() > 1000, "{} entries", one.entries.len());
        assert_eq!(table(2), one);
        assert_eq!(table(3), one);
    }
}
