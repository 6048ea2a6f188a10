//! The correlation system of Sec. V and App. C (eqs. `ec:124`, `ecxixi`, `eq1`-`eq6`, `ectij`,
//! `tij`, the T_1j and C_1j identities, the `[b_sigma(1,2) - 1] b_i b_j` expansions and the
//! `bgmr04` formula), each line evaluated AS PRINTED and compared with the derivation.
//! Where a printed line is wrong, the test asserts that the printed form differs from the
//! derivation by the measured amount and that the corrected form agrees (paper/errata.md).

// Matrices and vectors are indexed by component, as the paper writes them.
#![allow(clippy::needless_range_loop)]

use std::f64::consts::PI;
use theory::collision::{b_fn, collide, jr_phi, t_closed_form};
use theory::correlations::{TOneRow, derive};
use theory::field::{C64, Field, Mat4, mat_from_fn, mat_inv, mat_mul, transpose};
use theory::moments::{bgk_moments, jr_moments};
use theory::printed;
use theory::quadrature::{gauss_hermite, gauss_legendre, gauss_normal};
use theory::series::Series;
use theory::*;

const ALPHAS: [f64; 6] = [0.3, 0.5, 0.7, 0.8, 0.9, 0.99];

type V2 = (f64, f64);

fn dot(a: V2, b: V2) -> f64 {
    a.0 * b.0 + a.1 * b.1
}
fn sub(a: V2, b: V2) -> V2 {
    (a.0 - b.0, a.1 - b.1)
}

/// Deterministic pseudo-random numbers in [-1, 1) (xorshift64*).
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let x = self.0.wrapping_mul(0x2545_F491_4F6C_DD1D);
        (x >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    }
    fn point(&mut self) -> (V2, V2, V2) {
        let c1 = (2.0 * self.next(), 2.0 * self.next());
        let c2 = (2.0 * self.next(), 2.0 * self.next());
        let psi = PI * self.next();
        (c1, c2, (psi.cos(), psi.sin()))
    }
}

fn diff(a: &Series, b: &Series, upto: i32) -> f64 {
    (a.val.min(b.val).min(0)..=upto).map(|k| (a.coeff(k).unwrap() - b.coeff(k).unwrap()).norm()).fold(0.0, f64::max)
}

// ---------------------------------------------------------------------------------------------
// Collision rule and the [b_sigma - 1] expansions
// ---------------------------------------------------------------------------------------------

/// [b_sigma(1,2) - 1] b_i(c1) b_j(c2) from the collision rule (eq. `collisionRule`).
fn delta_rule(i: usize, j: usize, c1: V2, c2: V2, s: V2, alpha: f64) -> f64 {
    let (p1, p2) = collide(c1, c2, s, alpha);
    b_fn(i, p1.0, p1.1) * b_fn(j, p2.0, p2.1) - b_fn(i, c1.0, c1.1) * b_fn(j, c2.0, c2.1)
}

/// Coefficients of (1+alpha)^n, n = 1..4, of [b_sigma - 1] b_i b_j: the collision rule is
/// applied at four alphas and the Vandermonde system solved; a fifth alpha checks that the
/// difference is a quartic in (1+alpha) without constant term.
fn rule_coefficients(i: usize, j: usize, c1: V2, c2: V2, s: V2) -> [f64; 4] {
    let al: [f64; 4] = [0.0, 0.3, 0.6, 1.0];
    let m = nalgebra::Matrix4::from_fn(|r, n| (1.0 + al[r]).powi(n as i32 + 1));
    let b = nalgebra::Vector4::from_fn(|r, _| delta_rule(i, j, c1, c2, s, al[r]));
    let x = m.lu().solve(&b).expect("Vandermonde");
    let d = [x[0], x[1], x[2], x[3]];
    let check: f64 = 0.45;
    let poly: f64 = (0..4).map(|n| d[n] * (1.0 + check).powi(n as i32 + 1)).sum();
    let direct = delta_rule(i, j, c1, c2, s, check);
    assert!((poly - direct).abs() < 1e-9 * (1.0 + direct.abs()), "not a quartic in 1+alpha: {poly} vs {direct}");
    d
}

#[test]
fn collision_rule_conventions() {
    // eq. collisionRule: c1' = c1 - (1+a)/2 (s.g) s, c2' = c2 + (1+a)/2 (s.g) s; eq. invCR its inverse.
    let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
    let close = |a: f64, b: f64, what: &str| assert!((a - b).abs() < 1e-12 * (1.0 + b.abs()), "{what}: {a} vs {b}");
    for _ in 0..200 {
        let (c1, c2, s) = rng.point();
        let al = 0.5 * (rng.next() + 1.0);
        let (p1, p2) = collide(c1, c2, s, al);
        let g = sub(c1, c2);
        let u = dot(s, g);
        // normal relative velocity reversed and reduced by alpha, tangential one and momentum kept
        close(dot(s, sub(p1, p2)), -al * u, "restitution");
        close(dot((-s.1, s.0), sub(p1, p2)), dot((-s.1, s.0), g), "tangential");
        close(p1.0 + p2.0, c1.0 + c2.0, "momentum x");
        close(p1.1 + p2.1, c1.1 + c2.1, "momentum y");
        // energy loss -(1-a^2)/2 (s.g)^2 (this is what gives T_12 = -(d/2) zeta_s)
        close(dot(p1, p1) + dot(p2, p2) - dot(c1, c1) - dot(c2, c2), -(1.0 - al * al) / 2.0 * u * u, "energy");
        // the rule is even in sigma: which way sigma-hat points ("from j to i") does not matter
        let (m1, m2) = collide(c1, c2, (-s.0, -s.1), al);
        close(m1.0, p1.0, "even x1");
        close(m1.1, p1.1, "even y1");
        close(m2.0, p2.0, "even x2");
        close(m2.1, p2.1, "even y2");
        // eq. invCR: c* = c -/+ (1+a)/(2a) (s.g) s is mapped back onto c by the rule
        let f = (1.0 + al) / (2.0 * al) * u;
        let (s1, s2) = ((c1.0 - f * s.0, c1.1 - f * s.1), (c2.0 + f * s.0, c2.1 + f * s.1));
        close(dot(s, sub(s1, s2)), -u / al, "s.g* = -s.g/alpha");
        let (q1, q2) = collide(s1, s2, s, al);
        close(q1.0, c1.0, "inverse x1");
        close(q1.1, c1.1, "inverse y1");
        close(q2.0, c2.0, "inverse x2");
        close(q2.1, c2.1, "inverse y2");
    }
}

