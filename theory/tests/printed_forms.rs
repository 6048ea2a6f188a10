//! Every printed closed form of Secs. IV-V and App. C against the derivation.
//! Where the print is wrong the test asserts the corrected form and that the
//! printed one differs (paper/errata.md).

// Matrices and vectors are indexed by component, as the paper writes them.
#![allow(clippy::needless_range_loop)]

use std::f64::consts::PI;
use theory::collision::{collide, t_closed_form, t_quadrature};
use theory::moments::{jr_moments, jr_moments_quadrature};
use theory::printed;
use theory::series::Series;
use theory::*;

fn diff(a: &Series, b: &Series, upto: i32) -> f64 {
    (a.val.min(b.val).min(0)..=upto).map(|k| (a.coeff(k).unwrap() - b.coeff(k).unwrap()).norm()).fold(0.0, f64::max)
}

#[test]
fn t_ij_quadrature_equals_closed_forms_and_print() {
    let (cf, qd) = (t_closed_form(), t_quadrature(24, 40, 10));
    for k in 0..3 {
        for i in 0..4 {
            for j in 0..4 {
                assert!(
                    (cf[k][i][j] - qd[k][i][j]).abs() < 1e-8,
                    "T{}{} eps^{k}: {} vs {}",
                    i + 1,
                    j + 1,
                    cf[k][i][j],
                    qd[k][i][j]
                );
            }
        }
    }
    for (i, j, s) in printed::t() {
        for k in 0..3 {
            assert!((cf[k][i][j] - s.coeff(k as i32).unwrap().re).abs() < 1e-12, "printed T{}{}", i + 1, j + 1);
        }
    }
    // exact identities of App. C hold for the JR integrals to eps^2
    let h = (PI / 2.0).sqrt();
    assert!(cf[2][0][1] + h < 1e-12 && (cf[1][0][2] - PI.sqrt() / 2.0).abs() < 1e-12);
    assert!(cf.iter().all(|t| t[0][0].abs() < 1e-12 && t[0][3].abs() < 1e-12));
}

#[test]
fn momentos_derived_by_quadrature_and_printed() {
    let (a, q) = (jr_moments(), jr_moments_quadrature(12));
    for k in 0..3 {
        for i in 0..4 {
            for j in 0..4 {
                assert!((a[k][i][j] - q[k][i][j]).abs() < 1e-12);
            }
        }
    }
    for (i, j, s) in printed::moments() {
        for k in 0..3 {
            assert!((a[k][i][j] - s.coeff(k as i32).unwrap().re).abs() < 1e-12, "momentos ({},{})", i + 1, j + 1);
        }
    }
    // the JR distribution is normalised with <c^2> = 1 and 2<c_y^2> = P_yy = 1 - eps^2/2
    assert!((a[0][0][0] - 1.0).abs() < 1e-14 && a[2][0][0].abs() < 1e-14 && a[2][0][1].abs() < 1e-14);
    assert!((a[2][0][3] + 0.25).abs() < 1e-14);
}

#[test]
fn eigen_series_against_print() {
    let th = Theory::new();
    let d = &th.series;
    let pl = printed::lambda();
    assert!(diff(&d.lambda[1], &pl[1], 4) < 1e-12, "lambda_2");
    // lambda_3: all printed terms agree except eps^3, printed -19/64 i, derived -19 sqrt(pi)/64 i
    let l3 = &d.lambda[2];
    for k in [0, 1, 2, 4] {
        assert!((l3.coeff(k).unwrap() - pl[2].coeff(k).unwrap()).norm() < 1e-12, "lambda_3 eps^{k}");
    }
    assert!((l3.coeff(3).unwrap().im + 19.0 * PI.sqrt() / 64.0).abs() < 1e-12);
    assert!((pl[2].coeff(3).unwrap().im - l3.coeff(3).unwrap().im).abs() > 0.2);
    let (v2, v3) = (printed::v2(), printed::v3());
    for j in 0..4 {
        assert!(diff(&d.v[1][j], &v2[j], 4) < 1e-12, "v2{}", j + 1);
        assert!(diff(&d.v[2][j], &v3[j], 4) < 1e-12, "v3{}", j + 1);
    }
}

#[test]
fn q_matrix_against_print() {
    let th = Theory::new();
    let (q, pq) = (&th.series.q, printed::q());
    for i in 0..4 {
        for j in 0..4 {
            let dq = diff(&q[i][j], &pq[i][j], 2);
            if (i == 2 || i == 3) && j == 0 {
                // printed Q31 = -9 eps^2/16 lacks v31 - v32's  +i eps/(2 sqrt2)
                let want = if i == 2 { 1.0 } else { -1.0 } / (2.0 * 2f64.sqrt());
                assert!((q[i][j].coeff(1).unwrap().im - want).abs() < 1e-12);
                assert!((dq - want.abs()).abs() < 1e-12);
            } else {
                assert!(dq < 1e-12, "Q{}{}", i + 1, j + 1);
            }
        }
    }
}

