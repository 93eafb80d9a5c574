//! Bodies: spheres and two-sphere clumps, held as flat arrays for the step.
//!
//! [`BodySet`] holds rigid-body state (one entry per body), [`SphereSet`] the constituent
//! spheres that contacts are made of (one entry per sphere, pointing at its body).

mod clump;
pub mod permutation;
mod set;
mod sphere_set;
mod template;

pub use clump::ClumpGeometry;
pub use set::BodySet;
pub use sphere_set::{Placer, SphereSet};
pub use template::BodyTemplate;

/// Index of a body in the [`BodySet`].
pub type BodyIndex = u32;
/// Index of a constituent sphere in the [`SphereSet`].
pub type SphereIndex = u32;
