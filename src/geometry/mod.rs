//! Static geometry: planes, boxes and fixed spheres.

mod wall;

pub use wall::{Wall, WallShape};
