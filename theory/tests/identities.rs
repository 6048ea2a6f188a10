//! Identities and limits that make the numbers trustworthy (issue 2, sec. 3).

// Matrices and vectors are indexed by component, as the paper writes them.
#![allow(clippy::needless_range_loop)]

use theory::correlations::solve_eq1_eq6;
use theory::field::Field;
use theory::series::Series;
use theory::steady::{mode_matrix, mode_matrix_printed, normal_solution_slopes};
use theory::*;

const ALPHAS: [f64; 6] = [0.3, 0.5, 0.7, 0.8, 0.9, 0.99];

#[test]
fn b0_is_moments_plus_c_and_b1j_vanish() {
    let th = Theory::new();
    for route in [Route::Exact, Route::Paper] {
        for &a in &ALPHAS {
            let p = th.prediction(route, a).unwrap();
            let (b, m, c) = (p.b0(), p.moments(), p.c());
            for i in 0..4 {
                for j in 0..4 {
                    assert!((b[(i, j)] - m[(i, j)] - c[(i, j)]).abs() < 1e-13, "{route:?} {a} ({i},{j})");
                    assert!((b[(i, j)] - b[(j, i)]).abs() < 1e-12);
                }
                assert!(b[(0, i)].abs() < 1e-12, "B_1j(0) = 0 (number conservation)");
            }
        }
    }
}

#[test]
fn c1j_identities_phivchi() {
    let th = Theory::new();
    for route in [Route::Exact, Route::Paper] {
        for &a in &ALPHAS {
            let p = th.prediction(route, a).unwrap();
            let c = p.c();
            let (_, pxy, pyy) = p.steady();
            let want = [-1.0, -1.0, -pxy / 2.0, -pyy / 2.0];
            // the exact route holds them exactly; the paper's O(eps^2) route holds C11, C12, C14
            // exactly and C13 = -Pxy/2 through O(eps^2), its truncation order (Pxy is O(eps))
            let eps3 = (1.0 - a * a).powf(1.5);
            for j in 0..4 {
                let dev = (c[(0, j)] - want[j]).abs();
                let tol = if route == Route::Paper && j == 2 { 0.12 * eps3 } else { 1e-12 };
                assert!(dev < tol, "{route:?} alpha {a} C1{} = {} vs {} (tolerance {tol:e})", j + 1, c[(0, j)], want[j]);
            }
        }
    }
}

#[test]
fn c1j_identities_series() {
    let th = Theory::new();
    let (c, st) = (&th.series.c, &th.series.steady);
    let want = [Series::from_f(-1.0), Series::from_f(-1.0), -st.pxy.scale(0.5), -st.pyy.scale(0.5)];
    for j in 0..4 {
        for k in 0..=4 {
            let d = c[0][j].coeff(k).unwrap() - want[j].coeff(k).unwrap();
            assert!(d.norm() < 1e-12, "C1{} eps^{k}", j + 1);
        }
    }
}

#[test]
fn b_of_s_initial_value_and_decay() {
    let th = Theory::new();
    for route in [Route::Exact, Route::Paper] {
        for &a in &ALPHAS {
            let p = th.prediction(route, a).unwrap();
            let slow = p.lambda()[1].re;
            let (b0, bs0, binf) = (p.b0(), p.b_s(0.0), p.b_s(40.0 / slow));
            let bmid = p.b_s(1.0);
            for i in 0..4 {
                for j in 0..4 {
                    assert!((b0[(i, j)] - bs0[(i, j)]).abs() < 1e-12, "{route:?} {a} B(0)");
                    assert!(binf[(i, j)].abs() < 1e-12, "{route:?} {a} B(inf)");
                }
            }
            // something actually decays: the hydrodynamic part dominates B22(1)
            assert!(bmid[(1, 1)] < b0[(1, 1)] && bmid[(1, 1)] > 0.0);
        }
    }
}

