//! The statistics kernels on synthetic data whose exact answers are known.
//! All random tests use fixed seeds; tolerances are a few standard errors
//! computed from the known sampling distribution, so a wrong kernel fails.

use rand::SeedableRng;
use rand::rngs::Xoshiro256PlusPlus;
use rand_distr::{Distribution, StandardNormal};
use stats::pooled::{LaggedCovariance, PooledCovariance};
use stats::series::{autocovariance, blocking, integrated_autocorrelation_time};
use stats::usf::{B_PAIRS, MOMENTS, OneTime, SampleMoments, TwoTime};
use stats::{jackknife, pool};

/// Stationary AR(1) x_t = rho x_{t-1} + sqrt(1 - rho^2) e_t, unit variance,
/// autocorrelation rho^k, integrated time (1 + rho)/(1 - rho).
fn ar1(rng: &mut Xoshiro256PlusPlus, rho: f64, n: usize, mean: f64, sd: f64) -> Vec<f64> {
    let mut x: f64 = StandardNormal.sample(rng);
    let k = (1.0 - rho * rho).sqrt();
    (0..n)
        .map(|_| {
            let out = mean + sd * x;
            let e: f64 = StandardNormal.sample(rng);
            x = rho * x + k * e;
            out
        })
        .collect()
}

/// Exact variance of the mean of n consecutive unit-variance AR(1) values.
fn ar1_var_of_mean(rho: f64, n: usize) -> f64 {
    let nf = n as f64;
    ((1.0 + rho) / (1.0 - rho) - 2.0 * rho * (1.0 - rho.powi(n as i32)) / (nf * (1.0 - rho).powi(2))) / nf
}

fn rng(seed: u64) -> Xoshiro256PlusPlus {
    Xoshiro256PlusPlus::seed_from_u64(seed)
}

#[test]
fn ar1_var_of_mean_formula_against_direct_sum() {
    // Var(mean) = (1/n^2) sum_{s,t} rho^|s-t|.
    for &(rho, n) in &[(0.5, 10usize), (0.9, 50), (0.0, 7)] {
        let mut s = 0.0;
        for a in 0..n {
            for b in 0..n {
                s += f64::powi(rho, (a as i32 - b as i32).abs());
            }
        }
        assert!((s / (n * n) as f64 - ar1_var_of_mean(rho, n)).abs() < 1e-12);
    }
}

#[test]
fn ar1_autocorrelation_and_integrated_time() {
    let rho = 0.8;
    let n = 1 << 20;
    let x = ar1(&mut rng(1), rho, n, 0.0, 1.0);
    let g = autocovariance(&x, 10);
    // sd of the sample variance of AR(1): sqrt(2 (1 + rho^2)/(1 - rho^2) / n) ~ 0.0025.
    assert!((g[0] - 1.0).abs() < 0.012, "variance {}", g[0]);
    for (k, gk) in g.iter().enumerate() {
        // Bartlett: sd of rho_hat(k) <= sqrt((1 + rho^2)/(1 - rho^2) / n) * ~1.5 ~ 0.003
        assert!((gk / g[0] - rho.powi(k as i32)).abs() < 0.012, "lag {k}: {}", gk / g[0]);
    }
    let t = integrated_autocorrelation_time(&x, 6.0).unwrap();
    let exact = (1.0 + rho) / (1.0 - rho);
    println!("tau_int = {} +- {} (exact {exact}), window {}", t.tau, t.stderr, t.window);
    assert!((t.tau - exact).abs() < 4.0 * t.stderr + 0.01 * exact);
    // Sokal's error formula itself: relative error ~ sqrt(2(2W+1)/n) ~ 1%.
    assert!(t.stderr / t.tau < 0.03);
    // White noise: tau = 1.
    let w = ar1(&mut rng(2), 0.0, 1 << 16, 0.0, 1.0);
    let tw = integrated_autocorrelation_time(&w, 6.0).unwrap();
    assert!((tw.tau - 1.0).abs() < 4.0 * tw.stderr, "white-noise tau {}", tw.tau);
}

