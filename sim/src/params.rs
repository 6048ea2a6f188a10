//! Run parameters shared by both engines, with validation.

use crate::SimError;
use serde::{Deserialize, Serialize};

/// Packing fraction of hard disks, phi = n pi sigma^2 / 4.
pub fn packing_fraction(density: f64) -> f64 {
    density * std::f64::consts::PI / 4.0
}

/// Enskog contact value of the pair correlation of hard disks at packing
/// fraction phi (Henderson's form): chi = (1 - 7 phi / 16) / (1 - phi)^2.
/// MD collides chi times as often as the Boltzmann equation at the same
/// temperature (about 2.5 % more at the paper's n = 0.02); given to DSMC as
/// `collision_rate_factor` it gives DSMC the same collision frequency.
pub fn enskog_chi(phi: f64) -> f64 {
    (1.0 - 7.0 * phi / 16.0) / ((1.0 - phi) * (1.0 - phi))
}

/// Which engine integrates the dynamics.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Engine {
    /// Event-driven molecular dynamics with Lees-Edwards boundaries.
    Edmd,
    /// Direct simulation Monte Carlo of the homogeneous Boltzmann equation.
    Dsmc,
}

/// The physical system, in units m = sigma = T(0) = 1.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SystemParams {
    /// Number of disks N.
    pub n_particles: usize,
    /// Number density n sigma^2; the box side is L = sqrt(N / n).
    pub density: f64,
    /// Coefficient of normal restitution alpha in (0, 1].
    pub alpha: f64,
    /// Shear rate a, in units sqrt(T(0)/m)/sigma; flow u = a y e_x.
    pub shear_rate: f64,
    /// Temperature of the initial velocities (peculiar), T(0) = sum V^2 / (2N).
    pub initial_temperature: f64,
    /// The shape of the initial velocity distribution: `None` an isotropic Maxwellian; else a
    /// Gaussian with this kinetic pressure tensor (a steady state's, so that the shear heating
    /// starts at its steady value instead of zero).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub initial_stress: Option<InitialStress>,
}

/// A kinetic pressure tensor in units of n T: P_xx/(nT) = 2 - yy, P_xy/(nT) = xy, P_yy/(nT) = yy
/// (its trace is 2 n T in two dimensions).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct InitialStress {
    pub xy: f64,
    pub yy: f64,
}

impl InitialStress {
    /// Checks that the tensor is a covariance: 0 < P_yy/(nT) < 2 (so P_xx/(nT) = 2 - P_yy/(nT) > 0)
    /// and xy^2 < xx yy (positive definite).
    pub fn validate(&self) -> Result<(), SimError> {
        if !(self.yy > 0.0 && self.yy < 2.0) {
            return Err(bad("initial_stress.yy", self.yy, "a number in (0, 2): P_yy/(nT), with P_xx/(nT) = 2 - P_yy/(nT) > 0"));
        }
        if !(self.xy.is_finite() && self.xy * self.xy < (2.0 - self.yy) * self.yy) {
            return Err(bad("initial_stress.xy", self.xy, "|P_xy| < sqrt(P_xx P_yy): a positive definite tensor"));
        }
        Ok(())
    }

    /// The velocity covariance <V_i V_j> / T as [xx, xy, yy].
    pub fn covariance(&self) -> [f64; 3] {
        [2.0 - self.yy, self.xy, self.yy]
    }
}

impl SystemParams {
    /// Box side L = sqrt(N / n).
    pub fn box_side(&self) -> f64 {
        (self.n_particles as f64 / self.density).sqrt()
    }

    /// Packing fraction phi = n pi sigma^2 / 4 (d = 2).
    pub fn packing_fraction(&self) -> f64 {
        packing_fraction(self.density)
    }

    /// Checks the system against what the engines can place and integrate, before anything is
    /// allocated: N in [2, [`MAX_PARTICLES`]], a packing fraction in (0, [`MAX_PACKING_FRACTION`]],
    /// alpha in (0, 1], a shear rate in [0, [`MAX_SHEAR_RATE`]] and a finite initial temperature > 0.
    pub fn validate(&self) -> Result<(), SimError> {
        if !(2..=MAX_PARTICLES).contains(&self.n_particles) {
            return Err(bad("n_particles", self.n_particles, "an integer in [2, 10000000]"));
        }
        if !(self.density.is_finite() && self.density > 0.0 && self.packing_fraction() <= MAX_PACKING_FRACTION) {
            return Err(bad(
                "density",
                self.density,
                "a number in (0, 0.6366]: packing fraction at most 0.5, where random placement still succeeds",
            ));
        }
        if !(self.alpha > 0.0 && self.alpha <= 1.0) {
            return Err(bad("alpha", self.alpha, "a number in (0, 1]"));
        }
        if !(self.shear_rate.is_finite() && (0.0..=MAX_SHEAR_RATE).contains(&self.shear_rate)) {
            return Err(bad("shear_rate", self.shear_rate, "a number in [0, 1e6] (T_s grows as its square)"));
        }
        if !(self.initial_temperature.is_finite() && self.initial_temperature > 0.0) {
            return Err(bad("initial_temperature", self.initial_temperature, "a finite number > 0"));
        }
        self.initial_stress.map_or(Ok(()), |st| st.validate())
    }
}