#[test]
fn cij_predictionb_b22s_b33s_against_print() {
    let th = Theory::new();
    let d = &th.series;
    for (i, j, s) in printed::c() {
        assert!(diff(&d.c[i][j].truncate(2), &s, 2) < 1e-12, "C{}{}", i + 1, j + 1);
    }
    for (i, j, s) in printed::b0() {
        let dd = diff(&d.b0[i][j].truncate(2), &s, 2);
        if (i, j) == (1, 1) {
            // derived 1 + 43/32 eps^2 = <c^4> + C22 of the printed momentos and cij; printed 199/64
            assert!((d.b0[1][1].coeff(2).unwrap().re - 43.0 / 32.0).abs() < 1e-12);
            assert!((dd - (199.0 / 64.0 - 43.0 / 32.0)).abs() < 1e-12);
        } else {
            assert!(dd < 1e-12, "B{}{}(0)", i + 1, j + 1);
        }
    }
    // B(s) amplitudes: A2 e^{-l2 s} + 2 Re[A3 e^{-l3 s}] = A2 e^{-l2 s} + [2Re A3 cos + 2Im A3 sin] e^{-l3R s}
    let amp = &th.amplitudes;
    let parts = |i: usize| (amp[1][i][i].clone(), amp[2][i][i].re().scale(2.0), amp[2][i][i].im().scale(2.0));
    let (h, c, s) = parts(2);
    let (ph, pc, ps) = printed::b33s();
    assert!(diff(&h, &ph, 2) < 1e-12 && diff(&c, &pc, 2) < 1e-12 && diff(&s, &ps, 2) < 1e-12, "b33s");
    let (h, c, s) = parts(1);
    let (ph, pc, ps) = printed::b22s();
    assert!(diff(&c, &pc, 2) < 1e-12 && diff(&s, &ps, 2) < 1e-12, "b22s kinetic part");
    // hydrodynamic amplitude: derived 1 + 63/32 eps^2, printed 225/128
    assert!((h.coeff(2).unwrap().re - 63.0 / 32.0).abs() < 1e-12 && (ph.coeff(2).unwrap().re - 225.0 / 128.0).abs() < 1e-12);
}

use theory::field::Field;

#[test]
fn i1_i2_elastic_limit() {
    let th = Theory::new();
    let d = &th.series;
    // T^xi_22 = (Q T Q^T)_22 ~ -16 sqrt(2 pi) eps^2 (eq. i2)
    let mut s = Series::from_f(0.0);
    for k in 0..4 {
        for l in 0..4 {
            s = s + d.q[1][k].clone() * d.q[1][l].clone() * d.t[k][l].clone();
        }
    }
    assert!(diff(&s.truncate(2), &printed::i2(), 2) < 1e-12);
    // eq. i1: <(2+2c1^2)(2+2c2^2)|phi> = 4 C22 - 12 at leading order, so C22 -> -1 and B22 -> 1
    let x22 = 4.0 * d.c[0][0].coeff(0).unwrap().re + 8.0 * d.c[0][1].coeff(0).unwrap().re + 4.0 * d.c[1][1].coeff(0).unwrap().re;
    assert!((x22 - (4.0 * d.c[1][1].coeff(0).unwrap().re - 12.0)).abs() < 1e-12);
    assert!((2.0 * (PI / 2.0).sqrt() * x22 - printed::i2().coeff(2).unwrap().re).abs() < 1e-10);
}

/// Gauss-Legendre over the half circle sigma.g > 0.
fn sigma_int(g: (f64, f64), f: impl Fn(f64, f64) -> f64) -> f64 {
    let phi = g.1.atan2(g.0);
    let (x, w) = theory::quadrature::gauss_legendre(40, phi - PI / 2.0, phi + PI / 2.0);
    x.iter().zip(&w).map(|(p, w)| w * f(p.cos(), p.sin())).sum()
}

