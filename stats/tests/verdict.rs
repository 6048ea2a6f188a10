//! The verdict statistics on synthetic data with known answers: correlated curves without an
//! offset (p-values uniform), a curve off only at short lags (resolved, although most points are
//! within 3 sigma), a true 1 % offset with tiny errors (resolved and small), pure noise.
//! Rejection rates are compared with their binomial spread over many repeats with fixed seeds.

use rand::SeedableRng;
use rand::rngs::Xoshiro256PlusPlus;
use rand_distr::{Distribution, StandardNormal};
use stats::verdict::{
    Method, P_RESOLVED, Rule, Verdict, hotelling, independent_points, jackknife_covariance, largest_relative, max_curve_points,
    spread_indices,
};
use stats::{jackknife, pool};

fn rng(seed: u64) -> Xoshiro256PlusPlus {
    Xoshiro256PlusPlus::seed_from_u64(seed)
}

fn normal(r: &mut Xoshiro256PlusPlus) -> f64 {
    StandardNormal.sample(r)
}

/// One trajectory's curve over `lags` points: an AR(1) in the lag with correlation `rho` between
/// neighbours (as neighbouring lags of a two-time function are), unit variance, mean zero.
fn correlated_curve(r: &mut Xoshiro256PlusPlus, lags: usize, rho: f64) -> Vec<f64> {
    let k = (1.0 - rho * rho).sqrt();
    let mut x = normal(r);
    (0..lags)
        .map(|_| {
            let out = x;
            x = rho * x + k * normal(r);
            out
        })
        .collect()
}

/// The mean curve of `g` trajectories (the estimator), its jackknife replicates and stderr.
fn mean_with_jackknife(curves: &[Vec<f64>]) -> (Vec<f64>, Vec<Vec<f64>>, Vec<f64>) {
    let g = curves.len() as f64;
    let mut totals: Vec<Vec<f64>> = curves.to_vec();
    for t in &mut totals {
        t.push(1.0); // a count, so that the estimator is the mean
    }
    let est = |t: &[f64]| t[..t.len() - 1].iter().map(|x| x / t[t.len() - 1]).collect::<Vec<_>>();
    let jk = jackknife(&totals, None, &est).unwrap();
    assert_eq!(jk.replicates.len(), g as usize);
    (jk.value, jk.replicates, jk.stderr)
}

/// p-value of a curve: the deviations at `max_curve_points` lags spread over the curve.
fn curve_p(value: &[f64], reps: &[Vec<f64>], truth: &[f64], groups: usize) -> f64 {
    let idx = spread_indices(value.len(), max_curve_points(groups));
    let d: Vec<f64> = idx.iter().map(|&i| value[i] - truth[i]).collect();
    let sub: Vec<Vec<f64>> = reps.iter().map(|r| idx.iter().map(|&i| r[i]).collect()).collect();
    let cov = jackknife_covariance(&sub).unwrap();
    let s = hotelling(&d, &cov, groups).unwrap();
    assert_eq!(s.method, Method::Hotelling { groups });
    s.p_value
}

/// |observed - expected| within 4 binomial standard deviations.
fn assert_rate(hits: usize, repeats: usize, rate: f64, what: &str) {
    let mean = repeats as f64 * rate;
    let sd = (repeats as f64 * rate * (1.0 - rate)).sqrt();
    assert!((hits as f64 - mean).abs() <= 4.0 * sd, "{what}: {hits} of {repeats}, expected {mean:.1} +- {sd:.1}");
}

#[test]
fn jackknife_covariance_of_a_mean_is_the_sample_covariance_over_g() {
    let mut r = rng(7);
    let curves: Vec<Vec<f64>> = (0..12).map(|_| correlated_curve(&mut r, 5, 0.8)).collect();
    let (_, reps, stderr) = mean_with_jackknife(&curves);
    let cov = jackknife_covariance(&reps).unwrap();
    let g = curves.len() as f64;
    let mean: Vec<f64> = (0..5).map(|j| curves.iter().map(|c| c[j]).sum::<f64>() / g).collect();
    for a in 0..5 {
        for b in 0..5 {
            let s: f64 = curves.iter().map(|c| (c[a] - mean[a]) * (c[b] - mean[b])).sum::<f64>() / (g - 1.0);
            assert!((cov[(a, b)] - s / g).abs() < 1e-12, "({a},{b}): {} vs {}", cov[(a, b)], s / g);
        }
        assert!((cov[(a, a)].sqrt() - stderr[a]).abs() < 1e-12, "diagonal = stderr^2");
    }
}

