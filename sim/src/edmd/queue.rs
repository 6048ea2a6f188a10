//! Event queues holding exactly one scheduled time per particle.
//!
//! Each particle owns one slot, so rescheduling replaces its entry in place and
//! stale entries never accumulate; validity of a pair event is checked on pop
//! through the partner's collision counter (see `engine`).
//!
//! [`CalendarQueue`] (Brown 1988) has O(1) expected cost per operation when
//! the bucket width tracks the event rate; [`TournamentTree`] is the
//! O(log N) alternative, kept for comparison (`edmd-bench --queue tree`).

use super::collision::select;

pub trait EventQueue {
    fn with_capacity(n: usize) -> Self;
    /// Replaces all entries; `now` is the current time, `rate` the expected
    /// number of events per unit time (0 if unknown).
    fn rebuild(&mut self, times: &[f64], now: f64, rate: f64);
    fn set(&mut self, i: usize, t: f64);
    /// The earliest entry (index, time); time is infinite if nothing is scheduled.
    fn min(&mut self) -> (usize, f64);
    /// [`EventQueue::min`], calling `hint` with particles whose events are
    /// due soon after it, so that the caller can prefetch their data. Hints
    /// change nothing in the queue or in the order of events.
    #[inline(always)]
    fn min_hinting(&mut self, hint: impl FnMut(usize)) -> (usize, f64) {
        let _ = hint;
        self.min()
    }
    /// Prefetches what [`EventQueue::set`] to time `t` would touch first
    /// (a hint only).
    #[inline(always)]
    fn prefetch_for(&self, t: f64) {
        let _ = t;
    }
    /// After [`EventQueue::min_hinting`] with [`EventQueue::set_walk_ahead`]:
    /// particles whose events come several events later and that it has
    /// just hinted (usize::MAX for none). A guess for prefetching only.
    #[inline(always)]
    fn hinted_ahead(&self) -> [usize; 2] {
        [usize::MAX; 2]
    }
    /// Walk and hint the lists of buckets a few days ahead
    /// ([`EventQueue::hinted_ahead`]), if the queue can.
    fn set_walk_ahead(&mut self, on: bool) {
        let _ = on;
    }
    /// Hint further ahead in [`EventQueue::min_hinting`] (if the queue can).
    fn set_lookahead(&mut self, on: bool) {
        let _ = on;
    }
    /// Bytes of the arrays the event loop touches (for the cost analysis of
    /// `edmd-bench`).
    fn bytes(&self) -> usize;
}

/// Mean number of due events per calendar bucket (bucket width = this / event rate).
pub const BUCKET_EVENTS: f64 = 2.0;

/// A particle's entry (its time, infinite when not queued, and its links)
/// or a bucket's sentinel, in 16 bytes: four to a cache line.
#[derive(Debug, Clone, Copy)]
struct Node {
    time: f64,
    next: u32,
    prev: u32,
}

/// Calendar queue with unsorted buckets.
///
/// Each bucket is a circular doubly linked list through its own sentinel
/// node (nodes `n..n + buckets`), and the particles with no finite time sit
/// on one more such list, so linking and unlinking never test for an end of
/// list: such tests are coin tosses for the branch predictor when buckets
/// hold one or two entries. (Array buckets were measured too: with lazy
/// deletion, more instructions and more cache misses; with one cache line
/// per bucket, swap-remove and a spill list, the same trajectory bit for bit
/// but 0.8x at N = 2000 and slower still at 1e5.)
#[derive(Debug, Clone)]
pub struct CalendarQueue {
    node: Vec<Node>,
    n: usize,
    mask: usize,
    inv_width: f64,
    cur: i64,
    finite: usize,
    /// Hint the second entry of the next bucket too.
    lookahead: bool,
    /// [`EventQueue::set_walk_ahead`]: two walks over the lists of the
    /// buckets [`WALK_AHEAD_DAYS`] and one more day ahead of the current one,
    /// one for the even and one for the odd day, one entry per pop each
    /// (the node of the entry reached at one pop is prefetched then and read
    /// at the next); `walk` holds the entries reached at the last pop (or
    /// the sentinel that ended a walk).
    walk_ahead: bool,
    walk_day: [i64; 2],
    walk: [usize; 2],
}

