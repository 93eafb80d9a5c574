//! The runout of a deposit (REFERENCE.md section 5: the column collapse's L_f): how far along
//! +x the bodies have spread, read like the flume's front so that a stray grain does not set it.

use super::front::leading_edge;
use crate::body::{BodySet, SphereSet};

/// The leading edge along +x (m) of the body at which the mass ahead reaches `fraction` of the
/// total; a body's edge is the furthest point of its spheres.
pub fn runout(bodies: &BodySet, spheres: &SphereSet, fraction: f64) -> f64 {
    let mut edges = vec![f64::NEG_INFINITY; bodies.len()];
    for (k, &b) in spheres.body.iter().enumerate() {
        let e = &mut edges[b as usize];
        *e = e.max(spheres.position[k].x + spheres.radius[k]);
    }
    leading_edge(&edges, &bodies.mass, fraction)
}
