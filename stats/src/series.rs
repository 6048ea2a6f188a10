//! Diagnostics of ONE correlated series (within-trajectory correlation):
//! autocovariance, integrated autocorrelation time, blocking. Error bars of
//! the paper's quantities come from the jackknife over trajectories; these
//! tell how long the correlations are and cross-check it.

use crate::StatsError;

/// Mean of a series.
pub fn mean(x: &[f64]) -> f64 {
    x.iter().sum::<f64>() / x.len() as f64
}

/// Autocovariance gamma(t) = (1/n) sum_s (x_s - xbar)(x_{s+t} - xbar),
/// t = 0..=max_lag, about the series' own mean (the usual single-series
/// estimator; biased, positive semi-definite).
pub fn autocovariance(x: &[f64], max_lag: usize) -> Vec<f64> {
    let n = x.len();
    let m = mean(x);
    (0..=max_lag.min(n.saturating_sub(1)))
        .map(|t| (0..n - t).map(|s| (x[s] - m) * (x[s + t] - m)).sum::<f64>() / n as f64)
        .collect()
}

/// Integrated autocorrelation time with Sokal's automatic window.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TauInt {
    /// tau = 1 + 2 sum_{t=1}^{W} rho(t), so Var(mean) = tau sigma^2 / n.
    /// For AR(1) with coefficient rho: (1 + rho)/(1 - rho).
    pub tau: f64,
    /// Window W: the smallest with W >= c tau(W).
    pub window: usize,
    /// Sokal's estimate of its standard error, tau sqrt(2 (2W + 1) / n).
    pub stderr: f64,
}

/// Integrated autocorrelation time, window constant `c` (Sokal: 4-6).
pub fn integrated_autocorrelation_time(x: &[f64], c: f64) -> Result<TauInt, StatsError> {
    let n = x.len();
    if n < 8 {
        return Err(StatsError::TooShort(format!("{n} samples for an autocorrelation time")));
    }
    // Lags are computed one at a time until the window closes: O(n W).
    let m = mean(x);
    let d: Vec<f64> = x.iter().map(|v| v - m).collect();
    let gamma = |t: usize| d[..n - t].iter().zip(&d[t..]).map(|(a, b)| a * b).sum::<f64>() / n as f64;
    let g0 = gamma(0);
    if g0 <= 0.0 {
        return Err(StatsError::TooShort("series with zero variance".into()));
    }
    let mut tau = 1.0;
    for w in 1..=n / 2 {
        tau += 2.0 * gamma(w) / g0;
        if w as f64 >= c * tau {
            let stderr = tau * (2.0 * (2 * w + 1) as f64 / n as f64).sqrt();
            return Ok(TauInt { tau, window: w, stderr });
        }
    }
    Err(StatsError::TooShort(format!("no window W <= n/2 = {} satisfies W >= {c} tau (tau = {tau})", n / 2)))
}

/// One level of the Flyvbjerg-Petersen blocking transformation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BlockLevel {
    pub block_size: usize,
    pub n_blocks: usize,
    /// sqrt(var / (n_blocks - 1)) of the block means: the standard error of
    /// the mean if blocks were independent.
    pub stderr: f64,
    /// Its own error, stderr / sqrt(2 (n_blocks - 1)).
    pub stderr_err: f64,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Blocking {
    pub levels: Vec<BlockLevel>,
    /// Level chosen by Jonsson's test (Phys. Rev. E 98, 043304 (2018)):
    /// the first j with M_j = sum_{k>=j} n_k (gamma_k / sigma_k^2)^2 below the
    /// 99% quantile of chi^2 with (number of terms) degrees of freedom, gamma_k the
    /// lag-1 autocovariance of level k; `None` if no level passes.
    pub chosen: Option<usize>,
}

impl Blocking {
    /// Standard error of the mean at the chosen level.
    pub fn stderr(&self) -> Option<f64> {
        self.chosen.map(|j| self.levels[j].stderr)
    }
}

/// Flyvbjerg-Petersen blocking of the mean of a series: repeatedly average
/// neighbours (dropping the last element of odd levels) down to 4 blocks.
pub fn blocking(x: &[f64]) -> Result<Blocking, StatsError> {
    if x.len() < 8 {
        return Err(StatsError::TooShort(format!("{} samples for blocking", x.len())));
    }
    let mut cur = x.to_vec();
    let mut levels = Vec::new();
    let mut m_terms = Vec::new(); // n_k (gamma_k / sigma_k^2)^2
    let mut size = 1;
    while cur.len() >= 4 {
        let n = cur.len();
        let m = mean(&cur);
        let var = cur.iter().map(|v| (v - m).powi(2)).sum::<f64>() / n as f64;
        let g1 = cur.windows(2).map(|w| (w[0] - m) * (w[1] - m)).sum::<f64>() / n as f64;
        let se = (var / (n as f64 - 1.0)).sqrt();
        levels.push(BlockLevel { block_size: size, n_blocks: n, stderr: se, stderr_err: se / (2.0 * (n as f64 - 1.0)).sqrt() });
        m_terms.push(if var > 0.0 { n as f64 * (g1 / var).powi(2) } else { 0.0 });
        cur = cur.chunks_exact(2).map(|p| 0.5 * (p[0] + p[1])).collect();
        size *= 2;
    }
    let d = levels.len();
    let mut chosen = None;
    for j in 0..d {
        let mj: f64 = m_terms[j..].iter().sum();
        if mj < chi2_quantile_99((d - j) as f64) {
            chosen = Some(j);
            break;
        }
    }
    Ok(Blocking { levels, chosen })
}

/// 99% quantile of chi^2 with k degrees of freedom (Wilson-Hilferty; within
/// 1% for k >= 2 and 3% at k = 1).
pub fn chi2_quantile_99(k: f64) -> f64 {
    let z = 2.326_347_874_040_841;
    let h = 2.0 / (9.0 * k);
    k * (1.0 - h + z * h.sqrt()).powi(3)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn chi2_quantiles_against_tables() {
        // chi^2_{0.99} table values for k = 1, 2, 5, 10, 30.
        for &(k, q) in &[(1.0, 6.634897), (2.0, 9.210340), (5.0, 15.086272), (10.0, 23.209251), (30.0, 50.892181)] {
            let rel = (chi2_quantile_99(k) / q - 1.0).abs();
            assert!(rel < if k < 2.0 { 0.03 } else { 0.01 }, "k={k}: {}", chi2_quantile_99(k));
        }
    }

    #[test]
    fn autocovariance_of_a_known_series() {
        let x = [1.0, -1.0, 1.0, -1.0];
        let g = autocovariance(&x, 2);
        assert_eq!(g, vec![1.0, -0.75, 0.5]);
    }
}