/// How far ahead, in calendar days (about two events each), the walks of
/// [`EventQueue::set_walk_ahead`] run: far enough that the prefetching
/// stages built on them finish before the events come (3 and 5 measured
/// the same at N = 1e5, 2 less). With one walk instead of two, 60% of the
/// events had been through the whole pipeline, and it gained 1.08-1.10x
/// at 1e5 instead of 1.12-1.14x. With two, the pipeline stages the disk
/// of 86.5% of the events at 1e5 (counted exactly, with the staged event
/// time: `--collisions-per-particle 6`, 4.05e6 pops); three and four walks,
/// each over every third or fourth day, stage 95.7% with three but ran
/// 0.94x (`scripts/bench-ab`, 40 rounds, a copy of the two-walk binary at
/// 1.005). A guess, not measured: the events they add were scheduled
/// only a few pops earlier, when their disks' lines were read, and those
/// lines are still in the cache.
const WALK_AHEAD_DAYS: i64 = 3;

impl CalendarQueue {
    /// Sentinel of the list of particles with no finite time.
    #[inline(always)]
    fn never(&self) -> usize {
        self.n + self.mask + 1
    }

    #[inline(always)]
    fn unlink(&mut self, i: usize) {
        let Node { time, next, prev } = self.node[i];
        self.node[prev as usize].next = next;
        self.node[next as usize].prev = prev;
        self.finite -= time.is_finite() as usize;
    }

    /// Puts i at the front of the list whose sentinel is `s`.
    #[inline(always)]
    fn push_front(&mut self, s: usize, i: usize, time: f64) {
        let first = self.node[s].next;
        self.node[i] = Node { time, next: first, prev: s as u32 };
        self.node[first as usize].prev = i as u32;
        self.node[s].next = i as u32;
    }

    #[inline(always)]
    fn link(&mut self, i: usize, t: f64) {
        if !t.is_finite() {
            let s = self.never();
            self.push_front(s, i, t);
            return;
        }
        let s = self.bucket_of(t);
        self.push_front(s, i, t);
        self.finite += 1;
    }

    /// The calendar day of time `t` (i64::MAX for infinity). An entry is
    /// due when its day is not after `cur`: it was linked into the bucket of
    /// the later of its day and the `cur` of then, and `cur` never goes back
    /// between rebuilds, so the day alone decides (no key is stored).
    #[inline(always)]
    fn key(&self, t: f64) -> i64 {
        // times are >= 0 on the rebased clock, so truncation is the floor;
        // the cast saturates at infinity
        (t * self.inv_width) as i64
    }

    /// The sentinel of the bucket for finite time `t`.
    #[inline(always)]
    fn bucket_of(&self, t: f64) -> usize {
        self.n + ((self.key(t).max(self.cur) as usize) & self.mask)
    }

    /// Empties every list and resets the sentinels.
    fn clear(&mut self) {
        for (s, nd) in self.node.iter_mut().enumerate().skip(self.n) {
            *nd = Node { time: f64::INFINITY, next: s as u32, prev: s as u32 };
        }
        self.finite = 0;
    }
}

impl EventQueue for CalendarQueue {
    fn with_capacity(n: usize) -> Self {
        // 2-4 buckets per particle: with 16-byte nodes, N, N/2 and 4N buckets
        // measured 0.98x, 0.93x and 1.00x at N = 1e5
        let nb = (2 * n).next_power_of_two().max(16);
        let unqueued = Node { time: f64::INFINITY, next: 0, prev: 0 };
        let mut q = Self {
            node: vec![unqueued; n + nb + 1],
            n,
            mask: nb - 1,
            inv_width: 1.0,
            cur: 0,
            finite: 0,
            lookahead: false,
            walk_ahead: false,
            walk_day: [i64::MIN; 2],
            walk: [usize::MAX; 2],
        };
        q.clear();
        for i in 0..n {
            let s = q.never();
            q.push_front(s, i, f64::INFINITY);
        }
        q
    }

