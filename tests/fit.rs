//! The trapping law of paper Eq. 13, T = a1 exp(-a2 b/d_max) + a3, fitted back from points.

use slitflow::study::fit::fit;

#[test]
fn exact_points_give_back_their_coefficients() {
    let (a1, a2, a3): (f64, f64, f64) = (0.62, 0.35, 0.38);
    let points: Vec<(f64, f64)> = [0.0, 1.0, 3.0, 5.0, 7.0]
        .iter()
        .map(|&x| (x, a1 * (-a2 * x).exp() + a3))
        .collect();
    let f = fit(&points).unwrap();
    assert!(
        (f.a1 - a1).abs() < 1e-6 && (f.a2 - a2).abs() < 1e-6 && (f.a3 - a3).abs() < 1e-6,
        "{f:?}"
    );
    assert!(f.rms < 1e-8);
}

#[test]
fn noisy_points_fit_no_worse_than_the_truth() {
    let (a1, a2, a3): (f64, f64, f64) = (0.5, 0.5, 0.45);
    let noise = [0.01, -0.02, 0.015, -0.01, 0.005, 0.0];
    let points: Vec<(f64, f64)> = [0.0, 1.0, 3.0, 5.0, 7.0, 7.0]
        .iter()
        .zip(noise)
        .map(|(&x, n)| (x, a1 * (-a2 * x).exp() + a3 + n))
        .collect();
    let f = fit(&points).unwrap();
    let truth: f64 = noise.iter().map(|n| n * n).sum::<f64>() / points.len() as f64;
    assert!(f.rms <= truth.sqrt() + 1e-12, "{f:?}");
    assert!((f.a2 - a2).abs() < 0.2, "{f:?}");
}

#[test]
fn two_spacings_are_too_few() {
    assert!(fit(&[(1.0, 0.9), (3.0, 0.7), (3.0, 0.72)]).is_none());
}