#[test]
fn b_sigma_expansions_term_by_term() {
    // App. C, the five printed [b_sigma(1,2) - 1] b_i(c1) b_j(c2), compared power by power of
    // (1+alpha) with the collision rule at random velocities and sigma. Four are right; in
    // c1x c1y c2x c2y the (1+alpha)^4 term is printed with a minus sign (erratum 13).
    let mut rng = Rng(0x1234_5678_9abc_def1);
    let mut max_gap: f64 = 0.0;
    for _ in 0..300 {
        let (c1, c2, s) = rng.point();
        for (k, &(i, j)) in printed::B_SIGMA_PAIRS.iter().enumerate() {
            let d = rule_coefficients(i, j, c1, c2, s);
            let p = printed::b_sigma_expansion(k, c1, c2, s);
            let scale = 1.0 + d.iter().chain(&p).map(|x| x.abs()).fold(0.0, f64::max);
            for n in 0..4 {
                if (k, n) == (2, 3) {
                    // derived: +(1+a)^4/16 (s.g)^4 sx^2 sy^2; printed: -(1+a)^4/16 (s.g)^4 sx^2 sy^2
                    let want = dot(s, sub(c1, c2)).powi(4) * s.0 * s.0 * s.1 * s.1 / 16.0;
                    assert!((d[n] - want).abs() < 1e-9 * scale, "derived (1+a)^4 term of c1x c1y c2x c2y");
                    assert!((p[n] + want).abs() < 1e-12 * scale, "printed (1+a)^4 term of c1x c1y c2x c2y");
                    assert!((p[n] - d[n] + 2.0 * want).abs() < 1e-9 * scale);
                    max_gap = max_gap.max(2.0 * want.abs());
                } else {
                    assert!(
                        (d[n] - p[n]).abs() < 1e-9 * scale,
                        "expansion {k} ({}{}), (1+a)^{}: {} vs {}",
                        i + 1,
                        j + 1,
                        n + 1,
                        d[n],
                        p[n]
                    );
                }
            }
            // the whole printed line at alpha = 0.8 against the rule
            let al: f64 = 0.8;
            let sum: f64 = (0..4).map(|n| p[n] * (1.0 + al).powi(n as i32 + 1)).sum();
            let rule = delta_rule(i, j, c1, c2, s, al);
            let gap = if k == 2 { -(1.0 + al).powi(4) / 8.0 * dot(s, sub(c1, c2)).powi(4) * (s.0 * s.1).powi(2) } else { 0.0 };
            assert!((sum - rule - gap).abs() < 1e-9 * (1.0 + rule.abs()), "expansion {k} at alpha 0.8");
        }
    }
    // the sign matters at generic points
    assert!(max_gap > 1e-2, "{max_gap}");
}

// ---------------------------------------------------------------------------------------------
// Quadrature over the two-particle space
// ---------------------------------------------------------------------------------------------

/// Nodes for int dc1 dc2 int dsigma Theta(sigma.g) F with the weight e^{-c1^2-c2^2}/pi^2
/// included: sigma = (cos psi, sin psi), g = u sigma + w sigma_perp (u > 0), G = (c1+c2)/2,
/// Jacobian 1, c1^2 + c2^2 = (u^2 + w^2)/2 + 2 G^2. Calls f(c1, c2, sigma, u, weight).
fn pair_nodes(n_psi: usize, n_u: usize, n_g: usize, mut f: impl FnMut(V2, V2, V2, f64, f64)) {
    let (uu, wu) = gauss_legendre(n_u, 0.0, 14.0);
    let (ww, www) = gauss_normal(n_g, 1.0);
    let (gg, wg) = gauss_normal(n_g, 0.25);
    for m in 0..n_psi {
        let psi = 2.0 * PI * (m as f64 + 0.5) / n_psi as f64;
        let s = (psi.cos(), psi.sin());
        let wpsi = 2.0 * PI / n_psi as f64;
        for (iu, &u) in uu.iter().enumerate() {
            let gu = wpsi * wu[iu] * (-u * u / 2.0).exp() / (PI * PI);
            for (iw, &w) in ww.iter().enumerate() {
                let g = (u * s.0 - w * s.1, u * s.1 + w * s.0);
                for (ia, &gx) in gg.iter().enumerate() {
                    for (ib, &gy) in gg.iter().enumerate() {
                        let wt = gu * www[iw] * wg[ia] * wg[ib];
                        f((gx + g.0 / 2.0, gy + g.1 / 2.0), (gx - g.0 / 2.0, gy - g.1 / 2.0), s, u, wt);
                    }
                }
            }
        }
    }
}

