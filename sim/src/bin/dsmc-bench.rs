//! Throughput of the DSMC engine on one thread.
//!
//! `cargo run --release -p sim --bin dsmc-bench -- [--alpha 0.9] [--n 2000]
//!  [--collisions-per-particle 10000] [--density 0.02] [--shear-rate 6.32e-3] [--seed 1] [--portable]`
//! `--portable` runs the portable build of the hot loop even where the
//! AVX-512 build could run (`build` in the JSON says which ran; see `sim::wide`).
//!
//! Runs a warm-up trajectory (a tenth of the length), then times one
//! trajectory that starts from a Maxwellian at T(0) = 1, spends half its
//! collisions relaxing to the steady shear flow and half measuring (one
//! sample per collision per particle, as a production run would). The last
//! line of output is one JSON object. The default length, 1e7 collisions
//! (about 1 s), is there to be timed: 200 collisions per particle, the
//! default of `edmd-bench`, last 20 ms here, which a shared machine's
//! hiccups swamp (medians over 10 interleaved runs: 9.8e6/s at 200, 1.07e7/s
//! at 10000, with half the spread).

use sim::{Engine, RunSpec, SampleEvery, SystemParams};
use std::time::Instant;

/// Large arrays on transparent huge pages (faster for large systems; see `sim::huge_pages`).
#[global_allocator]
static ALLOC: sim::huge_pages::HugePageAlloc = sim::huge_pages::HugePageAlloc;

struct Args {
    alpha: f64,
    n: usize,
    cpp: f64,
    density: f64,
    shear_rate: f64,
    seed: u64,
    portable: bool,
}

fn parse() -> Result<Args, String> {
    let mut a = Args { alpha: 0.9, n: 2000, cpp: 10_000.0, density: 0.02, shear_rate: 6.32e-3, seed: 1, portable: false };
    let mut it = std::env::args().skip(1);
    while let Some(flag) = it.next() {
        if flag == "--portable" {
            a.portable = true;
            continue;
        }
        let mut val = || it.next().ok_or_else(|| format!("{flag} needs a value"));
        let num = |s: String| s.parse::<f64>().map_err(|e| format!("{flag}: {e}"));
        match flag.as_str() {
            "--alpha" => a.alpha = num(val()?)?,
            "--n" => a.n = val()?.parse().map_err(|e| format!("--n: {e}"))?,
            "--collisions-per-particle" => a.cpp = num(val()?)?,
            "--density" => a.density = num(val()?)?,
            "--shear-rate" => a.shear_rate = num(val()?)?,
            "--seed" => a.seed = val()?.parse().map_err(|e| format!("--seed: {e}"))?,
            "-h" | "--help" => {
                println!(
                    "dsmc-bench [--alpha A] [--n N] [--collisions-per-particle C] [--density n] [--shear-rate a] [--seed S] [--portable]"
                );
                std::process::exit(0);
            }
            other => return Err(format!("unknown argument `{other}`")),
        }
    }
    if !(a.cpp.is_finite() && a.cpp > 0.0) {
        return Err(format!("--collisions-per-particle {}: allowed: a finite number > 0", a.cpp));
    }
    Ok(a)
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
        },
        transient_collisions_per_particle: 0.5 * cpp,
        measure_collisions_per_particle: 0.5 * cpp,
        sample_every: SampleEvery::CollisionsPerParticle(1.0),
        collision_rate_factor: 1.0,
    }
}

fn main() {
    sim::sigpipe::restore_default();
    let a = match parse() {
        Ok(a) => a,
        Err(e) => {
            eprintln!("dsmc-bench: {e}");
            std::process::exit(2);
        }
    };
    let run = |s: &RunSpec, seed| {
        if a.portable { sim::dsmc::run_portable(s, seed, &|_| {}) } else { sim::dsmc::run(s, seed, &|_| {}) }
    };
    let build = if !a.portable && sim::wide::available() { "avx512" } else { "portable" };
    let warm = spec(&a, 0.1 * a.cpp);
    if let Err(e) = run(&warm, a.seed.wrapping_add(1)) {
        eprintln!("dsmc-bench: warm-up failed: {e}");
        std::process::exit(1);
    }
    let s = spec(&a, a.cpp);
    let start = Instant::now();
    let traj = match run(&s, a.seed) {
        Ok(t) => t,
        Err(e) => {
            eprintln!("dsmc-bench: {e}");
            std::process::exit(1);
        }
    };
    let secs = start.elapsed().as_secs_f64();
    let st = traj.stats;
    let temps: Vec<f64> = traj.samples.iter().map(|x| x.moments.temperature()).collect();
    let temperature = temps.iter().sum::<f64>() / temps.len() as f64;
    eprintln!(
        "dsmc: N = {}, alpha = {}, {} collisions ({} candidates) in {:.3} s; steady T = {:.6}",
        a.n, a.alpha, st.collisions, st.events, secs, temperature
    );
    println!(
        "{{\"engine\":\"dsmc\",\"build\":\"{build}\",\"n\":{},\"alpha\":{},\"density\":{},\"shear_rate\":{},\"collisions\":{},\"events\":{},\"seconds\":{:.6},\"collisions_per_second\":{:.1},\"events_per_second\":{:.1},\"rejection_ratio\":{:.6},\"temperature\":{:.8},\"samples\":{}}}",
        a.n,
        a.alpha,
        a.density,
        a.shear_rate,
        st.collisions,
        st.events,
        secs,
        st.collisions as f64 / secs,
        st.events as f64 / secs,
        1.0 - st.collisions as f64 / st.events as f64,
        temperature,
        traj.samples.len()
    );
}
