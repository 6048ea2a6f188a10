//! Throughput of the EDMD engine on the paper's system (Section VI: N = 2000,
//! n = 0.02, a = 6.32e-3), on one thread, started near the steady
//! temperature and timed after a warm-up.
//!
//! `edmd-bench [--alpha 0.9] [--n 2000] [--collisions-per-particle 200]
//!  [--density 0.02] [--shear-rate 6.32e-3] [--cell-width 5] [--queue calendar|tree]
//!  [--warmup 50] [--seed 1] [--rebase 20] [--scan [--rounds 1]] [--portable]`
//! `edmd-bench --latency`
//! `edmd-bench --prefetch-ab A,B [--rounds 40] [--chunk 0.5] [--n ...]`
//! `--rebase C` rebuilds (rebase, rebin, renumber, re-predict) at least every
//! C collisions per particle (`Config::rebase_collisions_per_particle`).
//! `--portable` runs the portable build of the event loop even where the
//! AVX-512 build could run (`build` in the JSON says which ran; see `sim::wide`).
//! The last line is one JSON object (with `--scan`, one JSON line per N);
//! `fingerprint` hashes the bits of the final state, so two builds follow the
//! same trajectory bit for bit iff their fingerprints agree; `sample_us` is
//! the wall time of one sample's observables (`System::observables`);
//! `prefetch` the software prefetches that ran (bits of
//! `sim::edmd::prefetch`, by default `default_for(n)`).
//!
//! Wall time on a shared machine is noisy; instruction counts are not:
//! `valgrind --tool=callgrind edmd-bench --warmup 2 --collisions-per-particle C`
//! for two values of C, and the difference of the totals (Ir) divided by the
//! difference of the collision counts is the cost per collision with set-up
//! and warm-up cancelled (use a span of whole strain-remap periods, about
//! 3.2 collisions per particle at the paper's parameters).
//!
//! Large systems: the arrays the event loop touches take about 200 bytes per
//! disk (`event_loop_mib` in the JSON: 0.38 MiB at N = 2000, 9.8 at 5e4, 19.6
//! at 1e5). `--latency` prints what one scattered load costs here as an
//! array grows (a dependent pointer chase, one JSON line per size): about
//! 6-8 ns up to 1 MiB (the L2 cache), 40-50 ns from 3 to 8 MiB, and 125-140
//! ns from 12 MiB on (the share of the last-level cache this guest gets is
//! under 12 MiB), so between 5e4 and 1e5 most of an event's scattered
//! loads go from the second regime to the third. The share that still hits
//! the fast cache keeps falling beyond: with `--warmup 2
//! --collisions-per-particle 4`, 2.9 us per collision at 1e5, 3.2 at 2e5,
//! 5.1 at 5e5 and 6.6-7.0 at 1e6 (190 MiB; one load still costs about 140
//! ns there, so an event then waits for about 4 loads in a row, against
//! about 1 at 1e5, beyond the 1.3 us of N = 500). Above about 2e4 disks the
//! working set also outgrows, with 4 KiB pages, the TLB's reach. This
//! binary, like `simulate`, allocates through `sim::huge_pages`, which backs
//! arrays of 1 MiB and more with 2 MiB transparent huge pages where Linux
//! allows it (1.2x at N = 1e5 here, nothing changes at N = 2000, results are
//! the same); `huge_pages_kib` in the JSON is the memory that got them.
//! The event loop also prefetches the records of the disks whose events come
//! next (`EventQueue::min_hinting`: 1.09x at N = 1e5) and, from 1e4 disks on,
//! the queue slots and cells that an event will need (1.10x more at 1e5; see
//! `sim::edmd::prefetch`), and from 3e4 disks on a pipeline that prefetches
//! the cells and their first disks for events several events ahead (1.20x
//! more at 1e5 and 1.09x at 5e4 since the queue's walk ahead runs on from
//! day to day, see `PIPELINE_MIN_N`); the queue's nodes are 16 bytes (1.06x at
//! 1e5). `--prefetch-ab A,B` times two choices of those prefetches (bits of
//! `sim::edmd::prefetch`) on one system, in turn, in chunks of `--chunk`
//! collisions per particle, `--rounds` pairs of chunks: both see the same
//! state and the same moment of a noisy host, so the median ratio is good to
//! about 0.5% with 500 rounds (a binary against a copy of itself through
//! `scripts/bench-ab` is good to 3-5% with 30). Even so the cost per
//! collision grows while the instructions per collision stay flat: events
//! are taken in time order, so each belongs to a disk at a random place in
//! memory. From N = 500 to 1e5 it grew 1.61-1.67x (log N: 1.85x) in four
//! paired runs of 40 rounds on 2026-12-15 (`BENCH_AB_ROWS=F scripts/bench-ab
//! 40` over this binary with `--warmup 2` and `--n 100000
//! --collisions-per-particle 6` or `--n 500 --collisions-per-particle
//! 200`; the median over rounds of the ratio), where
//! the build before the queue's walk ahead ran on from day to day grew
//! 1.82-1.88x in the same rounds (and 2.1-2.3x from 2000 to 1e5 before the
//! prefetch pipeline). `scripts/instructions-per-collision`
//! counts them with valgrind, the same on any host however busy: with the
//! software prefetches off, 8510 at N = 500, 8498 at 2000, 8490 at 2e4 and
//! 8477 at 1e5 (the prefetches add 165 at 500, 681 at 2e4 and 3290 at 1e5,
//! where the pipeline runs, fed by the queue's walk ahead, and also
//! computes the next exit of each crossing it stages, to prefetch its
//! queue slot). The data references per collision are flat too (2176 at
//! 500, 2177 at 1e5), but with a 2 MiB cache (this core's second level)
//! cachegrind counts 0 misses per collision at 500 and 82 reads and 22
//! writes at 1e5 (116 and 23 before a disk's state shared its line with its
//! cell links; see `sim::edmd::cells`). Every one of those reads waits 40-50
//! ns or, when the host takes the shared cache, 130-190 ns (`--latency`); to
//! keep the growth from 500 to 1e5 within that of log N (1.85x, so about
//! 0.85 x 1.1-1.3 us, about 1000 ns, more per collision than at 500), the
//! loop would need about 4 of them in flight at all times in the first case,
//! and 11-16, as many as the core's first-level cache can track (its fill
//! buffers), in the second. A replay that prefetched the data
//! of the exact future events (the event disk's records and the queue lines)
//! gained at most about 1.2x; one that prefetched, two events ahead, every
//! line an event reads, the cells and the neighbours found in them too,
//! gained 1.5-1.8x at 1e5 (the cells and neighbours alone 1.36-1.45x), which
//! is what the pipeline goes after (`sim::edmd::PIPELINE_MIN_N`).
//! `--scan` measures N = 500 ... 1e5 in turn (each for the smaller of the
//! given length and 20 collisions per particle, but at least 2e5
//! collisions), `--rounds R` times over, and ends with one JSON summary: per N the median over rounds of the cost per
//! collision and of its growth from N = 500 within a round (sizes measured
//! seconds apart, so the host's slow drift cancels), next to the growth of
//! log N; the growth of each round; and before each round the latency of a
//! load in a 4 MiB and a 64 MiB array, which says how much of the shared
//! last-level cache the host left to the run (`SCAN_PROBE_MIB`), and the
//! time of one step of a dependent multiply-add chain
//! (`core_ns_per_step_by_round`, 4 cycles: the core's clock as the host's
//! load leaves it; see `core_step_ns`). A slow core slows N = 500 more than
//! 1e5, whose events wait on memory, so a round's growth falls with it.
//! `scripts/bench-ab` with a wrapper per size does the same for two sizes.

