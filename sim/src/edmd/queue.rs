//! The event queue: a calendar queue (Brown 1988) holding exactly one
//! scheduled time per disk.
//!
//! Each disk owns one node, so rescheduling replaces its entry in place and
//! stale entries never accumulate; the validity of a pair event is checked
//! on pop through the partner's collision counter (see `engine`). With the
//! bucket width tracking the event rate, every operation has O(1) expected
//! cost. (A tournament tree, the O(log N) alternative, is in the `bench`
//! crate for comparison.)

use super::collision::select;
use super::tuning::TUNING;

/// A disk's entry (its time, infinite when not queued, and its links) or a
/// bucket's sentinel, in 16 bytes: four to a cache line.
#[derive(Debug, Clone, Copy)]
struct Node {
    time: f64,
    next: u32,
    prev: u32,
}

/// Calendar queue with unsorted buckets.
///
/// Each bucket is a circular doubly linked list through its own sentinel
/// node (nodes `n..n + buckets`), and the disks with no finite time sit on
/// one more such list, so linking and unlinking never test for an end of
/// list: such tests are coin tosses for the branch predictor when buckets
/// hold one or two entries.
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
    /// [`CalendarQueue::set_walk_ahead`]: one walk over the buckets' lists,
    /// day after day, some days ahead of the current one (`TUNING.walk`), one
    /// entry per pop (the node of the entry reached at one pop is prefetched
    /// then and read at the next). `walk` is the entry reached, or the
    /// sentinel of `walk_day` once that day's list is done; `walk_out` the
    /// entry named at the last pop (usize::MAX for none).
    walk_ahead: bool,
    walk_day: i64,
    walk: usize,
    walk_out: usize,
}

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

    /// One step of the walk ahead (`TUNING.walk`), without branches: on
    /// along the day's list; from its end, to the first entry of the next
    /// day, or of the day after when the next is empty; back to the start
    /// when it has fallen behind; nowhere while it is too far ahead. Names
    /// and hints the entry reached; names nothing while waiting (and hints
    /// the entry it stands on again) or standing on a sentinel (after two
    /// empty days, or a restart on an empty day: hints particle 0, cached).
    #[inline(always)]
    fn step_walk(&mut self, hint: &mut impl FnMut(usize)) {
        let n = self.n;
        let (min_days, start_days, max_days) = (TUNING.walk.restart_below, TUNING.walk.start, TUNING.walk.wait_beyond);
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
        crate::memory_hint::prefetch_line(&self.node, h);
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

    /// An empty queue for n disks.
    pub fn with_capacity(n: usize) -> Self {
        let nb = (TUNING.buckets_per_disk * n).next_power_of_two().max(16);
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

    /// Replaces all entries; `now` is the current time, `rate` the expected
    /// number of events per unit time (0 if unknown).
    pub fn rebuild(&mut self, times: &[f64], now: f64, rate: f64) {
        assert_eq!(times.len(), self.n, "one time per particle");
        let rate = if rate > 0.0 && rate.is_finite() {
            rate
        } else {
            // each particle's next event is about its mean horizon ahead
            let (s, c) = times.iter().filter(|t| t.is_finite()).fold((0.0, 0usize), |(s, c), t| (s + (t - now).max(0.0), c + 1));
            if c == 0 || s <= 0.0 { 1.0 } else { (c * c) as f64 / s }
        };
        let width = TUNING.bucket_events / rate;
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

    /// Reschedules disk i to time t (infinite: not queued). Always inlined:
    /// the event loop's AVX-512 build (`crate::wide`) compiles only what is
    /// inlined into it.
    #[inline(always)]
    pub fn set(&mut self, i: usize, t: f64) {
        self.unlink(i);
        self.link(i, t);
    }

    /// The earliest entry (disk, time); the time is infinite if nothing is queued.
    #[inline(always)]
    pub fn min(&mut self) -> (usize, f64) {
        self.min_hinting(|_| {})
    }

    /// Bytes of the nodes (what the event loop touches).
    pub fn bytes(&self) -> usize {
        std::mem::size_of_val(self.node.as_slice())
    }

    /// Hint the second entry of the next bucket too in [`CalendarQueue::min_hinting`].
    pub fn set_lookahead(&mut self, on: bool) {
        self.lookahead = on;
    }

    /// Walk the buckets' lists a few days ahead at each pop and hint the
    /// entries met ([`CalendarQueue::hinted_ahead`]).
    pub fn set_walk_ahead(&mut self, on: bool) {
        self.walk_ahead = on;
        self.reset_walk();
    }

    /// After [`CalendarQueue::min_hinting`] with the walk ahead on: a disk
    /// whose event comes several events later and that it has just hinted
    /// (usize::MAX for none). A guess, for prefetching only. (One 8-byte
    /// field, so the load is forwarded from the store that wrote it.)
    #[inline(always)]
    pub fn hinted_ahead(&self) -> usize {
        self.walk_out
    }

    /// Prefetches the sentinel of the bucket that [`CalendarQueue::set`] to
    /// time `t` links into (a hint only).
    #[inline(always)]
    pub fn prefetch_slot_for(&self, t: f64) {
        crate::memory_hint::prefetch_line(&self.node, self.bucket_of(t));
    }

    /// [`CalendarQueue::min`], calling `hint` with disks whose events are
    /// due soon after it, so that the caller can prefetch their data: every
    /// entry of the current bucket (the ones met while looking for the
    /// minimum; the others due in it come next) and the first entry of the
    /// next bucket, read from its sentinel (the sentinels are visited in
    /// order, so that read hits the cache); with the lookahead, the second
    /// entry of the next bucket too; with the walk ahead, the entry the walk
    /// reaches instead of the next bucket's. Hints change nothing in the
    /// queue or in the order of events; the walk's hint may be any disk (one
    /// due days on, in a later year or never, or disk 0 while the walk stands
    /// on a sentinel).
    #[inline(always)]
    pub fn min_hinting(&mut self, mut hint: impl FnMut(usize)) -> (usize, f64) {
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
                // the walk named the next bucket's entries days ago
                if next < self.n && !self.walk_ahead {
                    crate::memory_hint::prefetch_line(&self.node, next);
                    hint(next);
                    if self.lookahead {
                        let after = self.node[next].next as usize;
                        if after < self.n {
                            crate::memory_hint::prefetch_line(&self.node, after);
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

#[cfg(test)]
mod tests {
    use super::*;

    /// The queue against a linear scan on a random schedule/pop sequence;
    /// `min_hinting` against `min` (same answer, hints only of queued
    /// disks due no earlier). Returns the fraction of pops whose disk was
    /// hinted at the pop before.
    fn exercise() -> f64 {
        let n = 300;
        let mut rnd = crate::edmd::test_uniform(12345u64);
        let mut times: Vec<f64> = (0..n).map(|_| rnd() * 10.0).collect();
        times[7] = f64::INFINITY;
        let mut q = CalendarQueue::with_capacity(n);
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
        let foreseen = exercise();
        // the hints are worth their cost only if they often name the next event
        assert!(foreseen > 0.5, "next event hinted at {foreseen:.3} of the pops");
    }

    /// The walk ahead ([`CalendarQueue::set_walk_ahead`]) changes no pop, names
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
        let (min_days, max_days) = (TUNING.walk.restart_below, TUNING.walk.wait_beyond);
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
            "walk ahead: {named} named in {steps} pops, {in_window:.3} due {min_days} to {} days on, {early:.3} of pops named \
            early",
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
}
