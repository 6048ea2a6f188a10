//! `simulate`: runs every trajectory the requested figures need that the
//! cache `data/runs/` does not already hold.
//!
//!     simulate --profile quick                 # all figures
//!     simulate --profile paper --figures fig1,fig5
//!     simulate --profile paper --shard 3/8     # one job of a cluster array
//!     simulate --profile paper --dry-run       # plan only
//!     simulate --profile paper --plan-json     # the plan for a workflow engine (workflow/Snakefile)
//!     simulate --profile paper --run KEY --shard 2/4   # one cluster job: one run key, one shard
//!
//! Results do not depend on --threads or --shard: each trajectory's seed is
//! a hash of (base seed, alpha, index).

use anyhow::{Context, Result};
use clap::Parser;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use pipeline::cache::Shard;
use pipeline::cli::{Selection, init_threads};
use pipeline::config::Figures;
use pipeline::prerun::PreRunError;
use pipeline::simulate::{self, Job, JobStart, Progress};
use std::io::IsTerminal;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::time::Instant;

/// Large arrays on transparent huge pages (faster for large systems; see `host::huge_pages`).
#[global_allocator]
static ALLOC: host::huge_pages::HugePageAlloc = host::huge_pages::HugePageAlloc;

#[derive(Parser, Debug)]
#[command(about = "Simulate the runs the figures need (cached, resumable, shardable)")]
struct Args {
    #[command(flatten)]
    sel: Selection,
    /// Run only shard K of M (trajectory indices i with i mod M = K - 1).
    #[arg(long, default_value = "1/1")]
    shard: Shard,
    /// Worker threads (default: all cores). Does not change any result.
    #[arg(long)]
    threads: Option<usize>,
    /// No progress bar.
    #[arg(long)]
    quiet: bool,
    /// Print the plan and exit.
    #[arg(long)]
    dry_run: bool,
    /// Print the plan as JSON on stdout (run keys, sizes, the jobs each figure reads) and exit.
    #[arg(long, conflicts_with = "dry_run")]
    plan_json: bool,
    /// Only the jobs with these run keys (directory names under <data>/runs/, comma-separated).
    #[arg(long, value_delimiter = ',')]
    run: Vec<String>,
    /// When stderr is not a terminal (a log file, a cluster job's output), print a progress line
    /// (done/total, rate, ETA) every this many seconds.
    #[arg(long, default_value_t = 30.0, value_parser = pipeline::cli::positive_finite)]
    log_every: f64,
}

struct Bar {
    pb: ProgressBar,
    start: Instant,
    collisions: AtomicU64,
    trajectories: AtomicU64,
    total_trajectories: u64,
    last_ms: AtomicU64,
    announced_wait: AtomicBool,
    expected_collisions: f64,
    /// Interval of plain progress lines (stderr not a terminal, not --quiet).
    log_every_ms: Option<u64>,
    last_line_ms: AtomicU64,
}

impl Bar {
    fn refresh(&self) {
        let secs = self.start.elapsed().as_secs_f64().max(1e-9);
        let c = self.collisions.load(Ordering::Relaxed);
        self.pb.set_message(format!(
            "{}/{} traj, {:.2e} coll/s",
            self.trajectories.load(Ordering::Relaxed),
            self.total_trajectories,
            c as f64 / secs
        ));
    }
}

impl Bar {
    /// One line for a log: trajectories and collisions done of the total, the rate and the ETA.
    fn log_line(&self, ms: u64) {
        let secs = (ms as f64 / 1e3).max(1e-9);
        let c = self.collisions.load(Ordering::Relaxed) as f64;
        let rate = c / secs;
        let left = (self.expected_collisions - c).max(0.0) / rate.max(1e-9);
        eprintln!(
            "simulate: {}/{} trajectories, {:.3e} of {:.3e} collisions ({:.1} %) in {:.0} s, {:.3e} collisions/s, ETA {:.0} s",
            self.trajectories.load(Ordering::Relaxed),
            self.total_trajectories,
            c,
            self.expected_collisions,
            100.0 * c / self.expected_collisions.max(1.0),
            secs,
            rate,
            left
        );
    }
}

