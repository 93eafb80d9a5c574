//! Bed roughness: one layer of fixed spheres resting on the base of each section, on a square
//! lattice (paper: radius 10 mm on the flumes, 25 mm on the plain).

use super::dam::Dam;
use super::profile::Section;

/// Centres (bed distance along the section u, lateral y) of the roughness spheres of radius
/// `r` on `section`, across y in [`y_lo`, `y_hi`], at lattice spacing `spacing` (m); spheres
/// under a dam post are left out. None for r = 0 (a smooth base).
pub fn lattice(
    section: &Section,
    r: f64,
    spacing: f64,
    (y_lo, y_hi): (f64, f64),
    dam: Option<&Dam>,
) -> Vec<(f64, f64)> {
    if r == 0.0 {
        return Vec::new();
    }
    // Whole spheres that fit, allowing for rounding (0.6 / 0.02 is 29.999...).
    let fit = |length: f64| (length / spacing + 1e-9).floor() as usize;
    let (along, across) = (fit(section.length), fit(y_hi - y_lo));
    let mut out = Vec::with_capacity(along * across);
    for i in 0..along {
        let u = (i as f64 + 0.5) * spacing;
        for j in 0..across {
            let y = y_lo + (j as f64 + 0.5) * spacing;
            if !dam.is_some_and(|d| d.covers(section.s0 + u, y, r)) {
                out.push((u, y));
            }
        }
    }
    out
}
