//! Time integration of the bodies.

mod integrator;
mod rotation;

pub use integrator::integrate;
pub use rotation::Rotor;
