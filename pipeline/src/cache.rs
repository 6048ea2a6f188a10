//! The run cache `data/runs/<run-key>/`: one directory per (physics,
//! numerics, seed, engine version), holding `manifest.toml` and one
//! `traj-NNNNN.parquet` per finished trajectory.
//!
//! The key hashes exactly what changes a trajectory's numbers: the resolved
//! [`sim::RunSpec`] (engine, N, density, alpha, shear rate, initial
//! temperature, transient, window, sampling, rate factor), the base seed, the
//! seed-derivation scheme and the engine's version ([`sim::Engine::version`]). It does not hash the
//! run's name, the profile name, the figure or its style, the number of
//! trajectories (trajectory i is the same whatever their number, so raising
//! `trajectories` reuses the first ones) or `max_lag_s` (used by `reduce`
//! only).

use crate::atomic::{temp_owner, write_bytes_atomic};
use serde::{Deserialize, Serialize};
use sim::{Engine, RunSpec, SampleEvery};
use std::path::{Path, PathBuf};
use thiserror::Error;

/// Version of the seed derivation in [`trajectory_seed`]; part of the key.
pub const SEED_SCHEME: u32 = 1;

#[derive(Debug, Error)]
pub enum CacheError {
    #[error("{path}: {source}")]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    #[error("{path}: unreadable manifest: {message}")]
    Manifest { path: PathBuf, message: String },
    #[error(
        "{path}: manifest describes a different run (hash collision or edited manifest); \
         move the directory away"
    )]
    Mismatch { path: PathBuf },
    #[error("invalid shard {0:?}: expected K/M with 1 <= K <= M, e.g. 3/8")]
    Shard(String),
}

/// Content hash of a run, the name of its cache directory.
#[derive(Debug, Clone, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub struct RunKey(pub String);