/// eps^k coefficients (k = 0, 1, 2) of chi(c1) chi(c2) / Maxwellians for the JR distribution
/// (the g, G form `chichi`, which is right; erratum 9 is about the line before it).
fn jr_pair_weights(c1: V2, c2: V2) -> [f64; 3] {
    let p = |k, c: V2| jr_phi(k, c.0, c.1);
    [1.0, p(1, c1) + p(1, c2), p(2, c1) + p(2, c2) + p(1, c1) * p(1, c2)]
}

/// chi_JR(c) pi e^{c^2} = 1 + eps phi1 + eps^2 phi2 at finite eps.
fn jr_poly(eps: f64, c: V2) -> f64 {
    1.0 + eps * jr_phi(1, c.0, c.1) + eps * eps * jr_phi(2, c.0, c.1)
}

/// T_ij as eps^0..eps^2 coefficients from the PRINTED expansions, integrated with the JR
/// distribution: t[k][pair] for the five [`printed::B_SIGMA_PAIRS`] and, last, T_22 from the
/// `bgmr04` formula. Also returns K[k], the eps^k coefficients of
/// int dc1 dc2 chi chi int dsigma Theta (s.g)^5 sx^2 sy^2.
fn t_from_printed_expansions() -> ([[f64; 6]; 3], [f64; 3]) {
    // p[k][pair][n]: eps^k, coefficient of (1+alpha)^(n+1)
    let mut p = [[[0.0f64; 4]; 5]; 3];
    // bgmr04 at alpha = 1, 1-2h, 1-h, 1+h, 1+2h (a quartic in alpha: the 5-point derivative is exact)
    let h = 0.25;
    let alphas = [1.0, 1.0 - 2.0 * h, 1.0 - h, 1.0 + h, 1.0 + 2.0 * h];
    let mut q = [[0.0f64; 5]; 3];
    let mut kk = [0.0f64; 3];
    pair_nodes(32, 40, 10, |c1, c2, s, u, wt| {
        let pw = jr_pair_weights(c1, c2);
        for k in 0..5 {
            let e = printed::b_sigma_expansion(k, c1, c2, s);
            for o in 0..3 {
                for n in 0..4 {
                    p[o][k][n] += wt * pw[o] * u * e[n];
                }
            }
        }
        let x = u.powi(5) * (s.0 * s.1).powi(2);
        for o in 0..3 {
            kk[o] += wt * pw[o] * x;
        }
    });
    // the sigma-integrated bgmr04 formula over dc1 dc2 = d^2g d^2G, g in polar coordinates
    // (the integrand is odd in |g|, so Gauss-Hermite in the components of g would converge slowly)
    let (rr, wr) = gauss_legendre(40, 0.0, 14.0);
    let (gg, wg) = gauss_normal(10, 0.25);
    let n_th = 32;
    for m in 0..n_th {
        let th = 2.0 * PI * (m as f64 + 0.5) / n_th as f64;
        for (ir, &r) in rr.iter().enumerate() {
            let g = (r * th.cos(), r * th.sin());
            let wgr = 2.0 * PI / n_th as f64 * wr[ir] * r * (-r * r / 2.0).exp() / (PI * PI);
            for (ia, &gx) in gg.iter().enumerate() {
                for (ib, &gy) in gg.iter().enumerate() {
                    let wt = wgr * wg[ia] * wg[ib];
                    let (c1, c2) = ((gx + g.0 / 2.0, gy + g.1 / 2.0), (gx - g.0 / 2.0, gy - g.1 / 2.0));
                    let pw = jr_pair_weights(c1, c2);
                    for (a, &al) in alphas.iter().enumerate() {
                        let t0 = printed::t0_c1sq_c2sq_d2(c1, c2, al);
                        for o in 0..(if a == 0 { 3 } else { 1 }) {
                            q[o][a] += wt * pw[o] * t0;
                        }
                    }
                }
            }
        }
    }
    // alpha = sqrt(1 - eps^2): (1+alpha)^m = 2^m - m 2^(m-2) eps^2 + O(eps^4)
    let mut t = [[0.0f64; 6]; 3];
    for k in 0..5 {
        for n in 0..4 {
            let m = n as i32 + 1;
            t[0][k] += 2f64.powi(m) * p[0][k][n];
            t[1][k] += 2f64.powi(m) * p[1][k][n];
            t[2][k] += 2f64.powi(m) * p[2][k][n] - m as f64 * 2f64.powi(m - 2) * p[0][k][n];
        }
    }
    let dq = (q[0][1] - 8.0 * q[0][2] + 8.0 * q[0][3] - q[0][4]) / (12.0 * h);
    t[0][5] = q[0][0];
    t[1][5] = q[1][0];
    t[2][5] = q[2][0] - 0.5 * dq;
    (t, kk)
}

