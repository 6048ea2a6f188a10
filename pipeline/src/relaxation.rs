//! How a run approaches the steady state from its start (issue 25): the ensemble mean of the
//! kinetic temperature T(t) and shear stress P_xy(t)/(n T) over independent EDMD trajectories,
//! from an isotropic Maxwellian and from the steady state's pressure tensor, both at the
//! temperature `simulate` starts from (T_s of the Boltzmann theory over chi^2).
//!
//! From a Maxwellian, P_xy = 0, so the viscous heating -a P_xy starts at zero while the
//! collisional cooling runs at its steady rate: the gas cools below T_s before it climbs back.
//! Started with the steady P_xy, the heating starts at its steady value.

use crate::units::{enskog_chi, packing_fraction, time_from_s};
use rayon::prelude::*;
use sim::edmd::System;
use sim::{InitialStress, SystemParams};
use theory::{Conditions, Quantity, Route};

/// How the initial velocities are drawn.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Start {
    /// Isotropic at the theory's temperature: the kinetic P_xy is zero.
    Maxwellian,
    /// A Gaussian with the steady kinetic pressure tensor of the theory (route `exact`), at the
    /// theory's temperature.
    Steady,
    /// A Gaussian at `temperature_ratio` times the theory's temperature with the kinetic
    /// pressure tensor `xy`, `yy` (in units of n T): a steady state measured by a pre-run.
    Measured { temperature_ratio: f64, xy: f64, yy: f64 },
}

impl Start {
    pub fn name(self) -> &'static str {
        match self {
            Start::Maxwellian => "maxwellian",
            Start::Steady => "steady",
            Start::Measured { .. } => "measured",
        }
    }
}

/// The system whose approach is measured.
#[derive(Debug, Clone, Copy)]
pub struct Setup {
    pub n_particles: usize,
    pub density: f64,
    pub shear_rate: f64,
    pub alpha: f64,
}

/// The start of a run of `setup`: its temperature, its stress (none for [`Start::Maxwellian`]),
/// and the relaxation time 1/lambda_2 in units of s.
pub fn start_state(setup: &Setup, start: Start) -> Result<(f64, Option<InitialStress>, f64), theory::TheoryError> {
    let cond = Conditions { density: setup.density, shear_rate: setup.shear_rate };
    let chi = enskog_chi(packing_fraction(setup.density));
    let t_start = theory::steady_temperature(setup.alpha, &cond)? / (chi * chi);
    let value = |q| theory::evaluate(Route::Exact, setup.alpha, q, None, &cond).map(|v| v.unwrap_or(f64::NAN));
    let lambda2 = value(Quantity::lambda2)?;
    Ok(match start {
        Start::Maxwellian => (t_start, None, 1.0 / lambda2),
        Start::Steady => {
            (t_start, Some(InitialStress { xy: value(Quantity::Pxy_s)?, yy: value(Quantity::Pyy_s)? }), 1.0 / lambda2)
        }
        Start::Measured { temperature_ratio, xy, yy } => {
            (t_start * temperature_ratio, Some(InitialStress { xy, yy }), 1.0 / lambda2)
        }
    })
}

/// The ensemble's mean and standard error, at each s of the grid, of T/T_start (T_start: the
/// theory's temperature, whatever the start), P_xy/(n T) and P_yy/(n T) (kinetic).
#[derive(Debug, Clone)]
pub struct Approach {
    pub s: Vec<f64>,
    pub temperature: Vec<(f64, f64)>,
    pub shear_stress: Vec<(f64, f64)>,
    pub normal_stress: Vec<(f64, f64)>,
}

/// Runs `trajectories` EDMD trajectories of `setup` from `start` (seeds `seed + i`) to each s of
/// `grid` (units of s at the start temperature) and averages. Independent of the thread count.
pub fn measure(setup: &Setup, start: Start, grid: &[f64], trajectories: u64, seed: u64) -> Result<Approach, String> {
    let (t_start, stress, _) = start_state(setup, start).map_err(|e| e.to_string())?;
    // the theory's temperature, which every start is measured against
    let t_theory = match start {
        Start::Measured { temperature_ratio, .. } => t_start / temperature_ratio,
        _ => t_start,
    };
    let params = SystemParams {
        n_particles: setup.n_particles,
        density: setup.density,
        alpha: setup.alpha,
        shear_rate: setup.shear_rate,
        initial_temperature: t_start,
        initial_stress: stress,
    };
    let runs: Vec<Vec<[f64; 3]>> = (0..trajectories)
        .into_par_iter()
        .map(|i| {
            let mut sys = System::new(&params, seed + i).map_err(|e| e.to_string())?;
            let mut out = Vec::with_capacity(grid.len());
            for &s in grid {
                sys.advance_to(time_from_s(s, t_theory, setup.density)).map_err(|e| e.to_string())?;
                let (mut e2, mut xy, mut yy) = (0.0, 0.0, 0.0);
                for p in sys.current() {
                    e2 += p.vx * p.vx + p.vy * p.vy;
                    xy += p.vx * p.vy;
                    yy += p.vy * p.vy;
                }
                let n = setup.n_particles as f64;
                let t = e2 / (2.0 * n);
                out.push([t / t_theory, xy / (n * t), yy / (n * t)]);
            }
            Ok(out)
        })
        .collect::<Result<_, String>>()?;
    let stat = |k: usize, j: usize| {
        let m = runs.len() as f64;
        let xs: Vec<f64> = runs.iter().map(|r| r[k][j]).collect();
        let mean = xs.iter().sum::<f64>() / m;
        let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (m - 1.0).max(1.0);
        (mean, (var / m).sqrt())
    };
    Ok(Approach {
        s: grid.to_vec(),
        temperature: (0..grid.len()).map(|k| stat(k, 0)).collect(),
        shear_stress: (0..grid.len()).map(|k| stat(k, 1)).collect(),
        normal_stress: (0..grid.len()).map(|k| stat(k, 2)).collect(),
    })
}

