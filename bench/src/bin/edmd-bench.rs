//! Throughput of the EDMD engine on one thread, on the paper's system by
//! default (Section VI: N = 2000, n = 0.02, a = 6.32e-3, alpha = 0.9),
//! started near the steady temperature and timed after a warm-up. The last
//! line of output is one JSON object; `edmd-bench --help` lists the modes.
//!
//! Wall time on a shared machine is noisy: compare builds with interleaved
//! rounds (`bench/scripts/bench-ab`), prefetch policies with
//! `--prefetch-ab` (both on one system, in turn), and the work per collision
//! with `bench/scripts/instructions-per-collision` (valgrind, the same on any
//! host). `--latency` and the probes of `--scan` say how fast this host's
//! memory is at the moment. Results are kept in `bench/results/`.

use bench::{fingerprint, median, probes, quantile, start_temperature, tree};
use clap::Parser;
use serde::Serialize;
use sim::SystemParams;
use sim::edmd::{Config, PrefetchPolicy, System};
use std::time::Instant;

/// Large arrays on transparent huge pages (see `host::huge_pages`).
#[global_allocator]
static ALLOC: host::huge_pages::HugePageAlloc = host::huge_pages::HugePageAlloc;

/// Throughput of the EDMD engine on one thread (the last line of output is one JSON object).
#[derive(Parser, Debug)]
#[command(name = "edmd-bench")]
struct Args {
    /// Coefficient of normal restitution.
    #[arg(long, default_value_t = 0.9)]
    alpha: f64,
    /// Number of disks.
    #[arg(long, default_value_t = 2000)]
    n: usize,
    /// Length of the timed run, in collisions per particle.
    #[arg(long = "collisions-per-particle", default_value_t = 200.0, value_parser = positive)]
    cpp: f64,
    /// Number density n sigma^2.
    #[arg(long, default_value_t = 0.02)]
    density: f64,
    /// Shear rate a.
    #[arg(long = "shear-rate", default_value_t = 6.32e-3)]
    shear: f64,
    /// Target cell width in sigma (`Config::cell_width`).
    #[arg(long = "cell-width", default_value_t = Config::default().cell_width, value_parser = positive)]
    cell: f64,
    /// Untimed warm-up, in collisions per particle.
    #[arg(long, default_value_t = 50.0, value_parser = non_negative)]
    warmup: f64,
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Rebuild at least every this many collisions per particle (`Config::rebase_collisions_per_particle`).
    #[arg(long, default_value_t = Config::default().rebase_collisions_per_particle, value_parser = positive)]
    rebase: f64,
    /// Run the portable build of the event loop even where the AVX-512 build could run.
    #[arg(long)]
    portable: bool,
    /// Measure N = 500 ... 1e5 in turn (`--rounds` times) and end with a summary of the cost's growth.
    #[arg(long, conflicts_with_all = ["latency", "prefetch_ab", "queues"])]
    scan: bool,
    /// Print the latency of a dependent load in arrays from 256 KiB to 128 MiB, one JSON line each.
    #[arg(long, conflicts_with_all = ["prefetch_ab", "queues"])]
    latency: bool,
    /// Time two prefetch policies (off, hints, deep, pipeline) on one system, in turn: A,B.
    #[arg(long = "prefetch-ab", value_parser = policy_pair)]
    prefetch_ab: Option<(PrefetchPolicy, PrefetchPolicy)>,
    /// Time the calendar queue against a tournament tree in the hold model, for N entries.
    #[arg(long, conflicts_with = "prefetch_ab")]
    queues: bool,
    /// Rounds of `--scan` (default 1) or pairs of chunks of `--prefetch-ab` (default 40).
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..))]
    rounds: Option<u32>,
    /// Chunk of `--prefetch-ab`, in collisions per particle.
    #[arg(long, default_value_t = 0.5, value_parser = positive)]
    chunk: f64,
}

fn positive(s: &str) -> Result<f64, String> {
    let x: f64 = s.parse().map_err(|e| format!("{e}"))?;
    if x.is_finite() && x > 0.0 { Ok(x) } else { Err("allowed: a finite number > 0".into()) }
}

