//! When the candidate lists must be rebuilt.

use super::{moves, Movers};
use crate::body::SphereSet;
use crate::geometry::Wall;
use crate::math::Vec3;

/// Whether, and how, the lists must be rebuilt.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Staleness {
    /// They hold every contact.
    Fresh,
    /// Spheres have moved so that they may miss a contact: the movers may be searched again
    /// alone ([`Movers`]).
    Moved,
    /// Never built, or the walls present have changed: a whole rebuild.
    Whole,
}

/// Each sphere's place at its last search (a rebuild, or a partial one that searched it),
/// the walls at the last rebuild, and the skin, m.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct SkinTracker {
    skin: f64,
    reference: Vec<Vec3>,
    present: Vec<bool>,
    rebuilds: u64,
    /// Partial rebuilds since the tracker was made or restored (counted in `rebuilds` too).
    #[serde(skip)]
    partial: u64,
    /// The farthest any sphere lies from its place at the last rebuild, squared (m^2), as
    /// last reported by [`SkinTracker::moved`]; unknown (so measured when asked) until then,
    /// and after a restore.
    #[serde(skip)]
    farthest: Option<f64>,
    /// The earliest time at which a wall present at the last rebuild goes, s (infinite when
    /// none will), so that a step need not ask every wall (the flume has thousands of
    /// roughness spheres); unknown after a restore until [`SkinTracker::resume`], and found
    /// from `present` at every step while unknown.
    #[serde(skip)]
    next_removal: Option<f64>,
}

impl SkinTracker {
    /// A tracker for a skin of `skin` m, stale until the first rebuild.
    pub fn new(skin: f64) -> Self {
        Self {
            skin,
            reference: Vec::new(),
            present: Vec::new(),
            rebuilds: 0,
            partial: 0,
            farthest: None,
            next_removal: None,
        }
    }

    /// The skin, m.
    pub fn skin(&self) -> f64 {
        self.skin
    }

    /// Number of rebuilds so far, whole and partial.
    pub fn rebuilds(&self) -> u64 {
        self.rebuilds
    }

    /// Number of partial rebuilds since the tracker was made or restored.
    pub fn partial_rebuilds(&self) -> u64 {
        self.partial
    }

    /// Each sphere's position at its last search, m.
    pub fn reference(&self) -> &[Vec3] {
        &self.reference
    }

    /// How far, squared (m^2), the farthest sphere lies from its place at the last rebuild,
    /// as last told ([`SkinTracker::moved`]).
    #[cfg(test)]
    pub(crate) fn farthest(&self) -> Option<f64> {
        self.farthest
    }

    /// Takes note of how far, squared (m^2), the farthest sphere now lies from its place at
    /// the last rebuild ([`SphereSet::update_positions`] measures it as it places them).
    pub fn moved(&mut self, farthest: f64) {
        self.farthest = Some(farthest);
    }

    /// The walls present at the last rebuild.
    pub fn present(&self) -> &[bool] {
        &self.present
    }

    /// Whether the lists must be rebuilt: whole when never built or when the set of walls
    /// present at `t` changed, else when the spheres have moved so that a pair, or a sphere
    /// and a wall, may have closed a gap of a whole skin since they were searched
    /// ([`moves::stale`]).
    pub fn staleness(&self, spheres: &SphereSet, walls: &[Wall], t: f64) -> Staleness {
        let next_removal = self
            .next_removal
            .unwrap_or_else(|| next_removal(walls, &self.present));
        if self.reference.len() != spheres.len() || t >= next_removal {
            return Staleness::Whole;
        }
        let (positions, reference) = (&spheres.position[..], &self.reference[..]);
        let farthest = self
            .farthest
            .unwrap_or_else(|| moves::farthest(positions, reference));
        if moves::stale(self.skin, farthest, positions, reference) {
            Staleness::Moved
        } else {
            Staleness::Fresh
        }
    }

    /// The movers of a partial rebuild at the current positions, or `None` for a whole one
    /// ([`Movers::find`]).
    pub fn movers(&self, spheres: &SphereSet) -> Option<Movers> {
        Movers::find(&spheres.position, &self.reference, self.skin)
    }

    /// Finds again, after a restore, what the file leaves out of the `walls`: the earliest
    /// time one of those present at the last rebuild goes. Without it every step until the
    /// next rebuild asks every wall.
    pub fn resume(&mut self, walls: &[Wall]) {
        self.next_removal = Some(next_removal(walls, &self.present));
    }

