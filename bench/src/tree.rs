//! A complete binary tournament tree over the disks' event times: the
//! O(log N) queue that the engine's calendar queue (`sim::edmd::queue`,
//! O(1) expected) is compared with, in the classic "hold" model of event
//! queues (`edmd-bench --queues`): pop the earliest entry and reschedule it
//! a random time later.

use sim::edmd::queue::CalendarQueue;
use std::time::Instant;

/// Tournament tree over the times of n entries.
#[derive(Debug, Clone)]
pub struct TournamentTree {
    leaves: usize,
    time: Vec<f64>,
    node: Vec<u32>,
}

impl TournamentTree {
    /// An empty tree (all times infinite) for n entries.
    pub fn with_capacity(n: usize) -> Self {
        let leaves = n.next_power_of_two().max(2);
        let mut t = Self { leaves, time: vec![f64::INFINITY; leaves], node: vec![0; 2 * leaves] };
        for i in 0..leaves {
            t.node[leaves + i] = i as u32;
        }
        t
    }

    #[inline]
    fn winner(&self, a: u32, b: u32) -> u32 {
        if self.time[b as usize] < self.time[a as usize] { b } else { a }
    }

    /// Replaces all entries.
    pub fn rebuild(&mut self, times: &[f64]) {
        self.time[..times.len()].copy_from_slice(times);
        for k in (1..self.leaves).rev() {
            self.node[k] = self.winner(self.node[2 * k], self.node[2 * k + 1]);
        }
    }

    /// Reschedules entry i to time t.
    #[inline]
    pub fn set(&mut self, i: usize, t: f64) {
        self.time[i] = t;
        let mut k = (self.leaves + i) / 2;
        while k >= 1 {
            self.node[k] = self.winner(self.node[2 * k], self.node[2 * k + 1]);
            k /= 2;
        }
    }

    /// The earliest entry (index, time).
    #[inline]
    pub fn min(&self) -> (usize, f64) {
        let w = self.node[1] as usize;
        (w, self.time[w])
    }
}

/// What the hold model needs of an event queue.
trait HoldQueue {
    fn pop_min(&mut self) -> (usize, f64);
    fn reschedule(&mut self, i: usize, t: f64);
}

impl HoldQueue for CalendarQueue {
    fn pop_min(&mut self) -> (usize, f64) {
        self.min()
    }
    fn reschedule(&mut self, i: usize, t: f64) {
        self.set(i, t);
    }
}

impl HoldQueue for TournamentTree {
    fn pop_min(&mut self) -> (usize, f64) {
        self.min()
    }
    fn reschedule(&mut self, i: usize, t: f64) {
        self.set(i, t);
    }
}

/// One timed pass of holds: each pops the earliest entry and reschedules it
/// `x * horizon` later, for each `x` of `steps`. Returns (ns per hold, a
/// checksum of the popped sequence).
fn timed_holds(q: &mut impl HoldQueue, steps: &[f64], horizon: f64) -> (f64, usize) {
    let mut sum = 0usize;
    let start = Instant::now();
    for &x in steps {
        let (i, t) = q.pop_min();
        sum = sum.wrapping_mul(31).wrapping_add(i);
        q.reschedule(i, t + x * horizon);
    }
    (start.elapsed().as_secs_f64() * 1e9 / steps.len() as f64, sum)
}

/// The hold model: n entries at times uniform in [0, n), each pop
/// rescheduling the earliest to its time plus a uniform draw from [0, 2n)
/// (so about one event per unit time, as the calendar queue's width
/// assumes). Returns (ns per hold of the calendar queue, of the tree, and
/// whether both popped the same sequence).
pub fn hold(n: usize, holds: usize, seed: u64) -> (f64, f64, bool) {
    use rand::{RngExt, SeedableRng};
    let mut rng = rand::rngs::Xoshiro256PlusPlus::seed_from_u64(seed);
    let u: Vec<f64> = (0..n + holds).map(|_| rng.random::<f64>()).collect();
    let times: Vec<f64> = u[..n].iter().map(|x| x * n as f64).collect();
    let mut calendar = CalendarQueue::with_capacity(n);
    calendar.rebuild(&times, 0.0, 1.0);
    let mut tree = TournamentTree::with_capacity(n);
    tree.rebuild(&times);
    let (ns_calendar, sum_c) = timed_holds(&mut calendar, &u[n..], 2.0 * n as f64);
    let (ns_tree, sum_t) = timed_holds(&mut tree, &u[n..], 2.0 * n as f64);
    (ns_calendar, ns_tree, sum_c == sum_t)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The tree against a linear scan on a random schedule, with entries
    /// taken out (infinite) and put back.
    #[test]
    fn tournament_tree_pops_in_order() {
        let n = 300;
        let mut state = 12345u64;
        let mut rnd = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut times: Vec<f64> = (0..n).map(|_| rnd() * 10.0).collect();
        times[7] = f64::INFINITY;
        let mut q = TournamentTree::with_capacity(n);
        q.rebuild(&times);
        for step in 0..20_000 {
            let (i, t) = q.min();
            let rt = times.iter().cloned().fold(f64::INFINITY, f64::min);
            assert_eq!((t, times[i]), (rt, rt), "step {step}");
            let nt = if step % 97 == 0 { f64::INFINITY } else { t + rnd() * rnd() * 30.0 };
            times[i] = nt;
            q.set(i, nt);
            if step % 3 == 0 {
                let j = (rnd() * n as f64) as usize % n;
                times[j] = t + rnd() * 5.0;
                q.set(j, times[j]);
            }
        }
    }

    /// Both queues pop the same sequence in the hold model (ties have
    /// probability zero with continuous draws).
    #[test]
    fn calendar_and_tree_agree_in_the_hold_model() {
        let (c, t, same) = hold(1000, 50_000, 3);
        assert!(same && c > 0.0 && t > 0.0);
    }
}
