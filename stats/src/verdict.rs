//! Verdicts on a comparison of simulation with a prediction: is the difference *resolved*, and
//! how *large* is it. A reader needs both: a 1 % offset measured with 0.1 % error bars is resolved
//! and small; a 30 % offset measured with 20 % error bars is unresolved and large.
//!
//! A series is a set of simulated points y_k with predictions m_k (the prediction has no error)
//! and deviations d_k = y_k - m_k.
//!
//! - **Significance.** A chi-square of the deviations with their covariance and its p-value, the
//!   probability of a chi-square at least this large if the prediction were right:
//!   - points from *independent* runs (one-time quantities against alpha: every alpha is its own
//!     set of trajectories) have a diagonal covariance. Each z_k = d_k / stderr_k is Student-t
//!     distributed with `groups - 1` degrees of freedom (the stderr is estimated), so it is
//!     mapped to the normal deviate with the same tail probability before it is squared and
//!     summed ([`independent_points`]);
//!   - points of *one curve* (the lags of a two-time function, all from the same trajectories)
//!     are correlated. Their covariance is estimated by the jackknife over trajectories
//!     ([`jackknife_covariance`]) and the statistic is Hotelling's T² = dᵀ C⁻¹ d, whose exact
//!     law for an estimated covariance is (g - p)/(p (g - 1)) T² ~ F(p, g - p) ([`hotelling`]).
//!     A curve of hundreds of lags is scored at `p` lags spread over its range
//!     ([`spread_indices`], at most [`max_curve_points`]), so that g - p stays large.
//! - **Size.** The largest |d_k| / scale_k, with `scale_k` the prediction itself for one-time
//!   quantities and the curve's value at s = 0 for a curve (a relative deviation of a curve that
//!   has decayed to zero would say nothing).
//! - **Verdict** ([`Rule::decide`]): *agrees* if p ≥ [`P_RESOLVED`] (no resolved difference);
//!   *close* if resolved but size ≤ the claim's tolerance; *differs* otherwise.

use crate::StatsError;
use nalgebra::{DMatrix, DVector};
use statrs::distribution::{ChiSquared, ContinuousCDF, FisherSnedecor, Normal, StudentsT};

/// A difference is resolved when its p-value is below this: the two-sided tail of 3 standard
/// deviations of a normal variable.
pub const P_RESOLVED: f64 = 0.0027;

/// The most lags a curve is scored at.
pub const MAX_CURVE_POINTS: usize = 24;

/// The number of lags a curve from `groups` trajectories is scored at: at most a quarter of the
/// groups (the F law's second degrees of freedom, g - p, stay at three quarters of g, so the
/// estimated covariance costs little power), at most [`MAX_CURVE_POINTS`], at least 1.
pub fn max_curve_points(groups: usize) -> usize {
    (groups / 4).clamp(1, MAX_CURVE_POINTS)
}

/// How a chi-square was formed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Method {
    /// Independent points, each a Student-t with `groups - 1` degrees of freedom.
    Independent,
    /// Hotelling's T² of `points` correlated points with the covariance from `groups` jackknife groups.
    Hotelling { groups: usize },
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Significance {
    /// The chi-square (Hotelling's T² for a curve).
    pub chi2: f64,
    /// Number of points in it.
    pub points: usize,
    /// Probability of a statistic at least this large if the prediction were right.
    pub p_value: f64,
    pub method: Method,
}

impl Significance {
    pub fn resolved(&self) -> bool {
        self.p_value < P_RESOLVED
    }
}

/// Normal deviate with the same tail probability as a Student-t value `t` with `dof` degrees of
/// freedom. Tail probabilities below the smallest positive double are clamped there.
pub fn t_to_normal(t: f64, dof: f64) -> f64 {
    if !dof.is_finite() || dof > 1e7 {
        return t;
    }
    let st = StudentsT::new(0.0, 1.0, dof).expect("dof > 0");
    let tail = st.sf(t.abs()).max(f64::MIN_POSITIVE);
    let normal = Normal::standard();
    normal.inverse_cdf(tail).abs() * t.signum()
}