    /// Records a partial rebuild that searched `movers` again at the current positions.
    pub fn mark_movers(&mut self, spheres: &SphereSet, movers: &Movers) {
        self.rebuilds += 1;
        self.partial += 1;
        for &s in &movers.list {
            self.reference[s as usize] = spheres.position[s as usize];
        }
        self.farthest = Some(movers.widest * movers.widest);
    }

    /// Records a rebuild at the current positions and time `t`.
    pub fn mark(&mut self, spheres: &SphereSet, walls: &[Wall], t: f64) {
        self.rebuilds += 1;
        self.reference.clone_from(&spheres.position);
        self.farthest = Some(0.0);
        self.present = walls.iter().map(|w| w.is_present(t)).collect();
        self.next_removal = Some(next_removal(walls, &self.present));
    }
}

/// The earliest time at which one of the `walls` that are `present` goes, s (infinite when
/// none will).
fn next_removal(walls: &[Wall], present: &[bool]) -> f64 {
    walls
        .iter()
        .zip(present)
        .filter(|(_, &p)| p)
        .filter_map(|(w, _)| w.remove_at)
        .fold(f64::INFINITY, f64::min)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::body::BodySet;
    use crate::detection::near_pair;
    use crate::geometry::WallShape;
    use crate::math::Quat;

    const SKIN: f64 = 0.003;

    /// True when `tracker` would rebuild the lists of `spheres` among `walls` at `t`.
    fn stale(tracker: &SkinTracker, spheres: &SphereSet, walls: &[Wall], t: f64) -> bool {
        tracker.staleness(spheres, walls, t) != Staleness::Fresh
    }

    /// Two single-sphere bodies 0.1 m apart, placed, and a tracker marked at them.
    fn two_spheres() -> (BodySet, SphereSet, SkinTracker) {
        let mut bodies = BodySet::with_capacity(2);
        let mut spheres = SphereSet::default();
        for (i, x) in [0.0, 0.1].into_iter().enumerate() {
            let at = Vec3::new(x, 0.0, 0.0);
            let still = Vec3::zeros();
            bodies.push(at, still, Quat::identity(), still, 1.0, Vec3::repeat(1e-4));
            spheres.push(i as u32, Vec3::zeros(), 0.01, 0);
        }
        spheres.update_positions(&bodies, &[]);
        let mut tracker = SkinTracker::new(SKIN);
        tracker.mark(&spheres, &[], 0.0);
        (bodies, spheres, tracker)
    }

    /// Moves the two bodies `dx` m each towards each other along x from where they were
    /// marked and places the spheres, telling the tracker how far they went.
    fn close_in(bodies: &mut BodySet, spheres: &mut SphereSet, tracker: &mut SkinTracker, dx: f64) {
        bodies.position[0].x = dx;
        bodies.position[1].x = 0.1 - dx;
        let farthest = spheres.update_positions(bodies, tracker.reference());
        tracker.moved(farthest);
    }

    #[test]
    fn two_spheres_closing_half_a_skin_each_make_the_lists_stale() {
        let (mut bodies, mut spheres, mut tracker) = two_spheres();
        assert!(!stale(&tracker, &spheres, &[], 0.0));
        close_in(&mut bodies, &mut spheres, &mut tracker, 0.45 * SKIN);
        assert!(!stale(&tracker, &spheres, &[], 0.0));
        close_in(&mut bodies, &mut spheres, &mut tracker, -0.55 * SKIN);
        assert!(stale(&tracker, &spheres, &[], 0.0));
        tracker.mark(&spheres, &[], 0.0);
        assert!(!stale(&tracker, &spheres, &[], 0.0));
    }

    /// Twenty pairs of spheres, each pair's gap 1.01 skins (so not a candidate), closing on
    /// each other by `closing` m a step while the whole set drifts along x by half as much:
    /// the lists go stale before a pair they miss touches, and later than the half-skin rule
    /// would have them.
    #[test]
    fn lists_of_a_drifting_set_go_stale_just_before_a_missed_pair_touches() {
        let (r, closing) = (0.01, 2e-5);
        let drift = Vec3::new(0.5 * closing, 0.0, 0.0);
        let mut bodies = BodySet::with_capacity(40);
        let mut spheres = SphereSet::default();
        let mut start = Vec::new();
        for i in 0..40 {
            let side = if i % 2 == 0 { -1.0 } else { 1.0 };
            let at = Vec3::new(0.05 * (i / 2) as f64, side * (r + 0.505 * SKIN), 0.0);
            let still = Vec3::zeros();
            bodies.push(at, still, Quat::identity(), still, 1.0, Vec3::repeat(1e-4));
            spheres.push(i as u32, Vec3::zeros(), r, 0);
            start.push((at, side));
        }
        spheres.update_positions(&bodies, &[]);
        let mut tracker = SkinTracker::new(SKIN);
        tracker.mark(&spheres, &[], 0.0);
        let pairs = || (0..40).flat_map(|a| (a + 1..40).map(move |b| (a, b)));
        let listed: Vec<(usize, usize)> = pairs()
            .filter(|&(a, b)| near_pair(&spheres, a, b, SKIN))
            .collect();
        assert!(listed.is_empty(), "{listed:?}");
        let (mut stale_at, mut missed_at) = (None, None);
        for n in 1..400 {
            for (b, &(at, side)) in start.iter().enumerate() {
                bodies.position[b] = at + (drift - Vec3::y() * side * 0.5 * closing) * n as f64;
            }
            let farthest = spheres.update_positions(&bodies, tracker.reference());
            tracker.moved(farthest);
            if stale_at.is_none() && stale(&tracker, &spheres, &[], 0.0) {
                stale_at = Some(n);
            }
            if missed_at.is_none() && pairs().any(|(a, b)| near_pair(&spheres, a, b, 0.0)) {
                missed_at = Some(n);
            }
        }
        let (stale_at, missed_at) = (stale_at.unwrap(), missed_at.unwrap());
        // The pairs touch after 1.01 skins / closing = 151.5 steps; each sphere has gone
        // half a skin after 106.1 steps, a whole one after 212.1.
        assert_eq!(missed_at, 152);
        assert!(
            (108..missed_at).contains(&stale_at),
            "stale at step {stale_at}"
        );
    }

    #[test]
    fn a_wall_going_makes_the_lists_stale_at_its_time_and_not_before() {
        let (_, spheres, mut tracker) = two_spheres();
        let wall = |remove_at| Wall {
            shape: WallShape::Plane {
                point: Vec3::zeros(),
                normal: Vec3::z(),
            },
            material: 0,
            remove_at,
        };
        let walls = [wall(None), wall(Some(0.5)), wall(Some(0.25))];
        tracker.mark(&spheres, &walls, 0.0);
        let restored: SkinTracker =
            serde_json::from_str(&serde_json::to_string(&tracker).unwrap()).unwrap();
        assert_eq!(restored.next_removal, None, "not in the file");
        let mut resumed = restored.clone();
        resumed.resume(&walls);
        assert_eq!(resumed.next_removal, Some(0.25));
        for t in [tracker.clone(), restored, resumed] {
            assert!(!stale(&t, &spheres, &walls, 0.2499));
            assert!(stale(&t, &spheres, &walls, 0.25), "the gate at 0.25 s went");
        }
        tracker.mark(&spheres, &walls, 0.25);
        assert!(!stale(&tracker, &spheres, &walls, 0.4999));
        assert!(stale(&tracker, &spheres, &walls, 0.5));
        tracker.mark(&spheres, &walls, 0.5);
        assert!(
            !stale(&tracker, &spheres, &walls, 1e9),
            "no wall is left to go"
        );
    }

    #[test]
    fn a_restored_tracker_measures_the_moves_it_was_told_before_the_checkpoint() {
        let (mut bodies, mut spheres, mut tracker) = two_spheres();
        for (dx, expected) in [(0.45 * SKIN, false), (0.55 * SKIN, true)] {
            close_in(&mut bodies, &mut spheres, &mut tracker, dx);
            let json = serde_json::to_string(&tracker).unwrap();
            let restored: SkinTracker = serde_json::from_str(&json).unwrap();
            assert_eq!(restored.farthest, None, "not in the file");
            assert_eq!(
                stale(&restored, &spheres, &[], 0.0),
                expected,
                "moved {dx} m"
            );
            assert_eq!(
                stale(&tracker, &spheres, &[], 0.0),
                expected,
                "moved {dx} m"
            );
        }
    }
}