#[test]
fn printed_expansions_integrate_to_printed_t_ij() {
    // Integrating the printed expansions (and the bgmr04 formula) with the JR distribution must
    // give the printed T_22..T_44 (= the closed forms from the collision rule, tested in
    // printed_forms.rs). It does for all but T_33, which with the printed sign of the
    // (1+a)^4 term would be O(1) instead of -19/64 sqrt(pi/2) eps^2 (erratum 13).
    let (t, kk) = t_from_printed_expansions();
    let cf = t_closed_form();
    let h = (PI / 2.0).sqrt();
    // K = int chi chi int Theta (s.g)^5 sx^2 sy^2: eps^0 value sqrt(2 pi), no eps^1 term
    assert!((kk[0] - (2.0 * PI).sqrt()).abs() < 1e-8, "K0 = {}", kk[0]);
    assert!(kk[1].abs() < 1e-9);
    let mut pairs: Vec<(usize, usize)> = printed::B_SIGMA_PAIRS.to_vec();
    pairs.push((1, 1));
    for (idx, &(i, j)) in pairs.iter().enumerate() {
        for k in 0..3 {
            let gap = t[k][idx] - cf[k][i][j];
            if (i, j) == (2, 2) {
                // printed line = rule - (1+a)^4/8 (s.g)^4 sx^2 sy^2, (1+a)^4/8 = 2 - 2 eps^2 + O(eps^4)
                let want = [-2.0 * kk[0], -2.0 * kk[1], -2.0 * kk[2] + 2.0 * kk[0]][k];
                assert!((gap - want).abs() < 1e-8, "T33 eps^{k}: gap {gap} vs {want}");
            } else {
                assert!(
                    gap.abs() < 1e-8,
                    "T{}{} eps^{k} from the printed expansion: {} vs {}",
                    i + 1,
                    j + 1,
                    t[k][idx],
                    cf[k][i][j]
                );
            }
        }
    }
    // the printed T_33 = -19/64 sqrt(pi/2) eps^2 is what the collision rule gives, so the
    // paper's own integrals used the right sign: the misprint is typographical
    assert!((cf[2][2][2] + 19.0 / 64.0 * h).abs() < 1e-12 && cf[0][2][2].abs() < 1e-12);
    assert!((t[0][2] + 4.0 * h).abs() < 1e-8, "printed-expansion T33 at eps^0: {}", t[0][2]);
    // what T_33 from the printed expansion would do to the numbers at alpha = 0.8
    let mut tw = cf;
    for k in 0..3 {
        tw[k][2][2] = t[k][2];
    }
    let a = 0.8;
    let eps = (1.0f64 - a * a).sqrt();
    let th = Theory::new();
    let good = th.exact(a);
    let bad = derive(C64::new(a, 0.0), C64::new(eps, 0.0), &tw, &jr_moments(), &bgk_moments(), TOneRow::Identities, |x| x);
    let (t33_good, t33_bad) = (good.t[2][2].re, bad.t[2][2].re);
    assert!((t33_good - (-19.0 / 64.0 * h * eps * eps)).abs() < 1e-12);
    assert!((t33_bad - t33_good - (-2.0 * kk[0] + (-2.0 * kk[2] + 2.0 * kk[0]) * eps * eps)).abs() < 1e-8);
    println!(
        "alpha 0.8: T33 {t33_good:.6} -> {t33_bad:.6}; B33(0) {:.6} -> {:.6}; C33 {:.6} -> {:.6}; B22(0) {:.6} -> {:.6}",
        good.b0[2][2].re, bad.b0[2][2].re, good.c[2][2].re, bad.c[2][2].re, good.b0[1][1].re, bad.b0[1][1].re
    );
    // (numbers quoted in erratum 13)
    assert!((t33_bad - (-4.611413)).abs() < 1e-5, "T33 {t33_bad}");
    assert!((good.b0[2][2].re - 0.305783).abs() < 1e-5, "B33(0) {}", good.b0[2][2].re);
    assert!((bad.b0[2][2].re - (-0.581633)).abs() < 1e-5, "B33(0) with printed expansion {}", bad.b0[2][2].re);
    assert!((bad.b0[1][1].re - (-1.629046)).abs() < 1e-5, "B22(0) with printed expansion {}", bad.b0[1][1].re);
}

#[test]
fn tij_both_printed_forms_agree_and_t_symmetric() {
    // eq. tij: int b_i b_j T~_0 chi chi (precollisional form, alpha^-2 b^-1, eq. invCR)
    //        = int chi chi T_0 b_i b_j (collision rule); and T_ij = T_ji, which `ectij` needs.
    // Any chi will do: JR at eps = 0.6 as a function, alpha = 0.7 independent of it.
    let (al, eps) = (0.7, 0.6);
    let mut fwd = [[0.0f64; 4]; 4];
    let mut inv = [[0.0f64; 4]; 4];
    pair_nodes(32, 60, 10, |c1, c2, s, u, wt| {
        let w12 = jr_poly(eps, c1) * jr_poly(eps, c2);
        let f = (1.0 + al) / (2.0 * al) * u;
        let (s1, s2) = ((c1.0 - f * s.0, c1.1 - f * s.1), (c2.0 + f * s.0, c2.1 + f * s.1));
        let ratio = (-(dot(s1, s1) + dot(s2, s2) - dot(c1, c1) - dot(c2, c2))).exp();
        let wstar = ratio * jr_poly(eps, s1) * jr_poly(eps, s2) / (al * al);
        for i in 0..4 {
            for j in 0..4 {
                fwd[i][j] += wt * u * w12 * delta_rule(i, j, c1, c2, s, al);
                inv[i][j] += wt * u * b_fn(i, c1.0, c1.1) * b_fn(j, c2.0, c2.1) * (wstar - w12);
            }
        }
    });
    for i in 0..4 {
        for j in 0..4 {
            let sc = 1.0 + fwd[i][j].abs();
            assert!((fwd[i][j] - inv[i][j]).abs() < 1e-8 * sc, "T{}{}: {} vs {}", i + 1, j + 1, fwd[i][j], inv[i][j]);
            assert!((fwd[i][j] - fwd[j][i]).abs() < 1e-9 * sc, "T{}{} symmetric", i + 1, j + 1);
        }
    }
    // T_11 = 0 for any chi (b_1 = 1 is not changed by a collision); T_12 < 0 (cooling)
    assert!(fwd[0][0].abs() < 1e-12 && fwd[0][1] < -0.1);
}

