//! The event loop: one scheduled event per disk (the earlier of its next
//! collision and its next cell crossing), stale pair events detected through
//! per-disk collision counters, and periodic rebuilds that remap the strain
//! (Lees-Edwards, the paper's Section VI) and rebase the clock.
//!
//! A collision re-predicts both disks over their 3x3 blocks; a cell
//! crossing, the more frequent event in a dilute gas, tests only the disks of
//! the three newly adjacent cells and recomputes one exit time; once per unit
//! strain every disk is re-predicted (`predict_all`). Nothing is allocated in
//! the event loop.
//!
//! The loop is bound by memory latency and mispredicted branches, not by
//! arithmetic, which shapes the code: the pair, exit and crossing kernels
//! select instead of branching on coin-toss conditions, lists have
//! sentinels, a disk's state shares one cache line with its cell links and
//! its pending events one with the rest of what its events need ([`Sched`]),
//! disks are renumbered in cell order at each rebuild, and the records that
//! coming events need are prefetched ([`PrefetchPolicy`]). The loop is
//! compiled twice, portable and for AVX-512, and the AVX-512 build runs
//! where the CPU has it ([`crate::wide`]; the same results bit for bit); its
//! hot callees are `#[inline(always)]` so that they are compiled into it.

use super::cells::CellGrid;
use super::collision::{collision_impulse, contact_time, select};
use super::geometry::{Particle, ShearFrame, exit_time, exit_time_linear, wrap};
use super::init;
use super::prefetch::{Hints, Pipeline, PrefetchPolicy};
use super::queue::CalendarQueue;
use super::tuning::{Config, RAPID_COUNT, RAPID_DT};
use crate::wide::wide_dispatch;
use crate::{Homogeneity, MomentSums, SimError, SystemParams};
use rand::SeedableRng;
use rand::rngs::Xoshiro256PlusPlus;

/// What particle i has scheduled. The exit times through the walls of its
/// cell are kept per axis: a crossing along one axis leaves the exit along
/// the other unchanged (same path, same walls), so only one is recomputed.
/// Stored in [`Sched`].
#[derive(Debug, Clone, Copy)]
struct Pending {
    coll_t: f64,
    /// Exit times through the xi and the eta walls (local clock).
    exit: [f64; 2],
    partner: u32,
    partner_count: u32,
}

impl Pending {
    #[inline]
    fn time(&self) -> f64 {
        let t = select(self.exit[0] <= self.exit[1], self.exit[0], self.exit[1]);
        select(self.coll_t <= t, self.coll_t, t)
    }
}

/// Inelastic-collapse watch of one disk: time of its last collision, start
/// of the current run of rapid collisions and their number.
#[derive(Debug, Clone, Copy)]
struct Burst {
    last: f64,
    start: f64,
    count: u32,
}

/// One disk's pending events, with the sides of its exits and its
/// collapse watch, in one cache line: what an event of the disk reads and
/// writes besides its state, which shares a line with its cell links
/// ([`CellGrid`]), so that a scan meeting a disk reads one line, not two.
#[derive(Debug, Clone, Copy)]
#[repr(C, align(64))]
struct Sched {
    coll_t: f64,
    /// Exit times through the xi and the eta walls (local clock).
    exit: [f64; 2],
    burst: Burst,
    /// Predicted partner and that partner's collision count then.
    partner: [u32; 2],
    /// Side of each pending exit: +1 upper wall, -1 lower wall.
    exit_side: [i8; 2],
}

const _: () = assert!(std::mem::size_of::<Sched>() == 64);

const SCHED_NONE: Sched = Sched {
    coll_t: f64::INFINITY,
    exit: [f64::INFINITY; 2],
    burst: Burst { last: f64::NEG_INFINITY, start: 0.0, count: 0 },
    partner: [u32::MAX, 0],
    exit_side: [1; 2],
};

const PARTICLE_NONE: Particle = Particle { xi: 0.0, eta: 0.0, vx: 0.0, vy: 0.0, t: 0.0 };

/// A cell crossing's destination ([`System::landing`]).
struct Landing {
    cell: (usize, usize),
    shift: f64,
    beyond: [usize; 3],
}

/// What one call of [`System::step`] did.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Event {
    Collision,
    CellCrossing,
    /// A pair event invalidated by a later collision of the partner.
    Stale,
    /// Strain remap gamma -> gamma -/+ 1 with a full rebuild.
    Remap,
    /// Nothing can ever happen again (all disks at rest, say).
    Idle,
}

/// The state of one EDMD trajectory.
pub struct System {
    frame: ShearFrame,
    alpha: f64,
    /// Each disk's scheduled events, one cache line per disk (its state
    /// is in `grid`, with its links).
    sched: Vec<Sched>,
    count: Vec<u32>,
    /// Disks are renumbered in cell order at every rebuild: `id[k]` is the
    /// original index (the order of the initial state) of the disk in slot k,
    /// `slot[i]` the slot of disk i.
    id: Vec<u32>,
    slot: Vec<u32>,
    grid: CellGrid<Particle>,
    queue: CalendarQueue,
    config: Config,
    /// `config.wide` and the CPU has the wide features.
    wide: bool,
    /// Local clock (time since the last rebuild) and total time at local 0.
    now: f64,
    base: f64,
    next_remap: f64,
    collisions: u64,
    events: u64,
    stale: u64,
    max_overlap: f64,
    virial: [f64; 3],
    /// Which software prefetches the loop issues, and its pipeline's state.
    policy: PrefetchPolicy,
    hints: Hints,
    pipeline: Pipeline,
    collisions_at_rebuild: u64,
    events_at_rebuild: u64,
    events_since_collision: u64,
    last_event_time: f64,
    /// Scratch for the event times and the earliest collisions at a rebuild
    /// (no allocation per rebuild).
    times: Vec<f64>,
    best: Vec<(f64, u32)>,
    /// (cos, sin) of 2 pi c w / L for each cell column and row (see `observables`).
    phase_x: Vec<(f64, f64)>,
    phase_y: Vec<(f64, f64)>,
    phase_terms: usize,
    /// Scratch of the renumbering (no allocation per rebuild).
    cell_start: Vec<u32>,
    order: Vec<u32>,
    scratch_particle: Vec<Particle>,
    scratch_u32: Vec<u32>,
    scratch_sched: Vec<Sched>,
}

impl System {
    /// Random initial state from the parameters and the seed only.
    pub fn new(params: &SystemParams, seed: u64) -> Result<Self, SimError> {
        Self::with_config(params, seed, Config::default())
    }

