//! Throughput of the DSMC engine on one thread.
//!
//! Runs a warm-up trajectory (a tenth of the length), then times one
//! trajectory that starts from a Maxwellian at T(0) = 1, spends half its
//! collisions relaxing to the steady shear flow and half measuring (one
//! sample per collision per particle, as a production run would). The last
//! line of output is one JSON object. The default length, 1e7 collisions
//! (about a second), is long enough that a shared machine's hiccups do not
//! swamp it.

use clap::Parser;
use serde::Serialize;
use sim::{Engine, RunSpec, SampleEvery, SystemParams};
use std::time::Instant;

/// Large arrays on transparent huge pages (see `host::huge_pages`).
#[global_allocator]
static ALLOC: host::huge_pages::HugePageAlloc = host::huge_pages::HugePageAlloc;

/// Throughput of the DSMC engine on one thread (the last line of output is one JSON object).
#[derive(Parser, Debug)]
#[command(name = "dsmc-bench")]
struct Args {
    /// Coefficient of normal restitution.
    #[arg(long, default_value_t = 0.9)]
    alpha: f64,
    /// Number of particles.
    #[arg(long, default_value_t = 2000)]
    n: usize,
    /// Length of the timed trajectory, in collisions per particle.
    #[arg(long = "collisions-per-particle", default_value_t = 10_000.0, value_parser = positive)]
    cpp: f64,
    /// Number density n sigma^2.
    #[arg(long, default_value_t = 0.02)]
    density: f64,
    /// Shear rate a.
    #[arg(long = "shear-rate", default_value_t = 6.32e-3)]
    shear_rate: f64,
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Run the portable build of the hot loop even where the AVX-512 build could run.
    #[arg(long)]
    portable: bool,
}

fn positive(s: &str) -> Result<f64, String> {
    let x: f64 = s.parse().map_err(|e| format!("{e}"))?;
    if x.is_finite() && x > 0.0 { Ok(x) } else { Err("allowed: a finite number > 0".into()) }
}

#[derive(Serialize)]
struct Measurement {
    engine: &'static str,
    build: &'static str,
    n: usize,
    alpha: f64,
    density: f64,
    shear_rate: f64,
    collisions: u64,
    events: u64,
    seconds: f64,
    collisions_per_second: f64,
    events_per_second: f64,
    rejection_ratio: f64,
    temperature: f64,
    samples: usize,
}

fn spec(a: &Args, cpp: f64) -> RunSpec {
    RunSpec {
        engine: Engine::Dsmc,
        system: SystemParams {
            n_particles: a.n,
            density: a.density,
            alpha: a.alpha,
            shear_rate: a.shear_rate,
            initial_temperature: 1.0,
            initial_stress: None,
        },
        transient_collisions_per_particle: 0.5 * cpp,
        measure_collisions_per_particle: 0.5 * cpp,
        sample_every: SampleEvery::CollisionsPerParticle(1.0),
        collision_rate_factor: 1.0,
    }
}

fn run(a: &Args) -> Result<Measurement, String> {
    let run = |s: &RunSpec, seed| {
        if a.portable { sim::dsmc::run_portable(s, seed, &|_| {}) } else { sim::dsmc::run(s, seed, &|_| {}) }
    };
    run(&spec(a, 0.1 * a.cpp), a.seed.wrapping_add(1)).map_err(|e| format!("warm-up failed: {e}"))?;
    let start = Instant::now();
    let traj = run(&spec(a, a.cpp), a.seed).map_err(|e| e.to_string())?;
    let secs = start.elapsed().as_secs_f64();
    let st = traj.stats;
    let temperature = traj.samples.iter().map(|x| x.moments.temperature()).sum::<f64>() / traj.samples.len() as f64;
    eprintln!(
        "dsmc: N = {}, alpha = {}, {} collisions ({} candidates) in {secs:.3} s; steady T = {temperature:.6}",
        a.n, a.alpha, st.collisions, st.events
    );
    Ok(Measurement {
        engine: "dsmc",
        build: if !a.portable && sim::wide::available() { "avx512" } else { "portable" },
        n: a.n,
        alpha: a.alpha,
        density: a.density,
        shear_rate: a.shear_rate,
        collisions: st.collisions,
        events: st.events,
        seconds: secs,
        collisions_per_second: st.collisions as f64 / secs,
        events_per_second: st.events as f64 / secs,
        rejection_ratio: 1.0 - st.collisions as f64 / st.events as f64,
        temperature,
        samples: traj.samples.len(),
    })
}

fn main() {
    host::sigpipe::restore_default();
    match run(&Args::parse()) {
        Ok(m) => println!("{}", serde_json::to_string(&m).expect("benchmark records serialize")),
        Err(e) => {
            eprintln!("dsmc-bench: {e}");
            std::process::exit(1);
        }
    }
}