#[test]
fn c_system_two_solvers_agree() {
    // eqs. eq1-eq6 as a real 6x6 system vs Y = Q C Q^T solved by inversion
    let th = Theory::new();
    for &a in &ALPHAS {
        let d = th.exact(a);
        let x = solve_eq1_eq6(&d, 1.0).unwrap();
        let idx = [(1, 1), (1, 2), (1, 3), (2, 2), (2, 3), (3, 3)];
        for (k, &(i, j)) in idx.iter().enumerate() {
            assert!((x[k] - d.c[i][j].re).abs() < 1e-11, "alpha {a}: {} vs {}", x[k], d.c[i][j].re);
            assert!(d.c[i][j].im.abs() < 1e-12);
        }
        // the printed sign of eq. eq3 gives a different solution (see errata)
        let xp = solve_eq1_eq6(&d, -1.0).unwrap();
        assert!((xp[0] - x[0]).abs() > 1e-3, "printed eq3 sign must matter at alpha {a}");
    }
}

#[test]
fn appendix_b_identity_ecm() {
    let th = Theory::new();
    for &a in &ALPHAS {
        let st = th.exact(a).steady;
        let m = mode_matrix(&st);
        let x = [1.0, 0.0, st.pxy.re, st.pyy.re];
        let rhs = [0.0, -st.a.re * st.pxy.re, -st.a.re * st.pyy.re, 0.0];
        for i in 0..4 {
            let lhs: f64 = (0..4).map(|j| m[i][j].re * x[j]).sum();
            assert!((lhs - rhs[i]).abs() < 1e-13, "ecM row {i} alpha {a}: {lhs} vs {}", rhs[i]);
        }
        // the derived linearisation equals the printed M
        let mp = mode_matrix_printed(&st);
        for i in 0..4 {
            for j in 0..4 {
                assert!((m[i][j] - mp[i][j]).norm() < 1e-13, "M{i}{j} alpha {a}");
            }
        }
    }
}

#[test]
fn lambda2_equals_gamma_from_time_dependent_state() {
    let th = Theory::new();
    for &a in &ALPHAS {
        let d = th.exact(a);
        let (pxy1, _, l2) = normal_solution_slopes(&d.steady);
        assert!((l2 - d.lambda[1].re).abs() < 1e-12, "alpha {a}: {l2} vs {}", d.lambda[1].re);
        // differentiating the *steady* formula P_xy = -d zeta/(2a) instead would give lambda_2 = 0
        let naive = 2.0 * d.steady.zeta.re / (2.0 * d.steady.a.re.powi(2));
        assert!((pxy1 - naive).abs() > 1e-3);
    }
}

#[test]
fn eigen_residuals_below_1e12() {
    let th = Theory::new();
    let n = 60;
    for k in 0..=n {
        let a = 0.3 + (0.9999 - 0.3) * k as f64 / n as f64;
        let d = th.exact(a);
        let m = nalgebra::Matrix4::from_fn(|i, j| d.m[i][j].re);
        let mut ev: Vec<C64> = m.complex_eigenvalues().iter().cloned().collect();
        for i in 0..4 {
            // v M = lambda v
            let v = d.v[i];
            for j in 0..4 {
                let r: C64 = (0..4).map(|l| v[l] * m[(l, j)]).sum::<C64>() - d.lambda[i] * v[j];
                assert!(r.norm() < 1e-12, "alpha {a} mode {i} residual {}", r.norm());
            }
            // eigenvalue agrees with nalgebra's Schur
            let (pos, dist) = ev
                .iter()
                .enumerate()
                .map(|(p, e)| (p, (e - d.lambda[i]).norm()))
                .fold((0, f64::MAX), |x, y| if y.1 < x.1 { y } else { x });
            assert!(dist < 1e-10, "alpha {a} lambda {i}");
            ev.remove(pos);
        }
        // independent null vectors reproduce the normalised eigenvectors
        let eps = (1.0 - a * a).sqrt();
        let vb = theory::modes::left_eigenvectors_backsub(&d.m, &d.lambda, &C64::new(eps, 0.0));
        for i in 1..4 {
            for j in 0..4 {
                assert!((vb[i][j] - d.v[i][j]).norm() < 1e-9, "alpha {a} v{i}{j}");
            }
        }
        assert!(d.lambda[2].im < 0.0 && (d.lambda[3] - d.lambda[2].conj()).norm() < 1e-14);
    }
}

