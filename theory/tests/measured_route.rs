//! The `measured` route's kernels: the σ-integrated collision kernel against the `bgmr04`
//! closed form and against a brute-force sum over impact directions; the pair estimator of T_ij
//! on velocities drawn from the Jenkins–Richman distribution against a quadrature of the same
//! density, which in turn approaches the closed-form T_ij like ε³; and the route fed with the
//! Jenkins–Richman inputs reproduces the `exact` route.

use rand::RngExt;
use rand::SeedableRng;
use rand::rngs::Xoshiro256PlusPlus;
use rand_distr::{Distribution, Normal};
use theory::collision::{b_fn, collide, jr_phi, t_closed_form};
use theory::measured::{AngleRule, MeasuredInputs, collision_kernel, measured_b0, neighbour_pairs, t_estimate};
use theory::printed::t0_c1sq_c2sq_d2;
use theory::quadrature::{gauss_legendre, gauss_normal};
use theory::{Conditions, Quantity, Route, Theory};

fn points() -> Vec<((f64, f64), (f64, f64))> {
    let mut r = Xoshiro256PlusPlus::seed_from_u64(5);
    let n = Normal::new(0.0, 0.8).unwrap();
    (0..40).map(|_| ((n.sample(&mut r), n.sample(&mut r)), (n.sample(&mut r), n.sample(&mut r)))).collect()
}

#[test]
fn kernel_matches_the_bgmr04_closed_form_for_c1sq_c2sq() {
    for &alpha in &[0.5, 0.8, 0.95, 1.0] {
        for (c1, c2) in points() {
            let k = collision_kernel(c1, c2, alpha)[1][1];
            let want = t0_c1sq_c2sq_d2(c1, c2, alpha);
            assert!((k - want).abs() <= 1e-10 * (1.0 + want.abs()), "alpha {alpha}: {k} vs {want}");
        }
    }
}

#[test]
fn kernel_matches_a_brute_force_sum_over_directions() {
    let m = 20_000;
    for (c1, c2) in points().into_iter().take(6) {
        let alpha = 0.7;
        let mut want = [[0.0; 4]; 4];
        for n in 0..m {
            let th = 2.0 * std::f64::consts::PI * (n as f64 + 0.5) / m as f64;
            let s = (th.cos(), th.sin());
            let sg = s.0 * (c1.0 - c2.0) + s.1 * (c1.1 - c2.1);
            if sg <= 0.0 {
                continue;
            }
            let (p1, p2) = collide(c1, c2, s, alpha);
            for (i, row) in want.iter_mut().enumerate() {
                for (j, w) in row.iter_mut().enumerate() {
                    *w += 2.0 * std::f64::consts::PI / m as f64
                        * sg
                        * (b_fn(i, p1.0, p1.1) * b_fn(j, p2.0, p2.1) - b_fn(i, c1.0, c1.1) * b_fn(j, c2.0, c2.1));
                }
            }
        }
        let k = collision_kernel(c1, c2, alpha);
        for i in 0..4 {
            for j in 0..4 {
                assert!(
                    (k[i][j] - want[i][j]).abs() < 1e-4 * (1.0 + want[i][j].abs()),
                    "({i},{j}): {} vs {}",
                    k[i][j],
                    want[i][j]
                );
            }
        }
    }
}

/// The full Jenkins–Richman density over the Maxwellian, 1 + eps phi1 + eps^2 phi2 (App. C).
fn jr_weight(eps: f64, c: (f64, f64)) -> f64 {
    1.0 + eps * jr_phi(1, c.0, c.1) + eps * eps * jr_phi(2, c.0, c.1)
}