#[test]
fn correlated_curves_without_offset_give_uniform_p_values() {
    // 400 ensembles of 40 trajectories, curves of 60 strongly correlated lags (rho = 0.95).
    let (repeats, groups, lags) = (400, 40, 60);
    let mut r = rng(11);
    let truth = vec![0.0; lags];
    let (mut hotelling_hits, mut naive_hits) = (0, 0);
    for _ in 0..repeats {
        let curves: Vec<Vec<f64>> = (0..groups).map(|_| correlated_curve(&mut r, lags, 0.95)).collect();
        let (v, reps, se) = mean_with_jackknife(&curves);
        if curve_p(&v, &reps, &truth, groups) < 0.05 {
            hotelling_hits += 1;
        }
        // the naive alternative: the same T² against a chi-square law, as if the covariance were known
        let idx = spread_indices(lags, max_curve_points(groups));
        let d: Vec<f64> = idx.iter().map(|&i| v[i]).collect();
        let sub: Vec<Vec<f64>> = reps.iter().map(|x| idx.iter().map(|&i| x[i]).collect()).collect();
        let t2 = hotelling(&d, &jackknife_covariance(&sub).unwrap(), groups).unwrap().chi2;
        let chi = statrs::distribution::ChiSquared::new(idx.len() as f64).unwrap();
        if statrs::distribution::ContinuousCDF::sf(&chi, t2) < 0.05 {
            naive_hits += 1;
        }
        assert!(se.iter().all(|e| *e > 0.0));
    }
    assert_rate(hotelling_hits, repeats, 0.05, "Hotelling rejections at p < 0.05");
    // With g = 40 and p = 10 the estimated covariance inflates T² by about 40 %: the chi-square law
    // rejects far too often, which is why the F law is used.
    assert!(naive_hits as f64 > 2.0 * 0.05 * repeats as f64, "naive chi-square rejected only {naive_hits}");
}

#[test]
fn a_curve_off_at_short_lags_is_resolved_though_most_points_lie_within_three_sigma() {
    // The case of B22(s)/B22(0): the theory misses the curve at short s only.
    let (groups, lags) = (300, 251);
    let mut r = rng(13);
    let curves: Vec<Vec<f64>> = (0..groups).map(|_| correlated_curve(&mut r, lags, 0.98)).collect();
    let (v, reps, se) = mean_with_jackknife(&curves);
    // the "theory": the truth (zero) except a shift of 10 stderr at the first 10 % of the lags
    let theory: Vec<f64> = (0..lags).map(|i| if i < lags / 10 { -10.0 * se[i] } else { 0.0 }).collect();
    let within = (0..lags).filter(|&i| ((v[i] - theory[i]) / se[i]).abs() < 3.0).count();
    assert!(within as f64 >= 0.8 * lags as f64, "the old rule (80 % within 3 sigma) would say agrees: {within}/{lags}");
    let p = curve_p(&v, &reps, &theory, groups);
    assert!(p < 1e-6, "p = {p}");
    // and the same curve against the truth is not resolved
    let p0 = curve_p(&v, &reps, &vec![0.0; lags], groups);
    assert!(p0 > P_RESOLVED, "p0 = {p0}");
}

#[test]
fn a_true_one_percent_offset_with_tiny_errors_is_resolved_and_small() {
    // nine independent runs (alphas), 300 trajectories each, relative error 0.1 %
    let mut r = rng(17);
    let truth: Vec<f64> = (0..9).map(|k| 2.0 + 0.1 * k as f64).collect();
    let mut z = Vec::new();
    let mut d = Vec::new();
    for &m in &truth {
        let samples: Vec<f64> = (0..300).map(|_| m * 1.01 + 0.001 * m * 300f64.sqrt() * normal(&mut r)).collect();
        let mean = samples.iter().sum::<f64>() / 300.0;
        let var = samples.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / 299.0;
        let se = (var / 300.0).sqrt();
        z.push((mean - m) / se);
        d.push(mean - m);
    }
    let s = independent_points(&z, &[300; 9]).unwrap();
    assert!(s.resolved() && s.p_value < 1e-100, "p = {}", s.p_value);
    let (_, size) = largest_relative(&d, &truth).unwrap();
    assert!((size - 0.01).abs() < 0.003, "size {size}");
    assert_eq!(Rule::with_tolerance(0.03).decide(s.p_value, size), Verdict::Close);
    assert_eq!(Rule::with_tolerance(0.005).decide(s.p_value, size), Verdict::Differs);
}

#[test]
fn pure_noise_independent_points_give_uniform_p_values_also_with_few_trajectories() {
    // 9 points, each the mean of 16 trajectories with its estimated stderr: z is t-distributed
    // with 15 degrees of freedom, and the t-to-normal mapping keeps the test exact.
    let (repeats, g) = (2000, 16);
    let mut r = rng(19);
    let (mut hits, mut naive) = (0, 0);
    for _ in 0..repeats {
        let z: Vec<f64> = (0..9)
            .map(|_| {
                let x: Vec<f64> = (0..g).map(|_| normal(&mut r)).collect();
                let m = x.iter().sum::<f64>() / g as f64;
                let v = x.iter().map(|y| (y - m).powi(2)).sum::<f64>() / (g - 1) as f64;
                m / (v / g as f64).sqrt()
            })
            .collect();
        let s = independent_points(&z, &[g; 9]).unwrap();
        if s.p_value < 0.05 {
            hits += 1;
        }
        let chi2: f64 = z.iter().map(|x| x * x).sum();
        if statrs::distribution::ContinuousCDF::sf(&statrs::distribution::ChiSquared::new(9.0).unwrap(), chi2) < 0.05 {
            naive += 1;
        }
    }
    assert_rate(hits, repeats, 0.05, "t-corrected rejections");
    assert!(naive > hits + 30, "sum of raw z² rejects more often: {naive} vs {hits}");
}