    /// [`System::new`] with other numerics.
    pub fn with_config(params: &SystemParams, seed: u64, config: Config) -> Result<Self, SimError> {
        params.validate()?;
        config.validate()?;
        let n = params.n_particles;
        let l = params.box_side();
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
        let pos = init::place(n, l, &mut rng)?;
        let vel = crate::start::velocities(n, params.initial_temperature, params.initial_stress, &mut rng);
        Self::from_state(l, params.alpha, params.shear_rate, &pos, &vel, config)
    }

    /// A given initial state at strain 0: lab positions in [0, L)^2 and
    /// peculiar velocities. The shear rate may be negative (time reversal).
    pub fn from_state(
        l: f64,
        alpha: f64,
        shear_rate: f64,
        positions: &[(f64, f64)],
        velocities: &[[f64; 2]],
        config: Config,
    ) -> Result<Self, SimError> {
        let n = positions.len();
        if velocities.len() != n || n < 2 {
            return Err(SimError::Internal("state needs >= 2 positions and as many velocities".into()));
        }
        let mut grid = CellGrid::new(l, config.cell_width, n, PARTICLE_NONE).ok_or(SimError::InvalidParameter {
            name: "n_particles / density",
            value: format!("box side {l}"),
            allowed: crate::params::EDMD_MIN_BOX_SIDE_ALLOWED,
        })?;
        for (k, p) in init::particles(positions, velocities).into_iter().enumerate() {
            *grid.item_mut(k) = p;
        }
        let mut s = Self {
            frame: ShearFrame { l, a: shear_rate, gamma0: 0.0 },
            alpha,
            sched: vec![SCHED_NONE; n],
            count: vec![0; n],
            id: (0..n as u32).collect(),
            slot: (0..n as u32).collect(),
            grid,
            queue: CalendarQueue::with_capacity(n),
            config,
            wide: config.wide && crate::wide::available(),
            now: 0.0,
            base: 0.0,
            next_remap: f64::INFINITY,
            collisions: 0,
            events: 0,
            stale: 0,
            max_overlap: 0.0,
            virial: [0.0; 3],
            policy: PrefetchPolicy::Off, // set below, with the queue's part
            hints: PrefetchPolicy::Off.hints(),
            pipeline: Pipeline::EMPTY,
            collisions_at_rebuild: 0,
            events_at_rebuild: 0,
            events_since_collision: 0,
            last_event_time: 0.0,
            times: vec![0.0; n],
            best: vec![(f64::INFINITY, u32::MAX); n],
            phase_x: Vec::new(),
            phase_y: Vec::new(),
            phase_terms: 11,
            cell_start: Vec::new(),
            order: Vec::new(),
            scratch_particle: Vec::new(),
            scratch_u32: Vec::new(),
            scratch_sched: Vec::new(),
        };
        let phases = |cells: usize| {
            (0..cells).map(|c| (2.0 * std::f64::consts::PI * c as f64 / cells as f64).sin_cos()).map(|(s, c)| (c, s)).collect()
        };
        s.phase_x = phases(s.grid.nx);
        s.phase_y = phases(s.grid.ny);
        // offsets within a cell, slightly beyond it by round-off at most
        s.phase_terms = taylor_terms(1.01 * 2.0 * std::f64::consts::PI / s.grid.nx.min(s.grid.ny) as f64);
        s.set_prefetch_policy(PrefetchPolicy::for_n(n));
        s.rebuild(false);
        Ok(s)
    }

    pub fn n(&self) -> usize {
        self.sched.len()
    }
    pub fn box_side(&self) -> f64 {
        self.frame.l
    }
    pub fn shear_rate(&self) -> f64 {
        self.frame.a
    }
    /// Total simulated time.
    pub fn time(&self) -> f64 {
        self.base + self.now
    }
    /// Strain gamma in [-1/2, 1/2]; the Lees-Edwards offset is gamma L mod L.
    pub fn strain(&self) -> f64 {
        self.frame.gamma(self.now)
    }
    pub fn collisions(&self) -> u64 {
        self.collisions
    }
    pub fn events(&self) -> u64 {
        self.events
    }
    pub fn stale_events(&self) -> u64 {
        self.stale
    }
    pub fn max_overlap(&self) -> f64 {
        self.max_overlap
    }
    /// True when the event loop runs its AVX-512 build ([`Config::wide`]).
    pub fn wide(&self) -> bool {
        self.wide
    }
    /// The software prefetches in use.
    pub fn prefetch_policy(&self) -> PrefetchPolicy {
        self.policy
    }

    /// Chooses the software prefetches (by default [`PrefetchPolicy::for_n`]).
    /// They are hints only: the trajectory is the same bit for bit with any
    /// policy, switched at any time.
    pub fn set_prefetch_policy(&mut self, policy: PrefetchPolicy) {
        self.policy = policy;
        self.hints = policy.hints();
        self.queue.set_lookahead(self.hints.queue_lookahead);
        self.queue.set_walk_ahead(self.hints.pipeline);
        self.pipeline.clear();
    }

    pub fn cells(&self) -> (usize, usize) {
        (self.grid.nx, self.grid.ny)
    }

    /// Bytes of the arrays the event loop touches: per-disk records, cell
    /// lists and queue (not the scratch used only at rebuilds). Above the
    /// size that the last-level cache serves quickly, each of an event's
    /// scattered loads waits for memory (see `edmd-bench --latency`).
    pub fn event_loop_bytes(&self) -> usize {
        fn bytes<T>(v: &[T]) -> usize {
            std::mem::size_of_val(v)
        }
        bytes(&self.sched) + bytes(&self.count) + self.grid.bytes() + self.queue.bytes()
    }

    /// Collisional transfer sum r_ij (x) Delta p_i ([xx, xy, yy]) since the last call.
    pub fn take_virial(&mut self) -> [f64; 3] {
        std::mem::take(&mut self.virial)
    }