/// T_ij of eq. `tij` for the full JR density at alpha (no eps expansion of alpha or of the pair
/// weight), by quadrature: centre of mass G (normal, variance 1/4 per component), relative
/// velocity g in polar coordinates, the impact directions inside `collision_kernel`.
fn t_by_quadrature(alpha: f64) -> [[f64; 4]; 4] {
    let eps = (1.0 - alpha * alpha).sqrt();
    let (gs, wgs) = gauss_normal(14, 0.25);
    let (rs, wrs) = gauss_legendre(48, 0.0, 12.0);
    let n_phi = 32;
    let kernel = AngleRule::new();
    let mut t = [[0.0; 4]; 4];
    for (gx, wx) in gs.iter().zip(&wgs) {
        for (gy, wy) in gs.iter().zip(&wgs) {
            for (r, wr) in rs.iter().zip(&wrs) {
                // M(c1) M(c2) d2c1 d2c2 = e^{-2 G^2} e^{-g^2/2} g dg dphi d2G / pi^2
                let radial = wr * r * (-r * r / 2.0).exp() / std::f64::consts::PI.powi(2);
                for m in 0..n_phi {
                    let phi = 2.0 * std::f64::consts::PI * m as f64 / n_phi as f64;
                    let g = (r * phi.cos(), r * phi.sin());
                    let c1 = (gx + g.0 / 2.0, gy + g.1 / 2.0);
                    let c2 = (gx - g.0 / 2.0, gy - g.1 / 2.0);
                    let w =
                        wx * wy * radial * (2.0 * std::f64::consts::PI / n_phi as f64) * jr_weight(eps, c1) * jr_weight(eps, c2);
                    let k = kernel.kernel(c1, c2, alpha);
                    for i in 0..4 {
                        for j in 0..4 {
                            t[i][j] += w * k[i][j];
                        }
                    }
                }
            }
        }
    }
    t
}

fn closed_form_at(alpha: f64) -> [[f64; 4]; 4] {
    let (eps, t) = ((1.0 - alpha * alpha).sqrt(), t_closed_form());
    std::array::from_fn(|i| std::array::from_fn(|j| t[0][i][j] + eps * t[1][i][j] + eps * eps * t[2][i][j]))
}

#[test]
fn the_full_density_quadrature_approaches_the_closed_form_as_eps_cubed() {
    // The closed form is T_ij to O(eps^2); the quadrature keeps every order of the JR density and
    // of alpha. Their difference must shrink like eps^3 (8x from eps = 0.2 to eps = 0.1).
    let diff = |eps: f64| {
        let alpha = (1.0 - eps * eps).sqrt();
        let (q, c) = (t_by_quadrature(alpha), closed_form_at(alpha));
        (0..4).flat_map(|i| (0..4).map(move |j| (i, j))).map(|(i, j)| (q[i][j] - c[i][j]).abs()).fold(0.0, f64::max)
    };
    let (d1, d2) = (diff(0.2), diff(0.1));
    assert!(d1 < 0.2 * 0.2 * 0.2 * 20.0 && d2 < d1, "differences {d1} {d2}");
    let ratio = d1 / d2;
    assert!((5.0..12.0).contains(&ratio), "eps^3 scaling: ratio {ratio} ({d1} / {d2})");
}

/// Velocities drawn from the full JR density by rejection from the Maxwellian (variance 1/2 per
/// component); the density ratio is bounded by `bound` except on a set of weight ~1e-6.
fn jr_velocities(eps: f64, n: usize, r: &mut Xoshiro256PlusPlus) -> Vec<(f64, f64)> {
    let (normal, bound) = (Normal::new(0.0, 0.5f64.sqrt()).unwrap(), 6.0);
    let mut out = Vec::with_capacity(n);
    while out.len() < n {
        let c = (normal.sample(r), normal.sample(r));
        if r.random::<f64>() * bound < jr_weight(eps, c) {
            out.push(c);
        }
    }
    out
}

#[test]
fn pair_estimator_on_jenkins_richman_velocities_gives_their_t_ij() {
    let mut r = Xoshiro256PlusPlus::seed_from_u64(7);
    for &alpha in &[0.95f64, 0.85] {
        let eps = (1.0 - alpha * alpha).sqrt();
        let (snapshots, n) = (10, 2000);
        let pairs = neighbour_pairs(n, 6);
        assert_eq!(pairs.len(), n * 6);
        let est: Vec<[[f64; 4]; 4]> = (0..snapshots).map(|_| t_estimate(&jr_velocities(eps, n, &mut r), &pairs, alpha)).collect();
        let want = t_by_quadrature(alpha);
        let mut resolved = 0;
        for i in 0..4 {
            for j in 0..4 {
                assert!(est.iter().all(|t| (t[i][j] - t[j][i]).abs() < 1e-12), "symmetric");
                let xs: Vec<f64> = est.iter().map(|t| t[i][j]).collect();
                let mean = xs.iter().sum::<f64>() / snapshots as f64;
                let se = (xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / ((snapshots - 1) * snapshots) as f64).sqrt();
                if i == 0 && j == 0 {
                    assert!(mean.abs() < 1e-12, "number is conserved pair by pair: {mean}");
                    continue;
                }
                assert!(
                    (mean - want[i][j]).abs() < 5.0 * se,
                    "alpha {alpha} T_{}{}: {mean} +- {se} vs {}",
                    i + 1,
                    j + 1,
                    want[i][j]
                );
                if want[i][j].abs() > 10.0 * se {
                    resolved += 1;
                }
            }
        }
        // not vacuous: most entries are resolved, so a wrong kernel or sign would show
        assert!(resolved >= 8, "alpha {alpha}: only {resolved} entries resolved");
    }
}

