//! The measured start (`start = "measured"` in runs.toml, issue 25): a short pre-run from the
//! Maxwellian start, cached as a run of its own, measures the steady state's temperature and
//! kinetic pressure tensor, and the run's trajectories start from a Gaussian with those
//! (`sim::start::velocities`). The shear heating -a P_xy then starts at its steady value, so the
//! gas does not first cool below T_s (as it does from a Maxwellian, where P_xy = 0), and the
//! start is off the plateau only by the pre-run's statistical error.

use crate::cache::TrajectoryState;
use crate::simulate::Job;
use sim::{InitialStress, Trajectory};
use thiserror::Error;

/// The version of how a start is measured from a pre-run ([`measured_start`] and the sampling
/// interval set at it), hashed into the run keys of measured starts: bump it when either changes,
/// so that no cached trajectory is taken for one started differently.
pub const MEASURED_START_VERSION: u32 = 1;

#[derive(Debug, Error)]
pub enum PreRunError {
    #[error(
        "the pre-run {key} (start of run `{run}`, alpha = {alpha}) is incomplete: trajectory {index} of {total} is {state}; \
         `simulate` runs it first"
    )]
    Incomplete { key: String, run: String, alpha: f64, index: u64, total: u64, state: &'static str },
    #[error("the pre-run {key}: {message}")]
    Unreadable { key: String, message: String },
    #[error("the pre-run {key} measured no usable steady state (T = {temperature}, P_xy/(nT) = {xy}, P_yy/(nT) = {yy})")]
    Degenerate { key: String, temperature: f64, xy: f64, yy: f64 },
}

/// The steady state a pre-run measured: T (units of T(0)) and the kinetic pressure tensor in
/// units of n T.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeasuredStart {
    pub temperature: f64,
    pub stress: InitialStress,
}

/// The window means over every sample of every trajectory: T = sum V^2 / (2 N S) and
/// P_ij/(nT) = sum V_i V_j / (N S T) over the S samples (m = 1), i.e. ratios of the totals, so
/// that the start's covariance T [2 - yy, xy; xy, yy] has exactly the measured trace. None without
/// samples.
pub fn measured_start(trajectories: &[Trajectory]) -> Option<MeasuredStart> {
    let (mut v2, mut vxvy, mut vy2, mut count) = (0.0, 0.0, 0.0, 0.0);
    for s in trajectories.iter().flat_map(|t| &t.samples) {
        v2 += s.moments.v2;
        vxvy += s.moments.vxvy;
        vy2 += s.moments.vy2;
        count += s.moments.count;
    }
    (count > 0.0).then(|| {
        let t = v2 / (2.0 * count);
        MeasuredStart { temperature: t, stress: InitialStress { xy: vxvy / (count * t), yy: vy2 / (count * t) } }
    })
}

/// Reads the pre-run's trajectories 0..trajectories (each checked: checksum, index and seed) and
/// measures its steady state; every one of them must be cached.
pub fn measure(prerun: &Job, run: &str) -> Result<MeasuredStart, PreRunError> {
    let key = prerun.key.0.clone();
    let mut trajectories = Vec::with_capacity(prerun.trajectories as usize);
    for index in 0..prerun.trajectories {
        let state = match prerun.trajectory_state(index) {
            TrajectoryState::Done => None,
            TrajectoryState::Failed => Some("failed (an engine error; see its marker)"),
            TrajectoryState::Pending => Some("not simulated yet"),
        };
        if let Some(state) = state {
            let (run, alpha, total) = (run.to_string(), prerun.alpha, prerun.trajectories);
            return Err(PreRunError::Incomplete { key, run, alpha, index, total, state });
        }
        let t = crate::simulate::read_cached(prerun, index)
            .map_err(|message| PreRunError::Unreadable { key: key.clone(), message })?;
        trajectories.push(t);
    }
    let m = measured_start(&trajectories);
    match m {
        Some(m) if m.temperature.is_finite() && m.temperature > 0.0 && m.stress.validate().is_ok() => Ok(m),
        _ => {
            let (temperature, xy, yy) = m.map_or((f64::NAN, f64::NAN, f64::NAN), |m| (m.temperature, m.stress.xy, m.stress.yy));
            Err(PreRunError::Degenerate { key, temperature, xy, yy })
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use sim::{Homogeneity, MomentSums, Sample, TrajectoryStats};

    fn trajectory(velocities: &[&[(f64, f64)]]) -> Trajectory {
        let samples = velocities
            .iter()
            .map(|v| Sample {
                time: 0.0,
                collisions: 0,
                moments: MomentSums::from_velocities(v.iter().copied()),
                virial: [0.0; 3],
                homogeneity: Homogeneity::default(),
            })
            .collect();
        Trajectory { samples, stats: TrajectoryStats::default() }
    }

    /// Against the tensor written out by hand: samples {(1, 1), (-1, -1)} and {(2, 0), (0, 0)}
    /// have sum V^2 = 4 + 4, sum VxVy = 2, sum Vy^2 = 2 over 4 particle-samples: T = 8/8 = 1,
    /// xy = 2/4 = 0.5, yy = 2/4 = 0.5; and the trace xx + yy = 2 holds by construction.
    #[test]
    fn the_measured_start_is_the_ratio_of_the_window_totals() {
        let t = trajectory(&[&[(1.0, 1.0), (-1.0, -1.0)], &[(2.0, 0.0), (0.0, 0.0)]]);
        let m = measured_start(std::slice::from_ref(&t)).unwrap();
        assert_eq!(m, MeasuredStart { temperature: 1.0, stress: InitialStress { xy: 0.5, yy: 0.5 } });
        // two copies of a trajectory average to the same state; no samples, no state
        assert_eq!(measured_start(&[t.clone(), t]).unwrap(), m);
        assert_eq!(measured_start(&[]), None);
        assert!(m.stress.validate().is_ok() && InitialStress { xy: 1.0, yy: 1.0 }.validate().is_err());
    }
}
