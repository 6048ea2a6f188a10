//! Unit conversions between the engines' units (m = sigma = T(0) = 1) and the
//! paper's dimensionless variables (Section III): c = V / v_s with
//! v_s = sqrt(2 T_s / m), and s = t v_s / lambda with lambda = 1 / (n sigma)
//! (d = 2), i.e. s = t v_s n sigma.

/// Thermal speed v_s = sqrt(2 T / m) (m = 1).
pub fn thermal_speed(temperature: f64) -> f64 {
    (2.0 * temperature).sqrt()
}

/// The paper's time s = t v_s n sigma for an engine time `t` (sigma = 1).
pub fn s_from_time(t: f64, temperature: f64, density: f64) -> f64 {
    t * thermal_speed(temperature) * density
}

/// Engine time for a given s (inverse of [`s_from_time`]).
pub fn time_from_s(s: f64, temperature: f64, density: f64) -> f64 {
    s / (thermal_speed(temperature) * density)
}

/// Collisions per particle per unit s in the Boltzmann description at a
/// Maxwellian: nu = n sigma <|g|> integral over the unit circle of
/// Theta(g.sigma)(g.sigma) = 2 n sigma <|g|>, with <|g|> = sqrt(pi T / m) for
/// two 2-d Maxwellians; so nu / (v_s n sigma) = 2 sqrt(pi/2) = sqrt(2 pi).
/// (Counting both partners, as `sim` does: 2 x collisions / N.)
pub const BOLTZMANN_COLLISIONS_PER_S: f64 = 2.506_628_274_631_000_5; // sqrt(2 pi)

/// The Enskog factor and the packing fraction of disks, defined once in `sim`.
pub use sim::params::{enskog_chi, packing_fraction};

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sqrt_two_pi() {
        assert!((BOLTZMANN_COLLISIONS_PER_S - (2.0 * std::f64::consts::PI).sqrt()).abs() < 1e-15);
    }

    #[test]
    fn s_and_t_are_inverse() {
        let t = 3.7;
        let s = s_from_time(t, 0.3, 0.02);
        assert!((time_from_s(s, 0.3, 0.02) - t).abs() < 1e-12);
    }
}