use sim::SystemParams;
use sim::edmd::queue::{CalendarQueue, EventQueue, TournamentTree};
use sim::edmd::{Config, System};
use std::time::Instant;

/// Large arrays on transparent huge pages (faster for large systems; see `sim::huge_pages`).
#[global_allocator]
static ALLOC: sim::huge_pages::HugePageAlloc = sim::huge_pages::HugePageAlloc;

struct Args {
    alpha: f64,
    n: usize,
    cpp: f64,
    density: f64,
    shear: f64,
    cell: f64,
    queue: String,
    warmup: f64,
    seed: u64,
    scan: bool,
    rounds: usize,
    portable: bool,
    rebase: f64,
    latency: bool,
    /// `--prefetch-ab A,B`: two sets of `sim::edmd::prefetch` bits.
    prefetch_ab: Option<(u8, u8)>,
    chunk: f64,
}

const USAGE: &str = "edmd-bench [--alpha 0.9] [--n 2000] [--collisions-per-particle 200] [--density 0.02] \
[--shear-rate 6.32e-3] [--cell-width 5] [--queue calendar|tree] [--warmup 50] [--seed 1] [--rebase 20] \
[--scan [--rounds 1]] [--portable]
edmd-bench --latency
edmd-bench --prefetch-ab A,B [--rounds 40] [--chunk 0.5] [--n ...]
(the last line of output is one JSON object; see the module documentation)";

