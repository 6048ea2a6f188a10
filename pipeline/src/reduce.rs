//! The `reduce` stage: from the cached trajectories of each (run, alpha) to
//! the tidy table `source,alpha,quantity,s,value,stderr,n_traj`.
//!
//! The statistics are the `stats` crate's ([`stats::usf`] for the paper's
//! estimators, [`stats::jackknife`] over independent trajectories for the
//! errors); this module selects trajectories, runs the checks and lays out
//! the rows.
//!
//! - Unstable trajectories (see [`checks::unstable`]) and trajectories the
//!   engine rejected are excluded; both counts are written as rows
//!   `n_unstable` and `n_failed` next to the numbers.
//! - Shards need no merging step: every shard writes into the same
//!   content-addressed directory, and reduce reads trajectories
//!   0..trajectories from it, refusing (unless `allow_partial`) if any is
//!   missing.
//! - Time axis: `s` is the paper's s = t v_s n sigma with the measured v_s
//!   (`TimeAxis::Boltzmann`), or chi times that (`TimeAxis::Enskog`,
//!   collision-counted), see [`crate::config::TimeAxis`].

pub mod checks;
pub mod measured;

use crate::cache::{TrajectoryState, trajectory_path, trajectory_seed, velocities_path};
use crate::config::{ReducedSpec, RunDef, TimeAxis};
use crate::quantity::{N_UNSTABLE, ReducedQuantity};
use crate::simulate::{Job, rate_enhancement};
use crate::table::{ReducedRow, ReplicateRow, TableError};
use crate::trajectory_io::{Checked, TrajectoryId, read_trajectory, read_velocities};
use rayon::prelude::*;
use serde::Serialize;
use sim::SampleEvery;
use stats::usf::{B_PAIRS, OneTime, SampleMoments, TwoTime};
use std::path::PathBuf;
use thiserror::Error;

/// Row with the number of trajectories the engine rejected.
pub const N_FAILED: &str = "n_failed";

#[derive(Debug, Error)]
pub enum ReduceError {
    #[error(
        "run `{run}`, alpha = {alpha}: {missing} of {planned} trajectories missing in {dir} \
         (run `simulate` for every shard, or pass --allow-partial)"
    )]
    Missing { run: String, alpha: f64, missing: u64, planned: u64, dir: PathBuf },
    #[error(
        "run `{run}`, alpha = {alpha}: only {usable} usable trajectories (need >= 2 for error bars); \
         excluded as unstable (mode mean / ensemble median): {unstable}"
    )]
    TooFew { run: String, alpha: f64, usable: usize, unstable: String },
    #[error("run `{run}`, alpha = {alpha}, trajectory {index}: {source}")]
    Stats {
        run: String,
        alpha: f64,
        index: u64,
        #[source]
        source: stats::StatsError,
    },
    #[error("run `{run}`, alpha = {alpha}: jackknife: {source}")]
    Jackknife {
        run: String,
        alpha: f64,
        #[source]
        source: stats::StatsError,
    },
    #[error(
        "run `{run}`, alpha = {alpha}: trajectory {index} has {samples} samples, fewer than the {needed} the longest lag needs"
    )]
    TooShort { run: String, alpha: f64, index: u64, samples: usize, needed: usize },
    #[error(
        "run `{run}`, alpha = {alpha}: the measured route has no solution for {quantity} (in the estimate or a jackknife \
         replicate): the measured steady state is outside the Grad model's range"
    )]
    Measured { run: String, alpha: f64, quantity: String },
    // the causes are part of the message (not `#[source]`), so that it is printed once
    #[error("run `{run}`, alpha = {alpha}: {error} (a deleted manifest is rewritten by rerunning `simulate`)")]
    Manifest { run: String, alpha: f64, error: crate::cache::CacheError },
    #[error("{error}; delete the file and rerun `simulate`")]
    Unreadable { error: TableError },
    #[error(
        "{path}: holds trajectory {} (seed {}), but this file is trajectory {} (seed {}) of its run: a foreign or misplaced \
         file; delete it and rerun `simulate`",
        found.index, found.seed, want.index, want.seed
    )]
    Foreign { path: PathBuf, found: TrajectoryId, want: TrajectoryId },
    #[error(transparent)]
    Table(#[from] TableError),
}

