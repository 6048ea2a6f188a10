//! The `simulate` stage: resolve each (run, alpha) into a [`sim::RunSpec`],
//! find what the cache already holds, and run the missing trajectories in
//! parallel (rayon), each written atomically as soon as it is done.
//!
//! Start and transient: trajectories start from a Maxwellian at the steady
//! temperature predicted for the engine, so the transient only has to
//! relax the residual mismatch. In the Boltzmann USF the steady state fixes
//! the reduced shear rate a_s = a / (v_s n sigma) as a function of alpha
//! alone (theory, `steady`); with a collision rate enhanced by a factor chi
//! (Enskog for MD, `collision_rate_factor` for DSMC) the same balance holds
//! for a / (chi v_s n sigma), hence T_s(chi) = T_s(1) / chi^2. For MD this
//! neglects the O(phi) collisional transfer, which the transient absorbs.
//! The discarded transient is `transient_relaxation_times / lambda_2` in
//! units of s, lambda_2 being the slowest (temperature) mode of the theory
//! (exact route); converted to collisions per particle at sqrt(2 pi)
//! collisions per particle per unit s, which holds for every chi because
//! both the relaxation and the collisions speed up by chi. Whether it was
//! enough is measured by `reduce` (first versus second half of the window).
//!
//! With `start = "measured"`, a run's trajectories start instead from the steady state that a
//! short pre-run (from the Maxwellian start; a cached job of its own) measures ([`crate::prerun`]):
//! [`plan`] gives each such job its pre-run, `simulate` runs the pending pre-runs first, and
//! [`resolve_start`] sets the job's start from them. The run key hashes the pre-run's key, so
//! it is known before the pre-run has run.

use crate::cache::{
    self, CacheError, Manifest, ManifestInfo, RunKey, Shard, TrajectoryState, run_dir, run_key_started, trajectory_path,
    trajectory_seed, velocities_path,
};
use crate::claim::{ClaimOutcome, claim_path, try_claim};
use crate::config::{RunDef, StartDef};
use crate::trajectory_io::{TrajectoryId, read_trajectory, read_velocities, write_trajectory, write_velocities};
use crate::units::{BOLTZMANN_COLLISIONS_PER_S, enskog_chi, packing_fraction, time_from_s};
use rayon::prelude::*;
use sim::{Engine, RunSpec, SampleEvery, SystemParams};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use theory::{Conditions, Quantity, Route};
use thiserror::Error;