#[test]
fn blocking_converges_to_the_true_standard_error() {
    for &(rho, seed) in &[(0.9, 3u64), (0.5, 4), (0.0, 5)] {
        let n = 1 << 18;
        let x = ar1(&mut rng(seed), rho, n, 1.0, 2.0);
        let b = blocking(&x).unwrap();
        let truth = 2.0 * ar1_var_of_mean(rho, n).sqrt();
        let j = b.chosen.expect("a plateau");
        let lev = b.levels[j];
        println!(
            "rho={rho}: naive {:.3e}, blocking {:.3e} +- {:.1e} at block {}, true {truth:.3e}",
            b.levels[0].stderr, lev.stderr, lev.stderr_err, lev.block_size
        );
        assert!((lev.stderr - truth).abs() < 4.0 * lev.stderr_err + 0.02 * truth);
        // The naive (unblocked) error misses the factor sqrt(tau).
        let naive_expected = 2.0 / (n as f64).sqrt();
        assert!((b.levels[0].stderr / naive_expected - 1.0).abs() < 0.02);
    }
}

#[test]
fn pooled_covariance_of_gaussian_vectors() {
    // x = L e with L the Cholesky factor of C.
    let c = [[2.0, 0.6, -0.4], [0.6, 1.0, 0.3], [-0.4, 0.3, 0.5]];
    let mut l = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..=i {
            let s: f64 = (0..j).map(|k| l[i][k] * l[j][k]).sum();
            l[i][j] = if i == j { (c[i][i] - s).sqrt() } else { (c[i][j] - s) / l[j][j] };
        }
    }
    let mu = [5.0, -1.0, 0.2];
    let mut r = rng(6);
    let n = 200_000;
    // Spread over 10 "trajectories" to exercise pooling.
    let pc = PooledCovariance { k: 3 };
    let per: Vec<_> = (0..10)
        .map(|_| {
            let rows: Vec<[f64; 3]> = (0..n / 10)
                .map(|_| {
                    let e: [f64; 3] =
                        [StandardNormal.sample(&mut r), StandardNormal.sample(&mut r), StandardNormal.sample(&mut r)];
                    let mut x = mu;
                    for i in 0..3 {
                        for k in 0..3 {
                            x[i] += l[i][k] * e[k];
                        }
                    }
                    x
                })
                .collect();
            pc.accumulate(&rows).unwrap()
        })
        .collect();
    let est = pc.estimate(&pool(&per).unwrap());
    for i in 0..3 {
        assert!((est.mean[i] - mu[i]).abs() < 4.0 * (c[i][i] / n as f64).sqrt());
        for j in 0..3 {
            let sd = ((c[i][i] * c[j][j] + c[i][j] * c[i][j]) / n as f64).sqrt();
            assert!((est.cov[i * 3 + j] - c[i][j]).abs() < 4.0 * sd, "C[{i}][{j}] = {}", est.cov[i * 3 + j]);
        }
    }
}

/// The pitfall: subtracting each trajectory's own time average instead of the
/// ensemble mean biases the variance low by Var(own average), which for a
/// short window of a correlated series is large and exactly predictable.
#[test]
fn own_time_average_is_biased_low_ensemble_mean_is_not() {
    let (rho, window, trajectories) = (0.9, 50, 4000);
    let mut r = rng(7);
    let pc = PooledCovariance { k: 1 };
    let mut per = Vec::new();
    let mut own = Vec::new();
    for _ in 0..trajectories {
        let x = ar1(&mut r, rho, window, 3.0, 1.0);
        let m = x.iter().sum::<f64>() / window as f64;
        own.push(x.iter().map(|v| (v - m).powi(2)).sum::<f64>() / window as f64);
        let rows: Vec<[f64; 1]> = x.iter().map(|&v| [v]).collect();
        per.push(pc.accumulate(&rows).unwrap());
    }
    let predicted_own = 1.0 - ar1_var_of_mean(rho, window); // 0.692
    let mean_own = own.iter().sum::<f64>() / trajectories as f64;
    let sd_own = (own.iter().map(|v| (v - mean_own).powi(2)).sum::<f64>() / (trajectories as f64 - 1.0)).sqrt()
        / (trajectories as f64).sqrt();
    let ens = pc.estimate(&pool(&per).unwrap()).cov[0];
    // Jackknife error of the ensemble estimate.
    let jk = jackknife(&per, Some(100), &|t: &[f64]| vec![pc.estimate(t).cov[0]]).unwrap();
    println!(
        "own-average variance {mean_own:.4} +- {sd_own:.4} (predicted {predicted_own:.4}); ensemble {ens:.4} +- {:.4} (exact 1)",
        jk.stderr[0]
    );
    assert!((mean_own - predicted_own).abs() < 4.0 * sd_own);
    assert!((ens - 1.0).abs() < 4.0 * jk.stderr[0]);
    assert!(1.0 - predicted_own > 0.3, "the demonstration needs a visible bias");
}