    /// Every disk streamed to the current time (not stored).
    pub fn current(&self) -> impl Iterator<Item = Particle> + '_ {
        self.grid.items().map(move |p| self.frame.stream(p, self.now))
    }

    /// Sheared-frame positions (xi, eta) in [0, L)^2 and peculiar velocities
    /// now, in the order of the initial state.
    pub fn state(&self) -> Vec<(f64, f64, f64, f64)> {
        let l = self.frame.l;
        self.slot
            .iter()
            .map(|&k| self.frame.stream(self.grid.item(k as usize), self.now))
            .map(|q| (wrap(q.xi, l), wrap(q.eta, l), q.vx, q.vy))
            .collect()
    }

    /// Totals of the peculiar-velocity monomials now.
    pub fn moments(&self) -> MomentSums {
        let mut m = MomentSums::default();
        for q in self.current() {
            m.add(q.vx, q.vy);
        }
        m
    }

    /// Total peculiar momentum and kinetic energy sum V^2 / 2 now.
    pub fn momentum_energy(&self) -> ([f64; 2], f64) {
        self.current().fold(([0.0, 0.0], 0.0), |(p, e), q| ([p[0] + q.vx, p[1] + q.vy], e + 0.5 * (q.vx * q.vx + q.vy * q.vy)))
    }

    /// Lowest Fourier modes in the sheared frame (see [`Homogeneity`]).
    pub fn homogeneity(&self) -> Homogeneity {
        self.observables().1
    }

    /// [`System::moments`] and [`System::homogeneity`] in one pass (what a
    /// sample records).
    ///
    /// The phase k xi of a disk in column c is k (c w + d) with d its offset
    /// in the cell: exp(i k xi) is the column's tabulated exp(i k c w) times
    /// exp(i k d), |k d| <= 2 pi / (cells per side), from a short Taylor
    /// series (6 terms for the paper's 63 cells per side): cheaper than a
    /// library sin_cos per disk, and plain IEEE arithmetic, the same on every
    /// machine.
    pub fn observables(&self) -> (MomentSums, Homogeneity) {
        let l = self.frame.l;
        let k = 2.0 * std::f64::consts::PI / l;
        let g = &self.grid;
        let mut m = MomentSums::default();
        let (mut cx, mut sx, mut cy, mut sy, mut cv, mut sv) = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
        for (i, p) in g.items().enumerate() {
            let q = self.frame.stream(p, self.now);
            m.add(q.vx, q.vy);
            let (col, row) = g.coords_of(i);
            let (c1, s1) = rotate(self.phase_x[col], k * (q.xi - col as f64 * g.wx), self.phase_terms);
            let (c2, s2) = rotate(self.phase_y[row], k * (q.eta - row as f64 * g.wy), self.phase_terms);
            cx += c1;
            sx += s1;
            cy += c2;
            sy += s2;
            cv += q.vx * c2;
            sv += q.vx * s2;
        }
        let n = g.len() as f64;
        let t = m.temperature();
        let h = Homogeneity {
            density_mode_x: cx.hypot(sx) / n,
            density_mode_y: cy.hypot(sy) / n,
            velocity_profile_mode: if t > 0.0 { 2.0 * cv.hypot(sv) / n / t.sqrt() } else { 0.0 },
        };
        (m, h)
    }

    /// Largest overlap 1 - |r_ij| over all pairs now (O(N) via the cells).
    pub fn current_max_overlap(&self) -> f64 {
        let cur: Vec<Particle> = self.current().collect();
        let g = self.frame.gamma(self.now);
        let mut worst: f64 = 0.0;
        for i in 0..cur.len() {
            self.for_neighbours(i, |j| {
                if j > i {
                    let (r, _) = self.frame.relative(&cur[i], &cur[j], g);
                    worst = worst.max(1.0 - (r[0] * r[0] + r[1] * r[1]).sqrt());
                }
            });
        }
        worst
    }

    /// Time reversal: V -> -V and a -> -a (the lab velocities flip).
    pub fn reverse(&mut self) {
        self.rebuild(false);
        for q in self.grid.items_mut() {
            q.vx = -q.vx;
            q.vy = -q.vy;
        }
        self.frame.a = -self.frame.a;
        self.rebuild(false);
    }

    /// Scheduled (collision time, partner, crossing time, direction) of disk
    /// i (original numbering, as the partner), local clock.
    pub fn pending(&self, i: usize) -> (f64, u32, f64, i8) {
        let k = self.slot[i] as usize;
        let p = self.sched(k);
        let side = self.sched[k].exit_side;
        let (cross_t, cross_dir) = if p.exit[0] <= p.exit[1] { (p.exit[0], side[0]) } else { (p.exit[1], 2 * side[1]) };
        let partner = if p.partner == u32::MAX { u32::MAX } else { self.id[p.partner as usize] };
        (p.coll_t, partner, cross_t, cross_dir)
    }

    /// True when no event can ever happen again.
    pub fn is_idle(&mut self) -> bool {
        !self.queue.min().1.is_finite() && !self.next_remap.is_finite()
    }

    /// Processes the next event.
    #[inline(always)]
    pub fn step(&mut self) -> Result<Event, SimError> {
        let (i, t) = self.next_event();
        self.process(i, t)
    }

    /// The earliest queued event (disk, time), with the records of the disks
    /// due after it prefetched: they sit at random places in memory, and
    /// their first loads then overlap this event instead of stalling the next
    /// ones.
    #[inline(always)]
    fn next_event(&mut self) -> (usize, f64) {
        if !self.hints.queue {
            return self.queue.min();
        }
        let (sched, grid) = (&self.sched, &self.grid);
        let next = self.queue.min_hinting(|k| {
            crate::memory_hint::prefetch_line(sched, k);
            grid.prefetch_item(k);
        });
        if self.hints.pipeline {
            self.pipeline_step();
        }
        next
    }

    /// One step of the prefetch pipeline ([`PrefetchPolicy::Pipeline`]):
    /// the first disks of the cells staged at the last pop (their sentinels
    /// have arrived since), then the sentinels of the cells of the disk the
    /// queue's walk named at the last pop (its records have arrived since).
    #[inline(always)]
    fn pipeline_step(&mut self) {
        let g = &self.grid;
        let n = g.len();
        let pipe = &mut self.pipeline;
        for &c in &pipe.staged[..pipe.staged_len] {
            let first = g.head(c as usize) as usize;
            // an empty cell's head is its sentinel: hint disk 0 instead, which
            // is cached, rather than an address beyond the arrays
            let first = select(first < n, first, 0);
            g.prefetch_item(first);
        }
        pipe.staged_len = 0;
        let ahead = pipe.ahead;
        pipe.ahead = self.queue.hinted_ahead();
        if ahead < n {
            self.stage_cells(ahead);
        }
    }

    /// Prefetches the sentinels of the cells that disk k's pending event
    /// will scan, and stages them for [`System::pipeline_step`]: for a
    /// collision the 3x3 block, and the partner's state and [`Sched`] lines,
    /// which nothing else hints; for a crossing the three cells beyond the
    /// one it enters (whose sentinel is prefetched too) and the queue slot it
    /// will be rescheduled into, for the time known once it has crossed.
    #[inline(always)]
    fn stage_cells(&mut self, k: usize) {
        // one disk per pop: `staged` holds at most one 3x3 block
        debug_assert_eq!(self.pipeline.staged_len, 0);
        let b = self.sched[k];
        let eta_first = b.exit[1] < b.exit[0];
        let t_cross = select(eta_first, b.exit[1], b.exit[0]);
        if b.coll_t <= t_cross {
            let j = b.partner[0] as usize;
            self.grid.prefetch_item(j);
            crate::memory_hint::prefetch_line(&self.sched, j);
            let cells = self.stencil(k);
            for (s, c) in self.pipeline.staged.iter_mut().zip(cells) {
                *s = c as u32;
                self.grid.prefetch_cell(c);
            }
            self.pipeline.staged_len = 9;
            return;
        }
        let axis = eta_first as usize;
        let landing = self.landing(k, axis, b.exit_side[axis] > 0);
        let mut q = self.frame.stream(self.grid.item(k), t_cross);
        if axis == 0 {
            q.xi += landing.shift;
        } else {
            q.eta += landing.shift;
        }
        let (t_exit, _) = self.exit_along(axis, &q, landing.cell, t_cross);
        let other = select(eta_first, b.exit[0], b.exit[1]);
        self.queue.prefetch_slot_for(t_exit.min(other).min(b.coll_t));
        let g = &self.grid;
        // the entered cell's sentinel only: `insert_at` reads it but only
        // writes the first disk's record
        g.prefetch_cell(g.index(landing.cell.0, landing.cell.1));
        for (s, c) in self.pipeline.staged.iter_mut().zip(landing.beyond) {
            *s = c as u32;
            g.prefetch_cell(c);
        }
        self.pipeline.staged_len = 3;
    }

    /// Processes the queue's earliest event (i, t) from [`System::next_event`]
    /// (or the strain remap, if that comes first).
    #[inline(always)]
    fn process(&mut self, i: usize, t: f64) -> Result<Event, SimError> {
        if t > self.next_remap {
            self.now = self.next_remap;
            self.rebuild(true);
            return Ok(Event::Remap);
        }
        if !t.is_finite() {
            return Ok(Event::Idle);
        }
        self.now = t;
        let pe = self.sched(i);
        let eta_first = pe.exit[1] < pe.exit[0];
        let cross_t = select(eta_first, pe.exit[1], pe.exit[0]);
        if pe.coll_t <= cross_t {
            let j = pe.partner as usize;
            if self.count[j] != pe.partner_count {
                // i's path and cell are unchanged: only its collisions are re-predicted
                self.stale += 1;
                *self.grid.item_mut(i) = self.frame.stream(self.grid.item(i), t);
                let (best, partner, pc) = self.scan_stencil(i);
                let mut pe = pe;
                (pe.coll_t, pe.partner, pe.partner_count) = (best, partner, pc);
                self.store(i, pe);
                self.queue.set(i, pe.time());
                return Ok(Event::Stale);
            }
            self.events += 1;
            self.collide(i, j)?;
            if self.collisions - self.collisions_at_rebuild
                >= (self.config.rebase_collisions_per_particle * self.sched.len() as f64) as u64
            {
                self.rebuild(false);
            }
            Ok(Event::Collision)
        } else {
            self.events += 1;
            // a cell-crossing loop that makes no progress in time is a bug
            if t > self.last_event_time {
                self.last_event_time = t;
                self.events_since_collision = 0;
            } else {
                self.events_since_collision += 1;
                if self.events_since_collision > 10 * self.sched.len() as u64 + 1000 {
                    return Err(SimError::Internal(format!(
                        "{} cell crossings at the same time t = {}",
                        self.events_since_collision,
                        self.time()
                    )));
                }
            }
            if eta_first {
                self.cross::<1>(i, self.sched[i].exit_side[1]);
            } else {
                self.cross::<0>(i, self.sched[i].exit_side[0]);
            }
            Ok(Event::CellCrossing)
        }
    }

    wide_dispatch! {
        /// Runs until `k` more collisions have happened.
        pub fn advance_collisions(&mut self, k: u64) -> Result<(), SimError>
            = advance_collisions_here, wide build advance_collisions_wide if self.wide
    }

    #[inline(always)]
    fn advance_collisions_here(&mut self, k: u64) -> Result<(), SimError> {
        let target = self.collisions + k;
        while self.collisions < target {
            if self.step()? == Event::Idle {
                break;
            }
        }
        Ok(())
    }

    wide_dispatch! {
        /// Runs until total time `t_end` (no-op if already past it).
        pub fn advance_to(&mut self, t_end: f64) -> Result<(), SimError>
            = advance_to_here, wide build advance_to_wide if self.wide
    }

    #[inline(always)]
    fn advance_to_here(&mut self, t_end: f64) -> Result<(), SimError> {
        loop {
            let local = t_end - self.base;
            // one queue walk per event: the peek is the event processed
            let (i, t) = self.next_event();
            if t.min(self.next_remap) > local {
                if local > self.now {
                    self.now = local;
                }
                return Ok(());
            }
            self.process(i, t)?;
        }
    }

    /// The pending events of i.
    #[inline(always)]
    fn sched(&self, i: usize) -> Pending {
        let b = &self.sched[i];
        let [partner, partner_count] = b.partner;
        Pending { coll_t: b.coll_t, exit: b.exit, partner, partner_count }
    }

    #[inline(always)]
    fn store(&mut self, i: usize, pe: Pending) {
        let b = &mut self.sched[i];
        (b.coll_t, b.exit, b.partner) = (pe.coll_t, pe.exit, [pe.partner, pe.partner_count]);
    }

    #[inline]
    fn for_neighbours(&self, i: usize, mut f: impl FnMut(usize)) {
        let g = &self.grid;
        let (cx, cy) = g.coords_of(i);
        let cols = CellGrid::around(cx, g.nx);
        for row in CellGrid::around(cy, g.ny) {
            let base = row * g.nx;
            for col in cols {
                g.for_each_in(base + col, &mut f);
            }
        }
    }

    /// Earliest collision of i (already at `now`) over the 3x3 block:
    /// (time, partner, partner's collision count).
    #[inline(always)]
    fn scan_stencil(&self, i: usize) -> (f64, u32, u32) {
        let pi = *self.grid.item(i);
        let (best, partner) = self.scan_cells(&pi, self.stencil(i), (f64::INFINITY, u32::MAX));
        (best, partner, self.count_of(partner))
    }

    /// The 3x3 block of cells around i's cell.
    #[inline(always)]
    #[rustfmt::skip]
    fn stencil(&self, i: usize) -> [usize; 9] {
        let g = &self.grid;
        let (cx, cy) = g.coords_of(i);
        let cols = CellGrid::around(cx, g.nx);
        let rows = CellGrid::around(cy, g.ny).map(|r| r * g.nx);
        [
            rows[0] + cols[0], rows[0] + cols[1], rows[0] + cols[2],
            rows[1] + cols[0], rows[1] + cols[1], rows[1] + cols[2],
            rows[2] + cols[0], rows[2] + cols[1], rows[2] + cols[2],
        ]
    }

    /// Collision count of a predicted partner (0 for none).
    #[inline(always)]
    fn count_of(&self, partner: u32) -> u32 {
        // branch-free: the index clamped into range is read only for no partner
        let count = self.count[(partner as usize).min(self.count.len() - 1)];
        select(partner != u32::MAX, count, 0)
    }

    /// [`System::scan_stencil`] of two disks in the same cell (a pair that
    /// has just collided, mostly) in one walk over their common block: each
    /// disk met is streamed once and tested against both, and the lists are
    /// walked once. Same results as two scans, bit for bit.
    #[inline(always)]
    fn scan_stencil_pair(&self, i: usize, j: usize) -> [(f64, u32, u32); 2] {
        debug_assert_eq!(self.grid.cell_of(i), self.grid.cell_of(j));
        let (pi, pj) = (*self.grid.item(i), *self.grid.item(j));
        let gamma = self.frame.gamma(self.now);
        let (mut best_i, mut best_j) = ((f64::INFINITY, u32::MAX), (f64::INFINITY, u32::MAX));
        for c in self.stencil(i) {
            let end = self.grid.end(c);
            let mut k = self.grid.head(c);
            while k != end {
                let pk = self.frame.stream(self.grid.item(k as usize), self.now);
                keep_earlier(&mut best_i, contact_at(&self.frame, self.now, &pi, &pk, gamma), k);
                keep_earlier(&mut best_j, contact_at(&self.frame, self.now, &pj, &pk, gamma), k);
                k = self.grid.next(k as usize);
            }
        }
        [(best_i.0, best_i.1, self.count_of(best_i.1)), (best_j.0, best_j.1, self.count_of(best_j.1))]
    }

    /// Earliest collision of i (at `now`, state `pi`) with the disks of
    /// `cells`, starting from `best` = (time, partner).
    #[inline(always)]
    fn scan_cells<const K: usize>(&self, pi: &Particle, cells: [usize; K], best: (f64, u32)) -> (f64, u32) {
        debug_assert_eq!(pi.t, self.now);
        let gamma = self.frame.gamma(self.now);
        let mut best = best;
        for c in cells {
            let end = self.grid.end(c);
            let mut j = self.grid.head(c);
            while j != end {
                let ju = j as usize;
                // i itself is met too (no test for it): streamed to `now` it is
                // at zero separation, and contact_time(0, 0) is infinite.
                keep_earlier(&mut best, pair_time(&self.frame, self.now, pi, self.grid.item(ju), gamma), j);
                j = self.grid.next(ju);
            }
        }
        best
    }

    /// Next cell crossings of i (already streamed to `now`) through its xi
    /// and its eta walls.
    #[inline(always)]
    fn exits(&self, i: usize) -> [(f64, i8); 2] {
        [self.exit_xi(i), self.exit_eta(i)]
    }

    /// Full predictions for both disks of a collision (already streamed to
    /// `now`): their next crossings first, which need no memory, so that the
    /// queue slots they name (most often the new events' slots: a collision
    /// is rarely followed by another before a crossing) can be prefetched
    /// during the scans; then the earliest collision of each over its 3x3
    /// block, in one walk when they share a cell. Returns the event times.
    #[inline(always)]
    fn predict_pair(&mut self, i: usize, j: usize) -> (f64, f64) {
        let (ei, ej) = (self.exits(i), self.exits(j));
        if self.hints.queue_slot {
            for [(tx, _), (ty, _)] in [ei, ej] {
                self.queue.prefetch_slot_for(tx.min(ty));
            }
        }
        if self.grid.cell_of(i) == self.grid.cell_of(j) {
            let [si, sj] = self.scan_stencil_pair(i, j);
            (self.predict_with(i, si, ei), self.predict_with(j, sj, ej))
        } else {
            let si = self.scan_stencil(i);
            let ti = self.predict_with(i, si, ei);
            let sj = self.scan_stencil(j);
            (ti, self.predict_with(j, sj, ej))
        }
    }

    /// Stores i's prediction (already streamed to `now`): the earliest
    /// collision found by a scan and its `exits`. Returns the event time.
    #[inline(always)]
    fn predict_with(&mut self, i: usize, (best, partner, pc): (f64, u32, u32), exits: [(f64, i8); 2]) -> f64 {
        let [(tx, sx), (ty, sy)] = exits;
        let pe = Pending { coll_t: best, partner, partner_count: pc, exit: [tx, ty] };
        self.sched[i].exit_side = [sx, sy];
        self.store(i, pe);
        pe.time()
    }

    /// Next exit of i (at `now`) through the xi walls of its cell: the path
    /// xi(tau) = xi + B tau - a v_y tau^2 is a parabola (see `ShearFrame::stream`).
    #[inline(always)]
    fn exit_xi(&self, i: usize) -> (f64, i8) {
        self.exit_xi_at(self.grid.item(i), self.grid.coords_of(i).0, self.now)
    }

    /// [`System::exit_xi`] of a disk in state `q` at time `t` in cell column `cx`.
    #[inline(always)]
    fn exit_xi_at(&self, q: &Particle, cx: usize, t: f64) -> (f64, i8) {
        let g = &self.grid;
        let b = q.vx - self.frame.gamma(t) * q.vy;
        let (tx, sx) = exit_time(q.xi, b, self.frame.a * q.vy, cx as f64 * g.wx, (cx + 1) as f64 * g.wx);
        (t + tx, sx)
    }

    /// Next exit of i (at `now`) through the eta walls: a straight line.
    #[inline(always)]
    fn exit_eta(&self, i: usize) -> (f64, i8) {
        self.exit_eta_at(self.grid.item(i), self.grid.coords_of(i).1, self.now)
    }

    /// [`System::exit_eta`] of a disk in state `q` at time `t` in cell row `cy`.
    #[inline(always)]
    fn exit_eta_at(&self, q: &Particle, cy: usize, t: f64) -> (f64, i8) {
        let g = &self.grid;
        let (ty, sy) = exit_time_linear(q.eta, q.vy, cy as f64 * g.wy, (cy + 1) as f64 * g.wy);
        (t + ty, sy)
    }

    /// The collision of i and j at `now` (eq. `collisionRule`): new
    /// velocities, the collisional transfer (virial), the collapse watch, and
    /// new predictions for both.
    #[inline(always)]
    fn collide(&mut self, i: usize, j: usize) -> Result<(), SimError> {
        let t = self.now;
        if self.hints.collision_stencils {
            for k in [i, j] {
                let cells = self.stencil(k);
                // the first and last cell of each row: a row's three sentinels span 48 bytes
                for c in [0, 2, 3, 5, 6, 8] {
                    self.grid.prefetch_cell(cells[c]);
                }
            }
        }
        let mut pi = self.frame.stream(self.grid.item(i), t);
        let mut pj = self.frame.stream(self.grid.item(j), t);
        let (r, g) = self.frame.relative(&pi, &pj, self.frame.gamma(t));
        let dist = (r[0] * r[0] + r[1] * r[1]).sqrt();
        self.max_overlap = self.max_overlap.max(1.0 - dist);
        let dv = collision_impulse(r, g, self.alpha);
        pi.vx += dv[0];
        pi.vy += dv[1];
        pj.vx -= dv[0];
        pj.vy -= dv[1];
        self.virial[0] += r[0] * dv[0];
        self.virial[1] += r[0] * dv[1];
        self.virial[2] += r[1] * dv[1];
        *self.grid.item_mut(i) = pi;
        *self.grid.item_mut(j) = pj;
        self.count[i] = self.count[i].wrapping_add(1);
        self.count[j] = self.count[j].wrapping_add(1);
        self.collisions += 1;
        self.events_since_collision = 0;
        for k in [i, j] {
            let b = &mut self.sched[k].burst;
            if t - b.last < RAPID_DT {
                b.count += 1;
                if b.count >= RAPID_COUNT {
                    let (count, window) = (b.count, t - b.start);
                    let (i, j) = (self.id[i] as usize, self.id[j] as usize);
                    return Err(SimError::InelasticCollapse { i, j, count, window, time: self.time() });
                }
            } else {
                b.count = 0;
                b.start = t;
            }
            b.last = t;
        }
        let (ti, tj) = self.predict_pair(i, j);
        self.queue.set(i, ti);
        self.queue.set(j, tj);
        Ok(())
    }

    /// Moves i into the next cell along `AXIS` (0: xi, 1: eta) on `side`
    /// (+1 or -1) and scans only the newly adjacent column or row, keeping
    /// the collision predicted so far if still valid. Written without
    /// branches on the side: which wall a disk leaves by is a coin toss.
    #[inline(always)]
    fn cross<const AXIS: usize>(&mut self, i: usize, side: i8) {
        let landing = self.landing(i, AXIS, side > 0);
        let mut q = self.frame.stream(self.grid.item(i), self.now);
        if AXIS == 0 {
            q.xi += landing.shift;
        } else {
            q.eta += landing.shift;
        }
        if self.hints.crossing_cells {
            for c in landing.beyond {
                self.grid.prefetch_cell(c);
            }
        }
        *self.grid.item_mut(i) = q;
        self.grid.remove(i);
        self.grid.insert_at(i, landing.cell.0, landing.cell.1);
        let mut pe = self.sched(i);
        (pe.exit[AXIS], self.sched[i].exit_side[AXIS]) = if AXIS == 0 { self.exit_xi(i) } else { self.exit_eta(i) };
        if self.hints.queue_slot {
            // the scans below rarely bring the event forward: i's new slot
            // in the queue is most likely the one for the time known now
            self.queue.prefetch_slot_for(pe.time());
        }
        if pe.coll_t.is_finite() && self.count[pe.partner as usize] != pe.partner_count {
            (pe.coll_t, pe.partner, pe.partner_count) = self.scan_stencil(i);
            self.store(i, pe);
            self.queue.set(i, pe.time());
            return;
        }
        let (best, partner) = self.scan_cells(&q, landing.beyond, (pe.coll_t, pe.partner));
        // (an old partner still valid has partner_count = count[partner])
        (pe.coll_t, pe.partner, pe.partner_count) = (best, partner, self.count_of(partner));
        self.store(i, pe);
        self.queue.set(i, pe.time());
    }

    /// Where disk k lands when it leaves its cell along `axis` (0: xi,
    /// 1: eta) upwards (`up`) or downwards: the new cell's column and row,
    /// the change of its coordinate (nonzero where it wraps round the
    /// torus), and the three cells its 3x3 block newly holds (the column or
    /// row beyond the new cell, on the same side). Without branches on the
    /// side: which wall a disk leaves by is a coin toss.
    #[inline(always)]
    fn landing(&self, k: usize, axis: usize, up: bool) -> Landing {
        let g = &self.grid;
        let (cx, cy) = g.coords_of(k);
        let (c, n) = if axis == 0 { (cx, g.nx) } else { (cy, g.ny) };
        let moved = CellGrid::step(c, n, up);
        let cell = if axis == 0 { (moved, cy) } else { (cx, moved) };
        let beyond = g.beyond(axis, cell, CellGrid::step(moved, n, up));
        Landing { cell, shift: wrap_shift(c, n, up, self.frame.l), beyond }
    }

    /// Next exit through the walls along `axis` of a disk in state `q` at
    /// time `t` in cell `cell` (column, row).
    #[inline(always)]
    fn exit_along(&self, axis: usize, q: &Particle, cell: (usize, usize), t: f64) -> (f64, i8) {
        if axis == 0 { self.exit_xi_at(q, cell.0, t) } else { self.exit_eta_at(q, cell.1, t) }
    }

    /// Predicts every disk's next event (all at `now`) into `sched` and
    /// `times`, testing each pair of the 3x3 blocks once: the cell, then the
    /// forward half of its neighbours (E, NW, N, NE), which with >= 4 cells
    /// per side are distinct and cover each neighbouring pair of cells once.
    /// The contact time is symmetric (exactly: r, g -> -r, -g), so this equals
    /// a per-disk prediction up to the order in which equal times are met.
    fn predict_all(&mut self) {
        let gamma = self.frame.gamma(self.now);
        let (nx, ny) = (self.grid.nx, self.grid.ny);
        self.best.fill((f64::INFINITY, u32::MAX));
        let (frame, now, grid, best) = (&self.frame, self.now, &self.grid, &mut self.best);
        let mut test = |i: usize, j: usize| {
            let t = pair_time(frame, now, grid.item(i), grid.item(j), gamma);
            if t < best[i].0 {
                best[i] = (t, j as u32);
            }
            if t < best[j].0 {
                best[j] = (t, i as u32);
            }
        };
        for cy in 0..ny {
            let up = if cy + 1 == ny { 0 } else { cy + 1 };
            for cx in 0..nx {
                let [left, _, right] = CellGrid::around(cx, nx);
                let forward = [cy * nx + right, up * nx + left, up * nx + cx, up * nx + right];
                let home = cy * nx + cx;
                let home_end = grid.end(home);
                let mut i = grid.head(home);
                while i != home_end {
                    let iu = i as usize;
                    let mut j = grid.next(iu);
                    while j != home_end {
                        test(iu, j as usize);
                        j = grid.next(j as usize);
                    }
                    for c in forward {
                        let end = grid.end(c);
                        let mut j = grid.head(c);
                        while j != end {
                            test(iu, j as usize);
                            j = grid.next(j as usize);
                        }
                    }
                    i = grid.next(iu);
                }
            }
        }
        for i in 0..self.sched.len() {
            let (coll_t, partner) = self.best[i];
            let partner_count = self.count_of(partner);
            let (tx, sx) = self.exit_xi(i);
            let (ty, sy) = self.exit_eta(i);
            self.sched[i].exit_side = [sx, sy];
            let pe = Pending { coll_t, exit: [tx, ty], partner, partner_count };
            self.store(i, pe);
            self.times[i] = pe.time();
        }
    }

    /// Renumbers the disks (all at local time 0, wrapped) in the order of
    /// their cells, row by row: disks that can meet are then close in
    /// memory, and the sums over disks follow this order. The states
    /// move with the cell lists, which are rebuilt in the new numbering, and
    /// each [`Sched`] line moves whole: of it only the collapse watch
    /// survives a rebuild (the predictions are redone next), but one 64-byte
    /// copy per disk is simpler than gathering the watch apart.
    fn renumber_by_cell(&mut self) {
        let n = self.sched.len();
        let cells = self.grid.nx * self.grid.ny;
        // each disk located once; counting sort by cell, stable in slot order
        let located = &mut self.scratch_u32;
        located.clear();
        located.extend(self.grid.items().map(|p| self.grid.locate(p.xi, p.eta) as u32));
        let start = &mut self.cell_start;
        start.clear();
        start.resize(cells + 1, 0);
        for &c in located.iter() {
            start[c as usize + 1] += 1;
        }
        for c in 0..cells {
            start[c + 1] += start[c];
        }
        let order = &mut self.order;
        order.resize(n, 0);
        for (k, &c) in located.iter().enumerate() {
            order[start[c as usize] as usize] = k as u32;
            start[c as usize] += 1;
        }
        // rebin in the new numbering: slot k holds the disk located[order[k]]
        self.grid.renumber(order, located, &mut self.scratch_particle);
        permute(&mut self.sched, order, &mut self.scratch_sched);
        permute(&mut self.count, order, &mut self.scratch_u32);
        permute(&mut self.id, order, &mut self.scratch_u32);
        for (k, &i) in self.id.iter().enumerate() {
            self.slot[i as usize] = k as u32;
        }
    }

    /// Streams every disk to `now`, optionally remaps the strain by one unit,
    /// rebases the clock to 0, rebins and re-predicts everything.
    fn rebuild(&mut self, remap: bool) {
        let now = self.now;
        let l = self.frame.l;
        let a = self.frame.a;
        let shift = if remap { a.signum() } else { 0.0 };
        for q in self.grid.items_mut() {
            let mut s = self.frame.stream(q, now);
            s.xi = wrap(s.xi + shift * (s.eta - 0.5 * l), l);
            s.eta = wrap(s.eta, l);
            s.t = 0.0;
            *q = s;
        }
        self.frame.gamma0 = if remap { -0.5 * a.signum() } else { self.frame.gamma(now) };
        for b in self.sched.iter_mut().map(|s| &mut s.burst) {
            b.last -= now;
            b.start -= now;
        }
        let rate = if now > 0.0 { (self.events - self.events_at_rebuild) as f64 / now } else { 0.0 };
        self.base += now;
        self.now = 0.0;
        self.last_event_time = 0.0;
        self.renumber_by_cell();
        // the disk named ahead was numbered before (the queue's walk
        // starts again too)
        self.pipeline.clear();
        self.predict_all();
        self.queue.rebuild(&self.times, 0.0, rate);
        self.next_remap = if a != 0.0 { (0.5 * a.signum() - self.frame.gamma0) / a } else { f64::INFINITY };
        self.collisions_at_rebuild = self.collisions;
        self.events_at_rebuild = self.events;
    }
}

