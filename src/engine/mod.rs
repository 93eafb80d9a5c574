//! The two engines. Both turn body templates into the flat step state and pick a candidate
//! search; everything else (contact law, integrator, measurements, outputs) is shared.
//!
//! - [`rapier`]: Rapier is the model of record (bodies, colliders, mass properties), parry's
//!   BVH finds the candidates.
//! - [`core`]: slitflow's own mass properties from the clump formulas (REFERENCE.md
//!   section 2) and its own cell grid; shares nothing with Rapier or parry.

pub mod core;
pub mod rapier;