/// Chi-square of independent points: `z[k]` is a deviation over its estimated standard error,
/// from `groups[k]` independent groups (trajectories).
pub fn independent_points(z: &[f64], groups: &[usize]) -> Result<Significance, StatsError> {
    if z.is_empty() {
        return Err(StatsError::Empty("points"));
    }
    if z.len() != groups.len() {
        return Err(StatsError::Shape(format!("{} z-scores and {} group counts", z.len(), groups.len())));
    }
    let mut chi2 = 0.0;
    for (&zk, &g) in z.iter().zip(groups) {
        if g < 2 || !zk.is_finite() {
            return Err(StatsError::Shape(format!("z = {zk} from {g} groups")));
        }
        chi2 += t_to_normal(zk, (g - 1) as f64).powi(2);
    }
    let law = ChiSquared::new(z.len() as f64).expect("k > 0");
    Ok(Significance { chi2, points: z.len(), p_value: law.sf(chi2), method: Method::Independent })
}

/// Covariance of a jackknife estimate from its delete-one (or delete-block) replicates
/// `replicates[group][point]`: (g - 1)/g sum_k (theta_k - mean)(theta_k - mean)ᵀ. For the mean
/// of independent samples it equals the sample covariance over g.
pub fn jackknife_covariance(replicates: &[Vec<f64>]) -> Result<DMatrix<f64>, StatsError> {
    let g = replicates.len();
    if g < 2 {
        return Err(StatsError::TooFewGroups(g));
    }
    let p = replicates[0].len();
    if replicates.iter().any(|r| r.len() != p) {
        return Err(StatsError::Shape("replicates of different lengths".into()));
    }
    let mut mean = DVector::<f64>::zeros(p);
    for r in replicates {
        mean += DVector::from_column_slice(r);
    }
    mean /= g as f64;
    let mut cov = DMatrix::<f64>::zeros(p, p);
    for r in replicates {
        let d = DVector::from_column_slice(r) - &mean;
        cov.ger(1.0, &d, &d, 1.0);
    }
    Ok(cov * ((g as f64 - 1.0) / g as f64))
}

/// Hotelling's T² of the deviations `d` with covariance `cov` estimated from `groups`
/// independent groups, and its p-value from F(p, g - p).
pub fn hotelling(d: &[f64], cov: &DMatrix<f64>, groups: usize) -> Result<Significance, StatsError> {
    let p = d.len();
    if p == 0 {
        return Err(StatsError::Empty("points"));
    }
    if cov.nrows() != p || cov.ncols() != p {
        return Err(StatsError::Shape(format!("{p} deviations and a {}x{} covariance", cov.nrows(), cov.ncols())));
    }
    if groups <= p {
        return Err(StatsError::Shape(format!("{p} points need more than {p} groups, got {groups}")));
    }
    let chol = cov.clone().cholesky().ok_or_else(|| StatsError::Shape("the covariance is not positive definite".into()))?;
    let dv = DVector::from_column_slice(d);
    let t2 = dv.dot(&chol.solve(&dv));
    let (pf, gf) = (p as f64, groups as f64);
    let f = (gf - pf) / (pf * (gf - 1.0)) * t2;
    let law = FisherSnedecor::new(pf, gf - pf).expect("dof > 0");
    Ok(Significance { chi2: t2, points: p, p_value: law.sf(f), method: Method::Hotelling { groups } })
}

/// `k` indices spread evenly over `0..n`, the first and the last included (all of them if k ≥ n).
pub fn spread_indices(n: usize, k: usize) -> Vec<usize> {
    if k >= n {
        return (0..n).collect();
    }
    if k <= 1 {
        return if n == 0 { vec![] } else { vec![0] };
    }
    let mut v: Vec<usize> = (0..k).map(|i| ((i * (n - 1)) as f64 / (k - 1) as f64).round() as usize).collect();
    v.dedup();
    v
}