/// `v[k] = old v[order[k]]`, through a reused scratch vector.
fn permute<T: Copy>(v: &mut Vec<T>, order: &[u32], scratch: &mut Vec<T>) {
    scratch.clear();
    scratch.extend(order.iter().map(|&k| v[k as usize]));
    std::mem::swap(v, scratch);
}

/// Number of Taylor terms [`rotate`] needs for |x| <= `max_x` (<= pi/2):
/// the first omitted term of cos, x^(2m) / (2m)!, below 1e-17.
fn taylor_terms(max_x: f64) -> usize {
    let mut term = 1.0;
    for m in 1..=11 {
        term *= max_x * max_x / ((2 * m - 1) * (2 * m)) as f64;
        if term < 1e-17 {
            return m;
        }
    }
    11
}

/// (cos, sin) of a + x from (cos a, sin a) and a small x (|x| <= pi/2), by
/// the Taylor series of cos x and sin x with `terms` (<= 11, see
/// [`taylor_terms`]) terms after the leading one.
#[inline]
fn rotate((ca, sa): (f64, f64), x: f64, terms: usize) -> (f64, f64) {
    // 1 / ((2k-1) 2k) and 1 / (2k (2k+1)) for k = 11 down to 1 (Horner)
    const INV_C: [f64; 11] = {
        let mut t = [0.0; 11];
        let mut i = 0;
        while i < 11 {
            let k = (11 - i) as f64;
            t[i] = 1.0 / ((2.0 * k - 1.0) * (2.0 * k));
            i += 1;
        }
        t
    };
    const INV_S: [f64; 11] = {
        let mut t = [0.0; 11];
        let mut i = 0;
        while i < 11 {
            let k = (11 - i) as f64;
            t[i] = 1.0 / ((2.0 * k) * (2.0 * k + 1.0));
            i += 1;
        }
        t
    };
    let x2 = x * x;
    let (mut c, mut s) = (1.0, 1.0);
    for i in 11 - terms..11 {
        c = 1.0 - x2 * INV_C[i] * c;
        s = 1.0 - x2 * INV_S[i] * s;
    }
    let s = s * x;
    (ca * c - sa * s, sa * c + ca * s)
}

