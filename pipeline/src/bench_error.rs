//! The run-time-against-error benchmark of issue 6: how the jackknife
//! standard error of B_22(0), B_33(0) (eq. `a1a2`) and <c^4> (eq. `momentos`)
//! falls with the CPU time spent, for EDMD and for DSMC of the same system.
//!
//! Design: per (engine, alpha) the longest window is simulated once per
//! trajectory; a shorter window is the prefix of the same trajectory
//! (samples up to that many collisions per particle after the transient),
//! and fewer trajectories are the first ones in index order. The CPU cost of
//! a (trajectories, window) point is the sum over its trajectories of the
//! thread CPU time spent up to the end of its prefix, transient included:
//! the start-up and the transient are part of what a user pays. The points of
//! one (engine, alpha) therefore share data and are correlated; the fitted
//! slope is a description of the measured cost law, not an independent test.
//!
//! CPU clock: the calling thread's own time on the CPU ([`host::cpu_clock`]).
//! A trajectory runs on one rayon worker thread from start to end (the
//! engines do not use rayon), so its clock counts that trajectory only.
//!
//! Values and error bars are independent of the thread count: the seed is a
//! function of (engine, alpha, index) and trajectories are pooled in index
//! order. The CPU seconds are measurements and vary from run to run.

use crate::units::{BOLTZMANN_COLLISIONS_PER_S, packing_fraction, time_from_s};
use host::cpu_clock::{ClockSource, thread_cpu_ns};
use sim::{Engine, RunSpec, SampleEvery, SystemParams};
use stats::usf::{OneTime, SampleMoments};
use std::sync::Mutex;
use theory::{Conditions, Quantity, Route};

/// The paper's system (Section VI).
pub const N_PARTICLES: usize = 2000;
pub const DENSITY: f64 = 0.02;
pub const SHEAR_RATE: f64 = 6.32e-3;
/// Transient in temperature relaxation times 1/lambda_2, as the Maxwellian start needs it (the
/// paper profile's runs, which start from a measured steady state, discard 3).
pub const TRANSIENT_RELAXATION_TIMES: f64 = 5.0;
/// Sampling interval in s, as the alpha scan of `figures/runs.toml`.
pub const SAMPLE_EVERY_S: f64 = 0.5;

/// The benchmarked quantities: (name in `OneTime::names()`, label).
pub const QUANTITIES: [(&str, &str); 3] = [("B22_0", "B22(0)"), ("B33_0", "B33(0)"), ("c4", "<c^4>")];

/// Seed of trajectory `index` of (engine, alpha): a hash, so that neither the
/// order of the runs nor the thread count matters.
pub fn seed_for(engine: Engine, alpha: f64, index: usize) -> u64 {
    let tag = format!("usf-repro/bench-error/v1/{}/{:.6}/{index}", engine_name(engine), alpha);
    let h = blake3::hash(tag.as_bytes());
    u64::from_le_bytes(h.as_bytes()[..8].try_into().expect("blake3 gives 32 bytes"))
}

pub fn engine_name(engine: Engine) -> &'static str {
    match engine {
        Engine::Edmd => "edmd",
        Engine::Dsmc => "dsmc",
    }
}

/// Collision-rate factor relative to the Boltzmann equation: the Enskog chi
/// of MD at n = 0.02, which DSMC is given so that its collision frequency
/// matches MD's (`sim::params::enskog_chi`).
pub fn chi() -> f64 {
    sim::params::enskog_chi(packing_fraction(DENSITY))
}

pub fn conditions() -> Conditions {
    Conditions { density: DENSITY, shear_rate: SHEAR_RATE }
}

/// The spec of one benchmark trajectory, built as `simulate::job_for` builds a Maxwellian start:
/// start at T_s(Boltzmann) / chi^2, transient of 5 relaxation times, samples every 0.5 s at the
/// predicted T_s.
pub fn spec_for(engine: Engine, alpha: f64, window_cpp: f64) -> Result<RunSpec, BenchError> {
    let cond = conditions();
    let t_start = theory::steady_temperature(alpha, &cond)? / (chi() * chi());
    let lambda2 =
        theory::evaluate(Route::Exact, alpha, Quantity::lambda2, None, &cond)?.ok_or(BenchError::NoTheory("lambda2", alpha))?;
    let spec = RunSpec {
        engine,
        system: SystemParams {
            n_particles: N_PARTICLES,
            density: DENSITY,
            alpha,
            shear_rate: SHEAR_RATE,
            initial_temperature: t_start,
            initial_stress: None,
        },
        transient_collisions_per_particle: TRANSIENT_RELAXATION_TIMES / lambda2 * BOLTZMANN_COLLISIONS_PER_S,
        measure_collisions_per_particle: window_cpp,
        sample_every: SampleEvery::Time(time_from_s(SAMPLE_EVERY_S, t_start, DENSITY)),
        collision_rate_factor: match engine {
            Engine::Edmd => 1.0,
            Engine::Dsmc => chi(),
        },
    };
    spec.validate()?;
    Ok(spec)
}