#[derive(Debug, Error)]
pub enum SimulateError {
    #[error("run `{run}`, alpha = {alpha}: theory: {source}")]
    Theory {
        run: String,
        alpha: f64,
        #[source]
        source: theory::TheoryError,
    },
    #[error("run `{run}`, alpha = {alpha}: theory gives no {what}")]
    NoTheory { run: String, alpha: f64, what: &'static str },
    #[error("run `{run}`, alpha = {alpha}: {source}")]
    Spec {
        run: String,
        alpha: f64,
        #[source]
        source: sim::SimError,
    },
    #[error("--run {key}: no job of the plan has this run key ({known} jobs; `simulate --plan-json` lists their keys)")]
    UnknownRunKey { key: String, known: usize },
    #[error(transparent)]
    Cache(#[from] CacheError),
    #[error(transparent)]
    PreRun(#[from] crate::prerun::PreRunError),
}

/// Errors that stop [`execute`] (engine failures do not: see there).
#[derive(Debug, Error)]
pub enum ExecuteError {
    #[error(transparent)]
    Cache(#[from] CacheError),
    #[error(transparent)]
    Table(#[from] crate::table::TableError),
    #[error("run {0}: its start is measured by a pre-run that has not been read (resolve_start comes first)")]
    Unresolved(String),
}

/// One (run, alpha): the engine's spec, its cache key and directory.
#[derive(Debug, Clone)]
pub struct Job {
    pub run: String,
    pub alpha: f64,
    pub spec: RunSpec,
    pub base_seed: u64,
    pub key: RunKey,
    pub dir: PathBuf,
    pub trajectories: u64,
    pub manifest: Manifest,
    /// Each trajectory also stores its final velocities ([`cache::velocities_path`]).
    pub final_velocities: bool,
    pub start: JobStart,
}

/// Where a job's initial velocities come from.
#[derive(Debug, Clone)]
pub enum JobStart {
    /// The Maxwellian at the theory's temperature in the spec.
    Maxwellian,
    /// The steady state its pre-run (a job of its own) measures; `resolved` once
    /// [`resolve_start`] has set the spec's start from it. The run key is the same either way.
    Measured { prerun: Box<Job>, resolved: bool },
}

impl JobStart {
    /// Is the spec's start final (what the trajectories start from)?
    pub fn is_resolved(&self) -> bool {
        !matches!(self, JobStart::Measured { resolved: false, .. })
    }
}

impl Job {
    /// The collisions one trajectory takes, transient and window: N/2 per collision per particle.
    pub fn collisions_per_trajectory(&self) -> f64 {
        let s = &self.spec;
        s.system.n_particles as f64 / 2.0 * (s.transient_collisions_per_particle + s.measure_collisions_per_particle)
    }

    /// The cache state of trajectory `index`; with `final_velocities`, a trajectory whose
    /// velocities are missing is pending (rerun: the run is deterministic).
    pub fn trajectory_state(&self, index: u64) -> TrajectoryState {
        match cache::trajectory_state(&self.dir, index) {
            TrajectoryState::Done if self.final_velocities && !velocities_path(&self.dir, index).is_file() => {
                TrajectoryState::Pending
            }
            state => state,
        }
    }
}

/// The collision-rate enhancement over the Boltzmann equation.
pub fn rate_enhancement(run: &RunDef) -> f64 {
    match run.engine {
        Engine::Edmd => enskog_chi(packing_fraction(run.density)),
        Engine::Dsmc => run.collision_rate_factor,
    }
}

/// Resolves `run` at `alpha` into the spec handed to the engine. With `start = "measured"`,
/// the job carries its pre-run, and its spec's start is set by [`resolve_start`].
pub fn job_for(run: &RunDef, alpha: f64, data: &Path) -> Result<Job, SimulateError> {
    let size = JobSize {
        base_seed: run.base_seed,
        transient_relaxation_times: run.transient_relaxation_times,
        measure_collisions_per_particle: run.measure_collisions_per_particle,
        trajectories: run.trajectories,
        final_velocities: run.final_velocities,
    };
    let theory = TheoryStart::of(run, alpha)?;
    let StartDef::Measured(pre) = run.start else {
        return maxwellian_job(run, &run.name, alpha, theory, size, None, data);
    };
    let prerun_size = JobSize {
        base_seed: prerun_seed(run.base_seed),
        transient_relaxation_times: pre.transient_relaxation_times,
        measure_collisions_per_particle: pre.measure_collisions_per_particle,
        trajectories: pre.trajectories,
        final_velocities: false,
    };
    let prerun = maxwellian_job(run, &format!("{} (pre-run)", run.name), alpha, theory, prerun_size, None, data)?;
    let mut job = maxwellian_job(run, &run.name, alpha, theory, size, Some((&prerun.key, prerun.trajectories)), data)?;
    job.manifest.info.start_measured_by = Some(prerun.key.0.clone());
    job.start = JobStart::Measured { prerun: Box::new(prerun), resolved: false };
    Ok(job)
}

/// The base seed of a run's pre-run: a hash of the run's, so that no pre-run trajectory shares
/// a seed (hence initial positions and random stream) with a trajectory of the run.
pub fn prerun_seed(base_seed: u64) -> u64 {
    let mut h = blake3::Hasher::new();
    h.update(b"usf-repro pre-run seed v1\0");
    h.update(&base_seed.to_le_bytes());
    u64::from_le_bytes(h.finalize().as_bytes()[..8].try_into().expect("32-byte hash"))
}

/// What the theory gives a run at one alpha: the Maxwellian start's temperature (T_s of the
/// Boltzmann theory over the rate enhancement squared) and the relaxation time 1/lambda_2 in s.
#[derive(Debug, Clone, Copy)]
struct TheoryStart {
    t_start: f64,
    relaxation_s: f64,
}

impl TheoryStart {
    fn of(run: &RunDef, alpha: f64) -> Result<TheoryStart, SimulateError> {
        let cond = Conditions { density: run.density, shear_rate: run.shear_rate };
        let terr = |source| SimulateError::Theory { run: run.name.clone(), alpha, source };
        let t_boltzmann = theory::steady_temperature(alpha, &cond).map_err(terr)?;
        let chi = rate_enhancement(run);
        let lambda2 = theory::evaluate(Route::Exact, alpha, Quantity::lambda2, None, &cond)
            .map_err(terr)?
            .ok_or_else(|| SimulateError::NoTheory { run: run.name.clone(), alpha, what: "lambda2" })?;
        Ok(TheoryStart { t_start: t_boltzmann / (chi * chi), relaxation_s: 1.0 / lambda2 })
    }
}

/// What differs between a run's job and its pre-run's.
#[derive(Debug, Clone, Copy)]
struct JobSize {
    base_seed: u64,
    transient_relaxation_times: f64,
    measure_collisions_per_particle: f64,
    trajectories: usize,
    final_velocities: bool,
}

/// The job of `run` at `alpha` started from the Maxwellian at the theory's temperature; keyed
/// with `measured_start` (pre-run key and trajectories) when its start will be measured instead.
fn maxwellian_job(
    run: &RunDef,
    name: &str,
    alpha: f64,
    theory: TheoryStart,
    size: JobSize,
    measured_start: Option<(&RunKey, u64)>,
    data: &Path,
) -> Result<Job, SimulateError> {
    let TheoryStart { t_start, relaxation_s } = theory;
    let transient_s = size.transient_relaxation_times * relaxation_s;
    let spec = RunSpec {
        engine: run.engine,
        system: SystemParams {
            n_particles: run.n_particles,
            density: run.density,
            alpha,
            shear_rate: run.shear_rate,
            initial_temperature: t_start,
            initial_stress: None,
        },
        transient_collisions_per_particle: transient_s * BOLTZMANN_COLLISIONS_PER_S,
        measure_collisions_per_particle: size.measure_collisions_per_particle,
        sample_every: sample_interval(run.sample_every_s, t_start, run.density),
        collision_rate_factor: match run.engine {
            Engine::Edmd => 1.0,
            Engine::Dsmc => run.collision_rate_factor,
        },
    };
    spec.validate().map_err(|source| SimulateError::Spec { run: name.to_string(), alpha, source })?;
    let key = run_key_started(&spec, size.base_seed, spec.engine.version(), size.final_velocities, measured_start);
    let manifest = Manifest {
        key: key.clone(),
        engine_version: spec.engine.version(),
        seed_scheme: cache::SEED_SCHEME,
        base_seed: size.base_seed,
        spec: spec.clone(),
        info: ManifestInfo {
            run: name.to_string(),
            profile: run.profile.name().to_string(),
            transient_s,
            transient_relaxation_times: size.transient_relaxation_times,
            relaxation_time_s: relaxation_s,
            sample_every_s: run.sample_every_s,
            created_by: format!("usf-repro pipeline {}", env!("CARGO_PKG_VERSION")),
            start_measured_by: None,
        },
    };
    Ok(Job {
        run: name.to_string(),
        alpha,
        spec,
        base_seed: size.base_seed,
        dir: run_dir(data, &key),
        key,
        trajectories: size.trajectories as u64,
        manifest,
        final_velocities: size.final_velocities,
        start: JobStart::Maxwellian,
    })
}

/// The sampling interval in units of t: s = t v_s n sigma, with the measured clock chi faster
/// than the Boltzmann one per unit t at the same T, so the interval is set at the start's
/// temperature, for the samples to be `sample_every_s` apart in s.
fn sample_interval(sample_every_s: f64, temperature: f64, density: f64) -> SampleEvery {
    SampleEvery::Time(time_from_s(sample_every_s, temperature, density))
}

/// Sets the start of a `start = "measured"` job from its pre-run, which must be complete: the
/// temperature and kinetic pressure tensor it measured, and the sampling interval at that
/// temperature. Nothing to do for other jobs or when already set.
pub fn resolve_start(job: &mut Job) -> Result<(), SimulateError> {
    let JobStart::Measured { prerun, resolved } = &mut job.start else { return Ok(()) };
    if *resolved {
        return Ok(());
    }
    let m = crate::prerun::measure(prerun, &job.run)?;
    let spec = &mut job.spec;
    spec.system.initial_temperature = m.temperature;
    spec.system.initial_stress = Some(m.stress);
    spec.sample_every = sample_interval(job.manifest.info.sample_every_s, m.temperature, spec.system.density);
    spec.validate().map_err(|source| SimulateError::Spec { run: job.run.clone(), alpha: job.alpha, source })?;
    job.manifest.spec = spec.clone();
    *resolved = true;
    Ok(())
}

/// [`resolve_start`] for every job.
pub fn resolve_starts(jobs: &mut [Job]) -> Result<(), SimulateError> {
    jobs.iter_mut().try_for_each(resolve_start)
}

/// The pre-runs that `jobs` still need (each once, in job order), as jobs of their own.
pub fn pending_preruns(jobs: &[Job]) -> Vec<Job> {
    let mut out: Vec<Job> = Vec::new();
    for j in jobs {
        if let JobStart::Measured { prerun, resolved: false } = &j.start
            && !out.iter().any(|p| p.key == prerun.key)
        {
            out.push((**prerun).clone());
        }
    }
    out
}

/// Every job of `runs`, in run then alpha order.
pub fn plan(runs: &[RunDef], data: &Path) -> Result<Vec<Job>, SimulateError> {
    let mut jobs = Vec::new();
    for r in runs {
        for &a in &r.alpha {
            jobs.push(job_for(r, a, data)?);
        }
    }
    Ok(jobs)
}

/// Keeps only the jobs whose run key (directory name under `<data>/runs/`) is in `keys`; a key
/// that names no job of the plan is an error.
/// A pre-run's key selects the pre-run as a job of its own.
pub fn select_run_keys(jobs: Vec<Job>, keys: &[String]) -> Result<Vec<Job>, SimulateError> {
    let all: Vec<Job> = pending_preruns(&jobs).into_iter().chain(jobs).collect();
    if let Some(k) = keys.iter().find(|k| !all.iter().any(|j| &j.key.0 == *k)) {
        return Err(SimulateError::UnknownRunKey { key: k.clone(), known: all.len() });
    }
    Ok(all.into_iter().filter(|j| keys.contains(&j.key.0)).collect())
}

/// What a workflow engine schedules from (`simulate --plan-json`): every job with its size, and the
/// jobs each figure reads.
#[derive(Debug, Clone, serde::Serialize)]
pub struct WorkflowPlan {
    pub profile: String,
    pub figures: Vec<PlanFigure>,
    pub jobs: Vec<PlanJob>,
}

/// A figure, the run keys of the jobs its reduction reads, and which tables it has.
#[derive(Debug, Clone, serde::Serialize)]
pub struct PlanFigure {
    pub name: String,
    pub jobs: Vec<String>,
    /// `predict` writes its theory table.
    pub theory: bool,
    /// `reduce` writes its reduced table.
    pub reduced: bool,
}

/// One (run, alpha) job: its cache key and directory, and what sizes a cluster job for it.
#[derive(Debug, Clone, serde::Serialize)]
pub struct PlanJob {
    pub key: String,
    pub run: String,
    pub alpha: f64,
    pub engine: Engine,
    pub n_particles: usize,
    pub trajectories: u64,
    pub collisions_per_trajectory: f64,
    pub dir: PathBuf,
    /// Run keys of the jobs that must be complete first (a measured start's pre-run).
    pub after: Vec<String>,
}

/// The plan of `jobs` for the figures `chosen` (whose runs `jobs` resolve).
pub fn workflow_plan(profile: &str, chosen: &[&crate::config::FigureConfig], jobs: &[Job]) -> WorkflowPlan {
    let figures = chosen
        .iter()
        .map(|f| PlanFigure {
            name: f.name.clone(),
            jobs: jobs.iter().filter(|j| f.runs.contains(&j.run)).map(|j| j.key.0.clone()).collect(),
            theory: f.theory.is_some(),
            reduced: f.reduced.is_some(),
        })
        .collect();
    let plan_job = |j: &Job| PlanJob {
        key: j.key.0.clone(),
        run: j.run.clone(),
        alpha: j.alpha,
        engine: j.spec.engine,
        n_particles: j.spec.system.n_particles,
        trajectories: j.trajectories,
        collisions_per_trajectory: j.collisions_per_trajectory(),
        dir: j.dir.clone(),
        after: match &j.start {
            JobStart::Measured { prerun, .. } => vec![prerun.key.0.clone()],
            JobStart::Maxwellian => Vec::new(),
        },
    };
    let jobs = pending_preruns(jobs).iter().chain(jobs).map(plan_job).collect();
    WorkflowPlan { profile: profile.to_string(), figures, jobs }
}

/// One trajectory to run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Task {
    pub job: usize,
    pub index: u64,
    pub seed: u64,
}

/// Counts of what the cache holds for the planned jobs.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct CacheSummary {
    pub done: u64,
    pub failed: u64,
    pub pending: u64,
    /// Trajectories owned by other shards.
    pub other_shards: u64,
}

/// The trajectories of `jobs` in `shard` not yet in the cache.
pub fn pending_tasks(jobs: &[Job], shard: Shard) -> (Vec<Task>, CacheSummary) {
    let mut tasks = Vec::new();
    let mut sum = CacheSummary::default();
    for (j, job) in jobs.iter().enumerate() {
        for index in 0..job.trajectories {
            if !shard.contains(index) {
                sum.other_shards += 1;
                continue;
            }
            match job.trajectory_state(index) {
                TrajectoryState::Done => sum.done += 1,
                TrajectoryState::Failed => sum.failed += 1,
                TrajectoryState::Pending => {
                    sum.pending += 1;
                    tasks.push(Task { job: j, index, seed: trajectory_seed(job.base_seed, job.alpha, index) });
                }
            }
        }
    }
    (tasks, sum)
}

/// What happened to each task.
#[derive(Debug, Default)]
pub struct Outcome {
    pub written: u64,
    pub collisions: u64,
    /// (job, index, message) of trajectories the engine rejected.
    pub failures: Vec<(usize, u64, String)>,
    /// Tasks another process (sharing the data root) finished meanwhile.
    pub done_by_others: u64,
}

/// Progress hooks (the binary hangs a progress bar on them).
pub trait Progress: Sync {
    /// `delta` more collisions were simulated somewhere.
    fn collisions(&self, delta: u64);
    /// A trajectory finished (or failed, or was done by another process).
    fn trajectory_done(&self);
    /// Every task left is being simulated by another process; this one waits for them.
    fn waiting(&self, _tasks: usize, _owner: &str) {}
}

/// A no-op [`Progress`].
pub struct Silent;
impl Progress for Silent {
    fn collisions(&self, _: u64) {}
    fn trajectory_done(&self) {}
}

/// A cached file that failed its check and was moved aside.
#[derive(Debug, Clone)]
pub struct Quarantined {
    pub path: PathBuf,
    pub moved_to: PathBuf,
    /// What is wrong, starting with the file's path.
    pub reason: String,
}

/// Checks every cached trajectory of `shard` as `reduce` will read it (checksum, finite values,
/// the index and seed of its place; with `final_velocities` also the velocity file). A file that
/// fails is moved aside to `<name>.corrupt-<unix seconds>` (never deleted), so that the
/// trajectory is simulated again.
pub fn verify_cached(jobs: &[Job], shard: Shard) -> Result<Vec<Quarantined>, ExecuteError> {
    let cached: Vec<(usize, u64)> = jobs
        .iter()
        .enumerate()
        .flat_map(|(j, job)| (0..job.trajectories).filter(move |&i| shard.contains(i)).map(move |i| (j, i)))
        .filter(|&(j, i)| jobs[j].trajectory_state(i) == TrajectoryState::Done)
        .collect();
    let bad: Vec<(usize, u64, String)> = cached
        .par_iter()
        .filter_map(|&(j, index)| {
            let job = &jobs[j];
            // each reason names the file
            let reason = match read_cached(job, index) {
                Err(e) => Some(e),
                Ok(_) if job.final_velocities => {
                    let want = TrajectoryId { index, seed: trajectory_seed(job.base_seed, job.alpha, index) };
                    read_velocities(&velocities_path(&job.dir, index), want).err().map(|e| e.to_string())
                }
                Ok(_) => None,
            };
            reason.map(|r| (j, index, r))
        })
        .collect();
    let stamp = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map_or(0, |d| d.as_secs());
    let mut out = Vec::new();
    for (j, index, reason) in bad {
        let (job, path) = (&jobs[j], trajectory_path(&jobs[j].dir, index));
        let moved_to = set_aside(&path, stamp)?;
        if job.final_velocities {
            set_aside(&velocities_path(&job.dir, index), stamp)?;
        }
        out.push(Quarantined { path, moved_to, reason });
    }
    Ok(out)
}

/// Trajectory `index` of `job` as the cache holds it, checked (checksum, finite values, and the
/// index and seed of its place); the error names the file.
pub fn read_cached(job: &Job, index: u64) -> Result<sim::Trajectory, String> {
    let path = trajectory_path(&job.dir, index);
    let want = TrajectoryId { index, seed: trajectory_seed(job.base_seed, job.alpha, index) };
    match read_trajectory(&path) {
        Err(e) => Err(e.to_string()),
        Ok((_, id, _)) if id != want => Err(format!(
            "{}: holds trajectory {} (seed {}), not {} (seed {})",
            path.display(),
            id.index,
            id.seed,
            want.index,
            want.seed
        )),
        Ok((t, _, _)) => Ok(t),
    }
}

/// Renames `file` to `<name>.corrupt-<stamp>` beside it; a file already gone (moved by another
/// process checking the same cache, or a velocity file never written) is no error.
fn set_aside(file: &Path, stamp: u64) -> Result<PathBuf, ExecuteError> {
    let name = file.file_name().and_then(|n| n.to_str()).unwrap_or("file");
    let to = file.with_file_name(format!("{name}.corrupt-{stamp}"));
    match std::fs::rename(file, &to) {
        Ok(()) => Ok(to),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(to),
        Err(source) => Err(CacheError::Io { path: file.to_path_buf(), source }.into()),
    }
}

/// Writes (or checks) the manifest of every planned run whose directory exists or has work,
/// and removes stale temporaries where there is work: a deleted manifest is rewritten and an
/// edited one refused, also when every trajectory is cached.
pub fn prepare_run_dirs(jobs: &[Job], tasks: &[Task]) -> Result<(), ExecuteError> {
    for (j, job) in jobs.iter().enumerate() {
        let has_work = tasks.iter().any(|t| t.job == j);
        if !job.start.is_resolved() && (has_work || job.dir.is_dir()) {
            return Err(ExecuteError::Unresolved(job.key.0.clone()));
        }
        if has_work || job.dir.is_dir() {
            cache::ensure_manifest(&job.dir, &job.manifest)?;
        }
        if has_work {
            cache::remove_stale_temps(&job.dir).map_err(|source| CacheError::Io { path: job.dir.clone(), source })?;
        }
    }
    Ok(())
}

/// How often a process whose remaining tasks are all claimed by others looks again.
const CLAIM_POLL: std::time::Duration = std::time::Duration::from_millis(500);

/// Runs `tasks` in parallel. Each trajectory's file is written atomically
/// when it finishes, so an interruption loses only the trajectories in
/// flight. Engine errors (e.g. inelastic collapse) are recorded in a
/// `.failed.toml` marker and returned; they do not stop the other tasks.
/// I/O errors do. A task another process has claimed ([`crate::claim`]) is left to it and
/// waited for, and taken over if that process goes away, so processes sharing a data root
/// split the work.
pub fn execute(jobs: &[Job], tasks: &[Task], progress: &dyn Progress) -> Result<Outcome, ExecuteError> {
    prepare_run_dirs(jobs, tasks)?;
    let mut out = Outcome::default();
    let mut left: Vec<Task> = tasks.to_vec();
    while !left.is_empty() {
        let pass: Vec<(Task, TaskOutcome)> =
            left.par_iter().map(|t| run_task(&jobs[t.job], t, progress).map(|o| (*t, o))).collect::<Result<_, _>>()?;
        let mut busy = Vec::new();
        for (t, o) in pass {
            match o {
                TaskOutcome::Written { collisions } => {
                    out.written += 1;
                    out.collisions += collisions;
                }
                TaskOutcome::Failed(msg) => out.failures.push((t.job, t.index, msg)),
                TaskOutcome::DoneByOther => out.done_by_others += 1,
                TaskOutcome::Busy(owner) => busy.push((t, owner)),
            }
        }
        if let Some((_, owner)) = busy.first() {
            progress.waiting(busy.len(), owner);
            std::thread::sleep(CLAIM_POLL);
        }
        left = busy.into_iter().map(|(t, _)| t).collect();
    }
    out.failures.sort_by_key(|f| (f.0, f.1));
    Ok(out)
}

/// What [`run_task`] did with a task.
enum TaskOutcome {
    Written {
        collisions: u64,
    },
    /// The engine rejected it (the marker is written).
    Failed(String),
    /// Another process sharing the data root finished it.
    DoneByOther,
    /// Another live process holds its claim (who).
    Busy(String),
}

/// Runs one task, unless another process has finished or claimed it.
fn run_task(job: &Job, t: &Task, progress: &dyn Progress) -> Result<TaskOutcome, ExecuteError> {
    let pending = || job.trajectory_state(t.index) == TrajectoryState::Pending;
    let done_by_other = || {
        progress.trajectory_done();
        Ok(TaskOutcome::DoneByOther)
    };
    if !pending() {
        return done_by_other();
    }
    let claim_file = claim_path(&job.dir, t.index);
    let claim = match try_claim(&claim_file).map_err(|source| CacheError::Io { path: claim_file, source })? {
        ClaimOutcome::Claimed(c) => c,
        ClaimOutcome::Busy(owner) => return Ok(TaskOutcome::Busy(owner)),
    };
    // finished by its previous owner between our look and our claim
    if !pending() {
        return done_by_other();
    }
    let last = AtomicU64::new(0);
    let cb = |done: u64| {
        let prev = last.swap(done, Ordering::Relaxed);
        progress.collisions(done.saturating_sub(prev));
        claim.heartbeat();
    };
    let id = TrajectoryId { index: t.index, seed: t.seed };
    let result = if job.final_velocities {
        sim::dsmc::run_with_final_velocities(&job.spec, t.seed, &cb).map(|(tr, v)| (tr, Some(v)))
    } else {
        sim::run_trajectory(&job.spec, t.seed, &cb).map(|tr| (tr, None))
    };
    let outcome = match result {
        Ok((tr, velocities)) => {
            // the velocities first: the trajectory file marks the task done
            if let Some(v) = velocities {
                write_velocities(&velocities_path(&job.dir, t.index), &v, id)?;
            }
            let total = tr.stats.collisions;
            progress.collisions(total.saturating_sub(last.load(Ordering::Relaxed)));
            write_trajectory(&trajectory_path(&job.dir, t.index), &tr, id)?;
            TaskOutcome::Written { collisions: total }
        }
        Err(e) => {
            let msg = e.to_string();
            let text = format!("seed = {}\nerror = {:?}\n", t.seed, msg);
            let p = cache::failure_path(&job.dir, t.index);
            crate::atomic::write_bytes_atomic(&p, text.as_bytes()).map_err(|source| CacheError::Io { path: p, source })?;
            TaskOutcome::Failed(msg)
        }
    };
    drop(claim);
    progress.trajectory_done();
    Ok(outcome)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::Profile;

    fn run() -> RunDef {
        RunDef {
            name: "scan".into(),
            profile: Profile::Quick,
            engine: Engine::Edmd,
            source: "md".into(),
            n_particles: 500,
            density: 0.02,
            shear_rate: 6.32e-3,
            alpha: vec![0.8, 0.9],
            trajectories: 10,
            base_seed: 3,
            transient_relaxation_times: 5.0,
            measure_collisions_per_particle: 150.0,
            sample_every_s: 0.5,
            max_lag_s: None,
            collision_rate_factor: 1.0,
            final_velocities: false,
            start: StartDef::Maxwellian,
        }
    }

    fn measured(r: &RunDef) -> RunDef {
        let pre =
            crate::config::PreRunDef { trajectories: 3, transient_relaxation_times: 6.0, measure_collisions_per_particle: 20.0 };
        RunDef { start: StartDef::Measured(pre), ..r.clone() }
    }

    fn key(r: &RunDef, alpha: f64) -> RunKey {
        job_for(r, alpha, Path::new("data")).unwrap().key
    }

    #[test]
    fn key_ignores_names_profile_count_and_lag() {
        let base = run();
        let k = key(&base, 0.8);
        let mut r = base.clone();
        r.name = "renamed".into();
        r.profile = Profile::Paper;
        r.source = "md-label".into();
        r.trajectories = 300;
        r.max_lag_s = Some(10.0);
        r.alpha = vec![0.8];
        assert_eq!(key(&r, 0.8), k);
    }

    #[test]
    fn key_follows_the_physics() {
        let base = run();
        let k = key(&base, 0.8);
        assert_ne!(key(&base, 0.9), k, "alpha");
        for edit in [
            (|r: &mut RunDef| r.n_particles = 501) as fn(&mut RunDef),
            |r| r.density = 0.021,
            |r| r.shear_rate = 6.4e-3,
            |r| r.base_seed = 4,
            |r| r.transient_relaxation_times = 6.0,
            |r| r.measure_collisions_per_particle = 100.0,
            |r| r.sample_every_s = 0.25,
            |r| r.engine = Engine::Dsmc,
        ] {
            let mut r = base.clone();
            edit(&mut r);
            assert_ne!(key(&r, 0.8), k, "{r:?}");
        }
    }

    #[test]
    fn final_velocities_have_their_own_key_and_are_part_of_done() {
        let mut dsmc = run();
        dsmc.engine = Engine::Dsmc;
        let mut snap = dsmc.clone();
        snap.final_velocities = true;
        assert_ne!(key(&snap, 0.8), key(&dsmc, 0.8), "a run with final velocities has a directory of its own");
        let d = std::env::temp_dir().join(format!("usf-snap-state-{}", std::process::id()));
        let job = Job { dir: d.clone(), ..job_for(&snap, 0.8, &d).unwrap() };
        std::fs::create_dir_all(&d).unwrap();
        std::fs::write(trajectory_path(&d, 0), b"x").unwrap();
        assert_eq!(job.trajectory_state(0), TrajectoryState::Pending, "trajectory without its velocities");
        std::fs::write(velocities_path(&d, 0), b"x").unwrap();
        assert_eq!(job.trajectory_state(0), TrajectoryState::Done);
        let plain = Job { final_velocities: false, ..job.clone() };
        std::fs::remove_file(velocities_path(&d, 0)).unwrap();
        assert_eq!(plain.trajectory_state(0), TrajectoryState::Done, "runs without velocities need none");
        std::fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn start_temperature_and_transient_follow_theory() {
        let r = run();
        let j = job_for(&r, 0.8, Path::new("data")).unwrap();
        let cond = Conditions { density: 0.02, shear_rate: 6.32e-3 };
        let tb = theory::steady_temperature(0.8, &cond).unwrap();
        let chi = enskog_chi(packing_fraction(0.02));
        assert!((j.spec.system.initial_temperature * chi * chi / tb - 1.0).abs() < 1e-14);
        // Independent check of the time unit: theory::time_scale is v_s n at
        // the Boltzmann T_s; our sampling interval is set at T_s / chi^2,
        // where v_s is smaller by chi.
        let ts = theory::time_scale(0.8, &cond).unwrap();
        let dt = match j.spec.sample_every {
            SampleEvery::Time(dt) => dt,
            SampleEvery::CollisionsPerParticle(_) => unreachable!(),
        };
        assert!((dt * ts / chi - 0.5).abs() < 1e-12, "{dt} {ts}");
        let l2 = theory::evaluate(Route::Exact, 0.8, Quantity::lambda2, None, &cond).unwrap().unwrap();
        assert!(l2 > 0.0);
        assert!((j.spec.transient_collisions_per_particle - 5.0 / l2 * BOLTZMANN_COLLISIONS_PER_S).abs() < 1e-9);
    }

    /// The measured start's key: its own (not the Maxwellian run's), following every setting of
    /// the pre-run; the pre-run is a run of its own with seeds of its own.
    #[test]
    fn a_measured_start_is_keyed_by_its_pre_run() {
        let m = measured(&run());
        let job = job_for(&m, 0.8, Path::new("data")).unwrap();
        let JobStart::Measured { prerun, resolved: false } = &job.start else { panic!("{:?}", job.start) };
        assert_ne!(job.key, key(&run(), 0.8));
        assert_eq!(
            prerun.key,
            key(
                &RunDef {
                    base_seed: prerun_seed(3),
                    transient_relaxation_times: 6.0,
                    measure_collisions_per_particle: 20.0,
                    ..run()
                },
                0.8
            )
        );
        assert_ne!(prerun_seed(3), 3);
        assert_eq!(job.manifest.info.start_measured_by.as_deref(), Some(prerun.key.0.as_str()));
        for edit in [
            (|p: &mut crate::config::PreRunDef| p.trajectories = 4) as fn(&mut crate::config::PreRunDef),
            |p| p.transient_relaxation_times = 5.0,
            |p| p.measure_collisions_per_particle = 30.0,
        ] {
            let StartDef::Measured(mut pre) = m.start else { unreachable!() };
            edit(&mut pre);
            assert_ne!(key(&RunDef { start: StartDef::Measured(pre), ..m.clone() }, 0.8), job.key, "{pre:?}");
        }
        // the workflow plan lists the pre-run once, before the jobs that wait for it
        let jobs = plan(std::slice::from_ref(&m), Path::new("data")).unwrap();
        let wp = workflow_plan("quick", &[], &jobs);
        assert_eq!(wp.jobs.len(), 4);
        assert!(wp.jobs[..2].iter().all(|j| j.after.is_empty() && j.run == "scan (pre-run)"));
        assert_eq!(wp.jobs[2].after, vec![wp.jobs[0].key.clone()]);
    }

    /// A measured start end to end on a small system: the pre-run's trajectories, then the job's
    /// spec set from them (the same key, a start that is their window mean), and the refusals
    /// before that.
    #[test]
    fn a_measured_start_runs_its_pre_run_then_starts_from_it() {
        let d = std::env::temp_dir().join(format!("usf-measured-start-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        let small = RunDef {
            n_particles: 60,
            alpha: vec![0.8],
            measure_collisions_per_particle: 10.0,
            trajectories: 2,
            ..measured(&run())
        };
        let mut jobs = plan(&[small], &d).unwrap();
        assert!(matches!(
            resolve_start(&mut jobs[0]),
            Err(SimulateError::PreRun(crate::prerun::PreRunError::Incomplete { index: 0, .. }))
        ));
        let (tasks, _) = pending_tasks(&jobs, Shard::ALL);
        assert!(
            matches!(execute(&jobs, &tasks, &Silent), Err(ExecuteError::Unresolved(_))),
            "a job is never run from its placeholder start"
        );
        let preruns = pending_preruns(&jobs);
        assert_eq!(preruns.len(), 1);
        let (pre_tasks, _) = pending_tasks(&preruns, Shard::ALL);
        assert_eq!(execute(&preruns, &pre_tasks, &Silent).unwrap().written, 3);
        let key = jobs[0].key.clone();
        resolve_starts(&mut jobs).unwrap();
        assert_eq!(jobs[0].key, key, "the key does not depend on the measured values");
        assert!(pending_preruns(&jobs).is_empty());
        let read: Vec<sim::Trajectory> =
            (0..3).map(|i| crate::trajectory_io::read_trajectory(&trajectory_path(&preruns[0].dir, i)).unwrap().0).collect();
        let m = crate::prerun::measured_start(&read).unwrap();
        let spec = &jobs[0].spec;
        assert_eq!((spec.system.initial_temperature, spec.system.initial_stress), (m.temperature, Some(m.stress)));
        // the steady state of a sheared gas: P_xy < 0, P_yy < nT (Sec. IV), T near the theory's
        assert!(m.stress.xy < -0.05 && m.stress.yy < 1.0, "{m:?}");
        let t_theory = preruns[0].spec.system.initial_temperature;
        assert!((m.temperature / t_theory - 1.0).abs() < 0.15, "{} vs {t_theory}", m.temperature);
        let dt = |s: &RunSpec| match s.sample_every {
            SampleEvery::Time(dt) => dt,
            SampleEvery::CollisionsPerParticle(_) => unreachable!(),
        };
        assert!(
            (dt(spec) / dt(&preruns[0].spec) - (t_theory / m.temperature).sqrt()).abs() < 1e-12,
            "interval at the measured T"
        );
        assert_eq!(jobs[0].manifest.spec, *spec);
        let (tasks, _) = pending_tasks(&jobs, Shard::ALL);
        assert_eq!(execute(&jobs, &tasks, &Silent).unwrap().written, 2);
        assert_eq!(cache::read_manifest(&jobs[0].dir).unwrap().spec, *spec);
        std::fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn seeds_are_independent_of_planning_order() {
        let r = run();
        let jobs = plan(std::slice::from_ref(&r), Path::new("/nonexistent-usf-cache")).unwrap();
        let (tasks, sum) = pending_tasks(&jobs, Shard::ALL);
        assert_eq!(sum.pending, 20);
        let (t2, s2) = pending_tasks(&jobs[1..], "2/3".parse().unwrap());
        assert_eq!(s2.pending + s2.other_shards, 10);
        for t in &t2 {
            let full = tasks.iter().find(|x| x.job == 1 && x.index == t.index).unwrap();
            assert_eq!(full.seed, t.seed, "seed of a trajectory must not depend on the shard or the job list");
        }
    }
}