/// Contact time (absolute, local clock `now`) of `pi`, already at `now`, with
/// `pj` streamed there.
#[inline(always)]
fn pair_time(frame: &ShearFrame, now: f64, pi: &Particle, pj: &Particle, gamma: f64) -> f64 {
    contact_at(frame, now, pi, &frame.stream(pj, now), gamma)
}

/// The change of coordinate (-L, L or 0) of a disk that leaves column or row
/// `c` of `n` upwards (`up`) or downwards: nonzero where it wraps round the
/// torus.
#[inline(always)]
fn wrap_shift(c: usize, n: usize, up: bool, l: f64) -> f64 {
    select(up & (c + 1 == n), -l, select(!up & (c == 0), l, 0.0))
}

/// Contact time (absolute) of two disks both at `now`.
#[inline(always)]
fn contact_at(frame: &ShearFrame, now: f64, pi: &Particle, pj: &Particle, gamma: f64) -> f64 {
    let (r, g) = frame.relative(pi, pj, gamma);
    now + contact_time(r, g)
}

/// Keeps (t, k) in `best` = (time, partner) if t is earlier, without a branch.
#[inline(always)]
fn keep_earlier(best: &mut (f64, u32), t: f64, k: u32) {
    let better = t < best.0;
    *best = (select(better, t, best.0), select(better, k, best.1));
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The tabulated phases against library sin/cos of the positions, and the
    /// one-pass moments against `moments`, on a sheared system mid-run (disks
    /// spread over all cells, strain nonzero), for a coarse and a fine grid.
    #[test]
    fn one_pass_observables_match_the_direct_sums() {
        for (n, cell_width) in [(300, 5.0), (40, 1.2)] {
            let params = SystemParams {
                n_particles: n,
                density: 0.05,
                alpha: 0.9,
                shear_rate: 0.02,
                initial_temperature: 1.0,
                initial_stress: None,
            };
            let config = Config { cell_width, ..Config::default() };
            let mut s = System::with_config(&params, 11, config).unwrap();
            s.advance_collisions(5 * n as u64).unwrap();
            let (m, h) = s.observables();
            assert_eq!(m, s.moments());
            let l = s.box_side();
            let k = 2.0 * std::f64::consts::PI / l;
            let (mut cx, mut sx, mut cy, mut sy, mut cv, mut sv) = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
            for (xi, eta, vx, _) in s.state() {
                let (s1, c1) = (k * xi).sin_cos();
                let (s2, c2) = (k * eta).sin_cos();
                (cx, sx, cy, sy) = (cx + c1, sx + s1, cy + c2, sy + s2);
                (cv, sv) = (cv + vx * c2, sv + vx * s2);
            }
            let nf = n as f64;
            let t = m.temperature();
            let want = [cx.hypot(sx) / nf, cy.hypot(sy) / nf, 2.0 * cv.hypot(sv) / nf / t.sqrt()];
            let got = [h.density_mode_x, h.density_mode_y, h.velocity_profile_mode];
            for (g, w) in got.iter().zip(want) {
                assert!((g - w).abs() < 1e-13, "{got:?} vs {want:?} (cells {:?})", s.cells());
            }
        }
    }

    /// Prefetches are hints only: under every policy, and with the policy
    /// switched at every step, the trajectory is the same bit for bit.
    #[test]
    fn prefetch_policies_change_nothing() {
        let params = SystemParams {
            n_particles: 400,
            density: 0.02,
            alpha: 0.9,
            shear_rate: 0.01,
            initial_temperature: 0.1,
            initial_stress: None,
        };
        let new = |policy| {
            let mut s = System::new(&params, 5).unwrap();
            s.set_prefetch_policy(policy);
            s
        };
        assert_eq!(System::new(&params, 5).unwrap().prefetch_policy(), PrefetchPolicy::Hints);
        let mut runs: Vec<System> = PrefetchPolicy::ALL.into_iter().map(new).collect();
        runs.push(new(PrefetchPolicy::Off));
        let switched = runs.len() - 1;
        let bits = |s: &System| s.state().iter().flat_map(|q| [q.0, q.1, q.2, q.3]).map(f64::to_bits).collect::<Vec<_>>();
        for round in 0..5usize {
            for s in &mut runs[..switched] {
                s.advance_collisions(2000).unwrap();
            }
            for k in 0..2000usize {
                runs[switched].set_prefetch_policy(PrefetchPolicy::ALL[(7 * k + round) % PrefetchPolicy::ALL.len()]);
                runs[switched].advance_collisions(1).unwrap();
            }
            let want = bits(&runs[0]);
            for s in &runs[1..] {
                assert_eq!(s.collisions(), runs[0].collisions());
                assert_eq!(s.time().to_bits(), runs[0].time().to_bits());
                assert_eq!(bits(s), want);
            }
        }
    }

    #[test]
    fn taylor_terms_cover_the_cell_phase() {
        for x in [0.01, 0.1, 0.5, 1.0, std::f64::consts::FRAC_PI_2] {
            let m = taylor_terms(x);
            let (c, s) = rotate((1.0, 0.0), x, m);
            assert!((c - x.cos()).abs() < 4e-16 && (s - x.sin()).abs() < 4e-16, "{x}: {m} terms");
        }
        assert_eq!(taylor_terms(2.0 * std::f64::consts::PI / 63.0), 6);
    }
}