impl std::fmt::Display for RunKey {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

/// Feeds every result-relevant field, tagged, into a hasher; floats by
/// their bits so that formatting can never change a key.
fn hash_spec(h: &mut blake3::Hasher, spec: &RunSpec, base_seed: u64, engine_version: u32) {
    fn tag(h: &mut blake3::Hasher, name: &str) {
        h.update(name.as_bytes());
        h.update(&[0]);
    }
    fn f(h: &mut blake3::Hasher, name: &str, x: f64) {
        tag(h, name);
        h.update(&x.to_bits().to_le_bytes());
    }
    fn u(h: &mut blake3::Hasher, name: &str, x: u64) {
        tag(h, name);
        h.update(&x.to_le_bytes());
    }
    tag(h, "usf-repro run key v1");
    u(h, "engine_version", engine_version as u64);
    u(h, "seed_scheme", SEED_SCHEME as u64);
    u(h, "base_seed", base_seed);
    u(
        h,
        "engine",
        match spec.engine {
            Engine::Edmd => 1,
            Engine::Dsmc => 2,
        },
    );
    let s = &spec.system;
    u(h, "n_particles", s.n_particles as u64);
    f(h, "density", s.density);
    f(h, "alpha", s.alpha);
    f(h, "shear_rate", s.shear_rate);
    f(h, "initial_temperature", s.initial_temperature);
    // hashed only when given, so that the keys of isotropic starts are those they always had
    if let Some(st) = s.initial_stress {
        f(h, "initial_stress_xy", st.xy);
        f(h, "initial_stress_yy", st.yy);
    }
    f(h, "transient_collisions_per_particle", spec.transient_collisions_per_particle);
    f(h, "measure_collisions_per_particle", spec.measure_collisions_per_particle);
    match spec.sample_every {
        SampleEvery::CollisionsPerParticle(x) => f(h, "sample_every_collisions_per_particle", x),
        SampleEvery::Time(x) => f(h, "sample_every_time", x),
    }
    f(h, "collision_rate_factor", spec.collision_rate_factor);
}

/// The run key: a readable prefix (itself a function of the hashed fields)
/// and 16 hex digits of the blake3 hash.
pub fn run_key(spec: &RunSpec, base_seed: u64, engine_version: u32) -> RunKey {
    run_key_with_outputs(spec, base_seed, engine_version, false)
}

/// [`run_key`] of a run that also stores each trajectory's final velocities: a directory of its
/// own, so a trajectory cached without them is never taken for one with them.
pub fn run_key_with_outputs(spec: &RunSpec, base_seed: u64, engine_version: u32, final_velocities: bool) -> RunKey {
    run_key_started(spec, base_seed, engine_version, final_velocities, None)
}

/// [`run_key_with_outputs`] of a run whose start is measured by a pre-run (its key and the number
/// of its trajectories averaged) instead of the start in `spec`: the measured start is a function
/// of those and of the estimator ([`crate::prerun::MEASURED_START_VERSION`]), so the key is known
/// before the pre-run has run.
pub fn run_key_started(
    spec: &RunSpec,
    base_seed: u64,
    engine_version: u32,
    final_velocities: bool,
    measured_start: Option<(&RunKey, u64)>,
) -> RunKey {
    let mut h = blake3::Hasher::new();
    hash_spec(&mut h, spec, base_seed, engine_version);
    if final_velocities {
        h.update(b"\0final_velocities\0");
    }
    if let Some((prerun, trajectories)) = measured_start {
        h.update(b"\0start measured by\0");
        h.update(&crate::prerun::MEASURED_START_VERSION.to_le_bytes());
        h.update(prerun.0.as_bytes());
        h.update(&trajectories.to_le_bytes());
    }
    let hex = h.finalize().to_hex();
    let engine = match spec.engine {
        Engine::Edmd => "edmd",
        Engine::Dsmc => "dsmc",
    };
    RunKey(format!("{engine}-n{}-alpha{:.4}-{}", spec.system.n_particles, spec.system.alpha, &hex[..16]))
}

/// Seed of trajectory `index` of a run: a hash of (base seed, alpha,
/// index), so it does not depend on thread count, shard, or on which other
/// alphas or trajectories are run.
pub fn trajectory_seed(base_seed: u64, alpha: f64, index: u64) -> u64 {
    let mut h = blake3::Hasher::new();
    h.update(b"usf-repro trajectory seed v1\0");
    h.update(&base_seed.to_le_bytes());
    h.update(&alpha.to_bits().to_le_bytes());
    h.update(&index.to_le_bytes());
    let b = h.finalize();
    u64::from_le_bytes(b.as_bytes()[..8].try_into().expect("32-byte hash"))
}

/// A deterministic subset of trajectories: shard K of M holds the indices
/// i with i mod M = K - 1. Shards are disjoint and cover every index,
/// whichever runs or figures each shard's command names.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// 1-based.
    pub k: u64,
    pub m: u64,
}

impl Shard {
    pub const ALL: Shard = Shard { k: 1, m: 1 };

    pub fn contains(self, index: u64) -> bool {
        index % self.m == self.k - 1
    }
}

impl std::str::FromStr for Shard {
    type Err = CacheError;
    fn from_str(s: &str) -> Result<Self, CacheError> {
        let bad = || CacheError::Shard(s.to_string());
        let (k, m) = s.split_once('/').ok_or_else(bad)?;
        let k: u64 = k.trim().parse().map_err(|_| bad())?;
        let m: u64 = m.trim().parse().map_err(|_| bad())?;
        if k == 0 || m == 0 || k > m {
            return Err(bad());
        }
        Ok(Shard { k, m })
    }
}

/// What `manifest.toml` records: the key's ingredients plus information
/// for humans (which config runs asked for it), which is not hashed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Manifest {
    pub key: RunKey,
    pub engine_version: u32,
    pub seed_scheme: u32,
    pub base_seed: u64,
    pub spec: RunSpec,
    /// Informational, not hashed.
    pub info: ManifestInfo,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ManifestInfo {
    /// Run name in runs.toml that first created the directory.
    pub run: String,
    pub profile: String,
    /// Transient length in units of s and in units of 1/lambda_2.
    pub transient_s: f64,
    pub transient_relaxation_times: f64,
    /// Theory's 1/lambda_2 (exact route), units of s.
    pub relaxation_time_s: f64,
    /// Sampling interval in s (at the predicted steady temperature).
    pub sample_every_s: f64,
    pub created_by: String,
    /// The run key of the pre-run whose steady state the trajectories start from (absent: the
    /// start in `spec` is the theory's).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub start_measured_by: Option<String>,
}