// ---------------------------------------------------------------------------------------------
// T_1j and C_1j
// ---------------------------------------------------------------------------------------------

/// m[k][j] = int dc b_j(c) c_y d chi^(k)/dc_x for the JR distribution (eps^k coefficient).
fn jr_cy_dx_moments() -> [[f64; 4]; 3] {
    let (x, w) = gauss_hermite(14);
    let s2 = 2f64.sqrt();
    let mut m = [[0.0; 4]; 3];
    for (a, &cx) in x.iter().enumerate() {
        for (b, &cy) in x.iter().enumerate() {
            let wt = w[a] * w[b] / PI;
            // d/dc_x [e^{-c^2} (1 + eps phi1 + eps^2 phi2)] / e^{-c^2}, order by order
            let dchi = [-2.0 * cx, -2.0 * cx * jr_phi(1, cx, cy) - s2 * cy, -2.0 * cx * jr_phi(2, cx, cy) + 2.0 * cx * cy * cy];
            for k in 0..3 {
                for j in 0..4 {
                    m[k][j] += wt * b_fn(j, cx, cy) * cy * dchi[k];
                }
            }
        }
    }
    m
}

#[test]
fn t1j_identities_as_printed() {
    let th = Theory::new();
    let st = &th.series.steady;
    let pt = printed::t1j(st);
    // (a) the code's T_1j are the printed identities, to all orders, and T is symmetric
    for j in 0..4 {
        assert!(diff(&th.series.t[0][j], &pt[j], 6) < 1e-12, "code T1{} vs print", j + 1);
        assert!(diff(&th.series.t[j][0], &pt[j], 6) < 1e-12);
    }
    for &a in &ALPHAS {
        let d = th.exact(a);
        let p = printed::t1j(&d.steady);
        for j in 0..4 {
            assert!((d.t[0][j] - p[j]).norm() < 1e-14, "alpha {a} T1{}", j + 1);
        }
        // signs: cooling (T_12 < 0), a_s > 0 and T_13 > 0
        assert!(p[1].re < 0.0 && d.steady.a.re > 0.0 && p[2].re > 0.0);
    }
    // (b) printed identities vs the JR collision integrals computed with the collision rule
    let cf = t_closed_form();
    for j in 0..4 {
        for k in 0..3 {
            let want = pt[j].coeff(k as i32).unwrap();
            assert!(
                want.im.abs() < 1e-14 && (cf[k][0][j] - want.re).abs() < 1e-12,
                "T1{} eps^{k}: {} vs {}",
                j + 1,
                cf[k][0][j],
                want.re
            );
        }
    }
    // (c) the printed integrals: T_1j = -a_s int b_j c_y d chi/dc_x (from eq. beLambda). For
    // T_13 the printed integrand c_x c_y^2 is b_3 c_y; for T_14 the print has c_y^2 where
    // b_4 c_y = c_y^3 is meant (erratum 15): both integrals vanish, as int f(c_y) dchi/dc_x does.
    let m = jr_cy_dx_moments();
    let a_s: Vec<f64> = (0..3).map(|k| st.a.coeff(k).unwrap().re).collect();
    for j in 0..4 {
        for k in 0..3 {
            let t: f64 = -(0..=k).map(|i| a_s[i] * m[k - i][j]).sum::<f64>();
            let want = pt[j].coeff(k as i32).unwrap().re;
            assert!((t - want).abs() < 1e-12, "-a_s int b_{} c_y dchi/dcx, eps^{k}: {t} vs {want}", j + 1);
        }
    }
    // printed T_14 integrand, c_y^2 (not b_4 c_y): also zero at every order
    let (x, w) = gauss_hermite(14);
    for k in 0..3 {
        let mut printed14 = 0.0;
        for (a, &cx) in x.iter().enumerate() {
            for (b, &cy) in x.iter().enumerate() {
                let dchi = [
                    -2.0 * cx,
                    -2.0 * cx * jr_phi(1, cx, cy) - 2f64.sqrt() * cy,
                    -2.0 * cx * jr_phi(2, cx, cy) + 2.0 * cx * cy * cy,
                ][k];
                printed14 += w[a] * w[b] / PI * cy * cy * dchi;
            }
        }
        assert!(printed14.abs() < 1e-13 && m[k][3].abs() < 1e-13);
    }
    // the analytic d chi/dc_x used above, against a central difference of chi_JR
    let eps = 0.6;
    let chi = |c: V2| (-dot(c, c)).exp() / PI * jr_poly(eps, c);
    for &c in &[(0.3, -0.7), (1.1, 0.4)] {
        let hh = 1e-5;
        let fd = (chi((c.0 + hh, c.1)) - chi((c.0 - hh, c.1))) / (2.0 * hh);
        let an: f64 = (-dot(c, c)).exp() / PI
            * (-2.0 * c.0 * jr_poly(eps, c) + eps * (-(2f64.sqrt()) * c.1) + eps * eps * 2.0 * c.0 * c.1 * c.1);
        assert!((fd - an).abs() < 1e-8);
    }
}