/// Stationarity of the measurement window: relative temperature drift
/// between its first and second halves, pooled over trajectories.
#[derive(Debug, Clone, Serialize)]
pub struct TransientCheck {
    /// (T_first - T_second) / T_s.
    pub relative_drift: f64,
    pub stderr: f64,
    /// drift / stderr; |z| > 3 means the window is not stationary.
    pub z: f64,
    pub ok: bool,
    /// Discarded transient, units of s and of 1/lambda_2.
    pub transient_s: f64,
    pub transient_relaxation_times: f64,
    /// Start temperature (the theory's, or the pre-run's for a measured start) over the
    /// measured T_s, minus one.
    pub start_mismatch: f64,
    /// What is left of that mismatch after the transient if it relaxes with
    /// lambda_2: start_mismatch * exp(-transient_relaxation_times).
    pub expected_residual: f64,
}

/// An excluded trajectory.
#[derive(Debug, Clone, Serialize)]
pub struct Excluded {
    pub index: u64,
    pub mode: String,
    /// Window mean of the mode over the ensemble median.
    pub ratio: f64,
}

/// The window drifts of several jobs taken together: if every transient was long enough, each z
/// is a standard normal deviate (Student's t over its trajectories), so their mean is 0 within
/// 1/sqrt(jobs) and their chi-square follows the law of `jobs` degrees of freedom.
#[derive(Debug, Clone, PartialEq)]
pub struct DriftSummary {
    pub jobs: usize,
    pub mean_z: f64,
    /// Jobs whose first half is colder than the second (z < 0).
    pub negative: usize,
    pub significance: stats::verdict::Significance,
}

/// [`DriftSummary`] of jobs given as (drift z, trajectories used); an error without a job or
/// with a job of fewer than 2 trajectories.
pub fn drift_summary(jobs: &[(f64, usize)]) -> Result<DriftSummary, stats::StatsError> {
    let (z, groups): (Vec<f64>, Vec<usize>) = jobs.iter().copied().unzip();
    let significance = stats::verdict::independent_points(&z, &groups)?;
    Ok(DriftSummary {
        jobs: z.len(),
        mean_z: z.iter().sum::<f64>() / z.len() as f64,
        negative: z.iter().filter(|&&x| x < 0.0).count(),
        significance,
    })
}

/// Everything reduced from one (run, alpha).
#[derive(Debug, Clone, Serialize)]
pub struct JobReduction {
    pub run: String,
    pub source: String,
    pub alpha: f64,
    pub key: String,
    pub planned: u64,
    pub present: u64,
    pub failed: u64,
    pub unstable: Vec<Excluded>,
    pub used: u64,
    /// Trajectories read without a checksum to verify (written before files carried one).
    pub unverified: u64,
    pub homogeneity_threshold: f64,
    /// Ensemble median of each mode's window mean over its ideal-gas value
    /// (density x, density y, velocity profile): the enhancement common to
    /// all trajectories, which the outlier test does not see.
    pub median_over_ideal: [f64; 3],
    /// (name, value, stderr) of the one-time quantities (stats' names).
    #[serde(skip)]
    pub one_time: Vec<(String, f64, f64)>,
    /// Two-time results: (name, lag, value, stderr), and the lag grid in s
    /// (Boltzmann axis).
    #[serde(skip)]
    pub two_time: Vec<(String, usize, f64, f64)>,
    #[serde(skip)]
    pub s_grid: Vec<f64>,
    /// Jackknife replicates of `two_time`: `two_time_replicates[group][row]`, the estimate with
    /// usable trajectory `group` left out.
    #[serde(skip)]
    pub two_time_replicates: Vec<Vec<f64>>,
    /// The `measured` theory route from the final velocities (runs with `final_velocities`):
    /// (name, value, stderr), names [`measured::NAMES`].
    #[serde(skip)]
    pub measured: Vec<(String, f64, f64)>,
    /// Collision-rate enhancement chi (Enskog axis = chi * s).
    pub chi: f64,
    pub transient: TransientCheck,
}