impl Manifest {
    /// Does this manifest describe the same trajectories as `other`?
    pub fn same_run(&self, other: &Manifest) -> bool {
        self.key == other.key
            && self.engine_version == other.engine_version
            && self.seed_scheme == other.seed_scheme
            && self.base_seed == other.base_seed
            && self.spec == other.spec
    }
}

pub const MANIFEST: &str = "manifest.toml";

pub fn run_dir(data: &Path, key: &RunKey) -> PathBuf {
    data.join("runs").join(&key.0)
}

pub fn trajectory_path(dir: &Path, index: u64) -> PathBuf {
    dir.join(format!("traj-{index:05}.parquet"))
}

/// The final velocities of trajectory `index` (runs with `final_velocities`).
pub fn velocities_path(dir: &Path, index: u64) -> PathBuf {
    dir.join(format!("vel-{index:05}.parquet"))
}

/// Marker written when a trajectory failed in the engine (e.g. inelastic
/// collapse): the failure is deterministic, so it is not retried.
pub fn failure_path(dir: &Path, index: u64) -> PathBuf {
    dir.join(format!("traj-{index:05}.failed.toml"))
}

/// Creates `dir` with its manifest, or checks that an existing manifest
/// describes the same run.
pub fn ensure_manifest(dir: &Path, manifest: &Manifest) -> Result<(), CacheError> {
    let path = dir.join(MANIFEST);
    if path.exists() {
        return check_manifest(dir, manifest);
    }
    let text = toml::to_string(manifest).map_err(|e| CacheError::Manifest { path: path.clone(), message: e.to_string() })?;
    write_bytes_atomic(&path, text.as_bytes()).map_err(|source| CacheError::Io { path, source })
}

/// Checks that `dir`'s manifest exists and describes the same run as `manifest`.
pub fn check_manifest(dir: &Path, manifest: &Manifest) -> Result<(), CacheError> {
    if read_manifest(dir)?.same_run(manifest) { Ok(()) } else { Err(CacheError::Mismatch { path: dir.join(MANIFEST) }) }
}

pub fn read_manifest(dir: &Path) -> Result<Manifest, CacheError> {
    let path = dir.join(MANIFEST);
    let text = std::fs::read_to_string(&path).map_err(|source| CacheError::Io { path: path.clone(), source })?;
    toml::from_str(&text).map_err(|e| CacheError::Manifest { path, message: e.to_string() })
}

/// State of trajectory `index` in `dir`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TrajectoryState {
    Done,
    Failed,
    Pending,
}

pub fn trajectory_state(dir: &Path, index: u64) -> TrajectoryState {
    if trajectory_path(dir, index).is_file() {
        TrajectoryState::Done
    } else if failure_path(dir, index).is_file() {
        TrajectoryState::Failed
    } else {
        TrajectoryState::Pending
    }
}

/// A temporary younger than this may belong to a live writer on another host sharing the data
/// root (writes are buffered in memory, so a temporary lives for seconds).
pub const STALE_AFTER: std::time::Duration = std::time::Duration::from_secs(600);

/// Removes temporary files left by an interrupted run: only names of the pattern that
/// [`crate::atomic::temp_path_for`] writes, only when older than [`STALE_AFTER`], and never one
/// whose writer is a live process on this host. Another process's live temporaries and a user's
/// own files (`notes.tmp-keep.txt`) are left alone.
pub fn remove_stale_temps(dir: &Path) -> std::io::Result<usize> {
    let mut n = 0;
    let Ok(entries) = std::fs::read_dir(dir) else { return Ok(0) };
    for e in entries.flatten() {
        let Some(pid) = e.file_name().to_str().and_then(temp_owner) else { continue };
        let old =
            e.metadata().and_then(|m| m.modified()).ok().and_then(|t| t.elapsed().ok()).is_some_and(|age| age > STALE_AFTER);
        if old && !process_alive(pid) {
            match std::fs::remove_file(e.path()) {
                Ok(()) => n += 1,
                // another process cleaning the same directory got there first
                Err(err) if err.kind() == std::io::ErrorKind::NotFound => {}
                Err(err) => return Err(err),
            }
        }
    }
    Ok(n)
}