/// Jackknife over trajectories against the true sampling error of a
/// nonlinear ratio estimator (variance over squared mean, like B_22(0) with
/// the measured T_s), from 400 independent repetitions of the whole experiment.
#[test]
fn jackknife_matches_the_true_sampling_error() {
    let (rho, len, trajectories, reps) = (0.7, 100, 40, 400);
    let (mu, sd) = (2.0, 0.5);
    let pc = PooledCovariance { k: 1 };
    let est = |t: &[f64]| {
        let m = pc.estimate(t);
        vec![m.cov[0] / (m.mean[0] * m.mean[0]), m.mean[0]]
    };
    let mut r = rng(8);
    let mut values = Vec::new();
    let mut jk_var = Vec::new();
    let mut jk_var_block = Vec::new();
    for _ in 0..reps {
        let per: Vec<_> = (0..trajectories)
            .map(|_| {
                let rows: Vec<[f64; 1]> = ar1(&mut r, rho, len, mu, sd).into_iter().map(|v| [v]).collect();
                pc.accumulate(&rows).unwrap()
            })
            .collect();
        let j = jackknife(&per, None, &est).unwrap();
        let jb = jackknife(&per, Some(10), &est).unwrap();
        values.push(j.value[0]);
        jk_var.push(j.stderr[0].powi(2));
        jk_var_block.push(jb.stderr[0].powi(2));
    }
    let m = values.iter().sum::<f64>() / reps as f64;
    let true_sd = (values.iter().map(|v| (v - m).powi(2)).sum::<f64>() / (reps as f64 - 1.0)).sqrt();
    let jk_sd = (jk_var.iter().sum::<f64>() / reps as f64).sqrt();
    let jkb_sd = (jk_var_block.iter().sum::<f64>() / reps as f64).sqrt();
    println!(
        "ratio estimator: true sd {true_sd:.5}, jackknife (delete-1) {jk_sd:.5}, (10 blocks) {jkb_sd:.5}; mean {m:.5} vs {:.5}",
        sd * sd / (mu * mu)
    );
    // The empirical sd from 400 reps has relative error 1/sqrt(800) = 3.5%.
    assert!((jk_sd / true_sd - 1.0).abs() < 0.12);
    assert!((jkb_sd / true_sd - 1.0).abs() < 0.15);
    // And the estimator is consistent: its mean is sd^2/mu^2 up to O(tau/(M)) bias.
    assert!((m - sd * sd / (mu * mu)).abs() < 4.0 * true_sd / (reps as f64).sqrt() + 0.002);
}

#[test]
fn jackknife_of_the_mean_is_the_classical_standard_error() {
    let mut r = rng(9);
    // down to 2 trajectories, the fewest groups a jackknife has
    for n in [17usize, 3, 2] {
        let per: Vec<Vec<f64>> = (0..n).map(|_| vec![1.0, StandardNormal.sample(&mut r)]).collect();
        let j = jackknife(&per, None, &|t: &[f64]| vec![t[1] / t[0]]).unwrap();
        let xs: Vec<f64> = per.iter().map(|p| p[1]).collect();
        let m = xs.iter().sum::<f64>() / n as f64;
        let se = (xs.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (n - 1) as f64 / n as f64).sqrt();
        assert!((j.stderr[0] - se).abs() < 1e-12 && (j.value[0] - m).abs() < 1e-12, "n = {n}");
        assert!((j.bias_corrected[0] - m).abs() < 1e-12, "a linear estimator has no jackknife bias");
        assert_eq!(j.groups, n);
        assert!(jackknife(&per[..1], None, &|t: &[f64]| vec![t[1]]).is_err());
    }
}