#[test]
fn fed_with_the_jenkins_richman_inputs_the_route_is_the_exact_route() {
    let th = Theory::new();
    for &alpha in &[0.6, 0.8, 0.95] {
        let d = th.exact(alpha);
        let inputs = MeasuredInputs {
            t: std::array::from_fn(|i| std::array::from_fn(|j| d.t[i][j].re)),
            moments: std::array::from_fn(|i| std::array::from_fn(|j| d.moments[i][j].re)),
            pxy: d.steady.pxy.re,
            pyy: d.steady.pyy.re,
        };
        let b = measured_b0(alpha, &inputs).unwrap();
        let p = th.prediction(Route::Exact, alpha).unwrap();
        for (q, i, j) in [(Quantity::B22_0, 1, 1), (Quantity::B23_0, 1, 2), (Quantity::B34_0, 2, 3), (Quantity::B44_0, 3, 3)] {
            let want = p.value(q, None, &Conditions::default()).unwrap();
            assert!((b[i][j] - want).abs() < 1e-10, "alpha {alpha} {q:?}: {} vs {want}", b[i][j]);
        }
    }
    assert!(measured_b0(1.0, &MeasuredInputs { t: [[0.0; 4]; 4], moments: [[0.0; 4]; 4], pxy: 0.0, pyy: 1.0 }).is_err());
    // alpha outside (0, 1) is refused as such, also with inputs that would otherwise solve
    let good = MeasuredInputs {
        t: std::array::from_fn(|i| std::array::from_fn(|j| th.exact(0.8).t[i][j].re)),
        moments: std::array::from_fn(|i| std::array::from_fn(|j| th.exact(0.8).moments[i][j].re)),
        pxy: th.exact(0.8).steady.pxy.re,
        pyy: th.exact(0.8).steady.pyy.re,
    };
    for alpha in [0.0, 1.0, 1.5, -0.5] {
        assert!(matches!(measured_b0(alpha, &good), Err(theory::TheoryError::AlphaOutOfRange(_))), "alpha {alpha}");
    }
    // no shear stress: no steady shear rate, an error and not a panic
    let d = th.exact(0.8);
    let bad = MeasuredInputs {
        t: std::array::from_fn(|i| std::array::from_fn(|j| d.t[i][j].re)),
        moments: std::array::from_fn(|i| std::array::from_fn(|j| d.moments[i][j].re)),
        pxy: 0.0,
        pyy: d.steady.pyy.re,
    };
    // no cooling: a_s = 0, no steady state either
    let mut cold = bad.clone();
    (cold.t[0][1], cold.t[1][0], cold.pxy) = (0.0, 0.0, d.steady.pxy.re);
    assert!(measured_b0(0.8, &cold).unwrap_err().to_string().contains("no steady shear rate"));
    // for either sign of the zero (a_s = -zeta/P_xy is -inf or +inf)
    for pxy in [0.0, -0.0] {
        let e = measured_b0(0.8, &MeasuredInputs { pxy, ..bad.clone() }).unwrap_err().to_string();
        assert!(e.contains("no steady shear rate"), "P_xy = {pxy}: {e}");
    }
    // far-off inputs (cooling rate, P_xy and P_yy scaled by up to 1e3 either way) give finite
    // numbers or an error, never a panic or a NaN
    for fz in [1e-3, 0.1, 1.0, 10.0, 1e3] {
        for fp in [1e-3, 0.1, 1.0, 10.0, 1e3] {
            for fy in [1e-3, 1.0, 1e3] {
                let mut inp = bad.clone();
                inp.t[0][1] *= fz;
                inp.t[1][0] *= fz;
                inp.pxy = d.steady.pxy.re * fp;
                inp.pyy = d.steady.pyy.re * fy;
                if let Ok(b) = measured_b0(0.8, &inp) {
                    assert!(b.iter().flatten().all(|x| x.is_finite()), "{fz} {fp} {fy}: {b:?}");
                }
            }
        }
    }
}