/// Whether `pid` is a running process on this host (Linux `/proc`; elsewhere every writer is
/// taken for alive, so only [`STALE_AFTER`] protects, and nothing of a live one is removed).
pub(crate) fn process_alive(pid: u32) -> bool {
    let proc = Path::new("/proc");
    !proc.is_dir() || proc.join(pid.to_string()).exists()
}

#[cfg(test)]
mod tests {
    use super::*;
    use sim::SystemParams;

    fn spec(alpha: f64) -> RunSpec {
        RunSpec {
            engine: Engine::Edmd,
            system: SystemParams {
                n_particles: 500,
                density: 0.02,
                alpha,
                shear_rate: 6.32e-3,
                initial_temperature: 0.02,
                initial_stress: None,
            },
            transient_collisions_per_particle: 50.0,
            measure_collisions_per_particle: 60.0,
            sample_every: SampleEvery::Time(10.0),
            collision_rate_factor: 1.0,
        }
    }

    #[test]
    fn key_changes_with_physics_seed_and_engine_version_only() {
        let k = run_key(&spec(0.8), 7, 1);
        assert_eq!(k, run_key(&spec(0.8), 7, 1), "deterministic");
        assert_ne!(k, run_key(&spec(0.9), 7, 1), "alpha");
        assert_ne!(k, run_key(&spec(0.8), 8, 1), "base seed");
        assert_ne!(k, run_key(&spec(0.8), 7, 2), "engine version");
        let mut s = spec(0.8);
        s.sample_every = SampleEvery::Time(5.0);
        assert_ne!(k, run_key(&s, 7, 1), "sampling");
        let mut s = spec(0.8);
        s.sample_every = SampleEvery::CollisionsPerParticle(10.0);
        assert_ne!(k, run_key(&s, 7, 1), "sampling kind with the same number");
        let mut s = spec(0.8);
        s.system.n_particles = 501;
        assert_ne!(k, run_key(&s, 7, 1), "N");
        // The smallest change of a float changes the key.
        let mut s = spec(0.8);
        s.system.shear_rate = f64::from_bits(s.system.shear_rate.to_bits() + 1);
        assert_ne!(k, run_key(&s, 7, 1), "shear rate ulp");
        // every other field the engine reads
        let mut s = spec(0.8);
        s.engine = Engine::Dsmc;
        let dsmc = run_key(&s, 7, 1);
        assert_ne!(k, dsmc, "engine");
        s.collision_rate_factor = 1.0251;
        assert_ne!(dsmc, run_key(&s, 7, 1), "the DSMC collision-rate factor");
        let stressed = |xy, yy| {
            let mut s = spec(0.8);
            s.system.initial_stress = Some(sim::InitialStress { xy, yy });
            run_key(&s, 7, 1)
        };
        assert_ne!(stressed(-0.4, 0.7), stressed(-0.41, 0.7), "the initial P_xy");
        assert_ne!(stressed(-0.4, 0.7), stressed(-0.4, 0.71), "the initial P_yy");
        for change in [
            |s: &mut RunSpec| s.system.density = 0.03,
            |s: &mut RunSpec| s.system.initial_temperature = 0.03,
            |s: &mut RunSpec| s.transient_collisions_per_particle = 51.0,
            |s: &mut RunSpec| s.measure_collisions_per_particle = 61.0,
            |s: &mut RunSpec| s.system.initial_stress = Some(sim::InitialStress { xy: -0.4, yy: 0.7 }),
        ] {
            let mut s = spec(0.8);
            change(&mut s);
            assert_ne!(k, run_key(&s, 7, 1), "{s:?}");
        }
    }

    #[test]
    fn key_has_readable_prefix_and_16_hex_digits() {
        let k = run_key(&spec(0.8), 7, 1);
        assert!(k.0.starts_with("edmd-n500-alpha0.8000-"), "{k}");
        assert_eq!(k.0.len(), "edmd-n500-alpha0.8000-".len() + 16);
        assert!(k.0[22..].bytes().all(|b| b.is_ascii_hexdigit()));
    }

