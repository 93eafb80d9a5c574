//! Constituent spheres: what contacts are made of.

use super::permutation::gathered;
use super::{BodyIndex, BodySet};
use crate::material::MaterialId;
use crate::math::Vec3;
use crate::parallel::piece;
use rayon::prelude::*;

/// Every sphere of every body, as flat arrays. A body's spheres are contiguous.
#[derive(Debug, Clone, Default, serde::Serialize, serde::Deserialize)]
pub struct SphereSet {
    /// The body each sphere belongs to.
    pub body: Vec<BodyIndex>,
    /// Centre relative to the body's centre of mass, body principal frame, m.
    pub offset: Vec<Vec3>,
    /// Radius, m.
    pub radius: Vec<f64>,
    /// Material.
    pub material: Vec<MaterialId>,
    /// Centre in the world frame, m (kept up to date by [`SphereSet::update_positions`]).
    pub position: Vec<Vec3>,
}

impl SphereSet {
    /// Number of spheres.
    pub fn len(&self) -> usize {
        self.body.len()
    }

    /// True when there is no sphere.
    pub fn is_empty(&self) -> bool {
        self.body.is_empty()
    }

    /// Adds a sphere of `body` at `offset` (body principal frame).
    pub fn push(&mut self, body: BodyIndex, offset: Vec3, radius: f64, material: MaterialId) {
        self.body.push(body);
        self.offset.push(offset);
        self.radius.push(radius);
        self.material.push(material);
        self.position.push(Vec3::zeros());
    }

    /// The spheres renumbered, sphere `k` being sphere `from[k]` of this set, with their
    /// bodies renumbered too: body `b` becomes `body_to[b]`.
    pub fn gathered(&self, from: &[u32], body_to: &[u32]) -> Self {
        Self {
            body: from
                .iter()
                .map(|&i| body_to[self.body[i as usize] as usize])
                .collect(),
            offset: gathered(&self.offset, from),
            radius: gathered(&self.radius, from),
            material: gathered(&self.material, from),
            position: gathered(&self.position, from),
        }
    }

    /// Places every sphere from its body's pose, and returns how far the farthest sphere
    /// now lies from its place in `reference` (the spheres' positions at some earlier
    /// step), squared, m^2; infinite when `reference` does not hold every sphere.
    pub fn update_positions(&mut self, bodies: &BodySet, reference: &[Vec3]) -> f64 {
        let (body, offset) = (&self.body, &self.offset);
        let reference = (reference.len() == self.len()).then_some(reference);
        let span = piece(self.position.len());
        let farthest = self
            .position
            .par_chunks_mut(span)
            .enumerate()
            .map(|(c, positions)| {
                let mut farthest = 0.0f64;
                for (j, p) in positions.iter_mut().enumerate() {
                    let k = c * span + j;
                    let b = body[k] as usize;
                    *p = if offset[k] == Vec3::zeros() {
                        bodies.position[b]
                    } else {
                        bodies.position[b] + bodies.orientation[b] * offset[k]
                    };
                    if let Some(x0) = reference {
                        farthest = farthest.max((*p - x0[k]).norm_squared());
                    }
                }
                farthest
            })
            .reduce(|| 0.0, f64::max);
        if reference.is_some() {
            farthest
        } else {
            f64::INFINITY
        }
    }
}