impl Progress for Bar {
    fn collisions(&self, delta: u64) {
        self.collisions.fetch_add(delta, Ordering::Relaxed);
        self.pb.inc(delta);
        let ms = self.start.elapsed().as_millis() as u64;
        let last = self.last_ms.load(Ordering::Relaxed);
        if ms >= last + 250 && self.last_ms.compare_exchange(last, ms, Ordering::Relaxed, Ordering::Relaxed).is_ok() {
            self.refresh();
        }
        if let Some(every) = self.log_every_ms {
            let last = self.last_line_ms.load(Ordering::Relaxed);
            if ms >= last + every && self.last_line_ms.compare_exchange(last, ms, Ordering::Relaxed, Ordering::Relaxed).is_ok() {
                self.log_line(ms);
            }
        }
    }
    fn trajectory_done(&self) {
        self.trajectories.fetch_add(1, Ordering::Relaxed);
        self.refresh();
    }
    fn waiting(&self, tasks: usize, owner: &str) {
        if !self.announced_wait.swap(true, Ordering::Relaxed) {
            self.pb.suspend(|| eprintln!("simulate: waiting for {tasks} trajectories another process is simulating ({owner})"));
        }
    }
}

fn main() -> std::process::ExitCode {
    pipeline::cli::run_main(run)
}

fn run() -> Result<()> {
    host::sigpipe::restore_default();
    let args = Args::parse();
    init_threads(args.threads)?;
    let figs = Figures::load(&args.sel.figures_dir)?;
    let sel = args.sel.figure_names();
    let chosen = figs.select(&sel)?;
    let runs = figs.runs_for(&chosen, args.sel.profile)?;
    let mut jobs = simulate::plan(&runs, &args.sel.data)?;
    if args.plan_json {
        let plan = simulate::workflow_plan(args.sel.profile.name(), &chosen, &jobs);
        println!("{}", serde_json::to_string_pretty(&plan).context("serialising the plan")?);
        return Ok(());
    }
    if !args.run.is_empty() {
        jobs = simulate::select_run_keys(jobs, &args.run)?;
    }
    let what = format!(
        "profile {}, figures {}",
        args.sel.profile.name(),
        chosen.iter().map(|f| f.name.as_str()).collect::<Vec<_>>().join(",")
    );
    // a measured start needs the whole of its pre-run, whatever the shard
    let preruns = simulate::pending_preruns(&jobs);
    if !preruns.is_empty() {
        simulate_jobs(&args, &preruns, Shard::ALL, &format!("{what}, the pre-runs of measured starts"), Phase::PreRuns)?;
    }
    for job in &mut jobs {
        match simulate::resolve_start(job) {
            Ok(()) => {}
            // the plan of a dry run shows the start as pending
            Err(simulate::SimulateError::PreRun(PreRunError::Incomplete { .. })) if args.dry_run => {}
            Err(e) => return Err(e.into()),
        }
    }
    simulate_jobs(&args, &jobs, args.shard, &what, Phase::Runs)
}

/// What a call of [`simulate_jobs`] runs: what its failures mean differs.
#[derive(Clone, Copy, PartialEq)]
enum Phase {
    PreRuns,
    Runs,
}

impl Phase {
    /// What a failed trajectory does to the figures.
    fn consequence(self) -> &'static str {
        match self {
            Phase::PreRuns => {
                "the runs that start from these pre-runs cannot start (a failure is deterministic: lower prerun_trajectories \
                 below the failed index or change base_seed)"
            }
            Phase::Runs => "`reduce` reports them as n_failed; a failure is deterministic and is not retried",
        }
    }
}