#[test]
fn an_unresolved_large_difference_agrees_and_keeps_its_size() {
    // one point 30 % off with a 20 % error bar
    let s = independent_points(&[0.3 / 0.2], &[300]).unwrap();
    assert!(!s.resolved());
    let (_, size) = largest_relative(&[0.3], &[1.0]).unwrap();
    assert_eq!(Rule::with_tolerance(0.03).decide(s.p_value, size), Verdict::Agrees);
    assert!((size - 0.3).abs() < 1e-12);
}

#[test]
fn shapes_and_degenerate_inputs_are_errors() {
    assert!(independent_points(&[], &[]).is_err());
    assert!(independent_points(&[1.0], &[1]).is_err());
    assert!(independent_points(&[f64::NAN], &[10]).is_err());
    let cov = nalgebra::DMatrix::<f64>::identity(3, 3);
    assert!(hotelling(&[1.0, 2.0, 3.0], &cov, 3).is_err(), "needs more groups than points");
    assert!(hotelling(&[1.0, 2.0], &cov, 30).is_err());
    let singular = nalgebra::DMatrix::<f64>::zeros(2, 2);
    assert!(hotelling(&[1.0, 2.0], &singular, 30).is_err());
    assert!(jackknife_covariance(&[vec![1.0]]).is_err());
    let _ = pool(&[vec![1.0]]).unwrap();
}

#[test]
fn independent_points_converts_t_scores_by_their_own_degrees_of_freedom() {
    // one point, z = 2 from g groups: a Student t with g - 1 degrees of freedom, whose tails have
    // closed forms for 1 and 2 (Cauchy: 1/2 - atan(t)/pi; t_2: 1/2 - t/(2 sqrt(t^2 + 2))),
    // turned into the normal deviate with the same tail (typed in from Python's NormalDist)
    for (g, tail, deviate) in
        [(2usize, 0.147_583_617_650_433_26, 1.046_853_317_334_932), (3, 0.091_751_709_536_136_93, 1.330_045_079_213_288_3)]
    {
        let closed = if g == 2 { 0.5 - 2f64.atan() / std::f64::consts::PI } else { 0.5 - 2.0 / (2.0 * 6f64.sqrt()) };
        assert!((closed - tail).abs() < 1e-15);
        let s = independent_points(&[2.0], &[g]).unwrap();
        assert!((s.chi2 - deviate * deviate).abs() < 1e-9, "g = {g}: chi2 {} vs {}", s.chi2, deviate * deviate);
        assert_eq!(s.points, 1);
    }
    assert!(independent_points(&[2.0], &[1]).is_err(), "one group has no error bar");
}

#[test]
fn resolved_means_p_strictly_below_the_threshold() {
    let at = |p_value| stats::verdict::Significance { chi2: 1.0, points: 1, p_value, method: Method::Independent };
    assert!(!at(P_RESOLVED).resolved());
    assert!(at(P_RESOLVED * (1.0 - 1e-12)).resolved());
}

#[test]
fn two_groups_are_enough_for_a_jackknife_covariance_and_a_shape_error_is_an_error() {
    // delete-one means of two samples x1, x2 are x2 and x1: (g - 1)/g sum (theta - mean)^2
    // = (x1 - x2)^2 / 4, the sample variance over g
    let (x1, x2) = (1.5, -0.5);
    let cov = jackknife_covariance(&[vec![x2], vec![x1]]).unwrap();
    assert!((cov[(0, 0)] - (x1 - x2) * (x1 - x2) / 4.0).abs() < 1e-15);
    assert!(jackknife_covariance(&[vec![x1]]).is_err());
    // a covariance that is not p x p is refused whichever side is wrong
    for (r, c) in [(2, 3), (3, 2), (3, 3)] {
        assert!(hotelling(&[1.0, 2.0], &nalgebra::DMatrix::identity(r, c), 10).is_err(), "{r}x{c}");
    }
}

#[test]
fn hotelling_of_one_point_is_the_two_sided_t_test() {
    // p = 1: T^2 = t^2 and F(1, g - 1) = t_{g-1}^2, so p is the two-sided t tail; for g = 3
    // (2 degrees of freedom) it has the closed form 1 - t/sqrt(t^2 + 2)
    let t = 2.0f64;
    let s = hotelling(&[t], &nalgebra::DMatrix::identity(1, 1), 3).unwrap();
    assert!((s.chi2 - t * t).abs() < 1e-15);
    let want = 1.0 - t / (t * t + 2.0).sqrt();
    assert!((s.p_value - want).abs() < 1e-12, "p {} vs {want}", s.p_value);
}