fn parse() -> Result<Args, String> {
    let mut a = Args {
        alpha: 0.9,
        n: 2000,
        cpp: 200.0,
        density: 0.02,
        shear: 6.32e-3,
        cell: Config::default().cell_width,
        queue: "calendar".into(),
        warmup: 50.0,
        seed: 1,
        scan: false,
        rounds: 1,
        portable: false,
        rebase: Config::default().rebase_collisions_per_particle,
        latency: false,
        prefetch_ab: None,
        chunk: 0.5,
    };
    let mut rounds_given = false;
    let mut it = std::env::args().skip(1);
    while let Some(k) = it.next() {
        if k == "--help" || k == "-h" {
            // the usage is the module doc's first paragraph of forms
            println!("{}", USAGE);
            std::process::exit(0);
        }
        let flag = match k.as_str() {
            "--scan" => Some(&mut a.scan),
            "--portable" => Some(&mut a.portable),
            "--latency" => Some(&mut a.latency),
            _ => None,
        };
        if let Some(f) = flag {
            *f = true;
            continue;
        }
        let v = it.next().ok_or(format!("{k} needs a value"))?;
        let f = || v.parse::<f64>().map_err(|e| format!("{k} {v}: {e}"));
        match k.as_str() {
            "--alpha" => a.alpha = f()?,
            "--n" => a.n = v.parse().map_err(|e| format!("{k} {v}: {e}"))?,
            "--collisions-per-particle" => a.cpp = f()?,
            "--density" => a.density = f()?,
            "--shear-rate" => a.shear = f()?,
            "--cell-width" => a.cell = f()?,
            "--queue" => a.queue = v.clone(),
            "--rebase" => a.rebase = f()?,
            "--warmup" => a.warmup = f()?,
            "--seed" => a.seed = v.parse().map_err(|e| format!("{k} {v}: {e}"))?,
            "--chunk" => {
                a.chunk = f()?;
                if a.chunk.is_nan() || a.chunk <= 0.0 {
                    return Err(format!("{k} {v}: must be a positive number of collisions per particle"));
                }
            }
            "--prefetch-ab" => {
                let bits = |x: &str| {
                    x.trim()
                        .parse::<u8>()
                        .ok()
                        .filter(|&b| b <= sim::edmd::prefetch::ALL)
                        .ok_or(format!("{k} {v}: expected two sets of prefetch bits A,B, each 0..={}", sim::edmd::prefetch::ALL))
                };
                let (x, y) = v.split_once(',').ok_or(format!("{k} {v}: expected A,B"))?;
                a.prefetch_ab = Some((bits(x)?, bits(y)?));
            }
            "--rounds" => {
                rounds_given = true;
                a.rounds = v.parse().map_err(|e| format!("{k} {v}: {e}"))?;
                if a.rounds == 0 {
                    return Err(format!("{k} {v}: must be at least 1"));
                }
            }
            _ => return Err(format!("unknown argument {k}")),
        }
    }
    for (name, x, zero_ok) in
        [("--collisions-per-particle", a.cpp, false), ("--warmup", a.warmup, true), ("--rebase", a.rebase, false)]
    {
        if !(x.is_finite() && (x > 0.0 || (zero_ok && x == 0.0))) {
            return Err(format!("{name} {x}: allowed: a finite number {}", if zero_ok { ">= 0" } else { "> 0" }));
        }
    }
    if a.queue != "calendar" && a.queue != "tree" {
        return Err(format!("--queue {}: allowed: calendar, tree", a.queue));
    }
    if a.prefetch_ab.is_some() {
        if a.queue != "calendar" {
            return Err(format!("--prefetch-ab times the calendar queue's prefetches; --queue {} has none", a.queue));
        }
        if !rounds_given {
            a.rounds = 40;
        }
    }
    Ok(a)
}

