//! Finding candidate contact pairs: parry's bounding volume hierarchy with a Verlet skin.

mod broad_phase;

pub use broad_phase::{BroadPhase, Candidates};
