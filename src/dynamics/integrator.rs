//! First-order symplectic Euler, as ESyS-Particle (REFERENCE.md section 1): the velocity is
//! kicked by the force of this step, then the position drifts with the new velocity.

use crate::body::BodySet;
use crate::math::Vec3;
use crate::parallel::piece;
use rayon::prelude::*;

/// Advances every body by `dt` s under its accumulated force and torque and `gravity`
/// (m/s^2): v += (F / m + g) dt, x += v dt (paper Eq. 1); L += M dt, then the orientation
/// turns by the torque-free motion of the full inertia tensor over dt (paper Eq. 2).
/// Frozen bodies stay where they are. `shared(i, x)` gives the force (N) and the torque about
/// the centre of mass at `x` (N m) of a body whose load the force pass left to be summed here
/// (`None` for the others): it is written into the body's force and torque first, on the
/// thread that integrates the body. Returns the first body whose new state is not finite or
/// whose speed exceeds `max_speed` (m/s), with its speed (not finite for the former).
pub fn integrate(
    bodies: &mut BodySet,
    gravity: &Vec3,
    max_speed: f64,
    dt: f64,
    shared: impl Fn(usize, &Vec3) -> Option<(Vec3, Vec3)> + Sync,
) -> Option<(usize, f64)> {
    let BodySet {
        position,
        velocity,
        orientation,
        angular_momentum,
        angular_velocity,
        inverse_mass,
        rotor,
        force,
        torque,
        frozen,
        ..
    } = bodies;
    let span = piece(position.len());
    (
        position.par_chunks_mut(span),
        velocity.par_chunks_mut(span),
        orientation.par_chunks_mut(span),
        angular_momentum.par_chunks_mut(span),
        angular_velocity.par_chunks_mut(span),
        force.par_chunks_mut(span),
        torque.par_chunks_mut(span),
    )
        .into_par_iter()
        .enumerate()
        .filter_map(|(c, (x, v, q, l, w, f, t))| {
            let mut first_bad = None;
            for j in 0..x.len() {
                let i = c * span + j;
                if let Some((force, torque)) = shared(i, &x[j]) {
                    (f[j], t[j]) = (force, torque);
                }
                if frozen[i] {
                    continue;
                }
                v[j] += (f[j] * inverse_mass[i] + gravity) * dt;
                x[j] += v[j] * dt;
                l[j] += t[j] * dt;
                w[j] = rotor[i].turn(&mut q[j], &l[j], dt);
                if first_bad.is_none() {
                    let speed2 = v[j].norm_squared();
                    if !(x[j].sum() + speed2 + w[j].sum()).is_finite() {
                        first_bad = Some((i, f64::NAN));
                    } else if speed2 > max_speed * max_speed {
                        first_bad = Some((i, speed2.sqrt()));
                    }
                }
            }
            first_bad
        })
        .min_by_key(|&(i, _)| i)
}
