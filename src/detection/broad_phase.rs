//! The broad phase: parry `Bvh` trees of skin-inflated bounds, listing every pair that may
//! touch before any sphere has moved half the skin. Rebuilt only then, or when a wall
//! disappears, so candidate lists are reused over many steps. Rapier's narrow phase is not
//! used (STACK.md: 3.6 us against 0.65 us per particle-step).

use crate::body::SphereSet;
use crate::geometry::Wall;
use crate::math::{to_glam, Vec3};
use parry3d_f64::bounding_volume::Aabb;
use parry3d_f64::partitioning::{Bvh, BvhBuildStrategy, BvhWorkspace};

/// Candidate pairs found by one rebuild.
#[derive(Debug, Clone, Default)]
pub struct Candidates {
    /// (sphere, sphere) pairs of different bodies, lower index first.
    pub sphere_pairs: Vec<(u32, u32)>,
    /// (sphere, wall) pairs.
    pub wall_pairs: Vec<(u32, u32)>,
}

/// Verlet-list broad phase over parry's BVH.
pub struct BroadPhase {
    skin: f64,
    reference: Vec<Vec3>,
    walls_present: Vec<bool>,
    workspace: BvhWorkspace,
    rebuilds: u64,
}

impl BroadPhase {
    /// A broad phase with a skin of `skin` m.
    pub fn new(skin: f64) -> Self {
        Self {
            skin,
            reference: Vec::new(),
            walls_present: Vec::new(),
            workspace: BvhWorkspace::default(),
            rebuilds: 0,
        }
    }

    /// Number of rebuilds so far.
    pub fn rebuilds(&self) -> u64 {
        self.rebuilds
    }

    /// True when the candidate lists must be rebuilt: never built, a sphere has moved more
    /// than half the skin since the last build, or the set of present walls changed.
    pub fn is_stale(&self, spheres: &SphereSet, walls: &[Wall], t: f64) -> bool {
        if self.reference.len() != spheres.len()
            || walls.iter().zip(&self.walls_present).any(|(w, &p)| w.is_present(t) != p)
        {
            return true;
        }
        let limit = 0.25 * self.skin * self.skin;
        spheres
            .position
            .iter()
            .zip(&self.reference)
            .any(|(x, x0)| (x - x0).norm_squared() > limit)
    }

    /// Lists every pair of spheres of different bodies whose gap is below the skin (by their
    /// inflated bounds), and every sphere-wall pair likewise, for the walls present at `t`.
    pub fn rebuild(&mut self, spheres: &SphereSet, walls: &[Wall], t: f64) -> Candidates {
        self.rebuilds += 1;
        self.reference.clone_from(&spheres.position);
        self.walls_present = walls.iter().map(|w| w.is_present(t)).collect();
        let half_skin = 0.5 * self.skin;
        let bounds: Vec<Aabb> = spheres
            .position
            .iter()
            .zip(&spheres.radius)
            .map(|(x, &r)| inflated(x, x, r + half_skin))
            .collect();

        let mut out = Candidates::default();
        let tree = Bvh::from_leaves(BvhBuildStrategy::Binned, &bounds);
        tree.traverse_bvtt_single_tree::<false>(&mut self.workspace, &mut |a, b| {
            if spheres.body[a as usize] != spheres.body[b as usize] {
                out.sphere_pairs.push((a.min(b), a.max(b)));
            }
        });

        let mut bounded = Vec::new();
        for (w, wall) in walls.iter().enumerate() {
            if !self.walls_present[w] {
                continue;
            }
            match wall.bounds() {
                Some((lo, hi)) => bounded.push((w as u32, inflated(&lo, &hi, half_skin))),
                None => {
                    for (s, (x, &r)) in spheres.position.iter().zip(&spheres.radius).enumerate() {
                        if wall.plane_distance(x).is_some_and(|d| d < r + self.skin) {
                            out.wall_pairs.push((s as u32, w as u32));
                        }
                    }
                }
            }
        }
        if !bounded.is_empty() {
            // Leaves numbered 0.. (parry's `from_iter` assumes so for trees of one or two).
            let leaves: Vec<Aabb> = bounded.iter().map(|(_, b)| *b).collect();
            let wall_tree = Bvh::from_leaves(BvhBuildStrategy::Binned, &leaves);
            for (s, b) in bounds.iter().enumerate() {
                out.wall_pairs.extend(
                    wall_tree
                        .intersect_aabb(b)
                        .map(|leaf| (s as u32, bounded[leaf as usize].0)),
                );
            }
        }
        out
    }
}

/// The bounds from `lo - margin` to `hi + margin`.
fn inflated(lo: &Vec3, hi: &Vec3, margin: f64) -> Aabb {
    let m = Vec3::repeat(margin);
    Aabb::new(to_glam(&(lo - m)), to_glam(&(hi + m)))
}
