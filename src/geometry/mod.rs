//! Static geometry: planes, boxes and fixed spheres, the domain the bodies stay in, and the
//! space-filling curve the poured bodies are numbered along.

mod domain;
mod morton;
mod wall;

pub use domain::Domain;
pub use morton::{morton_order, sort_along_curve};
pub use wall::{Wall, WallShape};
