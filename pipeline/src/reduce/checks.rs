//! Per-trajectory checks: homogeneity (is the trajectory still a uniform
//! shear flow?) and the transient (is the measurement window stationary?).

use sim::Sample;

/// Ideal-gas expectation of the window-mean of each homogeneity mode for N
/// particles. For uncorrelated positions sum_k exp(i k x_k) is a sum of N
/// random unit phasors, so |(1/N) sum| is Rayleigh distributed with mean
/// sqrt(pi / (4 N)); likewise (2/N)|sum_k V_x,k exp(i k y_k)| / sqrt(T) has
/// mean 2 sqrt(pi T_x / (4 N T)) ~ sqrt(pi / N) (T_x ~ T; the USF
/// anisotropy T_x / T - 1 = O(eps^2) is absorbed by the threshold).
/// At n = 0.02 the structure factor is 1 to within a few percent.
pub fn ideal_mode_means(n_particles: usize) -> [f64; 3] {
    let n = n_particles as f64;
    let d = (std::f64::consts::PI / (4.0 * n)).sqrt();
    [d, d, (std::f64::consts::PI / n).sqrt()]
}

pub const MODE_NAMES: [&str; 3] = ["density_mode_x", "density_mode_y", "velocity_profile_mode"];

/// Window means of the three homogeneity modes.
pub fn mode_means(samples: &[Sample]) -> [f64; 3] {
    let n = samples.len().max(1) as f64;
    let mut m = [0.0; 3];
    for s in samples {
        m[0] += s.homogeneity.density_mode_x;
        m[1] += s.homogeneity.density_mode_y;
        m[2] += s.homogeneity.velocity_profile_mode;
    }
    m.map(|x| x / n)
}

/// Flags unstable trajectories of one (run, alpha) ensemble: clustering or
/// shear banding, after which a trajectory no longer samples the
/// homogeneous USF the theory describes.
///
/// The level of these modes is not a fixed multiple of its ideal-gas value:
/// long-wavelength fluctuations are enhanced hydrodynamically, increasingly
/// with inelasticity and box size (at N = 2000, n = 0.02, alpha = 0.6 the
/// velocity-profile mode is about 3.2 times its ideal-gas value in every
/// trajectory, at alpha = 0.98 about 1). So a trajectory is flagged when the
/// window mean of any mode exceeds `threshold` times the MEDIAN of that
/// window mean over the ensemble: an outlier among its peers. Window means
/// rather than maxima, because one large excursion of a fluctuating mode is
/// not an instability. Limitation: if most trajectories of an ensemble are
/// unstable the median is too; the median's ratio to the ideal-gas value is
/// therefore reported alongside ([`ensemble_medians`]).
///
/// Returns, per trajectory, the most offending mode and its ratio to the
/// median, or None.
pub fn unstable(window_means: &[[f64; 3]], threshold: f64) -> Vec<Option<(&'static str, f64)>> {
    let med = ensemble_medians(window_means);
    window_means
        .iter()
        .map(|m| {
            (0..3)
                .filter(|&k| med[k] > 0.0)
                .map(|k| (MODE_NAMES[k], m[k] / med[k]))
                .filter(|(_, r)| *r > threshold)
                .max_by(|a, b| a.1.total_cmp(&b.1))
        })
        .collect()
}

/// Median over trajectories of each mode's window mean.
pub fn ensemble_medians(window_means: &[[f64; 3]]) -> [f64; 3] {
    std::array::from_fn(|k| {
        let mut v: Vec<f64> = window_means.iter().map(|m| m[k]).collect();
        v.sort_by(f64::total_cmp);
        match v.len() {
            0 => 0.0,
            n if n % 2 == 1 => v[n / 2],
            n => 0.5 * (v[n / 2 - 1] + v[n / 2]),
        }
    })
}

