//! Simulation engines for a dilute gas of smooth inelastic hard disks in the
//! uniform shear flow (USF).
//!
//! Two engines produce the same [`Trajectory`] of [`Sample`]s:
//! - [`edmd`]: event-driven molecular dynamics under Lees-Edwards boundary
//!   conditions (the paper's Section VI);
//! - [`dsmc`]: direct simulation Monte Carlo of the homogeneous inelastic
//!   Boltzmann equation in the Lagrangian frame (no finite-density effects).
//!
//! Units: m = 1, sigma = 1, T(0) = 1 (so sqrt(T(0)/m)/sigma is the unit of
//! shear rate).

pub mod dsmc;
pub mod edmd;
pub mod error;
pub mod memory_hint;
pub mod observables;
pub mod params;
pub mod start;
pub mod wide;

pub use error::SimError;
pub use observables::{Homogeneity, MomentSums, Sample, Trajectory, TrajectoryStats};
pub use params::{Engine, InitialStress, RunSpec, SampleEvery, SystemParams};

/// Version of the EDMD engine's numerical behaviour. Bump it whenever a
/// change can alter any number it simulates: it is part of the pipeline's
/// run-cache key of every EDMD run (see [`Engine::version`]); what each
/// version changed is in the git log.
pub const EDMD_VERSION: u32 = 3;

/// Version of the DSMC engine's numerical behaviour (same rule as
/// [`EDMD_VERSION`]; the two are kept apart so that a change to one engine
/// keeps the other's cached runs).
pub const DSMC_VERSION: u32 = 4;

impl Engine {
    /// The engine's version ([`EDMD_VERSION`] or [`DSMC_VERSION`]).
    pub const fn version(self) -> u32 {
        match self {
            Engine::Edmd => EDMD_VERSION,
            Engine::Dsmc => DSMC_VERSION,
        }
    }
}

/// Runs one trajectory with the engine named in `spec`.
///
/// `progress` is called now and then with the number of collisions done so
/// far (for progress bars); it must be cheap.
pub fn run_trajectory(spec: &RunSpec, seed: u64, progress: &(dyn Fn(u64) + Sync)) -> Result<Trajectory, SimError> {
    spec.validate()?;
    match spec.engine {
        Engine::Edmd => edmd::run(spec, seed, progress),
        Engine::Dsmc => dsmc::run(spec, seed, progress),
    }
}
