//! Independent routes to numbers that the snapshots pin: the BGK moments against the paper's
//! printed forms (Sec. VI), the normalised two-time curves against their definition and initial
//! value, and B(0) = <b b|chi> + C (eq. `defB`) element by element through the public API.

use theory::{Conditions, Quantity, Route, evaluate};

fn q(route: Route, alpha: f64, qu: Quantity, s: Option<f64>) -> f64 {
    evaluate(route, alpha, qu, s, &Conditions::default()).unwrap().unwrap_or_else(|| panic!("{qu:?} on {route:?}"))
}

const ALPHAS: [f64; 5] = [0.55, 0.7, 0.8, 0.9, 0.99];

#[test]
fn bgk_moments_are_the_printed_forms() {
    // Sec. VI: <c^4>_BGK = 2 + eps^2, <c^2 c_y^2>_BGK = 1 - eps^2/4
    for &a in &ALPHAS {
        let e2 = 1.0 - a * a;
        for route in [Route::Paper, Route::Exact] {
            assert!((q(route, a, Quantity::c4_bgk, None) - (2.0 + e2)).abs() < 1e-12, "{route:?} {a}");
            assert!((q(route, a, Quantity::c2cy2_bgk, None) - (1.0 - e2 / 4.0)).abs() < 1e-12, "{route:?} {a}");
        }
    }
}

#[test]
fn b0_is_moment_plus_correlation_part_for_each_element() {
    use Quantity::*;
    let parts = [
        (B22_0, c4, C22),
        (B23_0, c2cxcy, C23),
        (B24_0, c2cy2, C24),
        (B33_0, cx2cy2, C33),
        (B34_0, cxcy3, C34),
        (B44_0, cy4, C44),
        (B22_0_bgk, c4_bgk, C22),
        (B24_0_bgk, c2cy2_bgk, C24),
    ];
    for &a in &ALPHAS {
        for route in [Route::Paper, Route::Exact] {
            for (b, m, c) in parts {
                let (vb, vm, vc) = (q(route, a, b, None), q(route, a, m, None), q(route, a, c, None));
                assert!((vb - vm - vc).abs() < 1e-12, "{route:?} alpha {a}: {b:?} = {vb} but {m:?} + {c:?} = {}", vm + vc);
            }
        }
    }
}

#[test]
fn normalised_curves_start_at_one_and_divide_by_their_own_initial_value() {
    use Quantity::*;
    for &a in &ALPHAS {
        for route in [Route::Paper, Route::Exact] {
            for (raw, norm, b0) in [(B22_s, B22_s_norm, B22_0), (B33_s, B33_s_norm, B33_0)] {
                // the initial condition of eq. `aiajt`: B(s = 0) = B(0)
                let start = q(route, a, raw, Some(0.0));
                assert!((start - q(route, a, b0, None)).abs() < 1e-10 * start.abs(), "{route:?} {a} {raw:?}");
                assert!((q(route, a, norm, Some(0.0)) - 1.0).abs() < 1e-12);
                for &s in &[0.4, 1.0, 3.0, 12.0] {
                    let want = q(route, a, raw, Some(s)) / start;
                    assert!((q(route, a, norm, Some(s)) - want).abs() < 1e-12, "{route:?} {a} {norm:?} at s = {s}");
                }
            }
        }
    }
}
