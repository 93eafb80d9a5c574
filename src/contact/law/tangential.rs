//! Tangential part: an incremental spring with a Coulomb limit (paper Eq. 7; ESyS-Particle's
//! frictional interaction). Keeps the tangential force of each contact as history.

use crate::math::Vec3;

/// The history one contact keeps: the tangential force on sphere `A`, N. Zero for a new
/// contact; reset to zero on separation.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct History {
    /// Tangential force on `A`, N.
    pub force: Vec3,
}

/// Shear stiffness K_s = K_n / (2 (1 + nu)) = pi E Rbar / (4 (1 + nu)), N/m (paper Eq. 7).
#[inline]
pub fn stiffness(kn: f64, poisson_ratio: f64) -> f64 {
    kn / (2.0 * (1.0 + poisson_ratio))
}

/// Poisson's ratio of a pair of materials: the mean of the two.
#[inline]
pub fn mixed_poisson_ratio(nu1: f64, nu2: f64) -> f64 {
    0.5 * (nu1 + nu2)
}

/// Advances the tangential force of one contact by one step and returns the energy lost to
/// sliding, J.
///
/// The stored force is first turned into the current tangent plane, keeping its magnitude
/// (so rotation of the contact neither makes nor destroys spring energy). Then
/// F_t += -K_s ds (paper Eq. 7), ds the tangential displacement of `A` relative to the
/// partner at the contact point this step, m. If |F_t| exceeds `limit` = mu |F_n elastic|
/// (N), the contact slides and F_t is scaled back to the limit.
///
/// Loss on a sliding step (paper Eq. 12, ESyS's F_t . dU_t on sliding steps): the work of the
/// tangential force over ds, with the force taken as the mean of its values before and after
/// the step (the trapezoid rule that makes a sticking step exchange exactly the spring's
/// energy change), minus that change of the spring energy F_t^2 / (2 K_s). With T the trial
/// force and L the limit this is (|T| - L)(T/|T| . F_old + L) / (2 K_s): in steady sliding
/// -F_t . ds, and it books the spring energy given up when the limit falls under a loaded
/// spring. A sticking step loses nothing: the work goes into the spring.
#[inline]
pub fn update(history: &mut History, normal: &Vec3, ds: &Vec3, ks: f64, limit: f64) -> f64 {
    let old = history.force;
    let old2 = old.norm_squared();
    let along = normal.dot(&old);
    let mut turned = old - normal * along;
    if old2 > 0.0 {
        turned *= kept_magnitude(along * along / old2, || old2 / turned.norm_squared());
    }
    let trial = turned - ds * ks;
    let trial2 = trial.norm_squared();
    if trial2 <= limit * limit {
        history.force = trial;
        return 0.0;
    }
    let trial_norm = trial2.sqrt();
    let direction = trial * trial_norm.recip();
    history.force = direction * limit;
    (trial_norm - limit) * (direction.dot(&turned) + limit) / (2.0 * ks)
}

/// The factor 1 / sqrt(1 - x) that gives a force turned into a plane at an angle theta to
/// it, sin^2 theta = `x`, its magnitude back. A contact's normal turns little in a step
/// (x about 1e-14 in a deposit, 1e-6 in a flow), and for x < 1e-5 the series
/// 1 + x / 2 + 3 x^2 / 8, off by under 5 x^3 / 16 (3e-16), saves a square root; else
/// sqrt(`ratio`()), the squared magnitudes before and after projecting (1 when the force lay
/// along the normal, which leaves nothing to scale).
#[inline]
fn kept_magnitude(x: f64, ratio: impl FnOnce() -> f64) -> f64 {
    if x < 1e-5 {
        return 1.0 + x * (0.5 + 0.375 * x);
    }
    let r = ratio();
    if r.is_finite() {
        r.sqrt()
    } else {
        1.0
    }
}

/// Elastic energy of the tangential spring F_t^2 / (2 K_s), J (paper Eq. 10).
#[inline]
pub fn energy(history: &History, ks: f64) -> f64 {
    history.force.norm_squared() / (2.0 * ks)
}

#[cfg(test)]
mod tests {
    use super::*;

    const KS: f64 = 1000.0;

    #[test]
    fn sticking_stores_the_displacement_and_loses_nothing() {
        let mut h = History::default();
        let loss = update(&mut h, &Vec3::z(), &Vec3::new(1e-4, 0.0, 0.0), KS, 1.0);
        assert_eq!(loss, 0.0);
        assert_eq!(h.force, Vec3::new(-0.1, 0.0, 0.0));
    }

    #[test]
    fn steady_sliding_loses_the_limit_times_the_slip() {
        let mut h = History {
            force: Vec3::new(-0.5, 0.0, 0.0),
        };
        let ds = Vec3::new(1e-3, 0.0, 0.0);
        let loss = update(&mut h, &Vec3::z(), &ds, KS, 0.5);
        assert!((h.force - Vec3::new(-0.5, 0.0, 0.0)).norm() < 1e-15);
        assert!((loss - 0.5 * 1e-3).abs() < 1e-15);
    }

    #[test]
    fn a_falling_limit_releases_the_spring_energy_as_loss() {
        let mut h = History {
            force: Vec3::new(0.0, 0.4, 0.0),
        };
        let loss = update(&mut h, &Vec3::z(), &Vec3::zeros(), KS, 0.3);
        assert!((h.force.norm() - 0.3).abs() < 1e-15);
        assert!((loss - (0.16 - 0.09) / (2.0 * KS)).abs() < 1e-15);
    }

    /// The series below x = 1e-5 and the square root above it give the factor that keeps
    /// the magnitude to a few parts in 1e16, on both sides of the switch; a spring turned by
    /// a small angle keeps its magnitude as one turned by a large one does.
    #[test]
    fn the_kept_magnitude_is_exact_on_both_sides_of_the_series() {
        for x in [0.0f64, 1e-14, 1e-9, 1e-6, 9.9e-6, 1.01e-5, 1e-3, 0.3, 0.99] {
            let exact = 1.0 / (1.0 - x).sqrt();
            let k = kept_magnitude(x, || 1.0 / (1.0 - x));
            assert!(
                (k - exact).abs() <= 4e-16 * exact,
                "x = {x}: {k} against {exact}"
            );
        }
        assert_eq!(kept_magnitude(1.0, || f64::INFINITY), 1.0);
        for angle in [1e-7f64, 1e-3, 3e-3, 0.5] {
            let mut h = History {
                force: Vec3::new(0.3, 0.0, 0.0),
            };
            let normal = Vec3::new(angle.sin(), 0.0, angle.cos());
            update(&mut h, &normal, &Vec3::zeros(), KS, 10.0);
            assert!(
                h.force.dot(&normal).abs() < 1e-16,
                "angle {angle}: {:?}",
                h.force
            );
            assert!(
                (h.force.norm() - 0.3).abs() < 2e-16,
                "angle {angle}: {:?}",
                h.force
            );
        }
    }

    #[test]
    fn a_turned_normal_keeps_the_stored_magnitude() {
        let mut h = History {
            force: Vec3::new(0.3, 0.0, 0.1),
        };
        update(&mut h, &Vec3::z(), &Vec3::zeros(), KS, 10.0);
        assert!(h.force.z.abs() < 1e-15);
        assert!((h.force.norm() - 0.1f64.hypot(0.3)).abs() < 1e-15);
    }
}
