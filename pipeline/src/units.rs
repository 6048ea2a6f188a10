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

/// Enskog contact value of the pair correlation for hard disks at packing
/// fraction phi (Henderson): chi = (1 - 7 phi / 16) / (1 - phi)^2. At the
/// paper's n = 0.02 (phi = 0.0157) it is 1.025: MD collides about 2.5% more
/// often than the Boltzmann equation.
pub fn enskog_chi_disks(phi: f64) -> f64 {
    (1.0 - 7.0 * phi / 16.0) / ((1.0 - phi) * (1.0 - phi))
}

/// Packing fraction of disks, phi = n pi sigma^2 / 4.
pub fn packing_fraction(density: f64) -> f64 {
    density * std::f64::consts::PI / 4.0
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sqrt_two_pi() {
        assert!((BOLTZMANN_COLLISIONS_PER_S - (2.0 * std::f64::consts::PI).sqrt()).abs() < 1e-15);
    }

    #[test]
    fn enskog_factor_at_paper_density_is_two_and_a_half_percent() {
        let chi = enskog_chi_disks(packing_fraction(0.02));
        assert!((chi - 1.025).abs() < 1e-3, "{chi}");
        // Independent route: the exact third virial coefficient of disks,
        // B3/B2^2 = 4/3 - sqrt(3)/pi, with Z = 1 + 2 phi chi gives
        // chi = 1 + 2 (4/3 - sqrt(3)/pi) phi + O(phi^2) = 1 + 1.5640 phi;
        // Henderson's form has 25/16 = 1.5625 there.
        let exact_slope = 2.0 * (4.0 / 3.0 - 3f64.sqrt() / std::f64::consts::PI);
        let phi = 1e-5;
        let slope = (enskog_chi_disks(phi) - 1.0) / phi;
        assert!((slope - exact_slope).abs() < 2e-3, "{slope} vs {exact_slope}");
    }

    #[test]
    fn s_and_t_are_inverse() {
        let t = 3.7;
        let s = s_from_time(t, 0.3, 0.02);
        assert!((time_from_s(s, 0.3, 0.02) - t).abs() < 1e-12);
    }
}