#[test]
fn lagged_covariance_of_ar1_is_rho_to_the_lag() {
    let rho = 0.85;
    let lc = LaggedCovariance { k: 2, max_lag: 20 };
    let mut r = rng(10);
    // Two components: x AR(1), y = x at the previous step + noise, so that
    // C_xy(l) = <x(t+l) y(t)> = rho^(l+1) and C_yx(l) = rho^|l-1|.
    // many short windows, as in the simulations: deviations taken about each window's own mean
    // instead of the ensemble mean would bias C(l) low by about Var(window mean), which must
    // exceed the tolerance by far for the test to see it
    let (trajectories, window) = (4000, 101);
    let per: Vec<_> = (0..trajectories)
        .map(|_| {
            let x = ar1(&mut r, rho, window, 1.5, 1.0);
            let rows: Vec<[f64; 2]> = (1..x.len()).map(|t| [x[t], x[t - 1]]).collect();
            lc.accumulate(&rows).unwrap()
        })
        .collect();
    let c = lc.estimate(&pool(&per).unwrap());
    let n = (trajectories * (window - 1)) as f64;
    let tau = (1.0 + rho) / (1.0 - rho);
    let tol = 5.0 * (2.0 * tau / n).sqrt();
    let own_mean_bias = ar1_var_of_mean(rho, window - 1);
    assert!(own_mean_bias > 2.0 * tol, "bias {own_mean_bias} against tolerance {tol}");
    for (l, cl) in c.iter().enumerate() {
        let l = l as i32;
        assert!((cl[0] - rho.powi(l)).abs() < tol, "C_xx({l}) = {}", cl[0]);
        assert!((cl[1] - rho.powi(l + 1)).abs() < tol, "C_xy({l}) = {}", cl[1]);
        assert!((cl[2] - rho.powi((l - 1).abs())).abs() < tol, "C_yx({l}) = {}", cl[2]);
    }
}

/// Synthetic "trajectories" of moment totals: N particles with Gaussian
/// velocities whose scale drifts as an AR(1) (so globals are correlated in time).
fn synthetic_trajectory(
    r: &mut Xoshiro256PlusPlus,
    n: usize,
    len: usize,
    scale: f64,
) -> (Vec<SampleMoments>, Vec<Vec<[f64; 2]>>) {
    let drift = ar1(r, 0.8, len, 0.0, 0.05);
    let mut out = Vec::new();
    let mut vel = Vec::new();
    for d in drift {
        let mut m = [0.0; 11];
        let mut vs = Vec::new();
        for _ in 0..n {
            let e1: f64 = StandardNormal.sample(r);
            let e2: f64 = StandardNormal.sample(r);
            let vx = scale * (1.0 + d) * (e1 + 0.3 * e2);
            let vy = scale * (1.0 + d) * 0.8 * e2;
            let (vx2, vy2) = (vx * vx, vy * vy);
            let v2 = vx2 + vy2;
            let q = [1.0, v2, vx * vy, vy2, vx2, v2 * v2, v2 * vy2, vx2 * vy2, vx * vy * vy2, vy2 * vy2, v2 * vx * vy];
            for (a, b) in m.iter_mut().zip(q) {
                *a += b;
            }
            vs.push([vx, vy]);
        }
        out.push(SampleMoments(m));
        vel.push(vs);
    }
    (out, vel)
}