#[test]
fn appendix_c_sigma_identities_d2() {
    // prefactors pi^{1/2}/Gamma(n/2) at d = 2
    let gm = |n: u32| PI.sqrt() / theory::steady::gamma_half(n);
    for g in [(0.7f64, -1.3f64), (1.9, 0.4), (-0.5, 2.2)] {
        let gn = (g.0 * g.0 + g.1 * g.1).sqrt();
        let gv = [g.0, g.1];
        let sg = |sx: f64, sy: f64| sx * g.0 + sy * g.1;
        let close = |a: f64, b: f64, what: &str| assert!((a - b).abs() < 1e-10 * (1.0 + b.abs()), "{what}: {a} vs {b}");
        for i in 0..2 {
            let si = |sx: f64, sy: f64| [sx, sy][i];
            close(sigma_int(g, |x, y| sg(x, y).powi(2) * si(x, y)), gm(5) * gn * gv[i], "(s.g)^2 s_i");
            close(sigma_int(g, |x, y| sg(x, y).powi(4) * si(x, y)), 2.0 * gm(7) * gn.powi(3) * gv[i], "(s.g)^4 s_i");
            for j in 0..2 {
                let sj = |sx: f64, sy: f64| [sx, sy][j];
                let dij = if i == j { 1.0 } else { 0.0 };
                close(
                    sigma_int(g, |x, y| sg(x, y).powi(3) * si(x, y) * sj(x, y)),
                    gm(7) / 2.0 * (3.0 * gn * gv[i] * gv[j] + gn.powi(3) * dij),
                    "(s.g)^3 s_i s_j",
                );
                close(
                    sigma_int(g, |x, y| sg(x, y).powi(5) * si(x, y) * sj(x, y)),
                    gm(9) * (5.0 * gn.powi(3) * gv[i] * gv[j] + gn.powi(5) * dij),
                    "(s.g)^5 s_i s_j",
                );
            }
        }
        close(sigma_int(g, |x, y| sg(x, y).powi(3)), gm(5) * gn.powi(3), "(s.g)^3");
        for j in 0..2 {
            let dyj = if j == 1 { 1.0 } else { 0.0 };
            close(
                sigma_int(g, |x, y| sg(x, y).powi(4) * y * y * [x, y][j]),
                gm(9) * (3.0 * gn * g.1 * g.1 * gv[j] + gn.powi(3) * gv[j] + 2.0 * gn.powi(3) * g.1 * dyj),
                "(s.g)^4 s_y^2 s_j",
            );
            close(
                sigma_int(g, |x, y| sg(x, y).powi(5) * y.powi(3) * [x, y][j]),
                1.5 * gm(11) * (5.0 * gn * g.1 * (gn * gn + g.1 * g.1) * gv[j] + gn.powi(3) * (gn * gn + 5.0 * g.1 * g.1) * dyj),
                "(s.g)^5 s_y^3 s_j",
            );
        }
        // (s.g)^4 s_x s_y s_z has no d = 2 analogue with three distinct indices: check s_x s_y s_y
        close(
            sigma_int(g, |x, y| sg(x, y).powi(4) * x * y * y),
            3.0 * gm(9) * gn * g.0 * g.1 * g.1 + gm(9) * gn.powi(3) * g.0,
            "(s.g)^4 s_x s_y^2 (from the s_y^2 s_j rule)",
        );
        // (s.g)^5 s_x^2 s_j^2 (d = 2): as printed
        for j in 0..2 {
            let dxj = if j == 0 { 1.0 } else { 0.0 };
            let bracket = gn.powi(3) * (gn * gn + g.0 * g.0)
                + 8.0 * gn.powi(3) * g.0 * gv[j] * dxj
                + (gn.powi(3) + 5.0 * gn * g.0 * g.0) * gv[j] * gv[j];
            let num = sigma_int(g, |x, y| sg(x, y).powi(5) * x * x * [x, y][j].powi(2));
            close(num, 1.5 * gm(11) * bracket, "(s.g)^5 s_x^2 s_j^2");
        }
    }
}

