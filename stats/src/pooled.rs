//! Ensemble (pooled) means, covariances and lagged covariances of vector
//! time series, as accumulator -> estimator pairs.
//!
//! Means are pooled over all trajectories and times; deviations are taken
//! from that stationary ensemble mean. Covariances are formed from raw
//! totals (sum x_a x_b - M mu_a mu_b); with the moments of this project
//! (mean^2 / variance ~ N) this keeps ~12 significant digits.

use crate::{StatsError, Totals};

/// Index of the pair (a, b), a <= b, in the packed upper triangle of a k x k matrix.
#[inline]
pub fn packed_index(k: usize, a: usize, b: usize) -> usize {
    let (a, b) = if a <= b { (a, b) } else { (b, a) };
    a * k - a * (a + 1) / 2 + b
}

/// One-time covariance of a k-component series.
/// Totals layout: [M, sum x_a (k), sum x_a x_b (packed upper triangle)].
#[derive(Debug, Clone, Copy)]
pub struct PooledCovariance {
    pub k: usize,
}

/// Pooled means and covariance matrix (1/M normalisation).
#[derive(Debug, Clone, PartialEq)]
pub struct MeanCov {
    pub samples: f64,
    pub mean: Vec<f64>,
    /// Row-major k x k.
    pub cov: Vec<f64>,
}

impl PooledCovariance {
    pub fn len(&self) -> usize {
        1 + self.k + self.k * (self.k + 1) / 2
    }

    pub fn is_empty(&self) -> bool {
        false
    }

    /// Totals of one trajectory (`rows`: its samples, each with k components).
    pub fn accumulate<R: AsRef<[f64]>>(&self, rows: &[R]) -> Result<Totals, StatsError> {
        let k = self.k;
        let mut t = vec![0.0; self.len()];
        for r in rows {
            let x = r.as_ref();
            if x.len() != k {
                return Err(StatsError::Shape(format!("sample with {} components, expected {k}", x.len())));
            }
            t[0] += 1.0;
            for a in 0..k {
                t[1 + a] += x[a];
                for b in a..k {
                    t[1 + k + packed_index(k, a, b)] += x[a] * x[b];
                }
            }
        }
        Ok(t)
    }

    pub fn estimate(&self, t: &[f64]) -> MeanCov {
        let k = self.k;
        let m = t[0];
        let mean: Vec<f64> = (0..k).map(|a| t[1 + a] / m).collect();
        let mut cov = vec![0.0; k * k];
        for a in 0..k {
            for b in 0..k {
                cov[a * k + b] = t[1 + k + packed_index(k, a, b)] / m - mean[a] * mean[b];
            }
        }
        MeanCov { samples: m, mean, cov }
    }
}

/// Two-time covariance C_ab(l) = <dx_a(t + l) dx_b(t)> of a k-component
/// series sampled on a uniform grid, for lags l = 0..=max_lag, averaged over
/// t and trajectories, with dx = x - (pooled ensemble mean).
///
/// Totals layout, per lag l (stride 1 + 2k + k^2):
/// [n(l), head_a(l) = sum_t x_a(t + l) (k), tail_b(l) = sum_t x_b(t) (k),
///  P_ab(l) = sum_t x_a(t + l) x_b(t) (k^2, row-major)], t over 0..n-l.
/// Then sum_t dx_a(t+l) dx_b(t) = P_ab - mu_a tail_b - mu_b head_a + n mu_a mu_b.
#[derive(Debug, Clone, Copy)]
pub struct LaggedCovariance {
    pub k: usize,
    pub max_lag: usize,
}

impl LaggedCovariance {
    fn stride(&self) -> usize {
        1 + 2 * self.k + self.k * self.k
    }

    pub fn len(&self) -> usize {
        (self.max_lag + 1) * self.stride()
    }

    pub fn is_empty(&self) -> bool {
        false
    }

    pub fn accumulate<R: AsRef<[f64]>>(&self, rows: &[R]) -> Result<Totals, StatsError> {
        let (k, st) = (self.k, self.stride());
        let mut t = vec![0.0; self.len()];
        if let Some(r) = rows.iter().find(|r| r.as_ref().len() != k) {
            return Err(StatsError::Shape(format!("sample with {} components, expected {k}", r.as_ref().len())));
        }
        for l in 0..=self.max_lag.min(rows.len().saturating_sub(1)) {
            let base = l * st;
            for s in 0..rows.len() - l {
                let (late, early) = (rows[s + l].as_ref(), rows[s].as_ref());
                t[base] += 1.0;
                for a in 0..k {
                    t[base + 1 + a] += late[a];
                    t[base + 1 + k + a] += early[a];
                    for b in 0..k {
                        t[base + 1 + 2 * k + a * k + b] += late[a] * early[b];
                    }
                }
            }
        }
        Ok(t)
    }

    /// Mean of the series: the pooled lag-0 head sums.
    pub fn mean(&self, t: &[f64]) -> Vec<f64> {
        (0..self.k).map(|a| t[1 + a] / t[0]).collect()
    }

    /// C_ab(l), row-major k x k per lag: `out[l][a * k + b]`. Lags with no
    /// pairs (trajectories shorter than l + 1) give NaN.
    pub fn estimate(&self, t: &[f64]) -> Vec<Vec<f64>> {
        let (k, st) = (self.k, self.stride());
        let mu = self.mean(t);
        (0..=self.max_lag)
            .map(|l| {
                let b0 = l * st;
                let n = t[b0];
                let mut c = vec![f64::NAN; k * k];
                if n > 0.0 {
                    for a in 0..k {
                        for b in 0..k {
                            let p = t[b0 + 1 + 2 * k + a * k + b];
                            let head_a = t[b0 + 1 + a];
                            let tail_b = t[b0 + 1 + k + b];
                            c[a * k + b] = (p - mu[a] * tail_b - mu[b] * head_a + n * mu[a] * mu[b]) / n;
                        }
                    }
                }
                c
            })
            .collect()
    }
}