/// The index and value of the largest |d_k| / |scale_k|.
pub fn largest_relative(d: &[f64], scale: &[f64]) -> Option<(usize, f64)> {
    d.iter().zip(scale).map(|(x, s)| (x / s).abs()).enumerate().filter(|(_, r)| r.is_finite()).max_by(|a, b| a.1.total_cmp(&b.1))
}

/// The three-way verdict.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Verdict {
    /// No resolved difference.
    Agrees,
    /// A resolved difference within the tolerance.
    Close,
    /// A resolved difference larger than the tolerance.
    Differs,
}

impl Verdict {
    pub const ALL: [Verdict; 3] = [Verdict::Agrees, Verdict::Close, Verdict::Differs];

    pub fn name(self) -> &'static str {
        match self {
            Verdict::Agrees => "agrees",
            Verdict::Close => "close",
            Verdict::Differs => "differs",
        }
    }

    pub fn from_name(s: &str) -> Option<Verdict> {
        Verdict::ALL.into_iter().find(|v| v.name() == s)
    }
}

/// The verdict rule: resolution threshold and size tolerance (a fraction, 0.03 = 3 %).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rule {
    pub p_resolved: f64,
    pub tolerance: f64,
}

impl Rule {
    pub fn with_tolerance(tolerance: f64) -> Rule {
        Rule { p_resolved: P_RESOLVED, tolerance }
    }

    pub fn decide(&self, p_value: f64, size: f64) -> Verdict {
        if p_value >= self.p_resolved {
            Verdict::Agrees
        } else if size <= self.tolerance {
            Verdict::Close
        } else {
            Verdict::Differs
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn t_to_normal_limits() {
        // large dof: the identity; small dof: a smaller normal deviate (t tails are heavier)
        assert!((t_to_normal(2.0, 1e9) - 2.0).abs() < 1e-12);
        assert!((t_to_normal(1.959963984540054, 1e6) - 1.959963984540054).abs() < 1e-5);
        let z = t_to_normal(2.131449545559323, 15.0); // the 97.5 % point of t_15
        assert!((z - 1.959963984540054).abs() < 1e-7, "{z}");
        assert!((t_to_normal(-2.131449545559323, 15.0) + 1.959963984540054).abs() < 1e-7);
        assert!(t_to_normal(50.0, 299.0).is_finite());
    }

    #[test]
    fn spread_indices_cover_the_range() {
        assert_eq!(spread_indices(5, 10), vec![0, 1, 2, 3, 4]);
        assert_eq!(spread_indices(251, 3), vec![0, 125, 250]);
        assert_eq!(spread_indices(10, 1), vec![0]);
        assert_eq!(spread_indices(0, 4), Vec::<usize>::new());
        let v = spread_indices(250, 24);
        assert_eq!((v.len(), v[0], v[23]), (24, 0, 249));
    }

    #[test]
    fn rule_is_three_way() {
        let r = Rule::with_tolerance(0.03);
        assert_eq!(r.decide(0.5, 0.3), Verdict::Agrees);
        assert_eq!(r.decide(1e-9, 0.01), Verdict::Close);
        assert_eq!(r.decide(1e-9, 0.05), Verdict::Differs);
        assert_eq!(r.decide(P_RESOLVED, 0.05), Verdict::Agrees);
        for v in Verdict::ALL {
            assert_eq!(Verdict::from_name(v.name()), Some(v));
        }
    }

    #[test]
    fn max_curve_points_bounds() {
        assert_eq!(max_curve_points(16), 4);
        assert_eq!(max_curve_points(300), MAX_CURVE_POINTS);
        assert_eq!(max_curve_points(2), 1);
    }
}