/// Steady temperature of the Grad/BGK-type theory (paper Sec. IV C, d = 2)
/// with the Enskog contact value, T_s ~ 1/chi^2: only a starting point.
fn steady_temperature_estimate(alpha: f64, n: f64, a: f64) -> f64 {
    let pi = std::f64::consts::PI;
    let zeta = 2f64.sqrt() * pi.sqrt() * (1.0 - alpha * alpha) / 2.0;
    let z = 8.0 * pi.sqrt() / (2f64.sqrt() * 4.0);
    let beta = 0.5 * (1.0 + alpha) * (1.0 - (1.0 - alpha) / 4.0);
    let a_s = z * (2.0 * zeta / (2.0 * z * beta)).sqrt() * (beta + zeta / z);
    let phi = n * pi / 4.0;
    let chi = (1.0 - 7.0 * phi / 16.0) / (1.0 - phi).powi(2);
    let v = a / (n * a_s) / chi;
    0.5 * v * v
}

/// One timed run: its JSON line and its cost in ns per collision.
/// The benchmark's system of n disks after the warm-up, and the starting
/// temperature it was given.
fn warmed_up<Q: EventQueue>(a: &Args, n: usize) -> Result<(System<Q>, f64), sim::SimError> {
    let t_s = if a.shear > 0.0 { steady_temperature_estimate(a.alpha, a.density, a.shear) } else { 1.0 };
    let params =
        SystemParams { n_particles: n, density: a.density, alpha: a.alpha, shear_rate: a.shear, initial_temperature: t_s };
    let mut sys: System<Q> = System::with_config(
        &params,
        a.seed,
        Config { cell_width: a.cell, wide: !a.portable, rebase_collisions_per_particle: a.rebase },
    )?;
    sys.advance_collisions((a.warmup * n as f64 / 2.0) as u64)?;
    Ok((sys, t_s))
}

