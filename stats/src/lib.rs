//! Statistics kernels of the `reduce` stage (issue 4), free of I/O.
//!
//! Design: every estimator is split into a per-trajectory **accumulator**
//! (a fixed-length vector of additive totals, [`Totals`]) and an
//! **estimator** (a function of the pooled totals). Pooling is summation, so
//! the jackknife over independent trajectories ([`jackknife`]) applies to any
//! estimator, however nonlinear: it recomputes everything, e.g. the measured
//! T_s that sets the velocity unit v_s = sqrt(2 T_s), from the totals with
//! one trajectory (or block of trajectories) left out.
//!
//! Fluctuations are deviations from the stationary ENSEMBLE mean (pooled
//! over all trajectories and times), never from a trajectory's own time
//! average, which is biased low by the variance of that average.
//!
//! Modules: [`pooled`] (ensemble means and covariances, lagged covariances),
//! [`jackknife`], [`series`] (single-series diagnostics: autocovariance,
//! integrated autocorrelation time, Flyvbjerg-Petersen blocking) and [`usf`]
//! (the paper's B_ij(0), one-particle moments and B_ij(s)); [`verdict`] scores a comparison
//! with a prediction (significance with the points' covariance, size, and the verdict rule).

pub mod jackknife;
pub mod pooled;
pub mod series;
pub mod usf;
pub mod verdict;

pub use jackknife::{Estimator, JackknifeResult, jackknife};

use thiserror::Error;

/// Additive per-trajectory totals; pooling several trajectories is `+`.
pub type Totals = Vec<f64>;

/// Element-wise sum of per-trajectory totals.
pub fn pool(per_trajectory: &[Totals]) -> Result<Totals, StatsError> {
    let first = per_trajectory.first().ok_or(StatsError::Empty("trajectories"))?;
    let mut out = vec![0.0; first.len()];
    for t in per_trajectory {
        if t.len() != out.len() {
            return Err(StatsError::Shape(format!("totals of length {} and {}", t.len(), out.len())));
        }
        for (o, x) in out.iter_mut().zip(t) {
            *o += x;
        }
    }
    Ok(out)
}

#[derive(Debug, Error, Clone, PartialEq)]
pub enum StatsError {
    #[error("no {0} to average")]
    Empty(&'static str),
    #[error("the jackknife needs at least 2 groups of trajectories, got {0}")]
    TooFewGroups(usize),
    #[error("inconsistent shapes: {0}")]
    Shape(String),
    #[error("samples are not on a uniform time grid: {0}")]
    NonUniformGrid(String),
    #[error("series too short: {0}")]
    TooShort(String),
}
