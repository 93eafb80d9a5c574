//! The slit dam's layout (REFERENCE.md section 3, from paper Table 2): three posts of width
//! (W - 2b)/3, two against the lateral walls and one in the middle, and two slits of width b;
//! b = 0 is one closed wall.

use super::profile::Profile;
use crate::scenario::{DamSpec, Toe};

/// The dam as built.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Dam {
    /// Slit width b, m.
    pub b: f64,
    /// b / d_max.
    pub b_over_dmax: f64,
    /// Width of one post, m (W for a closed wall).
    pub post_width: f64,
    /// Bed coordinate of the upstream face, m.
    pub face_s: f64,
    /// Post height normal to the bed, m.
    pub height: f64,
    /// Post thickness along the flow, m.
    pub thickness: f64,
    /// Lateral extent (y_min, y_max) of each post in the full channel centred on y = 0, m.
    pub posts: Vec<(f64, f64)>,
    /// False when only the dam's place is kept, as the measuring section, without posts.
    pub built: bool,
    /// Which toe `distance` was measured from.
    pub measured_from: Toe,
}

impl Dam {
    /// The dam of `spec` in a channel of `width` on `profile`.
    pub fn new(spec: &DamSpec, width: f64, profile: &Profile) -> Self {
        let b = spec
            .b
            .unwrap_or_else(|| spec.b_over_dmax.unwrap_or(0.0) * spec.d_max);
        let toe = match spec.measured_from {
            Toe::PlainToe => profile.sections[2].s0,
            Toe::SlopeBreak => profile.sections[1].s0,
        };
        let half = width / 2.0;
        let (post_width, posts) = if b == 0.0 {
            (width, vec![(-half, half)])
        } else {
            let p = (width - 2.0 * b) / 3.0;
            (
                p,
                vec![(-half, -half + p), (-p / 2.0, p / 2.0), (half - p, half)],
            )
        };
        Self {
            b,
            b_over_dmax: b / spec.d_max,
            post_width,
            face_s: toe - spec.distance,
            height: spec.height,
            thickness: spec.thickness,
            posts,
            built: spec.built,
            measured_from: spec.measured_from,
        }
    }

    /// True when a point at lateral position `y` and bed coordinate `s` (m), `reach` around,
    /// overlaps a post's footprint (by more than rounding: touching does not count).
    pub fn covers(&self, s: f64, y: f64, reach: f64) -> bool {
        let reach = reach - 1e-9;
        self.built
            && s > self.face_s - reach
            && s < self.face_s + self.thickness + reach
            && self
                .posts
                .iter()
                .any(|&(lo, hi)| y > lo - reach && y < hi + reach)
    }
}