/// What one usable trajectory contributes.
struct Contribution {
    index: u64,
    one: Vec<f64>,
    two: Option<Vec<f64>>,
    halves: Vec<f64>,
    modes: [f64; 3],
    /// [`measured::snapshot_totals`] of the final velocities.
    snapshot: Option<Vec<f64>>,
    checked: Checked,
}

/// Reduces one (run, alpha). Trajectories are read in parallel but pooled
/// in index order, so the result does not depend on the thread count.
pub fn reduce_job(job: &Job, run: &RunDef, threshold: f64, allow_partial: bool) -> Result<JobReduction, ReduceError> {
    let (name, alpha) = (run.name.clone(), job.alpha);
    let mut done = Vec::new();
    let mut failed = 0;
    let mut missing = 0;
    for i in 0..job.trajectories {
        match job.trajectory_state(i) {
            TrajectoryState::Done => done.push(i),
            TrajectoryState::Failed => failed += 1,
            TrajectoryState::Pending => missing += 1,
        }
    }
    if missing > 0 && !allow_partial {
        return Err(ReduceError::Missing { run: name, alpha, missing, planned: job.trajectories, dir: job.dir.clone() });
    }
    // the directory's manifest must describe this run (an edited or deleted one is not trusted)
    if !done.is_empty() {
        crate::cache::check_manifest(&job.dir, &job.manifest).map_err(|error| ReduceError::Manifest {
            run: name.clone(),
            alpha,
            error,
        })?;
    }
    let dt = match job.spec.sample_every {
        SampleEvery::Time(dt) => dt,
        SampleEvery::CollisionsPerParticle(_) => unreachable!("simulate samples on a time grid"),
    };
    let two = run.max_lag_s.map(|lag| TwoTime {
        pairs: vec![0, 3], // B22, B33
        max_lag: (lag / run.sample_every_s).round() as usize,
        dt,
        density: run.density,
    });
    let n_particles = run.n_particles;
    let contributions: Vec<Contribution> = done
        .par_iter()
        .map(|&index| -> Result<Contribution, ReduceError> {
            let path = trajectory_path(&job.dir, index);
            let (tr, id, checked) = read_trajectory(&path).map_err(|error| ReduceError::Unreadable { error })?;
            let want = TrajectoryId { index, seed: trajectory_seed(job.base_seed, alpha, index) };
            if id != want {
                return Err(ReduceError::Foreign { path, found: id, want });
            }
            let serr = |source| ReduceError::Stats { run: run.name.clone(), alpha, index, source };
            let moments: Vec<SampleMoments> = tr.samples.iter().map(|s| SampleMoments(s.moments.to_array())).collect();
            let mut one = OneTime.accumulate(&moments).map_err(serr)?;
            // collisions per particle in the window, and its duration: the collision rate
            let (first, last) = (tr.samples.first(), tr.samples.last());
            let (cpp, duration) = match (first, last) {
                (Some(a), Some(b)) => (2.0 * (b.collisions - a.collisions) as f64 / n_particles as f64, b.time - a.time),
                _ => (0.0, 0.0),
            };
            one.extend([cpp, duration]);
            let two = match &two {
                Some(tt) => {
                    if tr.samples.len() < 2 * (tt.max_lag + 1) {
                        return Err(ReduceError::TooShort {
                            run: run.name.clone(),
                            alpha,
                            index,
                            samples: tr.samples.len(),
                            needed: 2 * (tt.max_lag + 1),
                        });
                    }
                    let times: Vec<f64> = tr.samples.iter().map(|s| s.time).collect();
                    tt.check_grid(&times, 1e-6).map_err(serr)?;
                    Some(tt.accumulate(&moments).map_err(serr)?)
                }
                None => None,
            };
            let snapshot = if job.final_velocities {
                let id = TrajectoryId { index, seed: trajectory_seed(job.base_seed, alpha, index) };
                let v = read_velocities(&velocities_path(&job.dir, index), id)?;
                Some(measured::snapshot_totals(&v, alpha))
            } else {
                None
            };
            Ok(Contribution {
                index,
                one,
                two,
                halves: checks::half_window_totals(&tr.samples),
                modes: checks::mode_means(&tr.samples),
                snapshot,
                checked,
            })
        })
        .collect::<Result<_, _>>()?;

    let modes: Vec<[f64; 3]> = contributions.iter().map(|c| c.modes).collect();
    let flags = checks::unstable(&modes, threshold);
    let unstable: Vec<Excluded> = contributions
        .iter()
        .zip(&flags)
        .filter_map(|(c, f)| f.map(|(mode, ratio)| Excluded { index: c.index, mode: mode.to_string(), ratio }))
        .collect();
    let usable: Vec<&Contribution> = contributions.iter().zip(&flags).filter(|(_, f)| f.is_none()).map(|(c, _)| c).collect();
    let ideal = checks::ideal_mode_means(n_particles);
    let med = checks::ensemble_medians(&modes);
    let median_over_ideal: [f64; 3] = std::array::from_fn(|k| med[k] / ideal[k]);
    if usable.len() < 2 {
        let unstable = unstable
            .iter()
            .map(|u| format!("#{} ({} = {:.1} x median)", u.index, u.mode, u.ratio))
            .collect::<Vec<_>>()
            .join(", ");
        return Err(ReduceError::TooFew { run: name, alpha, usable: usable.len(), unstable });
    }
    let jerr = |source| ReduceError::Jackknife { run: run.name.clone(), alpha, source };

    // One-time: stats' estimates, v_s = sqrt(2 T_s), and the collision rate per particle per unit
    // of s = t v_s n sigma (sigma = 1), jackknifed as such.
    // The correlation parts C_ij = B_ij(0) - <b_i b_j|chi> (eq. defB) are jackknifed as such,
    // so their errors include the covariance of the two terms.
    let one_totals: Vec<Vec<f64>> = usable.iter().map(|c| c.one.clone()).collect();
    let density = run.density;
    let mut names = OneTime::names();
    let at = |n: &str| names.iter().position(|x| x == n).expect("OneTime names");
    let c_parts: Vec<(usize, usize)> = crate::quantity::CORRELATION_PARTS.iter().map(|(_, b, m)| (at(b), at(m))).collect();
    let one_est = |t: &[f64]| {
        let (moments, window) = t.split_at(t.len() - 2);
        let mut e = OneTime.estimate(moments);
        let v_s = (2.0 * e[0]).sqrt();
        let parts: Vec<f64> = c_parts.iter().map(|&(b, m)| e[b] - e[m]).collect();
        e.push(v_s);
        e.push(window[0] / (window[1] * v_s * density));
        e.extend(parts);
        e
    };
    let jk = stats::jackknife(&one_totals, None, &one_est).map_err(jerr)?;
    names.push("v_s".to_string());
    names.push(crate::quantity::COLLISION_RATE.to_string());
    names.extend(crate::quantity::CORRELATION_PARTS.iter().map(|c| c.0.to_string()));
    let one_time: Vec<(String, f64, f64)> =
        names.into_iter().zip(jk.value.iter().zip(&jk.stderr)).map(|(n, (&v, &e))| (n, v, e)).collect();
    let t_s = jk.value[0];

    let (two_time, s_grid, two_time_replicates) = match &two {
        Some(tt) => {
            let totals: Vec<Vec<f64>> = usable.iter().map(|c| c.two.clone().expect("two-time run")).collect();
            let est = |t: &[f64]| tt.estimate(t);
            let jk = stats::jackknife(&totals, None, &est).map_err(jerr)?;
            let names = tt.names();
            let is_row: Vec<bool> = names.iter().map(|(n, _)| n != "s").collect();
            let mut rows = Vec::new();
            let mut s = Vec::new();
            for ((n, l), (&v, &e)) in names.into_iter().zip(jk.value.iter().zip(&jk.stderr)) {
                if n == "s" {
                    s.push(v);
                } else {
                    rows.push((n, l, v, e));
                }
            }
            let reps = jk
                .replicates
                .iter()
                .map(|r| r.iter().zip(&is_row).filter(|(_, keep)| **keep).map(|(v, _)| *v).collect())
                .collect();
            (rows, s, reps)
        }
        None => (Vec::new(), Vec::new(), Vec::new()),
    };

    let measured = if job.final_velocities {
        let totals: Vec<Vec<f64>> = usable.iter().map(|c| c.snapshot.clone().expect("final velocities read")).collect();
        let n = run.n_particles as f64;
        let shear_per_density = run.shear_rate / (run.density * (n - 1.0) / n);
        let jk = stats::jackknife(&totals, None, &|t: &[f64]| measured::estimate(alpha, t, shear_per_density)).map_err(jerr)?;
        let out: Vec<(String, f64, f64)> =
            measured::NAMES.iter().zip(jk.value.iter().zip(&jk.stderr)).map(|(n, (&v, &e))| (n.to_string(), v, e)).collect();
        // a failed solve (in the estimate or in a jackknife replicate) would drop an alpha silently
        if let Some(bad) = out.iter().find(|x| !(x.1.is_finite() && x.2.is_finite())) {
            return Err(ReduceError::Measured { run: name, alpha, quantity: bad.0.clone() });
        }
        out
    } else {
        Vec::new()
    };

    let halves: Vec<Vec<f64>> = usable.iter().map(|c| c.halves.clone()).collect();
    let drift = stats::jackknife(&halves, None, &|t: &[f64]| vec![checks::relative_drift(t)]).map_err(jerr)?;
    let (d, e) = (drift.value[0], drift.stderr[0]);
    let z = if e > 0.0 { d / e } else { 0.0 };
    let start_mismatch = job.spec.system.initial_temperature / t_s - 1.0;
    let transient = TransientCheck {
        relative_drift: d,
        stderr: e,
        z,
        ok: z.abs() <= 3.0,
        transient_s: job.manifest.info.transient_s,
        transient_relaxation_times: run.transient_relaxation_times,
        start_mismatch,
        expected_residual: start_mismatch * (-run.transient_relaxation_times).exp(),
    };

    Ok(JobReduction {
        run: name,
        source: run.source.clone(),
        alpha,
        key: job.key.0.clone(),
        planned: job.trajectories,
        present: done.len() as u64,
        failed,
        unstable,
        used: usable.len() as u64,
        unverified: contributions.iter().filter(|c| c.checked == Checked::Legacy).count() as u64,
        homogeneity_threshold: threshold,
        median_over_ideal,
        one_time,
        two_time,
        s_grid,
        two_time_replicates,
        measured,
        chi: rate_enhancement(run),
        transient,
    })
}