/// The amplitude A, and its standard error, of a deviation that decays as A e^{-x} + c (x = s
/// lambda_2, the slowest mode's rate; c absorbs the error of the plateau it is measured from),
/// fitted by weighted least squares to the points (x, deviation, stderr) with x >= `x_min`.
/// None without two such points.
pub fn tail_amplitude(points: &[(f64, f64, f64)], x_min: f64) -> Option<(f64, f64)> {
    // normal equations of the basis (e^{-x}, 1)
    let (mut s11, mut s12, mut s22, mut b1, mut b2) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for &(x, d, e) in points.iter().filter(|p| p.0 >= x_min && p.2 > 0.0) {
        let (f, w) = ((-x).exp(), 1.0 / (e * e));
        s11 += w * f * f;
        s12 += w * f;
        s22 += w;
        b1 += w * f * d;
        b2 += w * d;
    }
    let det = s11 * s22 - s12 * s12;
    (det > 0.0 && det.is_finite()).then(|| ((s22 * b1 - s12 * b2) / det, (s22 / det).sqrt()))
}

/// The bias of the mean over a window from x0 to x0 + w (in relaxation times) of a deviation
/// A e^{-x}: A e^{-x0} (1 - e^{-w}) / w.
pub fn window_bias(a: f64, x0: f64, w: f64) -> f64 {
    a * (-x0).exp() * (1.0 - (-w).exp()) / w
}

/// The shortest transient x0 >= 0 (in relaxation times) after which the window mean of a
/// deviation A e^{-x} is biased by at most `limit`.
pub fn transient_for(a: f64, w: f64, limit: f64) -> f64 {
    let b0 = window_bias(a.abs(), 0.0, w);
    if b0 <= limit { 0.0 } else { (b0 / limit).ln() }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_tail_fit_and_the_transient_it_implies() {
        // exact data: the fit recovers A whatever the weights
        let pts: Vec<(f64, f64, f64)> =
            (0..40).map(|k| (k as f64 * 0.2, 0.03 * (-(k as f64 * 0.2)).exp(), 0.001 + 1e-4 * k as f64)).collect();
        let (a, e) = tail_amplitude(&pts, 1.0).unwrap();
        assert!((a - 0.03).abs() < 1e-12 && e > 0.0, "{a} {e}");
        assert!(tail_amplitude(&pts, 100.0).is_none());
        // a short window measures the deviation at its start; a long one averages it away as 1/w
        assert!((window_bias(0.03, 1.0, 1e-9) - 0.03 * (-1.0f64).exp()).abs() < 1e-9);
        assert!((window_bias(0.03, 0.0, 1e3) - 0.03 / 1e3).abs() < 1e-12);
        // the transient found leaves exactly the allowed bias
        let x0 = transient_for(0.03, 29.0, 1.2e-4);
        assert!(x0 > 0.0 && (window_bias(0.03, x0, 29.0) - 1.2e-4).abs() < 1e-15, "{x0}");
        assert_eq!(transient_for(1e-6, 29.0, 1.2e-4), 0.0, "a start already close enough needs none");
    }

    /// From a Maxwellian the gas first cools (no viscous heating yet); started with the steady
    /// stress it does not, and its P_xy starts at the theory's value.
    #[test]
    fn a_steady_start_removes_the_initial_cooling() {
        let setup = Setup { n_particles: 1000, density: 0.02, shear_rate: 6.32e-3, alpha: 0.7 };
        let (_, stress, relax) = start_state(&setup, Start::Steady).unwrap();
        let grid = [0.0, 0.25 * relax];
        let old = measure(&setup, Start::Maxwellian, &grid, 16, 1).unwrap();
        let new = measure(&setup, Start::Steady, &grid, 16, 1).unwrap();
        assert!((old.temperature[0].0 - 1.0).abs() < 1e-12 && (new.temperature[0].0 - 1.0).abs() < 1e-12);
        assert!(old.shear_stress[0].0.abs() < 0.03, "isotropic start: P_xy about 0, {:?}", old.shear_stress[0]);
        assert!((new.shear_stress[0].0 - stress.unwrap().xy).abs() < 1e-12, "{:?}", new.shear_stress[0]);
        // a quarter of a relaxation time in: the Maxwellian start has cooled, the steady one not
        let ((a, ea), (b, eb)) = (old.temperature[1], new.temperature[1]);
        let z = (b - a) / (ea * ea + eb * eb).sqrt();
        assert!(a < 0.95 && (b - 1.0).abs() < 0.03 && z > 5.0, "T/T_start: Maxwellian {a} +- {ea}, steady {b} +- {eb}");
    }
}
