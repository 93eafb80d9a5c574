//! Static geometry: planes, boxes and fixed spheres, and the domain the bodies stay in.

mod domain;
mod wall;

pub use domain::Domain;
pub use wall::{Wall, WallShape};