/// The totals-based USF estimators against a direct two-pass computation
/// with explicit c = V / v_s, and their invariance under a change of
/// velocity unit (which T_s absorbs).
#[test]
fn usf_one_time_against_direct_computation() {
    let mut r = rng(11);
    let n = 50;
    let trajs: Vec<_> = (0..6).map(|_| synthetic_trajectory(&mut r, n, 40, 0.3)).collect();
    let ot = OneTime;
    let per: Vec<_> = trajs.iter().map(|t| ot.accumulate(&t.0).unwrap()).collect();
    let est = ot.estimate(&pool(&per).unwrap());
    let names = OneTime::names();
    let get = |name: &str| est[names.iter().position(|x| x == name).unwrap()];
    // Direct: pooled T_s, then c per particle, then A_i per sample, then deviations.
    let all: Vec<&Vec<[f64; 2]>> = trajs.iter().flat_map(|t| t.1.iter()).collect();
    let m = all.len() as f64;
    let ts = all.iter().flat_map(|s| s.iter()).map(|v| v[0] * v[0] + v[1] * v[1]).sum::<f64>() / (2.0 * m * n as f64);
    let vs = (2.0 * ts).sqrt();
    let a: Vec<[f64; 3]> = all
        .iter()
        .map(|s| {
            s.iter().fold([0.0; 3], |acc, v| {
                let (cx, cy) = (v[0] / vs, v[1] / vs);
                [acc[0] + cx * cx + cy * cy, acc[1] + cx * cy, acc[2] + cy * cy]
            })
        })
        .collect();
    let mu: Vec<f64> = (0..3).map(|i| a.iter().map(|x| x[i]).sum::<f64>() / m).collect();
    assert!((get("T_s") / ts - 1.0).abs() < 1e-12);
    for &(i, j, name) in &B_PAIRS {
        let b = a.iter().map(|x| (x[i] - mu[i]) * (x[j] - mu[j])).sum::<f64>() / m / n as f64;
        assert!((get(&format!("{name}_0")) - b).abs() < 1e-9 * b.abs().max(1e-3), "{name}: {} vs {b}", get(&format!("{name}_0")));
    }
    let c4 = all.iter().flat_map(|s| s.iter()).map(|v| ((v[0] * v[0] + v[1] * v[1]) / (vs * vs)).powi(2)).sum::<f64>()
        / (m * n as f64);
    assert!((get("c4") / c4 - 1.0).abs() < 1e-12);
    assert!(MOMENTS[0].0 == "c4");
    // Unit change V -> 3 V: T_s x 9, everything else unchanged.
    let scaled: Vec<_> = trajs
        .iter()
        .map(|t| {
            let s: Vec<SampleMoments> =
                t.0.iter()
                    .map(|x| {
                        let mut y = x.0;
                        y[1..5].iter_mut().for_each(|v| *v *= 9.0);
                        y[5..11].iter_mut().for_each(|v| *v *= 81.0);
                        SampleMoments(y)
                    })
                    .collect();
            ot.accumulate(&s).unwrap()
        })
        .collect();
    let est3 = ot.estimate(&pool(&scaled).unwrap());
    assert!((est3[0] / est[0] - 9.0).abs() < 1e-10);
    for k in 1..est.len() {
        assert!((est3[k] - est[k]).abs() < 1e-9 * est[k].abs().max(1e-6), "{}", names[k]);
    }
    // The jackknife runs on it and gives finite, positive errors.
    let j = jackknife(&per, None, &|t: &[f64]| ot.estimate(t)).unwrap();
    assert!(j.stderr.iter().all(|s| s.is_finite() && *s > 0.0));
}