fn measure<Q: EventQueue>(a: &Args, n: usize, cpp: f64) -> Result<(String, f64), sim::SimError> {
    let (mut sys, t_s) = warmed_up::<Q>(a, n)?;
    let (c0, e0, s0) = (sys.collisions(), sys.events(), sys.stale_events());
    let k = (cpp * n as f64 / 2.0) as u64;
    let start = Instant::now();
    let cpu0 = thread_cpu_seconds();
    sys.advance_collisions(k)?;
    let secs = start.elapsed().as_secs_f64();
    let cpu = match (cpu0, thread_cpu_seconds()) {
        (Some(a), Some(b)) => b - a,
        _ => f64::NAN,
    };
    let coll = sys.collisions() - c0;
    let ev = sys.events() - e0;
    let ns_per_collision = secs * 1e9 / coll as f64;
    let m = sys.moments();
    let (nx, ny) = sys.cells();
    let fp = fingerprint(&sys);
    // cost of one sample's observables (what `run` records per sample)
    let reps = 200;
    let t_sample = Instant::now();
    for _ in 0..reps {
        std::hint::black_box(sys.observables());
    }
    let sample_us = t_sample.elapsed().as_secs_f64() / reps as f64 * 1e6;
    let line = format!(
        "{{\"n\":{n},\"alpha\":{},\"density\":{},\"shear_rate\":{},\"queue\":\"{}\",\"build\":\"{}\",\"prefetch\":{},\"cell_width\":{:.4},\"cells\":[{nx},{ny}],\"collisions\":{coll},\"events\":{ev},\"stale_events\":{},\"events_per_collision\":{:.3},\"seconds\":{:.4},\"collisions_per_second\":{:.1},\"ns_per_collision\":{:.1},\"cpu_seconds\":{},\"collisions_per_cpu_second\":{},\"temperature\":{:.6},\"start_temperature\":{:.6},\"max_overlap\":{:e},\"event_loop_mib\":{:.2},\"sample_us\":{sample_us:.1},\"huge_pages_kib\":{},\"fingerprint\":\"{fp:016x}\"}}",
        a.alpha,
        a.density,
        a.shear,
        a.queue,
        if sys.wide() { "avx512" } else { "portable" },
        sys.prefetch(),
        sys.box_side() / nx as f64,
        sys.stale_events() - s0,
        ev as f64 / coll as f64,
        secs,
        coll as f64 / secs,
        ns_per_collision,
        json_num(cpu),
        json_num(coll as f64 / cpu),
        m.temperature(),
        t_s,
        sys.max_overlap(),
        sys.event_loop_bytes() as f64 / (1 << 20) as f64,
        huge_pages_kib().map_or("null".to_string(), |k| k.to_string())
    );
    Ok((line, ns_per_collision))
}

/// `--prefetch-ab A,B`: one system, run in chunks of `a.chunk` collisions
/// per particle with prefetch bits A and B in turn (ABBA order), so that both
/// see the same state and the same minute of a noisy host. Prefetches are
/// hints, so the trajectory does not depend on the choice. The JSON gives
/// the median and quartiles over rounds of the throughput ratio B / A of a
/// round's two chunks.
fn prefetch_ab(a: &Args, (bits_a, bits_b): (u8, u8)) -> Result<String, sim::SimError> {
    let n = a.n;
    let (mut sys, _) = warmed_up::<CalendarQueue>(a, n)?;
    let k = ((a.chunk * n as f64 / 2.0) as u64).max(1);
    let mut chunk = |bits: u8| -> Result<f64, sim::SimError> {
        sys.set_prefetch(bits);
        let start = Instant::now();
        sys.advance_collisions(k)?;
        Ok(start.elapsed().as_secs_f64())
    };
    let (mut ratios, mut ns_a, mut ns_b) = (Vec::new(), Vec::new(), Vec::new());
    for round in 0..a.rounds {
        let (ta, tb) = if round % 2 == 0 {
            let ta = chunk(bits_a)?;
            (ta, chunk(bits_b)?)
        } else {
            let tb = chunk(bits_b)?;
            (chunk(bits_a)?, tb)
        };
        ratios.push(ta / tb);
        ns_a.push(ta * 1e9 / k as f64);
        ns_b.push(tb * 1e9 / k as f64);
    }
    let q = |p: f64| quantile(&ratios, p);
    Ok(format!(
        "{{\"prefetch_ab\":[{bits_a},{bits_b}],\"n\":{n},\"rounds\":{},\"chunk_collisions\":{k},\"ns_per_collision\":[{:.1},{:.1}],\"ratio_b_over_a\":{:.4},\"quartiles\":[{:.4},{:.4}],\"fingerprint\":\"{:016x}\"}}",
        a.rounds,
        median(ns_a),
        median(ns_b),
        q(0.5),
        q(0.25),
        q(0.75),
        fingerprint(&sys)
    ))
}

