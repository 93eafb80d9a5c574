//! The domain of a run: the box a body's centre must stay in (issue 7's escape guard).

use super::{Wall, WallShape};
use crate::math::Vec3;
use serde::{Deserialize, Serialize};

/// An axis-aligned box, m.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Domain {
    /// Lowest corner, m.
    pub min: Vec3,
    /// Highest corner, m.
    pub max: Vec3,
}

impl Domain {
    /// The bounds of every finite wall of `walls` and every sphere (centres `centres`, radii
    /// `radii`, m), reaching out to every plane square to an axis, `margin` m wider on every
    /// side. Slanted planes do not count.
    pub fn around(walls: &[Wall], centres: &[Vec3], radii: &[f64], margin: f64) -> Self {
        Self::scene(walls, centres, radii).padded(margin)
    }

    /// The box of [`Domain::around`], left open against `gravity` (m/s^2): along each axis
    /// gravity has a component on, there is no bound on the side it points away from, since
    /// a body thrown up falls back (the highest it can rise is set by the energy, not the
    /// scene).
    pub fn open_against(mut self, gravity: &Vec3) -> Self {
        for k in 0..3 {
            if gravity[k] < 0.0 {
                self.max[k] = f64::INFINITY;
            } else if gravity[k] > 0.0 {
                self.min[k] = f64::NEG_INFINITY;
            }
        }
        self
    }

    fn scene(walls: &[Wall], centres: &[Vec3], radii: &[f64]) -> Self {
        let (min, max) = walls
            .iter()
            .filter_map(Wall::bounds)
            .chain(
                centres
                    .iter()
                    .zip(radii)
                    .map(|(p, &r)| (p - Vec3::repeat(r), p + Vec3::repeat(r))),
            )
            .fold(None, |acc: Option<(Vec3, Vec3)>, (lo, hi)| {
                Some(acc.map_or((lo, hi), |(a, b)| (a.inf(&lo), b.sup(&hi))))
            })
            .unwrap_or((Vec3::zeros(), Vec3::zeros()));
        let mut scene = Self { min, max };
        for w in walls {
            if let WallShape::Plane { point, normal } = &w.shape {
                scene.reach_plane(point, normal);
            }
        }
        scene
    }

    /// Reaches out to a plane square to an axis (the far wall of a box of planes), so that a
    /// body may cross the whole box; a slanted plane bounds no axis and does not count.
    fn reach_plane(&mut self, point: &Vec3, normal: &Vec3) {
        let axes: Vec<usize> = (0..3).filter(|&k| normal[k] != 0.0).collect();
        if let [k] = axes[..] {
            self.min[k] = self.min[k].min(point[k]);
            self.max[k] = self.max[k].max(point[k]);
        }
    }

    /// True when `p` lies inside (or on the boundary).
    #[inline]
    pub fn contains(&self, p: &Vec3) -> bool {
        // Every bound is tested (`&`, not `&&`): no branch per coordinate.
        (p.x >= self.min.x)
            & (p.x <= self.max.x)
            & (p.y >= self.min.y)
            & (p.y <= self.max.y)
            & (p.z >= self.min.z)
            & (p.z <= self.max.z)
    }

    /// The box `pad` m wider on every side.
    pub fn padded(&self, pad: f64) -> Self {
        let pad = Vec3::repeat(pad);
        Self {
            min: self.min - pad,
            max: self.max + pad,
        }
    }
}