#[test]
fn c1j_identities_as_printed() {
    // C_1j = int b_1(c1) b_j(c2) phi = -<b_j|chi> (eq. phiVchi): printed -1, -1, -P_xy/2, -P_yy/2
    let th = Theory::new();
    for &a in &ALPHAS {
        let d = th.exact(a);
        let p = printed::c1j(&d.steady);
        for j in 0..4 {
            assert!((d.c[0][j] - p[j]).norm() < 1e-12 && (d.c[j][0] - p[j]).norm() < 1e-12, "alpha {a} C1{}", j + 1);
        }
        // C_1j = -<b_j> with the model's moments (1, 1, P_xy/2, P_yy/2)
        for j in 0..4 {
            assert!((d.c[0][j] + d.moments[0][j]).norm() < 1e-14);
        }
    }
    // and against the JR moments -<b_j>_JR to eps^2
    let (st, mom) = (&th.series.steady, jr_moments());
    let p = printed::c1j(st);
    for j in 0..4 {
        for k in 0..3 {
            assert!((p[j].coeff(k as i32).unwrap().re + mom[k][0][j]).abs() < 1e-12, "C1{} eps^{k}", j + 1);
        }
    }
    // Sec. IV, before eq. i2: "int dc1 phi = int dc1 c_i^2 phi = -1" holds with c_i^2 summed
    // (= c^2) and both velocities integrated; one component gives -<c_x^2> = -1/2 - eps^2/4.
    assert!((mom[0][0][1] - 1.0).abs() < 1e-14 && mom[2][0][1].abs() < 1e-14);
    let cx2 = [mom[0][0][1] - mom[0][0][3], mom[2][0][1] - mom[2][0][3]];
    assert!((cx2[0] - 0.5).abs() < 1e-14 && (cx2[1] - 0.25).abs() < 1e-14);
}

// ---------------------------------------------------------------------------------------------
// ecxixi, ectij, ec:124, eq1-eq6 (and ec22)
// ---------------------------------------------------------------------------------------------

/// The printed `ecxixi` / `ectij`: sum_l xi_il xi_jl M_ll + sum_{k>l} (xi_ik xi_jl + xi_il xi_jk) M_kl.
fn printed_pair_sum(q: &Mat4<C64>, m: &Mat4<C64>, i: usize, j: usize) -> C64 {
    let mut s = C64::new(0.0, 0.0);
    for l in 0..4 {
        s += q[i][l] * q[j][l] * m[l][l];
    }
    for k in 0..4 {
        for l in 0..k {
            s += (q[i][k] * q[j][l] + q[i][l] * q[j][k]) * m[k][l];
        }
    }
    s
}

#[test]
fn ecxixi_and_ectij_as_printed() {
    let th = Theory::new();
    for &a in &ALPHAS {
        let d = th.exact(a);
        let qt = transpose(&d.q);
        let (y, txi) = (mat_mul(&mat_mul(&d.q, &d.c), &qt), mat_mul(&mat_mul(&d.q, &d.t), &qt));
        for i in 0..4 {
            for j in 0..4 {
                assert!((d.c[i][j] - d.c[j][i]).norm() < 1e-12 && (d.t[i][j] - d.t[j][i]).norm() < 1e-14);
                let (x, t) = (printed_pair_sum(&d.q, &d.c, i, j), printed_pair_sum(&d.q, &d.t, i, j));
                assert!((x - y[i][j]).norm() < 1e-12 * (1.0 + x.norm()), "ecxixi ({},{}) alpha {a}", i + 1, j + 1);
                assert!((t - txi[i][j]).norm() < 1e-12 * (1.0 + t.norm()), "ectij ({},{}) alpha {a}", i + 1, j + 1);
            }
        }
        // the pairing is bilinear (erratum 11): with xi_3 conjugated, <xi_3 xi_3|phi> is X_44
        let qc = mat_from_fn(|i, j| d.q[i][j].conj());
        let xc = printed_pair_sum(&qc, &d.c, 2, 2);
        assert!((xc - y[3][3]).norm() < 1e-12 && (xc - y[2][2]).norm() > 1e-4);
    }
    // ectij against a direct quadrature of int chi chi T_0 xi_i(c1) xi_j(c2), with the full
    // (non-symmetrised) T_kl from the same nodes: needs T_kl = T_lk, which holds
    let d = th.exact(0.8);
    let (al, eps) = (0.8, 0.6);
    let mut tq = [[0.0f64; 4]; 4];
    let mut direct = [[C64::new(0.0, 0.0); 4]; 4];
    pair_nodes(24, 40, 10, |c1, c2, s, u, wt| {
        let w = wt * u * jr_poly(eps, c1) * jr_poly(eps, c2);
        let (p1, p2) = collide(c1, c2, s, al);
        let xi = |c: V2| -> [C64; 4] { std::array::from_fn(|i| (0..4).map(|k| d.q[i][k] * b_fn(k, c.0, c.1)).sum()) };
        let (x1p, x2p, x1, x2) = (xi(p1), xi(p2), xi(c1), xi(c2));
        for i in 0..4 {
            for j in 0..4 {
                tq[i][j] += w * delta_rule(i, j, c1, c2, s, al);
                direct[i][j] += (x1p[i] * x2p[j] - x1[i] * x2[j]) * w;
            }
        }
    });
    let tqc = mat_from_fn(|i, j| C64::new(tq[i][j], 0.0));
    for i in 0..4 {
        for j in 0..4 {
            let p = printed_pair_sum(&d.q, &tqc, i, j);
            assert!(
                (p - direct[i][j]).norm() < 1e-8 * (1.0 + p.norm()),
                "ectij quadrature ({},{}): {p} vs {}",
                i + 1,
                j + 1,
                direct[i][j]
            );
        }
    }
}

