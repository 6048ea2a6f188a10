//! Shared helpers for the EDMD tests (included with `mod`).
#![allow(dead_code)]

use sim::SystemParams;

pub const PI: f64 = std::f64::consts::PI;

/// 2D Enskog contact value chi(phi) = (1 - 7 phi / 16) / (1 - phi)^2 (Henderson).
pub fn chi(density: f64) -> f64 {
    let phi = density * PI / 4.0;
    (1.0 - 7.0 * phi / 16.0) / (1.0 - phi).powi(2)
}

/// Boltzmann collision frequency per particle, 2 n sigma sqrt(pi T / m).
pub fn boltzmann_frequency(density: f64, t: f64) -> f64 {
    2.0 * density * (PI * t).sqrt()
}

pub fn params(n: usize, density: f64, alpha: f64, a: f64, t0: f64) -> SystemParams {
    SystemParams { n_particles: n, density, alpha, shear_rate: a, initial_temperature: t0 }
}
