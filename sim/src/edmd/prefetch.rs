//! The event loop's software prefetch policy: which memory hints it issues.
//!
//! At large N the event loop waits on memory: events are taken in time
//! order, so each belongs to a disk at a random place in the arrays. The
//! calendar queue knows which disks come next, so their records, and the
//! cells and queue slots their events will touch, can be fetched while the
//! current event is processed. Every hint is only a hint
//! ([`crate::memory_hint::prefetch_line`]): the trajectory is the same bit
//! for bit under any policy. What each hint is worth is measured in
//! `bench/results/`.

use super::tuning::TUNING;

/// Which software prefetches the event loop issues.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum PrefetchPolicy {
    /// None: the algorithm alone (for instruction counts).
    Off,
    /// The queue's hints: the records of the disks whose events are due
    /// next. Enough while the working set fits in the second-level cache.
    Hints,
    /// The hints, the second entry of the next bucket, and at each event the
    /// cells it will scan and the queue slots it will write.
    Deep,
    /// The hints and the queue slots, plus a pipeline over the disks whose
    /// events come several events later: the queue's walk ahead hints their
    /// records; one pop later the sentinels of the cells their events will
    /// scan are prefetched; one pop later still, the first disk of each of
    /// those cells ([`Pipeline`]).
    Pipeline,
}

impl PrefetchPolicy {
    /// Every policy, from none to the most.
    pub const ALL: [PrefetchPolicy; 4] = [Self::Off, Self::Hints, Self::Deep, Self::Pipeline];

    /// The default for N disks: the hints only below
    /// [`TUNING`]`.deep_prefetch_min_n`, [`Self::Deep`] below
    /// `pipeline_min_n`, then [`Self::Pipeline`].
    pub fn for_n(n: usize) -> Self {
        if n >= TUNING.pipeline_min_n {
            Self::Pipeline
        } else if n >= TUNING.deep_prefetch_min_n {
            Self::Deep
        } else {
            Self::Hints
        }
    }

    /// The name used on command lines and in benchmark output.
    pub fn name(self) -> &'static str {
        match self {
            Self::Off => "off",
            Self::Hints => "hints",
            Self::Deep => "deep",
            Self::Pipeline => "pipeline",
        }
    }

    /// The policy of [`Self::name`], if any.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|p| p.name() == name)
    }

    /// The individual hints the policy switches on.
    pub(crate) const fn hints(self) -> Hints {
        let none = Hints {
            queue: false,
            queue_lookahead: false,
            crossing_cells: false,
            collision_stencils: false,
            queue_slot: false,
            pipeline: false,
        };
        match self {
            Self::Off => none,
            Self::Hints => Hints { queue: true, ..none },
            Self::Deep => Hints {
                queue: true,
                queue_lookahead: true,
                crossing_cells: true,
                collision_stencils: true,
                queue_slot: true,
                pipeline: false,
            },
            Self::Pipeline => Hints { queue: true, queue_slot: true, pipeline: true, ..none },
        }
    }
}

/// The individual hints of a [`PrefetchPolicy`], as the event loop reads them.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Hints {
    /// The queue hints the records of the disks due next.
    pub queue: bool,
    /// The queue also hints the second entry of the next bucket.
    pub queue_lookahead: bool,
    /// A crossing prefetches the cells it will scan before it updates lists.
    pub crossing_cells: bool,
    /// A collision prefetches both disks' 3x3 blocks of cells first.
    pub collision_stencils: bool,
    /// A crossing prefetches the queue slot it will be rescheduled into, a
    /// collision the slots of both disks' next crossings.
    pub queue_slot: bool,
    /// The pipeline of [`PrefetchPolicy::Pipeline`].
    pub pipeline: bool,
}

/// The state of the prefetch pipeline between pops: the disk the queue's
/// walk named at the last pop, and the cells whose sentinels were
/// prefetched then (their first disks are prefetched at the next pop).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Pipeline {
    pub ahead: usize,
    pub staged: [u32; 9],
    pub staged_len: usize,
}

impl Pipeline {
    pub const EMPTY: Pipeline = Pipeline { ahead: usize::MAX, staged: [0; 9], staged_len: 0 };

    /// Forgets what is staged (after a change of policy or of the disks' numbering).
    pub fn clear(&mut self) {
        (self.ahead, self.staged_len) = (usize::MAX, 0);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn policies_grow_with_n_and_round_trip_their_names() {
        assert_eq!(PrefetchPolicy::for_n(2000), PrefetchPolicy::Hints);
        assert_eq!(PrefetchPolicy::for_n(TUNING.deep_prefetch_min_n - 1), PrefetchPolicy::Hints);
        assert_eq!(PrefetchPolicy::for_n(TUNING.deep_prefetch_min_n), PrefetchPolicy::Deep);
        assert_eq!(PrefetchPolicy::for_n(TUNING.pipeline_min_n), PrefetchPolicy::Pipeline);
        for p in PrefetchPolicy::ALL {
            assert_eq!(PrefetchPolicy::from_name(p.name()), Some(p));
        }
        assert_eq!(PrefetchPolicy::from_name("all"), None);
        // the pipeline replaces the deep policy's lookahead and cell hints
        let (deep, pipe) = (PrefetchPolicy::Deep.hints(), PrefetchPolicy::Pipeline.hints());
        assert!(deep.crossing_cells && !pipe.crossing_cells && pipe.pipeline && !deep.pipeline);
    }
}