/// The most disks a run may hold (memory: a few hundred bytes each in the engines).
pub const MAX_PARTICLES: usize = 10_000_000;
/// The densest packing a run may ask for: random sequential placement jams near 0.547.
pub const MAX_PACKING_FRACTION: f64 = 0.5;
/// The largest shear rate (in sqrt(T(0)/m)/sigma): T_s scales as its square, and beyond this the
/// steady state's velocities and times leave the range where f64 event times are exact enough.
pub const MAX_SHEAR_RATE: f64 = 1e6;

/// The smallest box the EDMD engine's cell grid fits in: 4 cells per side (each periodic image of
/// a neighbour pair unique), each at least sqrt(5)/2 wide (a touching pair at strain 1/2 stays in
/// the 3x3 block), with the grid's own 1e-12 relative margin.
pub const EDMD_MIN_BOX_SIDE: f64 = 4.0 * crate::edmd::cells::MIN_CELL_XI * (1.0 + 1e-12);
/// [`EDMD_MIN_BOX_SIDE`] as the allowed range of an error.
pub(crate) const EDMD_MIN_BOX_SIDE_ALLOWED: &str =
    "sqrt(n_particles / density) of at least 4 sqrt(5)/2 = 4.472 (sigma) for the edmd engine (4 cells of width sqrt(5)/2)";

/// `value` in Rust's shortest round-trip form (1e300, not 301 digits).
fn bad(name: &'static str, value: impl std::fmt::Debug, allowed: &'static str) -> SimError {
    SimError::InvalidParameter { name, value: format!("{value:?}"), allowed }
}

/// When samples are taken during the measurement window.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SampleEvery {
    /// Every this many collisions per particle (2 x collisions / N).
    CollisionsPerParticle(f64),
    /// Every this much simulated time (units sigma sqrt(m/T(0))).
    Time(f64),
}

/// Everything that determines one trajectory, besides its seed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunSpec {
    pub engine: Engine,
    pub system: SystemParams,
    /// Collisions per particle run and discarded before measuring.
    pub transient_collisions_per_particle: f64,
    /// Length of the measurement window, in collisions per particle.
    pub measure_collisions_per_particle: f64,
    /// Sampling interval during the measurement window.
    pub sample_every: SampleEvery,
    /// DSMC only: multiplies the Boltzmann collision rate (e.g. the Enskog
    /// contact value chi(phi) to mimic MD). Must be 1 for EDMD.
    pub collision_rate_factor: f64,
}

impl RunSpec {
    /// Checks every parameter against its allowed range.
    pub fn validate(&self) -> Result<(), SimError> {
        self.system.validate()?;
        if !(self.transient_collisions_per_particle.is_finite() && self.transient_collisions_per_particle >= 0.0) {
            return Err(bad("transient_collisions_per_particle", self.transient_collisions_per_particle, "a finite number >= 0"));
        }
        if !(self.measure_collisions_per_particle.is_finite() && self.measure_collisions_per_particle > 0.0) {
            return Err(bad("measure_collisions_per_particle", self.measure_collisions_per_particle, "a finite number > 0"));
        }
        match self.sample_every {
            SampleEvery::CollisionsPerParticle(x) | SampleEvery::Time(x) => {
                if !(x.is_finite() && x > 0.0) {
                    return Err(bad("sample_every", x, "a finite number > 0"));
                }
            }
        }
        if !(self.collision_rate_factor.is_finite() && self.collision_rate_factor > 0.0) {
            return Err(bad("collision_rate_factor", self.collision_rate_factor, "a finite number > 0"));
        }
        if self.engine == Engine::Edmd && self.collision_rate_factor != 1.0 {
            return Err(bad("collision_rate_factor", self.collision_rate_factor, "exactly 1 for the edmd engine"));
        }
        // finite: the system is valid
        if self.engine == Engine::Edmd && self.system.box_side() < EDMD_MIN_BOX_SIDE {
            return Err(SimError::InvalidParameter {
                name: "n_particles / density",
                value: format!("box side {}", self.system.box_side()),
                allowed: EDMD_MIN_BOX_SIDE_ALLOWED,
            });
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// chi at the paper's density, and its slope at phi -> 0 against an independent route: the
    /// exact third virial coefficient of disks, B3/B2^2 = 4/3 - sqrt(3)/pi, with Z = 1 + 2 phi chi,
    /// gives chi = 1 + 2 (4/3 - sqrt(3)/pi) phi + O(phi^2) = 1 + 1.5640 phi (Henderson's form has
    /// 25/16 = 1.5625 there).
    #[test]
    fn enskog_factor_at_the_paper_density_and_its_low_density_slope() {
        assert!((packing_fraction(4.0 / std::f64::consts::PI) - 1.0).abs() < 1e-15);
        let chi = enskog_chi(packing_fraction(0.02));
        assert!((chi - 1.025).abs() < 1e-3, "{chi}");
        let exact_slope = 2.0 * (4.0 / 3.0 - 3f64.sqrt() / std::f64::consts::PI);
        let phi = 1e-5;
        let slope = (enskog_chi(phi) - 1.0) / phi;
        assert!((slope - exact_slope).abs() < 2e-3, "{slope} vs {exact_slope}");
        assert!((slope - 25.0 / 16.0).abs() < 1e-4, "{slope}");
    }
}