/// Quantile p of `v` (nearest rank).
fn quantile(v: &[f64], p: f64) -> f64 {
    let mut v = v.to_vec();
    v.sort_by(f64::total_cmp);
    v[((p * (v.len() - 1) as f64).round() as usize).min(v.len() - 1)]
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    let m = v.len() / 2;
    if v.len() % 2 == 1 { v[m] } else { 0.5 * (v[m - 1] + v[m]) }
}

/// Array sizes (MiB) whose load latency `--scan` measures before each round:
/// the shared last-level cache that this host leaves to one process varies
/// from hour to hour (4 MiB: 45 ns at some times and 175 ns at others, as
/// slow as 64 MiB), and with it the cost of large systems.
const SCAN_PROBE_MIB: [usize; 2] = [4, 64];

/// Fewest collisions that `--scan` times at one size. Its runs are at most 20
/// collisions per particle long, which at N = 500 was 5000 collisions, about
/// 7 ms: short enough that one scheduling blip moved a round's whole growth
/// curve (a round's growth to 1e5 ranged 1.59-2.63 in one scan).
const SCAN_MIN_COLLISIONS: f64 = 200_000.0;

/// The `--scan` summary: per size, the median cost and the median growth
/// from the first size within a round, against the growth of log N; and per
/// round the load latencies of [`SCAN_PROBE_MIB`] and the [`core_step_ns`]
/// measured before it.
fn scan_summary(sizes: &[usize], ns: &[Vec<f64>], probes: &[[f64; 2]], core: &[f64]) -> String {
    let list = |f: &dyn Fn(usize) -> f64| (0..sizes.len()).map(|k| format!("{:.3}", f(k))).collect::<Vec<_>>().join(",");
    let median_ns = list(&|k| median(ns.iter().map(|r| r[k]).collect()));
    let growth = list(&|k| median(ns.iter().map(|r| r[k] / r[0]).collect()));
    let log_growth = list(&|k| (sizes[k] as f64).ln() / (sizes[0] as f64).ln());
    let sizes = sizes.iter().map(|n| n.to_string()).collect::<Vec<_>>().join(",");
    let growth_by_round = ns
        .iter()
        .map(|r| format!("[{}]", r.iter().map(|c| format!("{:.3}", c / r[0])).collect::<Vec<_>>().join(",")))
        .collect::<Vec<_>>()
        .join(",");
    let probes = probes.iter().map(|[a, b]| format!("[{a:.1},{b:.1}]")).collect::<Vec<_>>().join(",");
    let core = core.iter().map(|c| format!("{c:.3}")).collect::<Vec<_>>().join(",");
    let [p4, p64] = SCAN_PROBE_MIB;
    format!(
        "{{\"scan_rounds\":{},\"n\":[{sizes}],\"median_ns_per_collision\":[{median_ns}],\"median_growth_from_first\":[{growth}],\"log_n_growth_from_first\":[{log_growth}],\"growth_by_round\":[{growth_by_round}],\"load_ns_{p4}_{p64}_mib_by_round\":[{probes}],\"core_ns_per_step_by_round\":[{core}]}}",
        ns.len()
    )
}