/// Rows of a figure's reduced table from one job's reduction.
pub fn rows_for(spec: &ReducedSpec, r: &JobReduction) -> Vec<ReducedRow> {
    let n_traj = r.used as i64;
    let row = |quantity: &str, s: Option<f64>, value: f64, stderr: Option<f64>, n_traj: i64| ReducedRow {
        source: r.source.clone(),
        alpha: r.alpha,
        quantity: quantity.to_string(),
        s,
        value,
        stderr,
        n_traj,
    };
    let one = |name: &str| r.one_time.iter().find(|x| x.0 == name).map(|x| (x.1, x.2));
    let mut rows = Vec::new();
    if !r.measured.is_empty() {
        // a snapshot run contributes the `measured` route only: B_ij(0) where asked, and C_ij
        let measured = |name: &str| r.measured.iter().find(|x| x.0 == name).map(|x| (x.1, x.2));
        for name in spec.quantities.iter().filter(|q| matches!(q, ReducedQuantity::B0(..))).map(|q| q.name()) {
            let (v, e) = measured(name).expect("measured::NAMES has every B_ij(0)");
            rows.push(row(name, None, v, Some(e), n_traj));
        }
        for name in crate::quantity::CORRELATION_PARTS
            .iter()
            .map(|c| c.0)
            .chain(measured::NAMES[measured::ROUTE_OUTPUTS..].iter().copied())
        {
            let (v, e) = measured(name).expect("measured::NAMES has every C_ij and diagnostic");
            rows.push(row(name, None, v, Some(e), n_traj));
        }
        rows.push(row(N_UNSTABLE, None, r.unstable.len() as f64, None, (r.present) as i64));
        rows.push(row(N_FAILED, None, r.failed as f64, None, r.planned as i64));
        return rows;
    }
    let always = ["T_s", "v_s", "Pxy_s", "Pyy_s", crate::quantity::COLLISION_RATE];
    for name in always.into_iter().chain(crate::quantity::CORRELATION_PARTS.iter().map(|c| c.0)) {
        if let Some((v, e)) = one(name) {
            rows.push(row(name, None, v, Some(e), n_traj));
        }
    }
    for &q in &spec.quantities {
        match q {
            ReducedQuantity::Ts | ReducedQuantity::Vs => {}
            ReducedQuantity::B0(..) | ReducedQuantity::Moment(_) => {
                let (v, e) = one(q.name()).expect("stats::usf::OneTime estimates every one-time quantity");
                rows.push(row(q.name(), None, v, Some(e), n_traj));
            }
            ReducedQuantity::Bs(_) | ReducedQuantity::BsNorm(_) => {
                let scale = time_scale(spec, r);
                for (n, l, v, e) in r.two_time.iter().filter(|x| x.0 == q.name()) {
                    rows.push(row(n, Some(r.s_grid[*l] * scale), *v, Some(*e), n_traj));
                }
            }
        }
    }
    rows.push(row(N_UNSTABLE, None, r.unstable.len() as f64, None, (r.present) as i64));
    rows.push(row(N_FAILED, None, r.failed as f64, None, r.planned as i64));
    rows
}