#[test]
fn elastic_limit_b22_to_one() {
    let th = Theory::new();
    for route in [Route::Exact, Route::Paper] {
        let p = th.prediction(route, 1.0).unwrap();
        assert!((p.b0()[(1, 1)] - 1.0).abs() < 1e-12);
        let p = th.prediction(route, 0.99999).unwrap();
        assert!((p.b0()[(1, 1)] - 1.0).abs() < 1e-4, "{route:?}: {}", p.b0()[(1, 1)]);
    }
    assert!(matches!(th.prediction(Route::Exact, 1.2), Err(TheoryError::AlphaOutOfRange(_))));
    assert!(matches!(th.prediction(Route::Exact, 0.0), Err(TheoryError::AlphaOutOfRange(_))));
    assert!(matches!(th.prediction(Route::Exact, f64::NAN), Err(TheoryError::AlphaOutOfRange(_))));
}

fn frob(a: &nalgebra::Matrix4<f64>) -> f64 {
    a.iter().map(|x| x * x).sum::<f64>().sqrt()
}

#[test]
fn exact_minus_paper_is_order_eps3() {
    let th = Theory::new();
    let diff = |eps: f64| {
        let a = (1.0 - eps * eps).sqrt();
        let (e, p) = (th.prediction(Route::Exact, a).unwrap(), th.prediction(Route::Paper, a).unwrap());
        (frob(&(e.b0() - p.b0())), frob(&(e.c() - p.c())), frob(&(e.b_s(0.7) - p.b_s(0.7))))
    };
    let (e1, e2) = (0.04, 0.08);
    let (d1, d2) = (diff(e1), diff(e2));
    for (name, x1, x2) in [("B(0)", d1.0, d2.0), ("C", d1.1, d2.1), ("B(0.7)", d1.2, d2.2)] {
        let slope = (x2 / x1).ln() / (e2 / e1).ln();
        assert!((2.7..=3.3).contains(&slope), "{name}: exponent {slope}");
    }
}

#[test]
fn paper_series_coefficients_match_fits_of_exact_route() {
    // Richardson on f(eps) = c + d eps^2 + ...: c = (4 f(e) - f(2e))/3, independent of the series code
    let th = Theory::new();
    let at = |eps: f64| th.exact((1.0 - eps * eps).sqrt());
    let rich = |f: &dyn Fn(f64) -> f64, e: f64| (4.0 * f(e) - f(2.0 * e)) / 3.0;
    let sp = std::f64::consts::PI.sqrt();
    // C22 = -1 + c eps^2: c = 27/32
    let c22 = |e: f64| (at(e).c[1][1].re + 1.0) / (e * e);
    assert!((rich(&c22, 0.01) - 27.0 / 32.0).abs() < 1e-4);
    // Im lambda_3 = -sqrt(pi) eps + c eps^3: c = -19 sqrt(pi)/64 (printed: -19/64)
    let l3 = |e: f64| (at(e).lambda[2].im + sp * e) / e.powi(3);
    assert!((rich(&l3, 0.01) + 19.0 * sp / 64.0).abs() < 1e-4, "{}", rich(&l3, 0.01));
    // hydrodynamic amplitude of B22(s): 1 + c eps^2, c = 63/32 (printed 225/128)
    let a2 = |e: f64| {
        let d = at(e);
        let qb: C64 = (0..4).map(|l| d.q[1][l] * d.b0[l][1]).sum();
        ((d.q_inv[1][1] * qb).re - 1.0) / (e * e)
    };
    assert!((rich(&a2, 0.01) - 63.0 / 32.0).abs() < 1e-4, "{}", rich(&a2, 0.01));
    // B22(0) = 1 + c eps^2: c = 43/32 (printed 199/64)
    let b22 = |e: f64| (at(e).b0[1][1].re - 1.0) / (e * e);
    assert!((rich(&b22, 0.01) - 43.0 / 32.0).abs() < 1e-4);
}