    fn rebuild(&mut self, times: &[f64], now: f64, rate: f64) {
        assert_eq!(times.len(), self.n, "one time per particle");
        let rate = if rate > 0.0 && rate.is_finite() {
            rate
        } else {
            // each particle's next event is about its mean horizon ahead
            let (s, c) = times.iter().filter(|t| t.is_finite()).fold((0.0, 0usize), |(s, c), t| (s + (t - now).max(0.0), c + 1));
            if c == 0 || s <= 0.0 { 1.0 } else { (c * c) as f64 / s }
        };
        // about BUCKET_EVENTS due events per bucket
        let width = BUCKET_EVENTS / rate;
        self.inv_width = 1.0 / width;
        self.clear();
        self.cur = (now * self.inv_width) as i64;
        for (i, &t) in times.iter().enumerate() {
            self.link(i, t);
        }
    }

    // always inlined: one call per event, and the event loop's AVX-512
    // build (`crate::wide`) compiles only what is inlined into it
    #[inline(always)]
    fn set(&mut self, i: usize, t: f64) {
        self.unlink(i);
        self.link(i, t);
    }

    #[inline(always)]
    fn min(&mut self) -> (usize, f64) {
        self.min_hinting(|_| {})
    }

    fn bytes(&self) -> usize {
        std::mem::size_of_val(self.node.as_slice())
    }

    fn set_lookahead(&mut self, on: bool) {
        self.lookahead = on;
    }

    fn set_walk_ahead(&mut self, on: bool) {
        self.walk_ahead = on;
        (self.walk_day, self.walk) = ([i64::MIN; 2], [usize::MAX; 2]);
    }

    #[inline(always)]
    fn hinted_ahead(&self) -> [usize; 2] {
        // One 8-byte load per entry, as `min_hinting` stored them: the
        // compiler's 16-byte load of both could not take its data from those
        // two stores and waited for them to reach the cache, behind every
        // older store in the buffer, some of them to lines still in memory.
        let w = |j: usize| {
            // SAFETY: a read of an initialized field through a reference;
            // volatile only keeps the two reads apart
            let w = unsafe { std::ptr::read_volatile(&self.walk[j]) };
            select(w < self.n, w, usize::MAX)
        };
        [w(0), w(1)]
    }

    /// The sentinel of the bucket for `t` (the list that `set` links into).
    #[inline(always)]
    fn prefetch_for(&self, t: f64) {
        crate::prefetch::prefetch(&self.node, self.bucket_of(t));
    }

