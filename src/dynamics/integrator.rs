//! First-order symplectic Euler, as ESyS-Particle (REFERENCE.md section 1): the velocity is
//! kicked by the force of this step, then the position drifts with the new velocity.

use crate::body::{BodySet, SphereSet};
use crate::geometry::Domain;
use crate::math::Vec3;
use crate::parallel::piece;
use rayon::prelude::*;

/// What the guards ask of a step's new state (REFERENCE.md section 1 gives the model; the
/// guards are slitflow's own): a body faster than `max_speed` (m/s) stops the run, and a
/// moving body's centre must stay in `domain` (m).
#[derive(Debug, Clone, Copy)]
pub struct Limits<'a> {
    /// Largest speed of a body, m/s.
    pub max_speed: f64,
    /// The box the bodies' centres must stay in, m.
    pub domain: &'a Domain,
}

/// What the guards found in the new state.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Verdict {
    /// The first body whose new state is not finite or whose speed exceeds the limit, with
    /// its speed (m/s; not finite for the former).
    pub bad: Option<(usize, f64)>,
    /// True when the new centre of a moving body lies outside the domain.
    pub outside: bool,
    /// How far the farthest sphere now lies from its reference place, squared, m^2
    /// ([`SphereSet::update_positions`]).
    pub farthest: f64,
}

/// Advances every body by `dt` s under its accumulated force and torque and `gravity`
/// (m/s^2): v += (F / m + g) dt, x += v dt (paper Eq. 1); L += M dt, then the orientation
/// turns by the torque-free motion of the full inertia tensor over dt (paper Eq. 2).
/// Frozen bodies stay where they are. The new state is checked against `limits` in the same
/// pass ([`Verdict`]), and each piece of bodies places its spheres as soon as it has moved
/// them, measuring their moves from `reference` as [`SphereSet::update_positions`] does.
pub fn integrate(
    bodies: &mut BodySet,
    (spheres, reference): (&mut SphereSet, &[Vec3]),
    gravity: &Vec3,
    limits: Limits,
    dt: f64,
) -> Verdict {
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
    let (placer, placed) = spheres.placing(position.len(), span, reference);
    let verdict = (
        position.par_chunks_mut(span),
        velocity.par_chunks_mut(span),
        orientation.par_chunks_mut(span),
        angular_momentum.par_chunks_mut(span),
        angular_velocity.par_chunks_mut(span),
        force.par_chunks_mut(span),
        torque.par_chunks_mut(span),
        placed,
    )
        .into_par_iter()
        .enumerate()
        .map(|(c, (x, v, q, l, w, f, t, placed))| {
            let mut verdict = Verdict::default();
            let first = c * span;
            // The piece's arrays are cut to one length first, so that the loop indexes them
            // without bounds checks, and each new value is kept in a local before it is
            // stored: read back from the arrays, which the compiler cannot tell apart, they
            // were loaded again, and the loop took half as long again (`bench/HISTORY.md`,
            // "The benchmark against LAMMPS").
            let n = x.len();
            let (v, q, l, w, f, t) = (
                &mut v[..n],
                &mut q[..n],
                &mut l[..n],
                &mut w[..n],
                &f[..n],
                &t[..n],
            );
            let (frozen, inverse_mass, rotor) = (
                &frozen[first..first + n],
                &inverse_mass[first..first + n],
                &rotor[first..first + n],
            );
            for j in 0..n {
                if frozen[j] {
                    continue;
                }
                let vj = v[j] + (f[j] * inverse_mass[j] + gravity) * dt;
                let xj = x[j] + vj * dt;
                let lj = l[j] + t[j] * dt;
                let wj = rotor[j].turn(&mut q[j], &lj, dt);
                (v[j], x[j], l[j], w[j]) = (vj, xj, lj, wj);
                verdict.outside |= !limits.domain.contains(&xj);
                if verdict.bad.is_none() {
                    let speed2 = vj.norm_squared();
                    if !(xj.sum() + speed2 + wj.sum()).is_finite() {
                        verdict.bad = Some((first + j, f64::NAN));
                    } else if speed2 > limits.max_speed * limits.max_speed {
                        verdict.bad = Some((first + j, speed2.sqrt()));
                    }
                }
            }
            verdict.farthest = placer.place(placed, first, (x, q));
            verdict
        })
        .reduce(Verdict::default, |a, b| Verdict {
            bad: a.bad.or(b.bad),
            outside: a.outside | b.outside,
            farthest: a.farthest.max(b.farthest),
        });
    Verdict {
        farthest: placer.farthest(verdict.farthest),
        ..verdict
    }
}
