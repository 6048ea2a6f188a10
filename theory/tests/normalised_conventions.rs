//! The two O(eps^2) readings of a normalised two-time curve (route `paper`): the ratio of the
//! truncated forms, B22(s)/B22(0) with eqs. `b22s` and `predictionB` (derived, see errata 1-2),
//! and the ratio itself expanded to O(eps^2). The expanded one is checked against closed forms
//! worked out by hand from the derived amplitudes:
//!
//! - B22: hydrodynamic 1 + 63/32 eps^2, kinetic -5/8 eps^2, B22(0) = 1 + 43/32 eps^2, so
//!   (1 + 5/8 eps^2) e^{-l2 s} - 5/8 eps^2 cos(l3I s) e^{-l3R s};
//! - B33: hydrodynamic 11/64 eps^2, cos 1/4 - 3/256 eps^2, sin sqrt2/32 eps, B33(0) = 1/4 + 41/256 eps^2,
//!   so 11/16 eps^2 e^{-l2 s} + [(1 - 11/16 eps^2) cos(l3I s) + sqrt2/8 eps sin(l3I s)] e^{-l3R s}.

use theory::{Conditions, Quantity, Route, evaluate};

fn q(route: Route, alpha: f64, qu: Quantity, s: Option<f64>) -> f64 {
    evaluate(route, alpha, qu, s, &Conditions::default()).unwrap().unwrap()
}

#[test]
fn expanded_ratios_match_the_hand_expansion() {
    for &alpha in &[0.6f64, 0.8, 0.9, 0.98] {
        let e2 = 1.0 - alpha * alpha;
        let e = e2.sqrt();
        let l2 = q(Route::Paper, alpha, Quantity::lambda2, None);
        let (lr, li) = (q(Route::Paper, alpha, Quantity::lambda3_re, None), q(Route::Paper, alpha, Quantity::lambda3_im, None));
        for &s in &[0.0, 0.3, 1.0, 2.5, 7.0, 20.0] {
            let b22 = (1.0 + 5.0 / 8.0 * e2) * (-l2 * s).exp() - 5.0 / 8.0 * e2 * (li * s).cos() * (-lr * s).exp();
            let b33 = 11.0 / 16.0 * e2 * (-l2 * s).exp()
                + ((1.0 - 11.0 / 16.0 * e2) * (li * s).cos() + 2f64.sqrt() / 8.0 * e * (li * s).sin()) * (-lr * s).exp();
            let got22 = q(Route::Paper, alpha, Quantity::B22_s_norm_eps2, Some(s));
            let got33 = q(Route::Paper, alpha, Quantity::B33_s_norm_eps2, Some(s));
            assert!((got22 - b22).abs() < 1e-12, "alpha {alpha} s {s}: B22 {got22} vs {b22}");
            assert!((got33 - b33).abs() < 1e-12, "alpha {alpha} s {s}: B33 {got33} vs {b33}");
        }
        assert!((q(Route::Paper, alpha, Quantity::B22_s_norm_eps2, Some(0.0)) - 1.0).abs() < 1e-14);
    }
}

#[test]
fn the_two_readings_differ_at_order_eps4_and_not_on_the_exact_route() {
    let diff =
        |alpha: f64, qa: Quantity, qb: Quantity| q(Route::Paper, alpha, qa, Some(1.0)) - q(Route::Paper, alpha, qb, Some(1.0));
    for (a, b) in [(Quantity::B22_s_norm_eps2, Quantity::B22_s_norm), (Quantity::B33_s_norm_eps2, Quantity::B33_s_norm)] {
        // eps = 0.1 and 0.2: an O(eps^4) difference grows 16-fold
        let (d1, d2) = (diff((1.0f64 - 0.01).sqrt(), a, b), diff((1.0f64 - 0.04).sqrt(), a, b));
        let ratio = d2 / d1;
        assert!(d1.abs() > 1e-8 && (ratio - 16.0).abs() < 4.0, "{a:?}: {d1} {d2} ratio {ratio}");
        for &alpha in &[0.6, 0.9] {
            let x = q(Route::Exact, alpha, a, Some(1.0));
            let y = q(Route::Exact, alpha, b, Some(1.0));
            assert!((x - y).abs() < 1e-12, "exact route: one reading");
        }
    }
    // and at alpha = 0.8 the readings differ by a few per cent (the size the report states)
    let rel = diff(0.8, Quantity::B33_s_norm_eps2, Quantity::B33_s_norm) / q(Route::Paper, 0.8, Quantity::B33_s_norm, Some(1.0));
    assert!(rel.abs() > 0.02, "B33 at alpha 0.8, s = 1: {rel}");
}