fn non_negative(s: &str) -> Result<f64, String> {
    let x: f64 = s.parse().map_err(|e| format!("{e}"))?;
    if x.is_finite() && x >= 0.0 { Ok(x) } else { Err("allowed: a finite number >= 0".into()) }
}

fn policy_pair(s: &str) -> Result<(PrefetchPolicy, PrefetchPolicy), String> {
    let names = PrefetchPolicy::ALL.map(PrefetchPolicy::name).join(", ");
    let policy = |x: &str| PrefetchPolicy::from_name(x.trim()).ok_or(format!("`{x}`: allowed: {names}"));
    let (a, b) = s.split_once(',').ok_or(format!("expected two policies A,B of {names}"))?;
    Ok((policy(a)?, policy(b)?))
}

/// One timed run.
#[derive(Serialize)]
struct Measurement {
    n: usize,
    alpha: f64,
    density: f64,
    shear_rate: f64,
    build: &'static str,
    prefetch: &'static str,
    cell_width: f64,
    cells: [usize; 2],
    collisions: u64,
    events: u64,
    stale_events: u64,
    events_per_collision: f64,
    seconds: f64,
    collisions_per_second: f64,
    ns_per_collision: f64,
    cpu_seconds: Option<f64>,
    collisions_per_cpu_second: Option<f64>,
    temperature: f64,
    start_temperature: f64,
    max_overlap: f64,
    event_loop_mib: f64,
    /// Wall time of one sample's observables (`System::observables`).
    sample_us: f64,
    huge_pages_kib: Option<u64>,
    fingerprint: String,
}