/// Verifies the cache of `jobs`, prints the plan and runs what is missing of `shard`.
fn simulate_jobs(args: &Args, jobs: &[Job], shard: Shard, what: &str, phase: Phase) -> Result<()> {
    if !args.dry_run {
        for q in simulate::verify_cached(jobs, shard)? {
            eprintln!(
                "simulate: {}: {}; moved aside to {}, simulating it again",
                q.path.display(),
                q.reason,
                q.moved_to.display()
            );
        }
    }
    let (tasks, summary) = simulate::pending_tasks(jobs, shard);

    eprintln!(
        "simulate: {what}, shard {}/{}: {} jobs; trajectories: {} cached, {} failed earlier, {} to run{}",
        shard.k,
        shard.m,
        jobs.len(),
        summary.done,
        summary.failed,
        summary.pending,
        if summary.other_shards > 0 { format!(", {} in other shards", summary.other_shards) } else { String::new() }
    );
    for j in jobs {
        let i = &j.manifest.info;
        let start = match &j.start {
            JobStart::Measured { resolved: true, .. } => format!("T_start {:.5} measured", j.spec.system.initial_temperature),
            JobStart::Measured { prerun, .. } => format!("T_start measured by {} (pending; dt set at it)", prerun.key.0),
            JobStart::Maxwellian => format!("T_start {:.5}", j.spec.system.initial_temperature),
        };
        eprintln!(
            "  {:<12} alpha {:.4}  N {:>5}  {start}  transient {:.1} cpp = {:.2} s = {:.1}/lambda_2  window {:.0} cpp  dt \
            {:.4}  -> {}",
            j.run,
            j.alpha,
            j.spec.system.n_particles,
            j.spec.transient_collisions_per_particle,
            i.transient_s,
            i.transient_relaxation_times,
            j.spec.measure_collisions_per_particle,
            match j.spec.sample_every {
                sim::SampleEvery::Time(dt) => dt,
                sim::SampleEvery::CollisionsPerParticle(c) => c,
            },
            j.dir.display()
        );
    }
    if args.dry_run {
        return Ok(());
    }
    if tasks.is_empty() {
        simulate::prepare_run_dirs(jobs, &tasks)?;
        return failed_earlier(summary.failed, phase);
    }

    let expected: f64 = tasks.iter().map(|t| jobs[t.job].collisions_per_trajectory()).sum();
    let pb = if args.quiet {
        ProgressBar::with_draw_target(Some(expected as u64), ProgressDrawTarget::hidden())
    } else {
        // Hidden automatically when stderr is not a terminal.
        ProgressBar::with_draw_target(Some(expected as u64), ProgressDrawTarget::stderr())
    };
    pb.set_style(
        ProgressStyle::with_template("{elapsed_precise} [{bar:30}] {percent:>3}% {msg} ETA {eta}")
            .context("progress template")?
            .progress_chars("=> "),
    );
    let bar = Bar {
        pb,
        start: Instant::now(),
        collisions: AtomicU64::new(0),
        trajectories: AtomicU64::new(0),
        total_trajectories: tasks.len() as u64,
        last_ms: AtomicU64::new(0),
        announced_wait: AtomicBool::new(false),
        expected_collisions: expected,
        log_every_ms: (!args.quiet && !std::io::stderr().is_terminal()).then_some((args.log_every * 1e3) as u64),
        last_line_ms: AtomicU64::new(0),
    };
    let out = simulate::execute(jobs, &tasks, &bar)?;
    bar.pb.finish_and_clear();
    let secs = bar.start.elapsed().as_secs_f64();
    eprintln!(
        "simulate: {} trajectories written, {} failed, {:.3e} collisions in {:.1} s ({:.3e} collisions/s, {} threads, {} build \
        of the engines' hot loops)",
        out.written,
        out.failures.len(),
        out.collisions as f64,
        secs,
        out.collisions as f64 / secs.max(1e-9),
        rayon::current_num_threads(),
        // same results either way (sim::wide); it matters for the time only
        if sim::wide::available() { "AVX-512" } else { "portable" }
    );
    if out.done_by_others > 0 {
        eprintln!("simulate: {} trajectories were simulated by another process sharing the data root", out.done_by_others);
    }
    for (j, i, msg) in &out.failures {
        eprintln!("  FAILED {} alpha {} trajectory {} ({}): {}", jobs[*j].run, jobs[*j].alpha, i, jobs[*j].key.0, msg);
    }
    if !out.failures.is_empty() {
        anyhow::bail!(
            "{} of {} trajectories failed in the engine (markers traj-NNNNN.failed.toml beside them); {}",
            out.failures.len(),
            tasks.len(),
            phase.consequence()
        );
    }
    failed_earlier(summary.failed, phase)
}

/// Trajectories that failed in an earlier run make the selection incomplete: an error, as when they failed.
fn failed_earlier(failed: u64, phase: Phase) -> Result<()> {
    if failed > 0 {
        anyhow::bail!("{failed} trajectories failed in an earlier run (markers traj-NNNNN.failed.toml); {}", phase.consequence());
    }
    Ok(())
}
