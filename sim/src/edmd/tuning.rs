//! The EDMD engine's tunable numerics, in one place.
//!
//! None of them changes the physics. [`Config`] is chosen per run: its cell
//! width and rebase interval change where round-off falls (so a trajectory's
//! last bits), `wide` changes nothing. [`TUNING`] holds the compile-time
//! choices, which change only the speed; how each value was chosen is
//! recorded in `bench/results/`.

use crate::SimError;

/// Per-run numerics of the event loop.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Config {
    /// Target cell width in sigma: the grid uses the nearest width >= this
    /// that divides L, and at least sqrt(5)/2, the widest pair separation
    /// along xi at |strain| <= 1/2. Wider cells mean fewer crossings but more
    /// disks per scan.
    pub cell_width: f64,
    /// Rebase the clock after this many collisions per particle when no
    /// strain remap happens first, to keep the local clock small (precision);
    /// a rebuild re-predicts every disk, so more often only costs time.
    pub rebase_collisions_per_particle: f64,
    /// Run the event loop's AVX-512 build when the CPU has it
    /// ([`crate::wide`]: the same trajectory bit for bit); false forces the
    /// portable build.
    pub wide: bool,
}

impl Default for Config {
    fn default() -> Self {
        Config { cell_width: 5.0, rebase_collisions_per_particle: 20.0, wide: true }
    }
}

impl Config {
    /// The numerics must be finite and positive (a cell narrower than the grid allows is widened).
    pub fn validate(&self) -> Result<(), SimError> {
        let bad =
            |name, value: f64| SimError::InvalidParameter { name, value: value.to_string(), allowed: "a finite number > 0" };
        if !(self.cell_width.is_finite() && self.cell_width > 0.0) {
            return Err(bad("cell_width", self.cell_width));
        }
        if !(self.rebase_collisions_per_particle.is_finite() && self.rebase_collisions_per_particle > 0.0) {
            return Err(bad("rebase_collisions_per_particle", self.rebase_collisions_per_particle));
        }
        Ok(())
    }
}

/// Compile-time choices of the event loop and its queue (speed only).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tuning {
    /// From this N on the event loop issues all its prefetches
    /// ([`super::PrefetchPolicy::Deep`]), not only the queue's hints: the
    /// working set (about 200 bytes per disk) has then left the second-level
    /// cache, and below it the extra hints cost instructions and save nothing.
    pub deep_prefetch_min_n: usize,
    /// From this N on the prefetch pipeline runs
    /// ([`super::PrefetchPolicy::Pipeline`]): it costs instructions on every
    /// event and pays only where nearly every scattered load goes to memory.
    pub pipeline_min_n: usize,
    /// Mean number of due events per calendar bucket (the bucket width is
    /// this over the event rate).
    pub bucket_events: f64,
    /// Calendar buckets per disk (rounded up to a power of two).
    pub buckets_per_disk: usize,
    /// The calendar queue's walk ahead for the pipeline, in calendar days.
    pub walk: WalkDays,
}

/// Where the queue's walk ahead runs, in calendar days (about two events
/// each) ahead of the current day: it starts `start` days ahead, starts
/// there again when it has fallen to fewer than `restart_below` days ahead,
/// and waits while it is more than `wait_beyond` days ahead. Running about
/// as fast as the pops, it rarely waits or restarts, so its branches are
/// predictable.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct WalkDays {
    pub restart_below: i64,
    pub start: i64,
    pub wait_beyond: i64,
}

/// The engine's compile-time tuning.
pub const TUNING: Tuning = Tuning {
    deep_prefetch_min_n: 10_000,
    pipeline_min_n: 30_000,
    bucket_events: 2.0,
    buckets_per_disk: 2,
    walk: WalkDays { restart_below: 1, start: 6, wait_beyond: 12 },
};

/// Inelastic-collapse watch: this many consecutive collisions of one disk,
/// each within [`RAPID_DT`] (units sigma sqrt(m/T(0))) of the previous one,
/// are taken as inelastic collapse. In a collapse the intervals shrink
/// geometrically and round-off ends the sequence after a few tens of
/// collisions, so the count must be modest; a healthy gas at packing 0.5 and
/// T = T(0) has a mean interval of about 5e-2, so 20 intervals below 1e-6 in
/// a row have a probability of about (2e-5)^20.
pub const RAPID_COUNT: u32 = 20;
/// See [`RAPID_COUNT`].
pub const RAPID_DT: f64 = 1e-6;