#[test]
fn steady_state_and_md_units() {
    let cond = Conditions::default();
    for &a in &ALPHAS {
        let th = Theory::new();
        let d = th.exact(a);
        let st = &d.steady;
        // the stationary Grad moment equations (ceq1-ceq3, d = 2), not the definition of P_xy:
        // yy: (beta z + zeta) P_yy = beta z; xy: (beta z + zeta) P_xy + a P_yy = 0, whose P_xy
        // must then close the energy balance zeta + a P_xy = 0 (a check of a_s), and equal
        // the printed P_xy = -zeta/a
        let (z, beta, zeta, aa, pyy) = (st.z.re, st.beta.re, st.zeta.re, st.a.re, st.pyy.re);
        assert!(((beta * z + zeta) * pyy - beta * z).abs() < 1e-13, "yy balance at alpha {a}");
        let pxy_from_xy = -aa * pyy / (beta * z + zeta);
        assert!((zeta + aa * pxy_from_xy).abs() < 1e-13, "energy balance at alpha {a}");
        assert!((st.pxy.re - pxy_from_xy).abs() < 1e-13);
        let t = steady_temperature(a, &cond).unwrap();
        let ts = time_scale(a, &cond).unwrap();
        // v_s = a / (n sigma a_s), T = v_s^2/2, time scale = v_s n
        let v = cond.shear_rate / (cond.density * st.a.re);
        assert!((t - v * v / 2.0).abs() < 1e-14 * t && (ts - v * cond.density).abs() < 1e-15);
    }
    assert!(steady_temperature(1.0, &cond).is_err());
}

#[test]
fn api_names_and_errors() {
    // the route names are the configs' and the tables' vocabulary
    assert_eq!(Route::ALL.map(Route::name), ["paper", "exact", "printed"]);
    for r in Route::ALL {
        assert_eq!(Route::from_name(r.name()), Some(r));
    }
    assert_eq!(Route::from_name("measured"), None, "the measured route is the pipeline's, not theory's");
    for q in Quantity::ALL {
        assert_eq!(Quantity::from_name(q.name()), Some(q));
        assert!(!q.description().is_empty());
    }
    let c = Conditions::default();
    assert!(matches!(evaluate(Route::Exact, 0.8, Quantity::B22_s, None, &c), Err(TheoryError::MissingTime(_))));
    assert!(matches!(evaluate(Route::Exact, 0.8, Quantity::B22_0, Some(1.0), &c), Err(TheoryError::UnexpectedTime(_))));
    assert!(evaluate(Route::Exact, 0.8, Quantity::B22_0, None, &c).unwrap().is_some());
    // printed: a value only where the printed expression differs from the derivation
    assert!(evaluate(Route::Printed, 0.8, Quantity::B22_0, None, &c).unwrap().is_some());
    assert!(evaluate(Route::Printed, 0.8, Quantity::B33_0, None, &c).unwrap().is_none());
    assert!(evaluate(Route::Printed, 0.8, Quantity::lambda3_im, None, &c).unwrap().is_some());
    assert!(evaluate(Route::Printed, 0.8, Quantity::B22_s, Some(1.0), &c).unwrap().is_some());
    // printed b33s amplitudes are right, but it is evaluated with the printed lambda_3 (erratum)
    assert!(evaluate(Route::Printed, 0.8, Quantity::B33_s, Some(1.0), &c).unwrap().is_some());
    assert!(evaluate(Route::Printed, 0.8, Quantity::Pxy_s, None, &c).unwrap().is_none());
}