/// Time of one load that depends on the previous one, each at a random
/// cache line of an array of `bytes` (a pointer chase around one random cycle,
/// Sattolo's shuffle): the latency an event pays for each scattered record
/// it needs, as the working set outgrows each cache level. Arrays of 1 MiB
/// and more sit on huge pages, as the engine's do (`sim::huge_pages`).
fn dependent_load_ns(bytes: usize, seed: u64, steps: usize) -> f64 {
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
/// cycles a step on current x86-64 cores: 3 for the multiply, 1 for the add),
/// so 4 / this is the clock the core ran at in GHz. The host's load changes it
/// as it changes the shared cache: on this guest 1.2-1.7 ns (3.3-2.4 GHz, a
/// lower clock or a busy sibling thread on the same core), and a small system,
/// whose events all hit the cache, slows in proportion while a large one,
/// waiting on memory, slows less, so the growth of a `--scan` round depends
/// on both probes.
fn core_step_ns(steps: u64) -> f64 {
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
fn random_cycle(n: usize, seed: u64) -> Vec<u32> {
    use rand::{RngExt, SeedableRng};
    let mut rng = rand::rngs::Xoshiro256PlusPlus::seed_from_u64(seed);
    let mut cycle: Vec<u32> = (0..n as u32).collect();
    for i in (1..n).rev() {
        cycle.swap(i, rng.random_range(0..i));
    }
    cycle
}

/// CPU time of this thread (user + system) from /proc, 10 ms resolution:
/// on a loaded shared machine it is a steadier measure than wall time.
fn thread_cpu_seconds() -> Option<f64> {
    let stat = std::fs::read_to_string("/proc/thread-self/stat").ok()?;
    // fields after the parenthesised command name; utime, stime are 14, 15
    let rest = &stat[stat.rfind(')')? + 2..];
    let f: Vec<&str> = rest.split_whitespace().collect();
    let ticks: f64 = f.get(11)?.parse::<f64>().ok()? + f.get(12)?.parse::<f64>().ok()?;
    Some(ticks / 100.0) // USER_HZ is 100 on Linux
}

/// Memory of this process on transparent huge pages (`AnonHugePages` of
/// /proc/self/smaps_rollup, Linux), to see whether `sim::huge_pages` took effect.
fn huge_pages_kib() -> Option<u64> {
    let s = std::fs::read_to_string("/proc/self/smaps_rollup").ok()?;
    let line = s.lines().find(|l| l.starts_with("AnonHugePages:"))?;
    line.split_whitespace().nth(1)?.parse().ok()
}

fn json_num(x: f64) -> String {
    if x.is_finite() { format!("{x:.4}") } else { "null".into() }
}

/// FNV-1a hash of the bits of the final state, time and collision count:
/// equal fingerprints mean bitwise-identical trajectories.
fn fingerprint<Q: EventQueue>(sys: &System<Q>) -> u64 {
    let mut h = 0xcbf2_9ce4_8422_2325u64;
    let mut eat = |x: u64| {
        for b in x.to_le_bytes() {
            h = (h ^ b as u64).wrapping_mul(0x0100_0000_01b3);
        }
    };
    for (xi, eta, vx, vy) in sys.state() {
        for v in [xi, eta, vx, vy] {
            eat(v.to_bits());
        }
    }
    eat(sys.time().to_bits());
    eat(sys.collisions());
    h
}

fn main() {
    sim::sigpipe::restore_default();
    let a = match parse() {
        Ok(a) => a,
        Err(e) => {
            eprintln!("edmd-bench: {e}");
            std::process::exit(2);
        }
    };
    if a.latency {
        // 256 KiB to 128 MiB in steps of 2 and 1.5
        for kib in (8..=16).flat_map(|p| [1usize << p, 3 << (p - 1)]).chain([1 << 17]) {
            println!("{{\"latency_kib\":{kib},\"ns_per_load\":{:.1}}}", dependent_load_ns(kib << 10, a.seed, 4_000_000));
        }
        return;
    }
    if let Some(ab) = a.prefetch_ab {
        match prefetch_ab(&a, ab) {
            Ok(line) => println!("{line}"),
            Err(e) => {
                eprintln!("edmd-bench: {e}");
                std::process::exit(1);
            }
        }
        return;
    }
    let sizes: Vec<usize> = if a.scan { vec![500, 1000, 2000, 5000, 10_000, 20_000, 50_000, 100_000] } else { vec![a.n] };
    let rounds = if a.scan { a.rounds } else { 1 };
    let mut ns = Vec::with_capacity(rounds);
    let mut probes = Vec::with_capacity(rounds);
    let mut core = Vec::with_capacity(rounds);
    for _ in 0..rounds {
        if a.scan {
            probes.push(SCAN_PROBE_MIB.map(|mib| dependent_load_ns(mib << 20, a.seed, 500_000)));
            core.push(core_step_ns(50_000_000));
        }
        let mut round = Vec::with_capacity(sizes.len());
        for &n in &sizes {
            // shorter runs for the scan: cost per collision, not statistics
            let cpp = if a.scan { a.cpp.min(20.0).max(2.0 * SCAN_MIN_COLLISIONS / n as f64) } else { a.cpp };
            let r = match a.queue.as_str() {
                "tree" => measure::<TournamentTree>(&a, n, cpp),
                _ => measure::<CalendarQueue>(&a, n, cpp),
            };
            match r {
                Ok((line, cost)) => {
                    println!("{line}");
                    round.push(cost);
                }
                Err(e) => {
                    eprintln!("edmd-bench: {e}");
                    std::process::exit(1);
                }
            }
        }
        ns.push(round);
    }
    if a.scan {
        println!("{}", scan_summary(&sizes, &ns, &probes, &core));
    }
}

#[cfg(test)]
mod tests {
    use super::{core_step_ns, median, quantile, random_cycle, scan_summary};

    /// Nearest-rank quantiles of a small sample, unsorted on input.
    #[test]
    fn quantiles_by_nearest_rank() {
        let v = [5.0, 1.0, 4.0, 2.0, 3.0];
        assert_eq!(
            [quantile(&v, 0.0), quantile(&v, 0.25), quantile(&v, 0.5), quantile(&v, 0.75), quantile(&v, 1.0)],
            [1.0, 2.0, 3.0, 4.0, 5.0]
        );
        assert_eq!(quantile(&[7.0], 0.25), 7.0);
    }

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

    #[test]
    fn medians_of_odd_and_even_counts() {
        assert_eq!(median(vec![3.0, 1.0, 2.0]), 2.0);
        assert_eq!(median(vec![4.0, 1.0, 3.0, 2.0]), 2.5);
    }

    /// Growth is taken within each round, then the median over rounds: a
    /// round twice as slow throughout gives the same growth.
    #[test]
    fn scan_growth_is_within_rounds() {
        let s = scan_summary(&[100, 10_000], &[vec![1.0, 2.0], vec![2.0, 4.0], vec![1.0, 3.0]], &[[40.0, 150.0]; 3], &[1.25; 3]);
        assert!(s.contains("\"median_ns_per_collision\":[1.000,3.000]"), "{s}");
        assert!(s.contains("\"median_growth_from_first\":[1.000,2.000]"), "{s}");
        assert!(s.contains("\"log_n_growth_from_first\":[1.000,2.000]"), "{s}");
        assert!(s.contains("\"growth_by_round\":[[1.000,2.000],[1.000,2.000],[1.000,3.000]]"), "{s}");
        assert!(s.contains("\"load_ns_4_64_mib_by_round\":[[40.0,150.0],[40.0,150.0],[40.0,150.0]]"), "{s}");
        assert!(s.contains("\"core_ns_per_step_by_round\":[1.250,1.250,1.250]"), "{s}");
    }

    /// The core probe times a real chain: 4 cycles a step is 0.5-4 ns on any
    /// clock from 1 to 8 GHz (a loop folded away by the compiler would take
    /// about nothing; one with memory round trips would take more).
    #[test]
    #[cfg_attr(debug_assertions, ignore = "times optimized code: an unoptimized chain goes through memory")]
    fn core_probe_times_a_dependent_chain() {
        let ns = core_step_ns(20_000_000);
        assert!((0.5..4.0).contains(&ns), "{ns} ns per step");
    }
}