#[test]
fn usf_two_time_at_lag_zero_equals_one_time_and_normalises() {
    let mut r = rng(12);
    let trajs: Vec<_> = (0..5).map(|_| synthetic_trajectory(&mut r, 30, 60, 1.0).0).collect();
    let tt = TwoTime { pairs: vec![0, 3], max_lag: 10, dt: 0.5, density: 0.02 };
    let ot = OneTime;
    let e2 = tt.estimate(&pool(&trajs.iter().map(|t| tt.accumulate(t).unwrap()).collect::<Vec<_>>()).unwrap());
    let e1 = ot.estimate(&pool(&trajs.iter().map(|t| ot.accumulate(t).unwrap()).collect::<Vec<_>>()).unwrap());
    let names = OneTime::names();
    let b22 = e1[names.iter().position(|x| x == "B22_0").unwrap()];
    let b33 = e1[names.iter().position(|x| x == "B33_0").unwrap()];
    let nl = 11;
    assert!((e2[0] / b22 - 1.0).abs() < 1e-10);
    assert!((e2[nl] / b33 - 1.0).abs() < 1e-10);
    assert!((e2[2 * nl] - 1.0).abs() < 1e-12 && (e2[3 * nl] - 1.0).abs() < 1e-12);
    // s grid: l dt v_s n.
    let vs = (2.0 * e1[0]).sqrt();
    assert!((e2[4 * nl + 3] - 3.0 * 0.5 * vs * 0.02).abs() < 1e-12);
    assert_eq!(tt.names().len(), e2.len());
    assert!(tt.check_grid(&[0.0, 0.5, 1.0], 1e-9).is_ok());
    assert!(tt.check_grid(&[0.0, 0.5, 1.1], 1e-9).is_err());
    // the tolerance is a fraction of dt (0.5): 0.1 dt allows 0.04 off the grid, not 0.06
    assert!(tt.check_grid(&[0.0, 0.5, 1.0], 0.0).is_ok(), "an exact grid with no tolerance");
    assert!(tt.check_grid(&[0.0, 0.54, 1.0], 0.1).is_ok());
    assert!(tt.check_grid(&[0.0, 0.56, 1.0], 0.1).is_err());
}

#[test]
// The test checks `is_empty()` against `len() == 0` itself, so the comparison must stay.
#[allow(clippy::len_zero)]
fn pooled_totals_are_the_count_the_sums_and_the_packed_products_by_hand() {
    // k = 3, samples (1, 2, 3) and (4, 5, 6): count, sums of x_a, sums of x_a x_b for a <= b
    let pc = PooledCovariance { k: 3 };
    let t = pc.accumulate(&[[1.0, 2.0, 3.0], [4.0, 5.0, 6.0]]).unwrap();
    assert_eq!(t, [2.0, 5.0, 7.0, 9.0, 17.0, 22.0, 27.0, 29.0, 36.0, 45.0]);
    assert_eq!(pc.len(), t.len(), "1 + k + k(k+1)/2 totals, nothing more");
    assert_eq!(pc.is_empty(), pc.len() == 0);
    let mc = pc.estimate(&t);
    // mean (2.5, 3.5, 4.5); every 1/M covariance entry is (3/2)^2 = 2.25 (the samples differ by 3 in each component)
    assert_eq!(mc.mean, [2.5, 3.5, 4.5]);
    assert!(mc.cov.iter().all(|c| (c - 2.25).abs() < 1e-12), "{:?}", mc.cov);
}

#[test]
// The test checks `is_empty()` against `len() == 0` itself, so the comparison must stay.
#[allow(clippy::len_zero)]
fn lagged_totals_by_hand() {
    // k = 1, lags 0 and 1, series 1, 2, 4: per lag the pair count, the late and early sums, and
    // the sum of late * early products
    let lc = LaggedCovariance { k: 1, max_lag: 1 };
    let t = lc.accumulate(&[[1.0], [2.0], [4.0]]).unwrap();
    assert_eq!(t, [3.0, 7.0, 7.0, 21.0, 2.0, 6.0, 3.0, 10.0]);
    assert_eq!(lc.len(), t.len());
    assert_eq!(lc.is_empty(), lc.len() == 0);
}

