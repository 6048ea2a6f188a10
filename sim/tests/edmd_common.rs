//! Shared helpers for the EDMD tests (included with `mod`).
#![allow(dead_code)]

use sim::SystemParams;

pub const PI: f64 = std::f64::consts::PI;

/// The Enskog contact value at number density n ([`sim::params::enskog_chi`]).
pub fn chi(density: f64) -> f64 {
    sim::params::enskog_chi(sim::params::packing_fraction(density))
}

/// Boltzmann collision frequency per particle, 2 n sigma sqrt(pi T / m).
pub fn boltzmann_frequency(density: f64, t: f64) -> f64 {
    2.0 * density * (PI * t).sqrt()
}

pub fn params(n: usize, density: f64, alpha: f64, a: f64, t0: f64) -> SystemParams {
    SystemParams { n_particles: n, density, alpha, shear_rate: a, initial_temperature: t0, initial_stress: None }
}