    #[test]
    fn seeds_depend_on_base_alpha_and_index() {
        let s = trajectory_seed(1, 0.8, 0);
        assert_eq!(s, trajectory_seed(1, 0.8, 0));
        assert_ne!(s, trajectory_seed(2, 0.8, 0));
        assert_ne!(s, trajectory_seed(1, 0.9, 0));
        assert_ne!(s, trajectory_seed(1, 0.8, 1));
        let mut all: Vec<u64> = (0..1000).map(|i| trajectory_seed(1, 0.8, i)).collect();
        all.sort_unstable();
        all.dedup();
        assert_eq!(all.len(), 1000);
    }

    #[test]
    fn shards_partition_the_indices() {
        for m in 1..=7u64 {
            let shards: Vec<Shard> = (1..=m).map(|k| format!("{k}/{m}").parse().unwrap()).collect();
            for i in 0..100u64 {
                let owners = shards.iter().filter(|s| s.contains(i)).count();
                assert_eq!(owners, 1, "index {i} with M = {m}");
            }
            // Balanced to within one.
            let sizes: Vec<usize> = shards.iter().map(|s| (0..100u64).filter(|&i| s.contains(i)).count()).collect();
            assert!(sizes.iter().max().unwrap() - sizes.iter().min().unwrap() <= 1);
        }
        for bad in ["0/3", "4/3", "3", "a/b", "1/0", ""] {
            assert!(bad.parse::<Shard>().is_err(), "{bad}");
        }
    }

    #[test]
    fn manifest_round_trip_and_mismatch() {
        let d = std::env::temp_dir().join(format!("usf-manifest-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        let sp = spec(0.8);
        let m = Manifest {
            key: run_key(&sp, 7, 1),
            engine_version: 1,
            seed_scheme: SEED_SCHEME,
            base_seed: 7,
            spec: sp.clone(),
            info: ManifestInfo {
                run: "scan".into(),
                profile: "quick".into(),
                transient_s: 10.0,
                transient_relaxation_times: 5.0,
                relaxation_time_s: 2.0,
                sample_every_s: 0.5,
                created_by: "test".into(),
                start_measured_by: None,
            },
        };
        ensure_manifest(&d, &m).unwrap();
        assert_eq!(read_manifest(&d).unwrap(), m);
        // Different info (another run name / profile) is the same run.
        let mut m2 = m.clone();
        m2.info.run = "other".into();
        m2.info.profile = "paper".into();
        ensure_manifest(&d, &m2).unwrap();
        let mut m3 = m.clone();
        m3.base_seed = 8;
        assert!(matches!(ensure_manifest(&d, &m3), Err(CacheError::Mismatch { .. })));
        std::fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn stale_temporaries_only_of_dead_writers_and_of_our_pattern() {
        let d = std::env::temp_dir().join(format!("usf-stale-{}", std::process::id()));
        std::fs::create_dir_all(&d).unwrap();
        let dead = {
            let mut c = std::process::Command::new("true").spawn().unwrap();
            let pid = c.id();
            c.wait().unwrap();
            pid
        };
        let me = std::process::id();
        let old = std::time::SystemTime::now() - 2 * STALE_AFTER;
        let make = |name: &str, aged: bool| {
            let p = d.join(name);
            let f = std::fs::File::create(&p).unwrap();
            if aged {
                f.set_modified(old).unwrap();
            }
            p
        };
        let orphan = make(&format!(".traj-00001.parquet.tmp-{dead}-9f3a-0"), true);
        let young = make(&format!(".traj-00002.parquet.tmp-{dead}-9f3a-1"), false);
        let live = make(&format!(".manifest.toml.tmp-{me}-9f3a-2"), true);
        let user = make("notes.tmp-keep.txt", true);
        let user2 = make(".notes.tmp-keep", true);
        assert_eq!(remove_stale_temps(&d).unwrap(), 1);
        assert!(!orphan.exists(), "an old temporary of a dead writer goes");
        for kept in [&young, &live, &user, &user2] {
            assert!(kept.exists(), "{} must stay", kept.display());
        }
        std::fs::remove_dir_all(&d).unwrap();
    }
}