    /// Hints every entry of the current bucket (the ones met while looking
    /// for the minimum; the others due in it come next) and the first entry
    /// of the next bucket, read from its sentinel (the sentinels are visited
    /// in order, so that read hits the cache), and with
    /// [`EventQueue::set_lookahead`] the second entry of the next bucket too,
    /// read from the first (prefetched at the pops before). At the paper's
    /// parameters the disk of an event had been hinted at the pop before in
    /// 78% of pops without the lookahead (N = 2000 and 2e4), 82% with it; it
    /// gains 1.01-1.03x at N = 1e5 and costs a little at 2000 (see
    /// `engine::prefetch`; hinting the first entry two buckets on when the
    /// next bucket is empty added nothing measurable: the lookahead gained
    /// 1.015-1.019x with it, 1.012-1.017x without).
    /// Walking the next bucket's whole list to cover more was measured
    /// slower: its nodes are themselves cache misses. With the walks on
    /// ([`EventQueue::set_walk_ahead`]) the hints of the current bucket's
    /// entries still pay: leaving them out measured 0.98x at N = 1e5.
    #[inline(always)]
    fn min_hinting(&mut self, mut hint: impl FnMut(usize)) -> (usize, f64) {
        if self.finite == 0 {
            return (0, f64::INFINITY);
        }
        let mut scanned = 0usize;
        loop {
            let s = self.n + ((self.cur as usize) & self.mask);
            let mut best = s;
            let mut bt = f64::INFINITY;
            // due: day <= cur, i.e. t * inv_width < cur + 1 (the same product
            // that `key` truncates, so the same decision without a conversion)
            let day_end = (self.cur + 1) as f64;
            let mut k = self.node[s].next as usize;
            while k != s {
                let nd = &self.node[k];
                hint(k);
                // entries of a later year share the bucket; the earliest due one wins
                let better = (nd.time * self.inv_width < day_end) & (nd.time < bt);
                bt = select(better, nd.time, bt);
                best = select(better, k, best);
                k = nd.next as usize;
            }
            if best != s {
                let next = self.node[self.n + (((self.cur + 1) as usize) & self.mask)].next as usize;
                // one more entry of each bucket walked ahead: its
                // node was prefetched at the last pop
                for j in 0..2 * self.walk_ahead as usize {
                    let first = self.cur + WALK_AHEAD_DAYS;
                    let target = first + ((first & 1) != j as i64) as i64;
                    // start the target day's list, step on, or stay at the
                    // end (its sentinel), chosen without branches: at about
                    // two entries a day each case is a coin toss (valgrind's
                    // branch model at N = 2000, the pipeline forced on: 17.7
                    // fewer mispredictions and 243 more instructions per
                    // collision; at 1e5 1.012x and 1.017x, `--prefetch-ab`
                    // with the choice as a temporary bit, 500 and 300
                    // chunks of 0.1, the same bits twice 1.001x)
                    let restart = self.walk_day[j] != target;
                    let at = self.walk[j];
                    let ended = !restart & (at >= self.n);
                    let from = select(restart, self.n + ((target as usize) & self.mask), at);
                    let w = select(ended, at, self.node[from].next as usize);
                    self.walk_day[j] = target;
                    self.walk[j] = w;
                    // an ended walk hints disk 0 instead, whose lines are cached
                    let w = select(w < self.n, w, 0);
                    crate::prefetch::prefetch(&self.node, w);
                    hint(w);
                }
                // the walks named the next bucket's entries days ago (hinting
                // its first entry again as well: 0.99x at N = 1e5)
                if next < self.n && !self.walk_ahead {
                    crate::prefetch::prefetch(&self.node, next);
                    hint(next);
                    if self.lookahead {
                        let after = self.node[next].next as usize;
                        if after < self.n {
                            crate::prefetch::prefetch(&self.node, after);
                            hint(after);
                        }
                    }
                }
                return (best, bt);
            }
            self.cur += 1;
            scanned += 1;
            if scanned > self.mask {
                // a whole year empty: jump straight to the earliest entry
                self.cur = self.node[..self.n].iter().map(|nd| self.key(nd.time)).min().unwrap_or(i64::MAX);
                scanned = 0;
            }
        }
    }
}

/// Complete binary tournament tree over the particles' times.
#[derive(Debug, Clone)]
pub struct TournamentTree {
    leaves: usize,
    time: Vec<f64>,
    node: Vec<u32>,
}

impl TournamentTree {
    #[inline]
    fn winner(&self, a: u32, b: u32) -> u32 {
        if self.time[b as usize] < self.time[a as usize] { b } else { a }
    }
}

impl EventQueue for TournamentTree {
    fn with_capacity(n: usize) -> Self {
        let leaves = n.next_power_of_two().max(2);
        let mut t = Self { leaves, time: vec![f64::INFINITY; leaves], node: vec![0; 2 * leaves] };
        for i in 0..leaves {
            t.node[leaves + i] = i as u32;
        }
        t
    }

    fn rebuild(&mut self, times: &[f64], _now: f64, _rate: f64) {
        self.time[..times.len()].copy_from_slice(times);
        for k in (1..self.leaves).rev() {
            self.node[k] = self.winner(self.node[2 * k], self.node[2 * k + 1]);
        }
    }

    #[inline]
    fn set(&mut self, i: usize, t: f64) {
        self.time[i] = t;
        let mut k = (self.leaves + i) / 2;
        while k >= 1 {
            self.node[k] = self.winner(self.node[2 * k], self.node[2 * k + 1]);
            k /= 2;
        }
    }

    fn bytes(&self) -> usize {
        std::mem::size_of_val(self.time.as_slice()) + std::mem::size_of_val(self.node.as_slice())
    }

