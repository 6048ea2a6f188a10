//! Event-driven molecular dynamics of smooth inelastic hard disks (m = sigma
//! = 1) in the uniform shear flow, under Lees-Edwards boundary conditions
//! (periodic in x, sliding in y with the flow u = a y e_x), the paper's
//! Section VI.
//!
//! - [`geometry`]: the sheared (Lagrangian) frame in which the Lees-Edwards
//!   box is a plain torus and disks move with their peculiar velocity;
//! - [`cells`]: cell lists on that torus (cells move with the flow);
//! - [`queue`]: the calendar queue of events;
//! - [`collision`]: contact prediction and eq. `collisionRule`;
//! - [`init`]: random non-overlapping positions and a Maxwellian;
//! - [`engine`]: the event loop, strain remaps and clock rebasing;
//! - [`prefetch`]: which memory hints the event loop issues;
//! - [`tuning`]: the engine's numerics that change speed, not physics;
//! - [`run`] here: the transient and the sampled measurement window.

pub mod cells;
pub mod collision;
pub mod engine;
pub mod geometry;
pub mod init;
pub mod prefetch;
pub mod queue;
pub mod tuning;

pub use engine::{Event, System};
pub use prefetch::PrefetchPolicy;
pub use tuning::{Config, TUNING};

/// Uniform numbers in [0, 1) from a seeded xorshift64, for the engine's unit tests (cheap and
/// independent of the `rand` API).
#[cfg(test)]
pub(crate) fn test_uniform(seed: u64) -> impl FnMut() -> f64 {
    let mut state = seed;
    move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64
    }
}

use crate::{RunSpec, Sample, SampleEvery, SimError, Trajectory, TrajectoryStats};

/// Runs one trajectory: `transient_collisions_per_particle` discarded, then a
/// measurement window of `measure_collisions_per_particle` (a collision
/// counts for two particles: collisions per particle = 2 x collisions / N).
///
/// Samples are taken at the start of the window and then every
/// `sample_every`; with a time interval, sampling continues until the first
/// sample at or after the end of the window. `Sample::virial` holds the
/// collisional transfer since the previous sample (zero for the first).
pub fn run(spec: &RunSpec, seed: u64, progress: &(dyn Fn(u64) + Sync)) -> Result<Trajectory, SimError> {
    spec.validate()?;
    let n = spec.system.n_particles as f64;
    let per_particle = |c: f64| (c * n / 2.0).round() as u64;
    let mut sys = System::new(&spec.system, seed)?;
    let chunk = 1u64 << 16;
    let run_collisions = |sys: &mut System, k: u64| -> Result<(), SimError> {
        let target = sys.collisions() + k;
        while sys.collisions() < target {
            let step = chunk.min(target - sys.collisions());
            let before = sys.collisions();
            sys.advance_collisions(step)?;
            progress(sys.collisions());
            if sys.collisions() == before {
                return Err(SimError::Internal("no collisions can happen (all disks at rest?)".into()));
            }
        }
        Ok(())
    };
    run_collisions(&mut sys, per_particle(spec.transient_collisions_per_particle))?;
    let t0 = sys.time();
    let c0 = sys.collisions();
    let total = per_particle(spec.measure_collisions_per_particle);
    sys.take_virial();
    let sample = |sys: &mut System| {
        let (moments, homogeneity) = sys.observables();
        Sample { time: sys.time() - t0, collisions: sys.collisions() - c0, moments, virial: sys.take_virial(), homogeneity }
    };
    let mut samples = vec![sample(&mut sys)];
    match spec.sample_every {
        SampleEvery::CollisionsPerParticle(x) => {
            let mut k = 1u64;
            loop {
                let target = (per_particle(x * k as f64)).min(total);
                let k_more = (c0 + target).saturating_sub(sys.collisions());
                run_collisions(&mut sys, k_more)?;
                samples.push(sample(&mut sys));
                if target >= total {
                    break;
                }
                k += 1;
            }
        }
        SampleEvery::Time(dt) => {
            let mut k = 1u64;
            loop {
                sys.advance_to(t0 + dt * k as f64)?;
                if sys.is_idle() {
                    return Err(SimError::Internal("no collisions can happen (all disks at rest?)".into()));
                }
                progress(sys.collisions());
                samples.push(sample(&mut sys));
                if sys.collisions() - c0 >= total {
                    break;
                }
                k += 1;
            }
        }
    }
    Ok(Trajectory {
        samples,
        stats: TrajectoryStats {
            collisions: sys.collisions(),
            events: sys.events(),
            max_overlap: sys.max_overlap(),
            total_time: sys.time(),
            transient_time: t0,
        },
    })
}
