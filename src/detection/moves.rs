//! Whether the spheres' moves since the candidate lists were built may have let a contact
//! in that the lists do not hold.
//!
//! A rebuild lists every sphere pair whose gap is below the skin s, and every sphere-wall
//! pair likewise ([`super::near_pair`], [`super::near_wall`]). With d_i the displacement of
//! sphere i since then (m; since its own last search when a partial rebuild searched only
//! the spheres that moved, which `super::movers` shows changes nothing below), the gap of a sphere pair (i, j) has closed by at most
//! |d_i - d_j|, and that of a sphere and a wall (the walls do not move) by at most |d_i|.
//! The lists therefore hold every contact while
//! - |d_i| < s for every sphere (the walls), and
//! - |d_i - d_j| < s for every two spheres.
//!
//! The second holds while twice the largest |d_i| is at most s (the half-skin rule of Verlet
//! lists), and also while r_1 + r_2 is, the two largest |d_i - c| about any fixed point c
//! (|d_i - d_j| is at most |d_i - c| + |d_j - c|); c is taken at the centre of the box that
//! holds every d_i. The integration measures the largest |d_i| at every step as it places
//! the spheres; only when the half-skin rule fails are the spheres visited again for the
//! box and for r_1 and r_2, so a step pays nothing for it until then. A flow that moves as
//! one, however fast, keeps its displacements close together, and its lists then last
//! until its fastest sphere has gone a whole skin, up to twice as long as the half-skin rule
//! allows; grains rattling every way keep the rule.

use crate::math::Vec3;
use crate::parallel::piece;
use rayon::prelude::*;

/// True when the lists built with a skin of `skin` m at the sphere positions `reference`
/// (m) may miss a contact at `positions` (m), the largest squared displacement between the
/// two being `farthest` (m^2; the module's conditions).
pub fn stale(skin: f64, farthest: f64, positions: &[Vec3], reference: &[Vec3]) -> bool {
    let skin2 = skin * skin;
    if 4.0 * farthest <= skin2 {
        return false;
    }
    if farthest > skin2 {
        return true;
    }
    let (low, high) = reduce(
        positions,
        reference,
        || (Vec3::repeat(f64::INFINITY), Vec3::repeat(f64::NEG_INFINITY)),
        |(low, high), d| (low.inf(&d), high.sup(&d)),
        |(low, high), (l, h)| (low.inf(&l), high.sup(&h)),
    );
    let centre = 0.5 * (low + high);
    let [r1, r2] = reduce(
        positions,
        reference,
        || [0.0; 2],
        |two, d| two_largest(two, [(d - centre).norm_squared(), 0.0]),
        two_largest,
    );
    r1.sqrt() + r2.sqrt() > skin
}

/// The two largest of the four values of `a` and `b`, each given larger first.
fn two_largest(a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
    [a[0].max(b[0]), a[0].min(b[0]).max(a[1]).max(b[1])]
}

/// Folds the displacements `positions[i] - reference[i]` with `add` from `empty`, in
/// pieces on the threads, and joins the pieces with `merge` (which must not depend on the
/// order, so the result does not depend on the number of threads).
fn reduce<T: Send + Copy>(
    positions: &[Vec3],
    reference: &[Vec3],
    empty: impl Fn() -> T + Sync + Send,
    add: impl Fn(T, Vec3) -> T + Sync + Send,
    merge: impl Fn(T, T) -> T + Sync + Send,
) -> T {
    let span = piece(positions.len());
    positions
        .par_chunks(span)
        .zip(reference.par_chunks(span))
        .map(|(x, x0)| {
            x.iter()
                .zip(x0)
                .fold(empty(), |acc, (x, x0)| add(acc, x - x0))
        })
        .reduce(&empty, &merge)
}

/// The largest squared length of the displacements `positions[i] - reference[i]`, m^2.
pub fn farthest(positions: &[Vec3], reference: &[Vec3]) -> f64 {
    reduce(
        positions,
        reference,
        || 0.0,
        |m, d| m.max(d.norm_squared()),
        f64::max,
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    const SKIN: f64 = 0.003;

    /// True when the displacements `d` (m) may let a contact in.
    fn stale_after(d: &[Vec3]) -> bool {
        let reference = vec![Vec3::zeros(); d.len()];
        stale(SKIN, farthest(d, &reference), d, &reference)
    }

    #[test]
    fn lists_kept_fresh_hold_every_pair_and_every_wall() {
        let mut rng = rand_pcg::Pcg64::seed_from_u64(7);
        let mut kept = 0;
        for _ in 0..2000 {
            let scale = |rng: &mut rand_pcg::Pcg64, size: f64| {
                Vec3::from_fn(|_, _| rng.random_range(-size..size))
            };
            let drift = scale(&mut rng, 1.2 * SKIN);
            let jitter = rng.random_range(0.0..0.8 * SKIN);
            let d: Vec<Vec3> = (0..rng.random_range(1..20))
                .map(|_| drift + scale(&mut rng, jitter))
                .collect();
            if stale_after(&d) {
                continue;
            }
            kept += 1;
            for a in &d {
                assert!(a.norm() < SKIN, "a wall pair may be missed: {a:?}");
                for b in &d {
                    assert!((a - b).norm() < SKIN, "a pair may be missed: {a:?} {b:?}");
                }
            }
        }
        assert!(kept > 200, "only {kept} sets kept their lists");
    }

    #[test]
    fn a_flow_moving_as_one_keeps_its_lists_until_it_has_gone_a_skin() {
        let along = Vec3::new(0.6, 0.0, 0.8);
        let drift = |f: f64| stale_after(&[along * f * SKIN, along * (f * SKIN - 1e-5)]);
        assert!(!drift(0.9), "the half-skin rule alone would rebuild");
        assert!(drift(1.01), "a wall pair may be missed");
    }

    #[test]
    fn two_spheres_closing_on_each_other_make_the_lists_stale_at_half_a_skin_each() {
        let x = Vec3::x();
        let closing = |f: f64| stale_after(&[x * f * SKIN, -x * f * SKIN]);
        assert!(!closing(0.49));
        assert!(closing(0.51));
        let alone = |f: f64| stale_after(&[x * f * SKIN, Vec3::zeros()]);
        assert!(!alone(0.99), "the other stayed: the gap closed 0.99 skin");
        assert!(alone(1.01));
    }

    /// Six spheres 0.45 skins from the drift of the set, one on each side: no two have moved
    /// apart by more than 0.9 skins, so the lists hold, though twice the largest move is 1.5
    /// skins and the diagonal of the box holding the moves 1.56.
    #[test]
    fn an_even_spread_about_a_drift_keeps_the_lists() {
        let drift = Vec3::x() * 0.3 * SKIN;
        let d: Vec<Vec3> = [Vec3::x(), Vec3::y(), Vec3::z()]
            .iter()
            .flat_map(|e| [drift + e * 0.45 * SKIN, drift - e * 0.45 * SKIN])
            .collect();
        assert!(!stale_after(&d));
        let wider: Vec<Vec3> = d.iter().map(|d| drift + (d - drift) * 1.12).collect();
        assert!(stale_after(&wider), "two of them 1.008 skins apart");
    }

    #[test]
    fn no_sphere_has_not_moved() {
        assert!(!stale_after(&[]));
    }
}
