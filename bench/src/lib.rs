//! The performance lab of the engines, kept out of the physics crates:
//! - `edmd-bench` and `dsmc-bench`: throughput on one thread, with a
//!   fingerprint of the final state (two builds follow the same trajectory
//!   bit for bit iff their fingerprints agree), `--prefetch-ab` (two
//!   prefetch policies timed in turn on one system), `--scan` over N,
//!   `--latency` and `--queues`;
//! - [`probes`]: what a scattered load and a core's clock cost here;
//! - [`tree`]: a tournament tree, the O(log N) event queue the calendar
//!   queue is compared with;
//! - `bench/scripts/`: `bench-ab` (interleaved A/B rounds of two binaries)
//!   and `instructions-per-collision` (valgrind);
//! - `bench/results/<date>-<host>-<topic>/`: measurements, each with its
//!   command, raw numbers and a short README.

pub mod probes;
pub mod tree;

use sim::edmd::System;
use sim::params::{enskog_chi, packing_fraction};

/// Quantile p of `v` (nearest rank).
pub fn quantile(v: &[f64], p: f64) -> f64 {
    let mut v = v.to_vec();
    v.sort_by(f64::total_cmp);
    v[((p * (v.len() - 1) as f64).round() as usize).min(v.len() - 1)]
}

/// Median of `v` (the mean of the middle two for an even count).
pub fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    let m = v.len() / 2;
    if v.len() % 2 == 1 { v[m] } else { 0.5 * (v[m - 1] + v[m]) }
}

/// FNV-1a hash of the bits of the state, the time and the collision count:
/// equal fingerprints mean bitwise-identical trajectories.
pub fn fingerprint(sys: &System) -> u64 {
    let mut h = 0xcbf2_9ce4_8422_2325u64;
    let mut eat = |x: u64| {
        for b in x.to_le_bytes() {
            h = (h ^ b as u64).wrapping_mul(0x0100_0000_01b3);
        }
    };
    for (xi, eta, vx, vy) in sys.state() {
        for v in [xi, eta, vx, vy] {
            eat(v.to_bits());
        }
    }
    eat(sys.time().to_bits());
    eat(sys.collisions());
    h
}

/// Where `edmd-bench` starts its gas: the steady temperature of the
/// Grad-type moment solution of the paper's Sec. IV C (d = 2) at shear rate
/// a and density n, with the collision rate raised by the Enskog factor
/// (T_s ~ 1/chi^2). Only a starting point near the steady state, so that a
/// short warm-up suffices; the benchmark's fingerprints depend on its bits.
pub fn start_temperature(alpha: f64, density: f64, shear_rate: f64) -> f64 {
    let pi = std::f64::consts::PI;
    let zeta = 2f64.sqrt() * pi.sqrt() * (1.0 - alpha * alpha) / 2.0;
    let z = 8.0 * pi.sqrt() / (2f64.sqrt() * 4.0);
    let beta = 0.5 * (1.0 + alpha) * (1.0 - (1.0 - alpha) / 4.0);
    let a_s = z * (2.0 * zeta / (2.0 * z * beta)).sqrt() * (beta + zeta / z);
    let chi = enskog_chi(packing_fraction(density));
    let v = shear_rate / (density * a_s) / chi;
    0.5 * v * v
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Nearest-rank quantiles of a small sample, unsorted on input.
    #[test]
    fn quantiles_by_nearest_rank() {
        let v = [5.0, 1.0, 4.0, 2.0, 3.0];
        assert_eq!(
            [quantile(&v, 0.0), quantile(&v, 0.25), quantile(&v, 0.5), quantile(&v, 0.75), quantile(&v, 1.0)],
            [1.0, 2.0, 3.0, 4.0, 5.0]
        );
        assert_eq!(quantile(&[7.0], 0.25), 7.0);
    }

    #[test]
    fn medians_of_odd_and_even_counts() {
        assert_eq!(median(vec![3.0, 1.0, 2.0]), 2.0);
        assert_eq!(median(vec![4.0, 1.0, 3.0, 2.0]), 2.5);
    }

    /// The start temperature is that of the Grad-type solution scaled by
    /// 1/chi^2: at alpha = 0.9 and the paper's n and a, near the T_s = 0.0707
    /// that MD reaches, and it grows as a^2.
    #[test]
    fn start_temperature_is_near_the_steady_state() {
        let t = start_temperature(0.9, 0.02, 6.32e-3);
        assert!((t - 0.0707).abs() < 0.004, "{t}");
        let t2 = start_temperature(0.9, 0.02, 2.0 * 6.32e-3);
        assert!((t2 / t - 4.0).abs() < 1e-12);
    }
}
