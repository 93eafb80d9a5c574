//! Time integration of the bodies.

mod integrator;
mod rotation;

pub use integrator::{integrate, Limits, Verdict};
pub use rotation::Rotor;