#[test]
fn the_modes_follow_the_measured_steady_state() {
    use theory::measured::measured_steady;
    let th = Theory::new();
    let alpha = 0.8;
    let d = th.exact(alpha);
    let mut inputs = MeasuredInputs {
        t: std::array::from_fn(|i| std::array::from_fn(|j| d.t[i][j].re)),
        moments: std::array::from_fn(|i| std::array::from_fn(|j| d.moments[i][j].re)),
        pxy: d.steady.pxy.re,
        pyy: d.steady.pyy.re,
    };
    // the JR inputs give the model's own steady state (T_12 = -zeta, a = -zeta/P_xy in d = 2)
    let st = measured_steady(alpha, &inputs);
    for (got, want, name) in
        [(st.zeta.re, d.steady.zeta.re, "zeta"), (st.a.re, d.steady.a.re, "a_s"), (st.pxy.re, d.steady.pxy.re, "P_xy")]
    {
        assert!((got / want - 1.0).abs() < 1e-12, "{name}: {got} vs {want}");
    }
    let (rxy, ryy) = theory::measured::steady_residuals(&st);
    assert!(rxy.abs() < 1e-12 && ryy.abs() < 1e-12, "the model's own steady state is a fixed point: {rxy} {ryy}");
    // a 10 % larger measured cooling rate: 10 % larger zeta and a_s, and another B(0)
    let b = measured_b0(alpha, &inputs).unwrap();
    inputs.t[0][1] *= 1.1;
    inputs.t[1][0] *= 1.1;
    let st = measured_steady(alpha, &inputs);
    assert!((st.zeta.re / d.steady.zeta.re - 1.1).abs() < 1e-12 && (st.a.re / d.steady.a.re - 1.1).abs() < 1e-12);
    let b2 = measured_b0(alpha, &inputs).unwrap();
    let (rxy, ryy) = theory::measured::steady_residuals(&st);
    assert!(rxy.abs() > 1e-3 && ryy.abs() > 1e-3, "no longer a fixed point: {rxy} {ryy}");
    // by hand, from the balances at the fixed point, (bz + zeta) P_xy = -a P_yy and
    // bz (1 - P_yy) = zeta P_yy: with zeta and a 1.1 times larger, the xy balance is
    // -0.1 bz P_xy and the yy balance -0.1 zeta P_yy, both in units of bz = beta z
    let (s0, bz) = (&d.steady, d.steady.beta.re * d.steady.z.re);
    assert!((rxy - (-0.1 * s0.pxy.re)).abs() < 1e-12, "{rxy} vs {}", -0.1 * s0.pxy.re);
    assert!((ryy - (-0.1 * s0.zeta.re * s0.pyy.re / bz)).abs() < 1e-12, "{ryy}");
    assert!((b2[1][1] - b[1][1]).abs() > 1e-3, "B22(0) does not respond to the steady state: {} {}", b[1][1], b2[1][1]);
}

/// The pair sample of the T_ij estimator: n pairs per neighbour distance d, each unordered pair
/// once and never a disk with itself, d capped at (n - 1)/2 (beyond, d and n - d name the same
/// pairs); for n = 5 written out.
#[test]
fn neighbour_pairs_are_distinct_unordered_pairs() {
    assert_eq!(neighbour_pairs(5, 1), [(0, 1), (1, 2), (2, 3), (3, 4), (4, 0)]);
    for n in 2..14 {
        for per_particle in [1, 2, 3, 50] {
            let pairs = neighbour_pairs(n, per_particle);
            assert_eq!(pairs.len(), n * per_particle.min((n - 1) / 2), "n {n}, {per_particle} per particle");
            let mut seen = std::collections::BTreeSet::new();
            for &(a, b) in &pairs {
                assert!(a < n && b < n && a != b, "n {n}: ({a}, {b})");
                assert!(seen.insert((a.min(b), a.max(b))), "n {n}, {per_particle}: ({a}, {b}) twice");
            }
        }
    }
}