#[derive(Serialize)]
struct PrefetchAb {
    prefetch_ab: [&'static str; 2],
    n: usize,
    rounds: u32,
    chunk_collisions: u64,
    ns_per_collision: [f64; 2],
    ratio_b_over_a: f64,
    quartiles: [f64; 2],
    fingerprint: String,
}

/// The `--scan` summary: per size, the median cost and the median growth
/// from the first size within a round (sizes measured seconds apart, so the
/// host's slow drift cancels), against the growth of log N; and per round
/// the load latencies of [`SCAN_PROBE_MIB`] and the core's step time.
#[derive(Serialize, Debug)]
struct ScanSummary {
    scan_rounds: usize,
    n: Vec<usize>,
    median_ns_per_collision: Vec<f64>,
    median_growth_from_first: Vec<f64>,
    log_n_growth_from_first: Vec<f64>,
    growth_by_round: Vec<Vec<f64>>,
    load_ns_4_64_mib_by_round: Vec<[f64; 2]>,
    core_ns_per_step_by_round: Vec<f64>,
}

/// Array sizes (MiB) whose load latency `--scan` measures before each round:
/// the share of the last-level cache that a shared host leaves to one process.
const SCAN_PROBE_MIB: [usize; 2] = [4, 64];

/// Fewest collisions that `--scan` times at one size, so that one
/// scheduling blip cannot move a round's whole growth curve.
const SCAN_MIN_COLLISIONS: f64 = 200_000.0;

fn scan_summary(sizes: &[usize], ns: &[Vec<f64>], probes: &[[f64; 2]], core: &[f64]) -> ScanSummary {
    let per_size = |f: &dyn Fn(usize) -> f64| (0..sizes.len()).map(f).collect::<Vec<f64>>();
    ScanSummary {
        scan_rounds: ns.len(),
        n: sizes.to_vec(),
        median_ns_per_collision: per_size(&|k| median(ns.iter().map(|r| r[k]).collect())),
        median_growth_from_first: per_size(&|k| median(ns.iter().map(|r| r[k] / r[0]).collect())),
        log_n_growth_from_first: per_size(&|k| (sizes[k] as f64).ln() / (sizes[0] as f64).ln()),
        growth_by_round: ns.iter().map(|r| r.iter().map(|c| c / r[0]).collect()).collect(),
        load_ns_4_64_mib_by_round: probes.to_vec(),
        core_ns_per_step_by_round: core.to_vec(),
    }
}

/// The benchmark's system of n disks after the warm-up, and the temperature it started at.
fn warmed_up(a: &Args, n: usize) -> Result<(System, f64), sim::SimError> {
    let t_s = if a.shear > 0.0 { start_temperature(a.alpha, a.density, a.shear) } else { 1.0 };
    let params = SystemParams {
        n_particles: n,
        density: a.density,
        alpha: a.alpha,
        shear_rate: a.shear,
        initial_temperature: t_s,
        initial_stress: None,
    };
    let config = Config { cell_width: a.cell, wide: !a.portable, rebase_collisions_per_particle: a.rebase };
    let mut sys = System::with_config(&params, a.seed, config)?;
    sys.advance_collisions((a.warmup * n as f64 / 2.0) as u64)?;
    Ok((sys, t_s))
}

fn cpu_seconds() -> Option<f64> {
    host::cpu_clock::thread_cpu_ns().map(|(ns, _)| ns as f64 * 1e-9)
}

fn measure(a: &Args, n: usize, cpp: f64) -> Result<Measurement, sim::SimError> {
    let (mut sys, t_s) = warmed_up(a, n)?;
    let (c0, e0, s0) = (sys.collisions(), sys.events(), sys.stale_events());
    let k = (cpp * n as f64 / 2.0) as u64;
    let start = Instant::now();
    let cpu0 = cpu_seconds();
    sys.advance_collisions(k)?;
    let secs = start.elapsed().as_secs_f64();
    let cpu = cpu0.zip(cpu_seconds()).map(|(a, b)| b - a);
    let coll = sys.collisions() - c0;
    let ev = sys.events() - e0;
    let (nx, ny) = sys.cells();
    let fp = fingerprint(&sys);
    let reps = 200;
    let t_sample = Instant::now();
    for _ in 0..reps {
        std::hint::black_box(sys.observables());
    }
    let sample_us = t_sample.elapsed().as_secs_f64() / reps as f64 * 1e6;
    Ok(Measurement {
        n,
        alpha: a.alpha,
        density: a.density,
        shear_rate: a.shear,
        build: if sys.wide() { "avx512" } else { "portable" },
        prefetch: sys.prefetch_policy().name(),
        cell_width: sys.box_side() / nx as f64,
        cells: [nx, ny],
        collisions: coll,
        events: ev,
        stale_events: sys.stale_events() - s0,
        events_per_collision: ev as f64 / coll as f64,
        seconds: secs,
        collisions_per_second: coll as f64 / secs,
        ns_per_collision: secs * 1e9 / coll as f64,
        cpu_seconds: cpu,
        collisions_per_cpu_second: cpu.filter(|&c| c > 0.0).map(|c| coll as f64 / c),
        temperature: sys.moments().temperature(),
        start_temperature: t_s,
        max_overlap: sys.max_overlap(),
        event_loop_mib: sys.event_loop_bytes() as f64 / (1 << 20) as f64,
        sample_us,
        huge_pages_kib: host::huge_pages::huge_pages_kib(),
        fingerprint: format!("{fp:016x}"),
    })
}

/// `--prefetch-ab A,B`: one system, run in chunks of `a.chunk` collisions
/// per particle under policies A and B in turn (ABBA order), so that both
/// see the same state and the same minute of a noisy host. The result
/// holds the median and quartiles over rounds of the throughput ratio B / A
/// of a round's two chunks.
fn prefetch_ab(a: &Args, (pa, pb): (PrefetchPolicy, PrefetchPolicy), rounds: u32) -> Result<PrefetchAb, sim::SimError> {
    let n = a.n;
    let (mut sys, _) = warmed_up(a, n)?;
    let k = ((a.chunk * n as f64 / 2.0) as u64).max(1);
    let mut chunk = |policy| -> Result<f64, sim::SimError> {
        sys.set_prefetch_policy(policy);
        let start = Instant::now();
        sys.advance_collisions(k)?;
        Ok(start.elapsed().as_secs_f64())
    };
    let (mut ratios, mut ns_a, mut ns_b) = (Vec::new(), Vec::new(), Vec::new());
    for round in 0..rounds {
        let (ta, tb) = if round % 2 == 0 {
            let ta = chunk(pa)?;
            (ta, chunk(pb)?)
        } else {
            let tb = chunk(pb)?;
            (chunk(pa)?, tb)
        };
        ratios.push(ta / tb);
        ns_a.push(ta * 1e9 / k as f64);
        ns_b.push(tb * 1e9 / k as f64);
    }
    Ok(PrefetchAb {
        prefetch_ab: [pa.name(), pb.name()],
        n,
        rounds,
        chunk_collisions: k,
        ns_per_collision: [median(ns_a), median(ns_b)],
        ratio_b_over_a: quantile(&ratios, 0.5),
        quartiles: [quantile(&ratios, 0.25), quantile(&ratios, 0.75)],
        fingerprint: format!("{:016x}", fingerprint(&sys)),
    })
}

fn print_json(value: &impl Serialize) {
    println!("{}", serde_json::to_string(value).expect("benchmark records serialize"));
}

fn run(a: &Args) -> Result<(), sim::SimError> {
    if a.latency {
        // 256 KiB to 128 MiB in steps of 2 and 1.5
        for kib in (8..=16).flat_map(|p| [1usize << p, 3 << (p - 1)]).chain([1 << 17]) {
            let ns = probes::dependent_load_ns(kib << 10, a.seed, 4_000_000);
            print_json(&serde_json::json!({ "latency_kib": kib, "ns_per_load": ns }));
        }
        return Ok(());
    }
    if a.queues {
        let holds = 2_000_000;
        let (calendar, tree, same) = tree::hold(a.n, holds, a.seed);
        print_json(&serde_json::json!({
            "queues_hold_n": a.n, "holds": holds, "ns_per_hold_calendar": calendar, "ns_per_hold_tree": tree,
            "same_pops": same
        }));
        return Ok(());
    }
    if let Some(ab) = a.prefetch_ab {
        print_json(&prefetch_ab(a, ab, a.rounds.unwrap_or(40))?);
        return Ok(());
    }
    let sizes: Vec<usize> = if a.scan { vec![500, 1000, 2000, 5000, 10_000, 20_000, 50_000, 100_000] } else { vec![a.n] };
    let rounds = if a.scan { a.rounds.unwrap_or(1) as usize } else { 1 };
    let (mut ns, mut probe_ns, mut core) = (Vec::new(), Vec::new(), Vec::new());
    for _ in 0..rounds {
        if a.scan {
            probe_ns.push(SCAN_PROBE_MIB.map(|mib| probes::dependent_load_ns(mib << 20, a.seed, 500_000)));
            core.push(probes::core_step_ns(50_000_000));
        }
        let mut round = Vec::with_capacity(sizes.len());
        for &n in &sizes {
            // shorter runs for the scan: cost per collision, not statistics
            let cpp = if a.scan { a.cpp.min(20.0).max(2.0 * SCAN_MIN_COLLISIONS / n as f64) } else { a.cpp };
            let m = measure(a, n, cpp)?;
            round.push(m.ns_per_collision);
            print_json(&m);
        }
        ns.push(round);
    }
    if a.scan {
        print_json(&scan_summary(&sizes, &ns, &probe_ns, &core));
    }
    Ok(())
}

fn main() {
    host::sigpipe::restore_default();
    let args = Args::parse();
    if let Err(e) = run(&args) {
        eprintln!("edmd-bench: {e}");
        std::process::exit(1);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Growth is taken within each round, then the median over rounds: a
    /// round twice as slow throughout gives the same growth.
    #[test]
    fn scan_growth_is_within_rounds() {
        let s = scan_summary(&[100, 10_000], &[vec![1.0, 2.0], vec![2.0, 4.0], vec![1.0, 3.0]], &[[40.0, 150.0]; 3], &[1.25; 3]);
        assert_eq!(s.median_ns_per_collision, [1.0, 3.0]);
        assert_eq!(s.median_growth_from_first, [1.0, 2.0]);
        assert_eq!(s.log_n_growth_from_first, [1.0, 2.0]);
        assert_eq!(s.growth_by_round, [vec![1.0, 2.0], vec![1.0, 2.0], vec![1.0, 3.0]]);
        assert_eq!(s.load_ns_4_64_mib_by_round.len(), 3);
    }

    #[test]
    fn policy_pairs_parse_by_name() {
        assert_eq!(policy_pair("off, pipeline"), Ok((PrefetchPolicy::Off, PrefetchPolicy::Pipeline)));
        assert!(policy_pair("hints").unwrap_err().contains("A,B"));
        assert!(policy_pair("hints,31").unwrap_err().contains("allowed: off, hints, deep, pipeline"));
    }
}