/// The pieces of eqs. eq1-eq6 at one alpha (exact route): X_ab = a^T C b, T_ab = a^T T b for
/// a, b in {xi_2, xi_3^R, xi_3^I} (bilinear pairing), and lambda_2, lambda_3^R, lambda_3^I.
struct System {
    l2: f64,
    lr: f64,
    li: f64,
    x: [[f64; 3]; 3],
    t: [[f64; 3]; 3],
}

fn system(d: &theory::correlations::Derived<C64>) -> System {
    let vecs: [[f64; 4]; 3] =
        [std::array::from_fn(|k| d.q[1][k].re), std::array::from_fn(|k| d.q[2][k].re), std::array::from_fn(|k| d.q[2][k].im)];
    assert!((0..4).all(|k| d.q[1][k].im.abs() < 1e-14), "xi_2 is real");
    let form = |m: &Mat4<C64>, a: &[f64; 4], b: &[f64; 4]| {
        let mut s = 0.0;
        for k in 0..4 {
            for l in 0..4 {
                s += a[k] * b[l] * m[k][l].re;
            }
        }
        s
    };
    let x = std::array::from_fn(|a| std::array::from_fn(|b| form(&d.c, &vecs[a], &vecs[b])));
    let t = std::array::from_fn(|a| std::array::from_fn(|b| form(&d.t, &vecs[a], &vecs[b])));
    System { l2: d.lambda[1].re, lr: d.lambda[2].re, li: d.lambda[2].im, x, t }
}

#[test]
fn ec124_and_eq1_to_eq6_as_printed() {
    let th = Theory::new();
    for &a in &ALPHAS {
        let d = th.exact(a);
        // ec:124 (i, j = 2..4) with the complex modes, and its (1, j) rows, which hold by App. B
        // (eq. ecM) only with the signs of T_12, T_13, C_13, C_14 as printed
        let qt = transpose(&d.q);
        let (y, txi) = (mat_mul(&mat_mul(&d.q, &d.c), &qt), mat_mul(&mat_mul(&d.q, &d.t), &qt));
        for i in 0..4 {
            for j in 0..4 {
                let r = (d.lambda[i] + d.lambda[j]) * y[i][j] - txi[i][j];
                assert!(r.norm() < 1e-11 * (1.0 + txi[i][j].norm()), "ec:124 ({},{}) alpha {a}: {r}", i + 1, j + 1);
            }
        }
        let row1 = |t12: f64, t13: f64| {
            (1..4)
                .map(|j| {
                    let tx = C64::new(t12, 0.0) * d.q[j][1] + C64::new(t13, 0.0) * d.q[j][2];
                    (d.lambda[j] * y[0][j] - tx).norm()
                })
                .fold(0.0, f64::max)
        };
        let (t12, t13) = (d.t[0][1].re, d.t[0][2].re);
        assert!(row1(t12, t13) < 1e-12, "(1,j) rows of ec:124, alpha {a}");
        assert!(row1(-t12, t13) > 1e-3 * t12.abs() && row1(t12, -t13) > 1e-3 * t13.abs(), "T_1j signs must matter");

        let s = system(&d);
        let (x, t) = (&s.x, &s.t);
        let sc = |v: &[f64]| 1e-10 * (1.0 + v.iter().map(|z| z.abs()).fold(0.0, f64::max));
        // indices: 0 = xi_2, 1 = xi_3^R, 2 = xi_3^I
        // eq1: 2 l2 X22 = T22
        let r1 = 2.0 * s.l2 * x[0][0] - t[0][0];
        assert!(r1.abs() < sc(&[t[0][0]]), "eq1 alpha {a}: {r1}");
        // ec22 as printed (Sec. IV): 2 gamma X22 = -T22, gamma = lambda_2. Off by 2 T22 (erratum 14)
        let r22 = 2.0 * s.l2 * x[0][0] + t[0][0];
        assert!((r22 - 2.0 * t[0][0]).abs() < sc(&[t[0][0]]) && r22.abs() > 1e-3 * t[0][0].abs().max(1e-300));
        assert!(t[0][0] < 0.0);
        // eq2: (l2 + lR) X2R - lI X2I = T2R
        let r2 = (s.l2 + s.lr) * x[0][1] - s.li * x[0][2] - t[0][1];
        assert!(r2.abs() < sc(&[t[0][1], s.li * x[0][2]]), "eq2 alpha {a}: {r2}");
        assert!(((s.l2 + s.lr) * x[0][1] + s.li * x[0][2] - t[0][1]).abs() > 1e-6, "eq2: the sign of lI matters");
        // eq3 as printed: (l2 + lR) X2I - lI X2R = T2I; off by -2 lI X2R (erratum 5); + lI X2R holds
        let r3p = (s.l2 + s.lr) * x[0][2] - s.li * x[0][1] - t[0][2];
        let r3 = (s.l2 + s.lr) * x[0][2] + s.li * x[0][1] - t[0][2];
        assert!(r3.abs() < sc(&[t[0][2], s.li * x[0][1]]), "eq3 corrected, alpha {a}: {r3}");
        assert!((r3p + 2.0 * s.li * x[0][1]).abs() < sc(&[t[0][2], s.li * x[0][1]]) && r3p.abs() > 1e-6);
        // eq4: 2 lR (XRR - XII) - 4 lI XRI = TRR - TII
        let r4 = 2.0 * s.lr * (x[1][1] - x[2][2]) - 4.0 * s.li * x[1][2] - (t[1][1] - t[2][2]);
        assert!(r4.abs() < sc(&[t[1][1], t[2][2], s.li * x[1][2]]), "eq4 alpha {a}: {r4}");
        assert!((2.0 * s.lr * (x[1][1] - x[2][2]) + 4.0 * s.li * x[1][2] - (t[1][1] - t[2][2])).abs() > 1e-6);
        // eq5: lI (XRR - XII) + 2 lR XRI = TRI
        let r5 = s.li * (x[1][1] - x[2][2]) + 2.0 * s.lr * x[1][2] - t[1][2];
        assert!(r5.abs() < sc(&[t[1][2], s.li * x[1][1]]), "eq5 alpha {a}: {r5}");
        assert!((-s.li * (x[1][1] - x[2][2]) + 2.0 * s.lr * x[1][2] - t[1][2]).abs() > 1e-6);
        // eq6 read literally (opening bracket missing): 2 lR XRR + XII = TRR + TII, off by
        // XII (1 - 2 lR) (erratum 8); with the bracket 2 lR (XRR + XII) = TRR + TII holds
        let r6p = 2.0 * s.lr * x[1][1] + x[2][2] - (t[1][1] + t[2][2]);
        let r6 = 2.0 * s.lr * (x[1][1] + x[2][2]) - (t[1][1] + t[2][2]);
        assert!(r6.abs() < sc(&[t[1][1], t[2][2]]), "eq6 alpha {a}: {r6}");
        assert!((r6p - x[2][2] * (1.0 - 2.0 * s.lr)).abs() < sc(&[t[1][1], t[2][2]]) && r6p.abs() > 1e-3);
        // X_RI = X_IR (C symmetric), so eq4/eq5 do not depend on the order of the pair
        assert!((x[1][2] - x[2][1]).abs() < 1e-12 && (t[1][2] - t[2][1]).abs() < 1e-12);
    }
}