#[test]
fn bgmr04_t0_c1sq_c2sq_and_b_sigma_expansions() {
    type Point = (f64, f64);
    let pts: [(Point, Point, f64); 3] =
        [((0.3, -0.8), (1.1, 0.5), 0.7), ((-1.2, 0.4), (0.2, -0.9), 0.45), ((0.9, 1.3), (-0.6, 0.1), 0.95)];
    for &(c1, c2, al) in &pts {
        let g = (c1.0 - c2.0, c1.1 - c2.1);
        let gg = (0.5 * (c1.0 + c2.0), 0.5 * (c1.1 + c2.1));
        let gn = (g.0 * g.0 + g.1 * g.1).sqrt();
        let g2 = gg.0 * gg.0 + gg.1 * gg.1;
        let gdg = g.0 * gg.0 + g.1 * gg.1;
        let sq = |c: (f64, f64)| c.0 * c.0 + c.1 * c.1;
        let num = sigma_int(g, |x, y| {
            let (p1, p2) = collide(c1, c2, (x, y), al);
            (x * g.0 + y * g.1) * (sq(p1) * sq(p2) - sq(c1) * sq(c2))
        });
        let d: f64 = 2.0;
        let formula = -(PI.sqrt()) / theory::steady::gamma_half(7)
            * ((1.0 - al * al) * (d + 1.0 + 2.0 * al * al) / 16.0 * gn.powi(5)
                + (d + 5.0 - al * al * (d + 1.0) + 4.0 * al) / 4.0 * gn.powi(3) * g2
                - (1.0 + al) / 2.0 * (2.0 * d + 3.0 - 3.0 * al) * gn * gdg * gdg);
        assert!((num - formula).abs() < 1e-10 * (1.0 + formula.abs()), "bgmr04: {num} vs {formula}");
        // [b_sigma - 1] c1^2 c2y^2 and c1y^2 c2y^2 expansions, at a few sigma
        for psi in [0.3f64, 1.7, 4.0] {
            let s = (psi.cos(), psi.sin());
            let (p1, p2) = collide(c1, c2, s, al);
            let u = s.0 * g.0 + s.1 * g.1;
            let sc1 = s.0 * c1.0 + s.1 * c1.1;
            let a1 = 1.0 + al;
            let lhs = sq(p1) * p2.1 * p2.1 - sq(c1) * c2.1 * c2.1;
            let rhs = a1 * u * (sq(c1) * c2.1 * s.1 - c2.1 * c2.1 * sc1)
                + a1 * a1 / 4.0 * u * u * (sq(c1) * s.1 * s.1 + c2.1 * c2.1 - 4.0 * sc1 * c2.1 * s.1)
                + a1.powi(3) / 4.0 * u.powi(3) * (c2.1 * s.1 - sc1 * s.1 * s.1)
                + a1.powi(4) / 16.0 * u.powi(4) * s.1 * s.1;
            assert!((lhs - rhs).abs() < 1e-12, "c1^2 c2y^2 expansion");
            let lhs = p1.1 * p1.1 * p2.1 * p2.1 - c1.1 * c1.1 * c2.1 * c2.1;
            let rhs = a1 * u * s.1 * (c1.1 * c1.1 * c2.1 - c1.1 * c2.1 * c2.1)
                + a1 * a1 / 4.0 * u * u * s.1 * s.1 * (c1.1 * c1.1 + c2.1 * c2.1 - 4.0 * c1.1 * c2.1)
                - a1.powi(3) / 4.0 * u.powi(3) * s.1.powi(3) * g.1
                + a1.powi(4) / 16.0 * u.powi(4) * s.1.powi(4);
            assert!((lhs - rhs).abs() < 1e-12, "c1y^2 c2y^2 expansion: {lhs} vs {rhs}");
        }
    }
}

#[test]
fn chichi_expansion() {
    // eps^2 coefficient of chi(c1)chi(c2)/Maxwellians: derived phi2(c1)+phi2(c2)+phi1(c1)phi1(c2)
    for &(c1, c2) in &[((0.3, -0.8), (1.1, 0.5)), ((-1.2, 0.4), (0.2, -0.9))] {
        let ph = |k, c: (f64, f64)| theory::collision::jr_phi(k, c.0, c.1);
        let e2 = ph(2, c1) + ph(2, c2) + ph(1, c1) * ph(1, c2);
        let e1 = ph(1, c1) + ph(1, c2);
        let (g, gg) = ((c1.0 - c2.0, c1.1 - c2.1), (0.5 * (c1.0 + c2.0), 0.5 * (c1.1 + c2.1)));
        // printed g, G form (eq. chichi): right
        let p1 = -(g.0 * g.1 + 4.0 * gg.0 * gg.1) / 2f64.sqrt();
        let p2 = 0.25
            * (2.0
                + (g.0 * g.0 - 2.0) * g.1 * g.1
                + 8.0 * g.0 * g.1 * gg.0 * gg.1
                + 8.0 * (2.0 * gg.0 * gg.0 - 1.0) * gg.1 * gg.1);
        assert!((e1 - p1).abs() < 1e-12 && (e2 - p2).abs() < 1e-12, "chichi");
        // printed c1, c2 form just before it has 1/4 where 1/2 is right
        let printed_c = 0.25 - c1.1 * c1.1 - c2.1 * c2.1
            + c1.0 * c1.0 * c1.1 * c1.1
            + c2.0 * c2.0 * c2.1 * c2.1
            + 2.0 * c1.0 * c1.1 * c2.0 * c2.1;
        assert!((e2 - printed_c - 0.25).abs() < 1e-12);
    }
}
