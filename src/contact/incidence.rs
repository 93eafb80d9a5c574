//! Which contacts act on which body: a compressed table from each body to the candidate
//! pairs it takes part in, in ascending pair order, so that forces are summed per body in an
//! order that does not depend on the number of threads.

use crate::body::SphereSet;

/// The contacts acting on each body.
#[derive(Debug, Clone, Default)]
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
    /// Rebuilds the table for `bodies` bodies from the two candidate lists.
    pub fn rebuild(
        &mut self,
        bodies: usize,
        spheres: &SphereSet,
        sphere_pairs: &[(u32, u32)],
        wall_pairs: &[(u32, u32)],
    ) {
        assert!(sphere_pairs.len().max(wall_pairs.len()) < WALL as usize);
        let mut entries_of = Vec::with_capacity(2 * sphere_pairs.len() + wall_pairs.len());
        for (k, &(a, b)) in sphere_pairs.iter().enumerate() {
            entries_of.push((spheres.body[a as usize], k as u32));
            entries_of.push((spheres.body[b as usize], k as u32 | SECOND));
        }
        for (k, &(s, _)) in wall_pairs.iter().enumerate() {
            entries_of.push((spheres.body[s as usize], k as u32 | WALL));
        }
        self.offsets.clear();
        self.offsets.resize(bodies + 1, 0);
        for &(b, _) in &entries_of {
            self.offsets[b as usize + 1] += 1;
        }
        for i in 0..bodies {
            self.offsets[i + 1] += self.offsets[i];
        }
        let mut next: Vec<u32> = self.offsets[..bodies].to_vec();
        self.entries.clear();
        self.entries.resize(entries_of.len(), 0);
        for &(b, e) in &entries_of {
            self.entries[next[b as usize] as usize] = e;
            next[b as usize] += 1;
        }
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
