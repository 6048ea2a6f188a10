//! Probes of the host: the latency of a scattered load as an array outgrows
//! each cache level, and the time of one step of a dependent integer chain
//! (the core's clock as the host's load leaves it). A shared machine's
//! caches and clock change from hour to hour; these say which regime a
//! benchmark ran in.

use std::time::Instant;

/// Time of one load that depends on the previous one, each at a random
/// cache line of an array of `bytes` (a pointer chase around one random
/// cycle): the latency an event pays for each scattered record it needs.
pub fn dependent_load_ns(bytes: usize, seed: u64, steps: usize) -> f64 {
    let lines = (bytes / 64).max(2);
    let mut next = vec![[0u64; 8]; lines];
    for (line, &to) in next.iter_mut().zip(&random_cycle(lines, seed)) {
        line[0] = to as u64;
    }
    let mut k = 0usize;
    for _ in 0..lines {
        k = next[k][0] as usize;
    }
    let start = Instant::now();
    for _ in 0..steps {
        k = next[k][0] as usize;
    }
    std::hint::black_box(k);
    start.elapsed().as_secs_f64() * 1e9 / steps as f64
}

/// Time of one step of a dependent multiply-add chain held in a register (4
/// cycles a step on current x86-64 cores: 3 for the multiply, 1 for the
/// add), so 4 / this is the core's clock in GHz.
pub fn core_step_ns(steps: u64) -> f64 {
    // opaque constants: with known ones the compiler merges steps
    let (mut x, mul, add) =
        std::hint::black_box((0x2545_f491_4f6c_dd1du64, 6_364_136_223_846_793_005u64, 1_442_695_040_888_963_407u64));
    let start = Instant::now();
    for _ in 0..steps {
        x = x.wrapping_mul(mul).wrapping_add(add);
    }
    std::hint::black_box(x);
    start.elapsed().as_secs_f64() * 1e9 / steps as f64
}

/// A uniformly random cyclic permutation of 0..n (Sattolo's shuffle): from
/// any k, following k -> cycle[k] visits all n before it returns, so the
/// chase cannot settle in a short loop that fits in a cache.
pub fn random_cycle(n: usize, seed: u64) -> Vec<u32> {
    use rand::{RngExt, SeedableRng};
    let mut rng = rand::rngs::Xoshiro256PlusPlus::seed_from_u64(seed);
    let mut cycle: Vec<u32> = (0..n as u32).collect();
    for i in (1..n).rev() {
        cycle.swap(i, rng.random_range(0..i));
    }
    cycle
}

#[cfg(test)]
mod tests {
    use super::*;

    /// One cycle through every line (a plain shuffle would leave short loops).
    #[test]
    fn pointer_chase_visits_every_line() {
        for n in [2, 3, 64, 1000] {
            let cycle = random_cycle(n, 7);
            let (mut k, mut steps) = (cycle[0] as usize, 1);
            while k != 0 {
                k = cycle[k] as usize;
                steps += 1;
                assert!(steps <= n, "n = {n}: not one cycle");
            }
            assert_eq!(steps, n, "n = {n}");
        }
    }

    /// The core probe times a real chain: 4 cycles a step is 0.5-4 ns on any
    /// clock from 1 to 8 GHz (a loop folded away by the compiler would take
    /// about nothing; one with memory round trips would take more). The
    /// fastest of 40 short chains (0.1-1 ms each): on a shared machine some of
    /// them run without being preempted, where one long chain would not.
    #[test]
    #[cfg_attr(debug_assertions, ignore = "times optimized code: an unoptimized chain goes through memory")]
    fn core_probe_times_a_dependent_chain() {
        let ns = (0..40).map(|_| core_step_ns(250_000)).fold(f64::INFINITY, f64::min);
        assert!((0.5..4.0).contains(&ns), "{ns} ns per step");
    }
}