/// solve_c of `theory::correlations` with the (2,2) equation multiplied by `s22` on its right-hand
/// side: s22 = +1 is eq. `ec:124`/`eq1`, s22 = -1 the printed eq. `ec22`.
fn solve_c_22_sign<F: Field>(q: &Mat4<F>, lambda: &[F; 4], t: &Mat4<F>, c1: &[F; 4], s22: f64) -> Mat4<F> {
    let qt = transpose(q);
    let txi = mat_mul(&mat_mul(q, t), &qt);
    let y1: Vec<F> = (0..4).map(|j| (0..4).map(|l| c1[l].clone() * q[j][l].clone()).reduce(|a, b| a + b).unwrap()).collect();
    let y = mat_from_fn(|i, j| {
        if i == 0 {
            y1[j].clone()
        } else if j == 0 {
            y1[i].clone()
        } else {
            let v = txi[i][j].clone() / (lambda[i].clone() + lambda[j].clone());
            if (i, j) == (1, 1) { v.scale(s22) } else { v }
        }
    });
    let qi = mat_inv(q).expect("Q invertible");
    let c = mat_mul(&mat_mul(&qi, &y), &transpose(&qi));
    mat_from_fn(|i, j| c[i][j].re())
}

#[test]
fn ec22_printed_sign_contradicts_the_elastic_limit() {
    // Sec. IV, eq. ec22 prints 2 gamma <xi2 xi2|phi> = -<xi2 xi2|T chi chi>. With i1 and i2 it
    // gives C22 -> 7 and N<dE^2>/<E>^2 = B22(0) -> 9 for alpha -> 1, not the -1 and 1 the paper
    // concludes. eq1 / ec:124 (no minus sign, as in the code) give -1 and 1 (erratum 14).
    let th = Theory::new();
    let d = &th.series;
    let c1 = printed::c1j(&d.steady);
    let good = solve_c_22_sign(&d.q, &d.lambda, &d.t, &c1, 1.0);
    let bad = solve_c_22_sign(&d.q, &d.lambda, &d.t, &c1, -1.0);
    let c4 = d.moments[1][1].coeff(0).unwrap().re;
    for i in 0..4 {
        for j in 0..4 {
            assert!(diff(&good[i][j].truncate(2), &d.c[i][j].truncate(2), 2) < 1e-12, "replica of solve_c");
        }
    }
    let (g0, b0) = (good[1][1].coeff(0).unwrap().re, bad[1][1].coeff(0).unwrap().re);
    assert!((g0 + 1.0).abs() < 1e-12 && (b0 - 7.0).abs() < 1e-12, "C22(eps=0): {g0} vs printed-sign {b0}");
    assert!((c4 + g0 - 1.0).abs() < 1e-12 && (c4 + b0 - 9.0).abs() < 1e-12);
    // size at alpha = 0.8 (exact route)
    let e = th.exact(0.8);
    let c1e = printed::c1j(&e.steady);
    let ce = solve_c_22_sign(&e.q, &e.lambda, &e.t, &c1e, -1.0);
    let (b22, b22p) = (e.b0[1][1].re, e.moments[1][1].re + ce[1][1].re);
    println!("alpha 0.8: C22 {:.6} -> {:.6}, B22(0) {b22:.6} -> {b22p:.6}", e.c[1][1].re, ce[1][1].re);
    // (numbers quoted in erratum 14)
    assert!((e.c[1][1].re - (-0.871420)).abs() < 1e-5 && (ce[1][1].re - 7.136618).abs() < 1e-5);
    assert!((b22 - 1.308580).abs() < 1e-5, "{b22}");
    assert!((b22p - 9.316618).abs() < 1e-5, "{b22p}");
}
