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
    /// change nothing in the queue or in the order of events. (With
    /// [`EventQueue::set_walk_ahead`] the walk's hint may be any particle:
    /// one due days on, in a later year or never, or particle 0 while the
    /// walk stands on a sentinel, which has no branch to skip it.)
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
    /// a particle whose event comes several events later and that it has
    /// just hinted (usize::MAX for none). A guess for prefetching only.
    #[inline(always)]
    fn hinted_ahead(&self) -> usize {
        usize::MAX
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
    /// [`EventQueue::set_walk_ahead`]: one walk over the buckets' lists,
    /// day after day, some days ahead of the current one ([`WALK_DAYS`]), one
    /// entry per pop (the node of the entry reached at one pop is prefetched
    /// then and read at the next). `walk` is the entry reached, or the
    /// sentinel of `walk_day` once that day's list is done; `walk_out` the
    /// entry named at the last pop (usize::MAX for none).
    walk_ahead: bool,
    walk_day: i64,
    walk: usize,
    walk_out: usize,
}

/// The walk of [`EventQueue::set_walk_ahead`], in calendar days (about two
/// events, so about two pops, each) ahead of the current one: it starts
/// `WALK_DAYS.1` ahead, starts there again when it has fallen to less than
/// `WALK_DAYS.0` ahead, and waits while it is more than `WALK_DAYS.2` ahead.
/// It sees each day's list a few days before the day comes, so the entries
/// that events add later are not named, but it runs about as fast as the
/// pops, and rarely waits or jumps: its branches are then predictable.
/// Against two walks, one over the even and one over the odd days, each
/// idle at the end of its day's list and restarted when the day changed
/// (which took both cases as coin tosses), as they were just before, when
/// their steps were already chosen without branches: 20 fewer
/// mispredictions and 174 fewer instructions per collision at N =
/// 2000 with the pipeline forced on (valgrind), and at N = 1e5 1.066x with
/// days (2, 3, 5), 1.074x and 1.075x with (1, 3, 5), 1.08-1.10x for
/// (1, 3..8, 6..16) and 1.093x with these (`--prefetch-ab`, 300 chunks of
/// 0.1, the choice a temporary bit). In a synthetic test
/// (`walks_ahead_name_events_several_pops_early`) one walk named the
/// events of 99.2% of the pops two to 31 pops before they came, the two
/// 87.4%. Earlier, the two walks had gained 1.12-1.14x at 1e5 where one
/// walk over a single day, idle at its end, gained 1.08-1.10x (60% of the
/// events staged), and three and four walks ran 0.94x.
const WALK_DAYS: (i64, i64, i64) = (1, 6, 12);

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

    /// The sentinel of the bucket of calendar day `day` (days a year apart
    /// share it).
    #[inline(always)]
    fn sentinel_of_day(&self, day: i64) -> usize {
        self.n + ((day as usize) & self.mask)
    }

    /// The sentinel of the bucket for finite time `t`.
    #[inline(always)]
    fn bucket_of(&self, t: f64) -> usize {
        self.sentinel_of_day(self.key(t).max(self.cur))
    }

    /// One step of the walk ahead ([`WALK_DAYS`]), without branches: on
    /// along the day's list; from its end, to the first entry of the next
    /// day, or of the day after when the next is empty; back to the start
    /// when it has fallen behind; nowhere while it is too far ahead. Names
    /// and hints the entry reached; names nothing while waiting (and hints
    /// the entry it stands on again) or standing on a sentinel (after two
    /// empty days, or a restart on an empty day: hints particle 0, cached).
    #[inline(always)]
    fn step_walk(&mut self, hint: &mut impl FnMut(usize)) {
        let n = self.n;
        let (min_days, start_days, max_days) = WALK_DAYS;
        let (day, at) = (self.walk_day, self.walk);
        // at a sentinel the day is done (its `next` is the list's first
        // entry again); its node was prefetched at the last pop otherwise
        let next = select(at >= n, at, self.node[at].next as usize);
        let first = self.node[self.sentinel_of_day(day + 1)].next as usize;
        let second = self.node[self.sentinel_of_day(day + 2)].next as usize;
        let (done, skip) = (next >= n, first >= n);
        let w = select(done, select(skip, second, first), next);
        let d = select(done, day + 1 + skip as i64, day);
        let behind = d < self.cur + min_days;
        let start = self.cur + start_days;
        let w = select(behind, self.node[self.sentinel_of_day(start)].next as usize, w);
        let d = select(behind, start, d);
        let wait = day > self.cur + max_days;
        let (w, d) = (select(wait, at, w), select(wait, day, d));
        (self.walk, self.walk_day) = (w, d);
        self.walk_out = select((w < n) & !wait, w, usize::MAX);
        let h = select(w < n, w, 0);
        crate::prefetch::prefetch(&self.node, h);
        hint(h);
    }

    /// Puts the walk at a sentinel, far behind: its next step starts it.
    fn reset_walk(&mut self) {
        (self.walk_day, self.walk, self.walk_out) = (i64::MIN / 2, self.n, usize::MAX);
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
            walk_day: 0,
            walk: 0,
            walk_out: usize::MAX,
        };
        q.reset_walk();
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
        // the days are counted anew (a rebased clock, a new width): a walk
        // left where it was could wait for a day that never comes
        self.reset_walk();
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
        self.reset_walk();
    }

    /// (When there were two walks, the compiler read both entries as one
    /// 16-byte load, which could not take its data from `min_hinting`'s two
    /// 8-byte stores and waited for them to reach the cache, behind older
    /// stores to lines still in memory: 8.6-12.4% of `perf`'s samples at
    /// N = 1e5. One 8-byte load of one 8-byte store is forwarded.)
    #[inline(always)]
    fn hinted_ahead(&self) -> usize {
        self.walk_out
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
    /// slower: its nodes are themselves cache misses. With the walk on
    /// ([`EventQueue::set_walk_ahead`]) the hints of the current bucket's
    /// entries still pay: leaving them out measured 0.98x at N = 1e5.
    #[inline(always)]
    fn min_hinting(&mut self, mut hint: impl FnMut(usize)) -> (usize, f64) {
        if self.finite == 0 {
            return (0, f64::INFINITY);
        }
        let mut scanned = 0usize;
        loop {
            let s = self.sentinel_of_day(self.cur);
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
                let next = self.node[self.sentinel_of_day(self.cur + 1)].next as usize;
                if self.walk_ahead {
                    self.step_walk(&mut hint);
                }
                // the walk named the next bucket's entries days ago (hinting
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

    /// The walk ahead ([`EventQueue::set_walk_ahead`]) changes no pop, names
    /// only queued particles whose events are still to come, nearly all of
    /// them due within its window of days, and reaches most events some pops
    /// before they come: what the engine's pipeline needs to be worth its
    /// cost.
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
        let (steps, mut in_window, mut named, mut early, mut on_day) = (20_000, 0usize, 0usize, 0usize, 0usize);
        let mut recent: Vec<usize> = Vec::new();
        let (min_days, _, max_days) = WALK_DAYS;
        for _ in 0..steps {
            let (i, t) = q.min_hinting(|_| {});
            assert_eq!(plain.min(), (i, t));
            // named at least two pops before: in time for the pipeline's stages
            early += recent.iter().rev().skip(1).any(|&a| a == i) as usize;
            let k = q.hinted_ahead();
            if k != usize::MAX {
                assert!(k < n, "named {k} of {n}");
                named += 1;
                // the walk's day is the day of the list it walks (but for
                // an entry moved to another list since it reached it)
                on_day += (q.key(times[k]).max(q.cur) == q.walk_day) as usize;
                in_window += (min_days..=max_days + 2).contains(&(q.key(times[k]) - q.cur)) as usize;
            }
            recent.push(k);
            if recent.len() > 64 {
                recent.remove(0);
            }
            let nt = t + rnd() * 2.0 * n as f64;
            times[i] = nt;
            q.set(i, nt);
            plain.set(i, nt);
        }
        let (in_window, early) = (in_window as f64 / named as f64, early as f64 / steps as f64);
        let on_day = on_day as f64 / named as f64;
        assert!(on_day > 0.99, "{on_day:.4} of the named entries on the walk's day");
        assert!(named > steps / 2, "{named} entries named in {steps} pops");
        eprintln!(
            "walk ahead: {named} named in {steps} pops, {in_window:.3} due {min_days} to {} days on, {early:.3} of pops named early",
            max_days + 2
        );
        assert!(in_window > 0.9, "{in_window:.3} of the named entries in the walk's window of days");
        assert!(early > 0.9, "{early:.3} of the pops named two or more pops before");
    }

    /// A rebuild counts the days anew (here a clock rebased to 0 and
    /// another width); the walk must go on naming entries after it.
    #[test]
    fn walk_ahead_goes_on_after_a_rebuild() {
        let n = 2000;
        let mut rnd = crate::edmd::test_uniform(7u64);
        let mut times: Vec<f64> = (0..n).map(|_| 1000.0 + rnd() * n as f64).collect();
        let mut q = CalendarQueue::with_capacity(n);
        q.rebuild(&times, 1000.0, 1.0);
        q.set_walk_ahead(true);
        let mut named = |q: &mut CalendarQueue, times: &mut Vec<f64>| {
            let mut count = 0usize;
            for _ in 0..5000 {
                let (i, t) = q.min_hinting(|_| {});
                count += (q.hinted_ahead() != usize::MAX) as usize;
                times[i] = t + rnd() * 2.0 * n as f64;
                q.set(i, times[i]);
            }
            count
        };
        let before = named(&mut q, &mut times);
        let now = times.iter().cloned().fold(f64::INFINITY, f64::min);
        times.iter_mut().for_each(|t| *t -= now);
        q.rebuild(&times, 0.0, 0.7);
        let after = named(&mut q, &mut times);
        assert!(before > 4500 && after > 4500, "named in 5000 pops: {before} before the rebuild, {after} after");
    }

    #[test]
    fn tournament_tree_pops_in_order() {
        assert_eq!(exercise::<TournamentTree>(), 0.0, "the tree gives no hints");
    }
}
