//! Candidate search with parry's `Bvh` trees of skin-inflated bounds (the Rapier engine).
//! Rapier's own narrow phase is not used (STACK.md: 3.6 us against 0.65 us per
//! particle-step).

use super::{near_pair, near_wall, plane_pairs, Candidates, Scope};
use crate::body::SphereSet;
use crate::geometry::Wall;
use crate::math::{to_glam, Vec3};
use crate::parallel::piece;
use parry3d_f64::bounding_volume::Aabb;
use parry3d_f64::partitioning::{Bvh, BvhBuildStrategy, BvhLeafUpdateStatus, BvhWorkspace};
use rayon::prelude::*;

/// A tree is refitted to the moved spheres at most this many times in a row before it is
/// built again (refitting keeps its shape, which loosens as the spheres mix). In the flowing
/// half-width paper case a tree refitted 150 to 175 times was traversed as fast as one built
/// afresh at the same positions (9.9 against 10.4 ms, two threads), while parry's binned build
/// takes about 14 ms on one thread; the tree is built again at every renumbering anyway.
const REFITS_PER_BUILD: u32 = 128;

/// parry BVH search.
#[derive(Default)]
pub struct BvhSearch {
    workspace: BvhWorkspace,
    /// The spheres' tree of the last search.
    tree: Option<Bvh>,
    /// Refits since the tree was built.
    refits: u32,
    /// The bounded walls' tree of the last search.
    walls: Option<WallTree>,
    /// What the last refit did to each leaf (parry's scratch space).
    statuses: Vec<BvhLeafUpdateStatus>,
}

/// A tree of the bounded walls present, inflated by half the skin. Walls do not move: the
/// tree is built again only when one has gone (the flume's thousands of roughness spheres
/// were built into a tree at every rebuild).
struct WallTree {
    /// Which walls were present, and the half skin (m), when it was built.
    built_for: (Vec<bool>, f64),
    /// The wall of each leaf.
    wall: Vec<u32>,
    tree: Bvh,
}

impl WallTree {
    /// The tree of the bounded `walls` that are `present`, inflated by `half_skin` (m).
    fn new(walls: &[Wall], present: &[bool], half_skin: f64) -> Self {
        let (wall, leaves): (Vec<u32>, Vec<Aabb>) = walls
            .iter()
            .enumerate()
            .filter(|(w, _)| present[*w])
            .filter_map(|(w, wall)| {
                wall.bounds()
                    .map(|(lo, hi)| (w as u32, inflated(&lo, &hi, half_skin)))
            })
            .unzip();
        Self {
            built_for: (present.to_vec(), half_skin),
            wall,
            // Leaves numbered 0.. (parry's `from_iter` assumes so for trees of one or two).
            tree: Bvh::from_leaves(BvhBuildStrategy::Binned, &leaves),
        }
    }
}

impl BvhSearch {
    /// Drops the spheres' tree: the next search builds it anew.
    pub fn forget_spheres(&mut self) {
        self.tree = None;
    }

    /// The candidates of the spheres of `scope` at the current positions: trees of bounds
    /// inflated by half the skin propose, the gap decides. The spheres' tree of the last
    /// search is refitted when the spheres are the same (parry's binned build was most of a
    /// rebuild's time), the walls' is kept while the same walls are present; the gap decides,
    /// so the trees' shapes never change the candidates. The refit and the tree's traversal
    /// of itself (all spheres) or the movers' queries of it, grown by the largest slack, run
    /// on all threads (parry's `parallel` feature: the same tree and the same pairs, in the
    /// same order, as its serial ones), and so does putting the spheres to the walls' tree,
    /// each thread's pairs in sphere order.
    pub fn find(
        &mut self,
        spheres: &SphereSet,
        walls: &[Wall],
        present: &[bool],
        skin: f64,
        scope: Scope,
    ) -> Candidates {
        let half_skin = 0.5 * skin;
        let bounds: Vec<Aabb> = spheres
            .position
            .par_iter()
            .zip(&spheres.radius)
            .map(|(x, &r)| inflated(x, x, r + half_skin))
            .collect();
        let tree = match self.tree.take() {
            Some(mut tree)
                if tree.leaf_count() as usize == bounds.len() && self.refits < REFITS_PER_BUILD =>
            {
                let updates: Vec<(Aabb, u32, f64)> = bounds
                    .par_iter()
                    .enumerate()
                    .map(|(i, b)| (*b, i as u32, 0.0))
                    .collect();
                tree.insert_or_update_batch_partially_parallel(&updates, &mut self.statuses);
                tree.refit_parallel(&mut self.workspace);
                self.refits += 1;
                tree
            }
            _ => {
                self.refits = 0;
                Bvh::from_leaves(BvhBuildStrategy::Binned, &bounds)
            }
        };
        let tree = &*self.tree.insert(tree);
        let sphere_pairs = match scope {
            Scope::All => tree
                .traverse_bvtt_single_tree_parallel::<false>()
                .into_par_iter()
                .filter(|&(a, b)| near_pair(spheres, a as usize, b as usize, skin))
                .map(|(a, b)| (a.min(b), a.max(b)))
                .collect(),
            Scope::Movers(movers) => movers
                .list
                .par_iter()
                .flat_map_iter(|&s| {
                    let s = s as usize;
                    let x = &spheres.position[s];
                    let grown = inflated(x, x, spheres.radius[s] + half_skin + movers.widest);
                    tree.intersect_aabb(&grown)
                        .map(|t| t as usize)
                        .filter(|&t| {
                            scope.lists(s, t) && near_pair(spheres, s, t, skin + scope.slack(t))
                        })
                        .map(|t| (s.min(t) as u32, s.max(t) as u32))
                        .collect::<Vec<_>>()
                })
                .collect(),
        };
        let mut out = Candidates {
            sphere_pairs,
            wall_pairs: Vec::new(),
        };

        plane_pairs(spheres, walls, (present, scope), skin, &mut out.wall_pairs);
        let built_for = (present.to_vec(), half_skin);
        if self.walls.as_ref().is_none_or(|t| t.built_for != built_for) {
            self.walls = Some(WallTree::new(walls, present, half_skin));
        }
        let wall_tree = self.walls.as_ref().expect("built above");
        if !wall_tree.wall.is_empty() {
            let span = piece(bounds.len());
            let found: Vec<Vec<(u32, u32)>> = bounds
                .par_chunks(span)
                .enumerate()
                .map(|(c, bounds)| {
                    let mut pairs = Vec::new();
                    for (j, b) in bounds.iter().enumerate() {
                        let s = c * span + j;
                        if !scope.searches(s) {
                            continue;
                        }
                        pairs.extend(
                            wall_tree
                                .tree
                                .intersect_aabb(b)
                                .map(|leaf| wall_tree.wall[leaf as usize])
                                .filter(|&w| near_wall(spheres, s, &walls[w as usize], skin))
                                .map(|w| (s as u32, w)),
                        );
                    }
                    pairs
                })
                .collect();
            out.wall_pairs.extend(found.into_iter().flatten());
        }
        out
    }
}

/// The bounds from `lo - margin` to `hi + margin`.
fn inflated(lo: &Vec3, hi: &Vec3, margin: f64) -> Aabb {
    let m = Vec3::repeat(margin);
    Aabb::new(to_glam(&(lo - m)), to_glam(&(hi + m)))
}
