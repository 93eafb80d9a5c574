//! The truncated power-law size distribution of the paper's assemblies (REFERENCE.md section
//! 2): the number of spheres of diameter d goes as d^-k on [d_min, d_max].

use rand::Rng;

/// n(d) ~ d^-k on [d_min, d_max] (diameters in m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PowerLaw {
    /// Smallest diameter, m.
    pub d_min: f64,
    /// Largest diameter, m.
    pub d_max: f64,
    /// Exponent k.
    pub exponent: f64,
}

/// The integral of d^p over [a, b].
fn integral(a: f64, b: f64, p: f64) -> f64 {
    if (p + 1.0).abs() < 1e-12 {
        (b / a).ln()
    } else {
        (b.powf(p + 1.0) - a.powf(p + 1.0)) / (p + 1.0)
    }
}

impl PowerLaw {
    /// Mean volume of one sphere, m^3: pi/6 <d^3>.
    pub fn mean_volume(&self) -> f64 {
        let (a, b, k) = (self.d_min, self.d_max, self.exponent);
        std::f64::consts::PI / 6.0 * integral(a, b, 3.0 - k) / integral(a, b, -k)
    }

    /// The exponent for which the mean sphere volume is `mean_volume` (m^3), or `None` when no
    /// exponent in [-20, 20] reaches it (the mean volume falls as k rises).
    pub fn solve(d_min: f64, d_max: f64, mean_volume: f64) -> Option<Self> {
        let at = |k: f64| Self {
            d_min,
            d_max,
            exponent: k,
        };
        let (mut lo, mut hi) = (-20.0, 20.0);
        if mean_volume > at(lo).mean_volume() || mean_volume < at(hi).mean_volume() {
            return None;
        }
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if at(mid).mean_volume() > mean_volume {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        Some(at(0.5 * (lo + hi)))
    }

    /// One diameter drawn from the distribution (inverse of its cumulative distribution), m.
    pub fn sample(&self, rng: &mut impl Rng) -> f64 {
        let (a, b) = (self.d_min, self.d_max);
        if a == b {
            return a;
        }
        let u: f64 = rng.random();
        let q = 1.0 - self.exponent;
        if q.abs() < 1e-12 {
            a * (b / a).powf(u)
        } else {
            (a.powf(q) + u * (b.powf(q) - a.powf(q))).powf(1.0 / q)
        }
    }
}