#[test]
fn series_diagnostics_by_hand_and_independent_of_the_mean() {
    // autocovariance of 1, 2, 4 (mean 7/3) about its mean, 1/n normalisation
    let g = autocovariance(&[1.0, 2.0, 4.0], 2);
    for (got, want) in g.iter().zip([14.0 / 9.0, -1.0 / 27.0, -20.0 / 27.0]) {
        assert!((got - want).abs() < 1e-14, "{g:?}");
    }
    // both diagnostics see deviations from the mean only: a shift of the series changes neither
    let mut r = rng(21);
    let mut x = vec![0.0; 4000];
    for s in 1..x.len() {
        let e: f64 = StandardNormal.sample(&mut r);
        x[s] = 0.8 * x[s - 1] + e;
    }
    let shifted: Vec<f64> = x.iter().map(|v| v + 100.0).collect();
    let (a, b) = (autocovariance(&x, 20), autocovariance(&shifted, 20));
    assert!(a.iter().zip(&b).all(|(p, q)| (p - q).abs() < 1e-8 * a[0]), "{a:?} vs {b:?}");
    let (ta, tb) = (integrated_autocorrelation_time(&x, 6.0).unwrap(), integrated_autocorrelation_time(&shifted, 6.0).unwrap());
    assert!((ta.tau - tb.tau).abs() < 1e-8 * ta.tau && ta.window == tb.window, "{ta:?} vs {tb:?}");
    // ... nor does a change of units
    let scaled: Vec<f64> = x.iter().map(|v| 3.0 * v).collect();
    let ts = integrated_autocorrelation_time(&scaled, 6.0).unwrap();
    assert!((ta.tau - ts.tau).abs() < 1e-8 * ta.tau && ta.window == ts.window, "{ta:?} vs {ts:?}");
    // a ramp stays correlated over every window up to n/2: refused, not extrapolated
    let ramp: Vec<f64> = (0..8).map(f64::from).collect();
    let err = integrated_autocorrelation_time(&ramp, 6.0).unwrap_err().to_string();
    assert!(err.contains("no window W <= n/2 = 4"), "{err}");
    // by hand: 1 1 -1 -1 1 1 -1 -1 has gamma(0) = 1, gamma(1) = 1/8, so tau(W = 1) = 1.25, and with
    // c = 0.5 the window closes at once (1 >= 0.625); Sokal's error tau sqrt(2 (2W + 1) / n)
    let square: Vec<f64> = [1.0, 1.0, -1.0, -1.0].repeat(2);
    let t = integrated_autocorrelation_time(&square, 0.5).unwrap();
    assert_eq!(t.window, 1);
    assert!((t.tau - 1.25).abs() < 1e-15 && (t.stderr - 1.25 * 0.75f64.sqrt()).abs() < 1e-15, "{t:?}");
    // 8 samples are the fewest it accepts
    let alternating: Vec<f64> = (0..8).map(|s| if s % 2 == 0 { 1.0 } else { -1.0 }).collect();
    assert!(integrated_autocorrelation_time(&alternating, 1.0).is_ok());
    let err = integrated_autocorrelation_time(&alternating[..7], 1.0).unwrap_err().to_string();
    assert!(err.contains("7 samples"), "{err}");
}

#[test]
fn blocking_by_hand_on_eight_samples() {
    // 1 3 2 6 4 4 0 4: mean 3, variance 26/8, lag-1 autocovariance -5/8;
    // level 1 (pair means 2 4 4 2): variance 1, lag-1 autocovariance -1/4; two pairs left: stop
    let b = blocking(&[1.0, 3.0, 2.0, 6.0, 4.0, 4.0, 0.0, 4.0]).unwrap();
    let shape: Vec<(usize, usize)> = b.levels.iter().map(|l| (l.block_size, l.n_blocks)).collect();
    assert_eq!(shape, [(1, 8), (2, 4)]);
    let se = [(3.25f64 / 7.0).sqrt(), (1.0f64 / 3.0).sqrt()];
    for (l, (s, dof)) in b.levels.iter().zip(se.iter().zip([7.0f64, 3.0])) {
        assert!((l.stderr - s).abs() < 1e-14 && (l.stderr_err - s / (2.0 * dof).sqrt()).abs() < 1e-14, "{l:?}");
    }
    // Jonsson's M_0 = 8 (5/8 / 3.25)^2 + 4 (1/4)^2 = 0.546 is far below the chi^2(2) 99 % quantile (9.2)
    assert_eq!(b.chosen, Some(0));
    assert_eq!(b.stderr(), Some(se[0]));
    // a constant series has no error, at level 0; fewer than 8 samples are refused
    let flat = blocking(&[5.0; 8]).unwrap();
    assert_eq!((flat.chosen, flat.stderr()), (Some(0), Some(0.0)));
    assert!(blocking(&[5.0; 7]).unwrap_err().to_string().contains("7 samples"));
}