fn time_scale(spec: &ReducedSpec, r: &JobReduction) -> f64 {
    match spec.time_axis {
        TimeAxis::Boltzmann => 1.0,
        TimeAxis::Enskog => r.chi,
    }
}

/// The jackknife replicates of the two-time rows that [`rows_for`] writes for `spec`, on the same
/// time axis; group k is the k-th usable trajectory.
pub fn replicate_rows_for(spec: &ReducedSpec, r: &JobReduction) -> Vec<ReplicateRow> {
    let scale = time_scale(spec, r);
    let mut out = Vec::new();
    for q in spec.quantities.iter().filter(|q| q.is_two_time()) {
        for (row, (n, l, _, _)) in r.two_time.iter().enumerate().filter(|(_, x)| x.0 == q.name()) {
            for (g, rep) in r.two_time_replicates.iter().enumerate() {
                out.push(ReplicateRow {
                    source: r.source.clone(),
                    alpha: r.alpha,
                    quantity: n.clone(),
                    s: r.s_grid[*l] * scale,
                    group: g as i64,
                    value: rep[row],
                });
            }
        }
    }
    out
}

/// The B pairs stats computes, by paper name (for consistency tests).
pub fn stats_pair_names() -> Vec<&'static str> {
    B_PAIRS.iter().map(|p| p.2).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Against numbers worked by hand: z = (+1, -1, +2, 0) with many trajectories each gives a
    /// mean of 0.5, one negative, and chi^2 = 1 + 1 + 4 + 0 = 6 on 4, whose survival function is
    /// e^{-3} (1 + 3) = 0.19915 (chi^2 with 4 degrees of freedom: e^{-x/2} (1 + x/2)).
    #[test]
    fn the_drift_summary_of_stationary_looking_jobs() {
        let d = drift_summary(&[(1.0, 100_000), (-1.0, 100_000), (2.0, 100_000), (0.0, 100_000)]).unwrap();
        assert_eq!((d.jobs, d.mean_z, d.negative), (4, 0.5, 1));
        assert!((d.significance.chi2 - 6.0).abs() < 1e-3, "{}", d.significance.chi2);
        assert!((d.significance.p_value - 4.0 * (-3f64).exp()).abs() < 1e-3, "{}", d.significance.p_value);
        assert!(drift_summary(&[]).is_err() && drift_summary(&[(1.0, 1)]).is_err());
    }
}
