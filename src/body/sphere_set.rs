//! Constituent spheres: what contacts are made of.

use super::permutation::gathered;
use super::{BodyIndex, BodySet};
use crate::material::MaterialId;
use crate::math::{Quat, Vec3};
use crate::parallel::{cut, piece};
use rayon::prelude::*;
use std::ops::Range;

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
    /// step), squared, m^2; infinite when `reference` does not hold every sphere. The
    /// bodies are cut as the integration cuts them ([`SphereSet::placing`]).
    pub fn update_positions(&mut self, bodies: &BodySet, reference: &[Vec3]) -> f64 {
        let span = piece(bodies.len());
        let (placer, parts) = self.placing(bodies.len(), span, reference);
        let farthest = parts
            .into_par_iter()
            .enumerate()
            .map(|(c, part)| {
                let poses = (
                    &bodies.position[c * span..],
                    &bodies.orientation[c * span..],
                );
                placer.place(part, c * span, poses)
            })
            .reduce(|| 0.0, f64::max);
        placer.farthest(farthest)
    }

    /// The spheres of `bodies` bodies cut in consecutive pieces of `span` bodies: what
    /// places them, and each piece's sphere positions with the index of its first sphere.
    /// A body's spheres follow each other in body order, so a piece's are consecutive.
    pub fn placing<'a>(
        &'a mut self,
        bodies: usize,
        span: usize,
        reference: &'a [Vec3],
    ) -> (Placer<'a>, Vec<(&'a mut [Vec3], usize)>) {
        let body = &self.body;
        let first = |b: usize| body.partition_point(|&of| (of as usize) < b);
        let ranges: Vec<Range<usize>> = (0..bodies.div_ceil(span))
            .map(|c| first(c * span)..first((c + 1) * span))
            .collect();
        let parts = cut(&mut self.position, ranges.iter().cloned())
            .into_iter()
            .zip(ranges.iter().map(|r| r.start))
            .collect();
        let placer = Placer {
            body,
            offset: &self.offset,
            reference: (reference.len() == body.len()).then_some(reference),
        };
        (placer, parts)
    }
}

/// Places spheres at their bodies' poses, measuring how far each went from its place in a
/// reference ([`SphereSet::update_positions`]).
pub struct Placer<'a> {
    body: &'a [BodyIndex],
    offset: &'a [Vec3],
    reference: Option<&'a [Vec3]>,
}

impl Placer<'_> {
    /// Places the spheres `(positions, first)` (those of a piece, from sphere `first` on)
    /// from the poses (centre of mass, m, and orientation) of the bodies from `first_body`
    /// on, and returns how far the farthest of them lies from its reference place, squared,
    /// m^2 (0 without a reference).
    #[inline]
    pub fn place(
        &self,
        (positions, first): (&mut [Vec3], usize),
        first_body: usize,
        (centre, orientation): (&[Vec3], &[Quat]),
    ) -> f64 {
        // Cut to the piece first, and the place kept in a local, as in the integration's
        // loop ([`crate::dynamics::integrate`]).
        let own = first..first + positions.len();
        let (body, offset) = (&self.body[own.clone()], &self.offset[own.clone()]);
        let reference = self.reference.map(|x0| &x0[own]);
        let mut farthest = 0.0f64;
        for (j, p) in positions.iter_mut().enumerate() {
            let b = body[j] as usize - first_body;
            let placed = if offset[j] == Vec3::zeros() {
                centre[b]
            } else {
                centre[b] + orientation[b] * offset[j]
            };
            *p = placed;
            if let Some(x0) = reference {
                farthest = farthest.max((placed - x0[j]).norm_squared());
            }
        }
        farthest
    }

    /// The farthest squared move of the pieces, `farthest` (m^2), or infinite when there
    /// was no reference to measure it from.
    pub fn farthest(&self, farthest: f64) -> f64 {
        if self.reference.is_some() {
            farthest
        } else {
            f64::INFINITY
        }
    }
}