#[derive(Debug, thiserror::Error)]
pub enum BenchError {
    #[error(transparent)]
    Sim(#[from] sim::SimError),
    #[error(transparent)]
    Theory(#[from] theory::TheoryError),
    #[error(transparent)]
    Stats(#[from] stats::StatsError),
    #[error("theory has no {0} at alpha = {1}")]
    NoTheory(&'static str, f64),
    #[error("no thread CPU clock: neither /proc/thread-self/schedstat nor /proc/thread-self/stat is readable")]
    NoClock,
    #[error("window of {0} collisions per particle holds fewer than 2 samples")]
    ShortWindow(f64),
}

/// One simulated trajectory, reduced to what the benchmark needs.
#[derive(Debug, Clone)]
pub struct Measured {
    /// Per sample: collisions per particle since the window opened.
    pub cpp: Vec<f64>,
    pub moments: Vec<SampleMoments>,
    /// Collisions of the transient (where the window opens).
    pub transient_collisions: u64,
    /// (collisions done, thread CPU ns since the start), increasing.
    pub cpu_log: Vec<(u64, u64)>,
    pub total_collisions: u64,
    pub clock: ClockSource,
}

/// Runs one trajectory on the calling thread, logging its CPU clock at every
/// progress report of the engine.
pub fn measure(spec: &RunSpec, seed: u64) -> Result<Measured, BenchError> {
    let (t0, clock) = thread_cpu_ns().ok_or(BenchError::NoClock)?;
    let log = Mutex::new(vec![(0u64, 0u64)]);
    let progress = |c: u64| {
        if let Some((t, _)) = thread_cpu_ns()
            && let Ok(mut l) = log.lock()
        {
            l.push((c, t.saturating_sub(t0)));
        }
    };
    let tr = sim::run_trajectory(spec, seed, &progress)?;
    let (t1, _) = thread_cpu_ns().ok_or(BenchError::NoClock)?;
    let mut cpu_log = log.into_inner().unwrap_or_else(|p| p.into_inner());
    cpu_log.push((tr.stats.collisions, t1.saturating_sub(t0)));
    let half_n = spec.system.n_particles as f64 / 2.0;
    Ok(Measured {
        cpp: tr.samples.iter().map(|s| s.collisions as f64 / half_n).collect(),
        moments: tr.samples.iter().map(|s| SampleMoments(s.moments.to_array())).collect(),
        transient_collisions: (spec.transient_collisions_per_particle * half_n).round() as u64,
        cpu_log,
        total_collisions: tr.stats.collisions,
        clock,
    })
}

impl Measured {
    /// Number of samples within the first `window_cpp` collisions per particle.
    pub fn samples_within(&self, window_cpp: f64) -> usize {
        self.cpp.iter().take_while(|&&c| c <= window_cpp * (1.0 + 1e-9)).count()
    }

    /// CPU seconds spent up to the last sample of the prefix `window_cpp`.
    pub fn cpu_seconds_within(&self, window_cpp: f64, n_particles: usize) -> f64 {
        let k = self.samples_within(window_cpp).max(1);
        let c = self.transient_collisions as f64 + self.cpp[k - 1] * n_particles as f64 / 2.0;
        interpolate_cpu(&self.cpu_log, c) * 1e-9
    }

    pub fn cpu_seconds_total(&self) -> f64 {
        self.cpu_log.last().map_or(0.0, |p| p.1 as f64 * 1e-9)
    }
}

/// CPU ns at `collisions` by linear interpolation in a log of
/// (collisions, ns): the cost per collision is constant between reports.
pub fn interpolate_cpu(log: &[(u64, u64)], collisions: f64) -> f64 {
    let Some(&(c_last, t_last)) = log.last() else { return 0.0 };
    if collisions >= c_last as f64 {
        return t_last as f64;
    }
    for w in log.windows(2) {
        let ((c0, t0), (c1, t1)) = (w[0], w[1]);
        if collisions <= c1 as f64 {
            if c1 == c0 {
                return t1 as f64;
            }
            let f = (collisions - c0 as f64) / (c1 - c0) as f64;
            return t0 as f64 + f.clamp(0.0, 1.0) * (t1 as f64 - t0 as f64);
        }
    }
    t_last as f64
}

/// Jackknife (over trajectories) value and standard error of the benchmarked
/// quantities from the first `trajectories` trajectories and the window prefix.
pub fn estimate(runs: &[Measured], trajectories: usize, window_cpp: f64) -> Result<Vec<(f64, f64)>, BenchError> {
    let names = OneTime::names();
    let mut totals = Vec::with_capacity(trajectories);
    for m in &runs[..trajectories] {
        let k = m.samples_within(window_cpp);
        if k < 2 {
            return Err(BenchError::ShortWindow(window_cpp));
        }
        totals.push(OneTime.accumulate(&m.moments[..k])?);
    }
    let jk = stats::jackknife(&totals, None, &|t: &[f64]| OneTime.estimate(t))?;
    Ok(QUANTITIES
        .iter()
        .map(|(q, _)| {
            let i = names.iter().position(|n| n == q).expect("OneTime estimates B22_0, B33_0 and c4");
            (jk.value[i], jk.stderr[i])
        })
        .collect())
}

/// Least-squares line y = c + slope x with the standard errors of both.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LineFit {
    pub intercept: f64,
    pub slope: f64,
    pub slope_stderr: f64,
    pub intercept_stderr: f64,
    pub points: usize,
}

pub fn fit_line(x: &[f64], y: &[f64]) -> Option<LineFit> {
    let n = x.len();
    if n < 3 || y.len() != n {
        return None;
    }
    let nf = n as f64;
    let mx = x.iter().sum::<f64>() / nf;
    let my = y.iter().sum::<f64>() / nf;
    let sxx: f64 = x.iter().map(|a| (a - mx).powi(2)).sum();
    if sxx <= 0.0 {
        return None;
    }
    let sxy: f64 = x.iter().zip(y).map(|(a, b)| (a - mx) * (b - my)).sum();
    let slope = sxy / sxx;
    let intercept = my - slope * mx;
    let rss: f64 = x.iter().zip(y).map(|(a, b)| (b - intercept - slope * a).powi(2)).sum();
    let s2 = rss / (nf - 2.0);
    Some(LineFit {
        intercept,
        slope,
        slope_stderr: (s2 / sxx).sqrt(),
        intercept_stderr: (s2 * (1.0 / nf + mx * mx / sxx)).sqrt(),
        points: n,
    })
}

/// CPU time at which the fitted log-log line of the absolute error reaches
/// `target_relative` of |value|.
pub fn cpu_for_relative_error(fit: &LineFit, value: f64, target_relative: f64) -> f64 {
    (((target_relative * value.abs()).ln() - fit.intercept) / fit.slope).exp()
}

/// The same from one point, with the law se ~ 1/sqrt(trajectories) at fixed
/// window, which is exact in expectation for independent trajectories.
pub fn cpu_scaled_to(cpu: f64, relative_error: f64, target_relative: f64) -> f64 {
    cpu * (relative_error / target_relative).powi(2)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fit_recovers_a_power_law_and_its_inverse() {
        let x: Vec<f64> = (0..8).map(|i| (1.0 + i as f64).ln()).collect();
        let y: Vec<f64> = x.iter().map(|a| 0.3 - 0.5 * a).collect();
        let f = fit_line(&x, &y).unwrap();
        assert!((f.slope + 0.5).abs() < 1e-12 && (f.intercept - 0.3).abs() < 1e-12, "{f:?}");
        assert!(f.slope_stderr < 1e-12);
        // Inverse: the error at the returned CPU time is the target.
        let cpu = cpu_for_relative_error(&f, 2.0, 0.01);
        assert!(((f.intercept + f.slope * cpu.ln()).exp() / 0.02 - 1.0).abs() < 1e-12);
        // The single-point law agrees with a -1/2 line through that point.
        let p = (3.0f64, (0.3 - 0.5 * 3f64.ln()).exp() / 2.0);
        assert!((cpu_scaled_to(p.0, p.1, 0.01) / cpu - 1.0).abs() < 1e-10);
    }

    #[test]
    fn fit_slope_error_matches_scatter() {
        // Residuals +-d alternating on x = 0..4: slope error from the formula.
        let x = [0.0, 1.0, 2.0, 3.0];
        let y = [0.1, -0.1, 0.1, -0.1];
        let f = fit_line(&x, &y).unwrap();
        assert!((f.slope + 0.04).abs() < 1e-12, "{f:?}");
        let rss: f64 = x.iter().zip(&y).map(|(a, b)| (b - f.intercept - f.slope * a).powi(2)).sum();
        assert!((f.slope_stderr - (rss / 2.0 / 5.0).sqrt()).abs() < 1e-12);
    }

    #[test]
    fn cpu_interpolation_is_linear_in_collisions_and_clamped() {
        let log = [(0, 0), (100, 1000), (100, 1100), (300, 2100)];
        assert_eq!(interpolate_cpu(&log, 50.0), 500.0);
        assert_eq!(interpolate_cpu(&log, 200.0), 1600.0);
        assert_eq!(interpolate_cpu(&log, 1e9), 2100.0);
        assert_eq!(interpolate_cpu(&[], 5.0), 0.0);
    }

    #[test]
    fn seeds_differ_across_engine_alpha_index_and_are_stable() {
        let s = seed_for(Engine::Edmd, 0.9, 0);
        assert_eq!(s, seed_for(Engine::Edmd, 0.9, 0));
        assert_ne!(s, seed_for(Engine::Dsmc, 0.9, 0));
        assert_ne!(s, seed_for(Engine::Edmd, 0.7, 0));
        assert_ne!(s, seed_for(Engine::Edmd, 0.9, 1));
    }
}