/// Totals for the transient check of one trajectory:
/// [n_first, sum T over the first half, n_second, sum T over the second half],
/// T = sum V^2 / (2 N) at each sample. Pooled over trajectories and passed
/// through the jackknife, (T_first - T_second) / T tests stationarity.
pub fn half_window_totals(samples: &[Sample]) -> Vec<f64> {
    let h = samples.len() / 2;
    let t = |s: &Sample| s.moments.temperature();
    let first: f64 = samples[..h].iter().map(t).sum();
    let second: f64 = samples[h..].iter().map(t).sum();
    vec![h as f64, first, (samples.len() - h) as f64, second]
}

/// Relative drift (T_first - T_second) / T_all from pooled half-window totals.
pub fn relative_drift(t: &[f64]) -> f64 {
    let (a, b) = (t[1] / t[0], t[3] / t[2]);
    let all = (t[1] + t[3]) / (t[0] + t[2]);
    (a - b) / all
}

#[cfg(test)]
mod tests {
    use super::*;
    use sim::{Homogeneity, MomentSums};

    fn s(h: [f64; 3], v: f64) -> Sample {
        Sample {
            time: 0.0,
            collisions: 0,
            moments: MomentSums::from_velocities([(v, 0.0), (0.0, v)]),
            virial: [0.0; 3],
            homogeneity: Homogeneity { density_mode_x: h[0], density_mode_y: h[1], velocity_profile_mode: h[2] },
        }
    }

    #[test]
    fn ideal_gas_mode_mean_matches_random_phasors() {
        // Independent route: Monte Carlo of N random phases with a simple
        // deterministic generator (Weyl sequence of an irrational rotation
        // is not random enough; use a 64-bit LCG).
        let n = 400;
        let mut state: u64 = 12345;
        let mut next = || {
            state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let reps = 4000;
        let mut acc = 0.0;
        for _ in 0..reps {
            let (mut re, mut im) = (0.0, 0.0);
            for _ in 0..n {
                let p = 2.0 * std::f64::consts::PI * next();
                re += p.cos();
                im += p.sin();
            }
            acc += (re * re + im * im).sqrt() / n as f64;
        }
        let mc = acc / reps as f64;
        let ideal = ideal_mode_means(n)[0];
        // Rayleigh: sd/mean = sqrt(4/pi - 1) = 0.52, so the MC mean has
        // relative error 0.52 / sqrt(4000) = 0.8%.
        assert!((mc / ideal - 1.0).abs() < 0.03, "{mc} vs {ideal}");
    }

    #[test]
    fn flags_outliers_relative_to_the_ensemble_median() {
        // A uniformly enhanced ensemble (every trajectory 3x ideal) is not
        // flagged; one trajectory 5x above the others is.
        let mut means: Vec<[f64; 3]> = (0..9).map(|i| [0.03, 0.02 + 1e-4 * i as f64, 0.12]).collect();
        assert!(unstable(&means, 3.0).iter().all(Option::is_none));
        means.push([0.03, 0.02, 0.6]);
        let flags = unstable(&means, 3.0);
        assert!(flags[..9].iter().all(Option::is_none));
        let (mode, r) = flags[9].unwrap();
        assert_eq!(mode, "velocity_profile_mode");
        assert!((r - 5.0).abs() < 1e-12, "{r}");
        assert_eq!(ensemble_medians(&[[1.0, 2.0, 3.0], [3.0, 4.0, 5.0]]), [2.0, 3.0, 4.0]);
        // Window means of samples.
        let samples: Vec<_> = (0..4).map(|i| s([i as f64, 1.0, 2.0], 1.0)).collect();
        assert_eq!(mode_means(&samples), [1.5, 1.0, 2.0]);
    }

    #[test]
    fn drift_of_a_cooling_series() {
        // T = v^2 / 2 per particle: first half v = 1 (T = 0.5), second v = 0.9.
        let mut v: Vec<_> = (0..4).map(|_| s([0.0; 3], 1.0)).collect();
        v.extend((0..4).map(|_| s([0.0; 3], 0.9)));
        let t = half_window_totals(&v);
        let expect = (0.5 - 0.405) / ((0.5 + 0.405) / 2.0);
        assert!((relative_drift(&t) - expect).abs() < 1e-12);
    }
}
