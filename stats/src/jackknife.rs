//! Delete-one and delete-block jackknife over independent trajectories.

use crate::{StatsError, Totals, pool};

/// Maps pooled totals to estimates. Any `Fn(&[f64]) -> Vec<f64>` is one.
pub trait Estimator {
    fn estimate(&self, totals: &[f64]) -> Vec<f64>;
}

impl<F: Fn(&[f64]) -> Vec<f64>> Estimator for F {
    fn estimate(&self, totals: &[f64]) -> Vec<f64> {
        self(totals)
    }
}

/// Result of [`jackknife`], one entry per estimated quantity.
#[derive(Debug, Clone, PartialEq)]
pub struct JackknifeResult {
    /// Estimate from all trajectories.
    pub value: Vec<f64>,
    /// Jackknife standard error.
    pub stderr: Vec<f64>,
    /// Bias-corrected estimate g theta - (g - 1) mean(theta_(k)); the bias of
    /// ratio estimators is O(1/trajectories).
    pub bias_corrected: Vec<f64>,
    /// Number of groups g actually used.
    pub groups: usize,
    /// The estimates with each group left out in turn, `replicates[group][quantity]`: the
    /// covariance between quantities follows from them ([`crate::verdict::jackknife_covariance`]).
    pub replicates: Vec<Vec<f64>>,
}

/// Jackknife over trajectories: the trajectories (in the given order) are
/// split into `groups` contiguous blocks of nearly equal size (`None`: one
/// per trajectory), each block is deleted in turn and the estimator is
/// recomputed from the remaining pooled totals:
/// `se^2 = (g - 1)/g sum_k (theta_(k) - mean theta_(.))^2`.
pub fn jackknife<E: Estimator + ?Sized>(
    per_trajectory: &[Totals],
    groups: Option<usize>,
    estimator: &E,
) -> Result<JackknifeResult, StatsError> {
    let n = per_trajectory.len();
    let g = groups.unwrap_or(n).min(n);
    if g < 2 {
        return Err(StatsError::TooFewGroups(g));
    }
    let total = pool(per_trajectory)?;
    let value = estimator.estimate(&total);
    let mut leave_out: Vec<Vec<f64>> = Vec::with_capacity(g);
    for k in 0..g {
        let (lo, hi) = (k * n / g, (k + 1) * n / g);
        let block = pool(&per_trajectory[lo..hi])?;
        let rest: Vec<f64> = total.iter().zip(&block).map(|(t, b)| t - b).collect();
        let est = estimator.estimate(&rest);
        if est.len() != value.len() {
            return Err(StatsError::Shape(format!("estimator returned {} and {} values", est.len(), value.len())));
        }
        leave_out.push(est);
    }
    let gf = g as f64;
    let mut stderr = vec![0.0; value.len()];
    let mut bias_corrected = vec![0.0; value.len()];
    for q in 0..value.len() {
        let mean = leave_out.iter().map(|e| e[q]).sum::<f64>() / gf;
        let ss: f64 = leave_out.iter().map(|e| (e[q] - mean).powi(2)).sum();
        stderr[q] = ((gf - 1.0) / gf * ss).sqrt();
        bias_corrected[q] = gf * value[q] - (gf - 1.0) * mean;
    }
    Ok(JackknifeResult { value, stderr, bias_corrected, groups: g, replicates: leave_out })
}