    #[inline]
    fn min(&mut self) -> (usize, f64) {
        let w = self.node[1] as usize;
        (w, self.time[w])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Both queues against a linear scan on a random schedule/pop sequence;
    /// `min_hinting` against `min` (same answer, hints only of queued
    /// particles due no earlier). Returns the fraction of pops whose
    /// particle was hinted at the pop before.
    fn exercise<Q: EventQueue + Clone>() -> f64 {
        let n = 300;
        let mut rnd = crate::edmd::test_uniform(12345u64);
        let mut times: Vec<f64> = (0..n).map(|_| rnd() * 10.0).collect();
        times[7] = f64::INFINITY;
        let mut q = Q::with_capacity(n);
        q.rebuild(&times, 0.0, 0.0);
        let (mut hinted, mut foreseen) = (Vec::new(), 0usize);
        let steps = 20_000;
        for step in 0..steps {
            let mut plain = q.clone();
            let (i, t) = plain.min();
            foreseen += hinted.contains(&i) as usize;
            hinted.clear();
            assert_eq!(q.min_hinting(|k| hinted.push(k)), (i, t), "step {step}");
            for &k in &hinted {
                assert!(k < n && times[k].is_finite() && times[k] >= t, "step {step}: hint {k}");
            }
            let (ri, rt) = times.iter().enumerate().fold((0, f64::INFINITY), |a, (k, &x)| if x < a.1 { (k, x) } else { a });
            assert_eq!(t, rt, "step {step}");
            assert_eq!(times[i], rt);
            let _ = ri;
            let now = t;
            // reschedule the popped one and sometimes another into the future
            let nt = if step % 97 == 0 { f64::INFINITY } else { now + rnd() * rnd() * 30.0 };
            times[i] = nt;
            q.set(i, nt);
            if step % 3 == 0 {
                let j = (rnd() * n as f64) as usize % n;
                // sometimes due at once (a pair found overlapping)
                let nt = if step % 15 == 0 { now } else { now + rnd() * 5.0 };
                times[j] = nt;
                q.set(j, nt);
            }
        }
        foreseen as f64 / steps as f64
    }

    #[test]
    fn calendar_queue_pops_in_order() {
        let foreseen = exercise::<CalendarQueue>();
        // the hints are worth their cost only if they often name the next event
        assert!(foreseen > 0.5, "next event hinted at {foreseen:.3} of the pops");
    }

    /// The walks ahead ([`EventQueue::set_walk_ahead`]) change no pop, name
    /// only queued particles whose events are still to come, most of them
    /// due 3 or 4 days on, and reach most events some pops before they come:
    /// what the engine's pipeline needs to be worth its cost.
    #[test]
    fn walks_ahead_name_events_several_pops_early() {
        let n = 2000;
        let mut rnd = crate::edmd::test_uniform(99u64);
        // about the engine's regime: ~2 due entries per bucket, times spread
        // over a horizon of many buckets
        let mut times: Vec<f64> = (0..n).map(|_| rnd() * n as f64).collect();
        let mut q = CalendarQueue::with_capacity(n);
        q.rebuild(&times, 0.0, 1.0);
        let mut plain = q.clone();
        q.set_walk_ahead(true);
        let (steps, mut in_window, mut named, mut early) = (20_000, 0usize, 0usize, 0usize);
        let mut recent: Vec<[usize; 2]> = Vec::new();
        for _ in 0..steps {
            let (i, t) = q.min_hinting(|_| {});
            assert_eq!(plain.min(), (i, t));
            // named at least two pops before: in time for the pipeline's stages
            early += recent.iter().rev().skip(1).any(|a| a.contains(&i)) as usize;
            for k in q.hinted_ahead() {
                if k != usize::MAX {
                    assert!(k < n && times[k] >= t);
                    named += 1;
                    in_window += matches!(q.key(times[k]) - q.cur, 3 | 4) as usize;
                }
            }
            recent.push(q.hinted_ahead());
            if recent.len() > 32 {
                recent.remove(0);
            }
            let nt = t + rnd() * 2.0 * n as f64;
            times[i] = nt;
            q.set(i, nt);
            plain.set(i, nt);
        }
        let (in_window, early) = (in_window as f64 / named as f64, early as f64 / steps as f64);
        assert!(named > steps / 2, "{named} entries named in {steps} pops");
        eprintln!(
            "walks ahead: {named} named in {steps} pops, {in_window:.3} due 3 or 4 days on, {early:.3} of pops named early"
        );
        assert!(in_window > 0.9, "{in_window:.3} of the named entries due 3 or 4 days on");
        assert!(early > 0.5, "{early:.3} of the pops named two or more pops before");
    }

    #[test]
    fn tournament_tree_pops_in_order() {
        assert_eq!(exercise::<TournamentTree>(), 0.0, "the tree gives no hints");
    }
}
