//! `figures/runs.toml`: the simulation runs, each defined once and
//! referenced by name from the figure configs.

use super::{ConfigError, Profile, grid::check_unique, parse_toml};
use crate::units::{BOLTZMANN_COLLISIONS_PER_S, enskog_chi, packing_fraction};
use serde::Deserialize;
use sim::Engine;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// One run as written: every key optional, so a run's base table and its
/// `paper` / `quick` tables share one schema. The profile table wins.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawRun {
    pub note: Option<String>,
    pub engine: Option<Engine>,
    pub source: Option<String>,
    pub n_particles: Option<usize>,
    pub density: Option<f64>,
    pub shear_rate: Option<f64>,
    pub alpha: Option<Vec<f64>>,
    pub trajectories: Option<usize>,
    pub base_seed: Option<u64>,
    pub transient_relaxation_times: Option<f64>,
    pub measure_collisions_per_particle: Option<f64>,
    pub sample_every_s: Option<f64>,
    pub max_lag_s: Option<f64>,
    pub collision_rate_factor: Option<f64>,
    pub final_velocities: Option<bool>,
    pub start: Option<String>,
    pub prerun_trajectories: Option<usize>,
    pub prerun_transient_relaxation_times: Option<f64>,
    pub prerun_collisions_per_particle: Option<f64>,
    pub paper: Option<Box<RawRun>>,
    pub quick: Option<Box<RawRun>>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct RunsToml {
    #[serde(default)]
    runs: BTreeMap<String, RawRun>,
}

/// A run resolved for one profile, every key present and checked.
#[derive(Debug, Clone, PartialEq)]
pub struct RunDef {
    pub name: String,
    pub profile: Profile,
    pub engine: Engine,
    /// Label in the reduced tables' `source` column (`md` for edmd, `dsmc`).
    pub source: String,
    pub n_particles: usize,
    pub density: f64,
    pub shear_rate: f64,
    pub alpha: Vec<f64>,
    pub trajectories: usize,
    pub base_seed: u64,
    pub transient_relaxation_times: f64,
    pub measure_collisions_per_particle: f64,
    pub sample_every_s: f64,
    /// Present only for runs that feed two-time figures.
    pub max_lag_s: Option<f64>,
    pub collision_rate_factor: f64,
    /// DSMC only: each trajectory also stores its final velocities, and `reduce` turns them
    /// into the `measured` theory route (the only rows the run contributes to a figure).
    pub final_velocities: bool,
    pub start: StartDef,
}

/// Where a run's trajectories start (`start` in runs.toml).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StartDef {
    /// An isotropic Maxwellian at the theory's steady temperature over chi^2.
    Maxwellian,
    /// A Gaussian with the temperature and kinetic pressure tensor that a short pre-run (from the
    /// Maxwellian start, cached as a run of its own) measures in its window.
    Measured(PreRunDef),
}

/// The pre-run of a [`StartDef::Measured`] run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PreRunDef {
    pub trajectories: usize,
    pub transient_relaxation_times: f64,
    pub measure_collisions_per_particle: f64,
}

/// The values of `start`.
pub const STARTS: &str = "\"maxwellian\" (default) or \"measured\"";

impl RunDef {
    pub fn is_two_time(&self) -> bool {
        self.max_lag_s.is_some()
    }

    /// Collisions per particle per unit s expected in this run: the
    /// Boltzmann value sqrt(2 pi) times the Enskog factor (EDMD) or the
    /// prescribed rate factor (DSMC). Used to convert windows between
    /// collisions per particle and s; an estimate, not a measurement.
    pub fn collisions_per_s(&self) -> f64 {
        let enhancement = match self.engine {
            Engine::Edmd => enskog_chi(packing_fraction(self.density)),
            Engine::Dsmc => self.collision_rate_factor,
        };
        BOLTZMANN_COLLISIONS_PER_S * enhancement
    }

    /// Length of the measurement window in units of s (estimate).
    pub fn measure_window_s(&self) -> f64 {
        self.measure_collisions_per_particle / self.collisions_per_s()
    }
}

/// The parsed runs file; every run is validated for both profiles on load,
/// so a bad key is reported whichever profile is asked for.
#[derive(Debug, Clone)]
pub struct RunsFile {
    pub path: PathBuf,
    raw: BTreeMap<String, RawRun>,
}

pub const ENGINES: &str = "`edmd` or `dsmc`";

impl RunsFile {
    pub fn load(path: &Path) -> Result<Self, ConfigError> {
        let parsed: RunsToml = parse_toml(path)?;
        let file = RunsFile { path: path.to_path_buf(), raw: parsed.runs };
        if file.raw.is_empty() {
            return Err(ConfigError::missing(path, "runs", "at least one [runs.<name>] table"));
        }
        for name in file.raw.keys() {
            check_name(path, &format!("runs.{name}"), name)?;
            for profile in Profile::ALL {
                file.resolve(name, profile)?;
            }
        }
        Ok(file)
    }

    pub fn names(&self) -> impl Iterator<Item = &str> {
        self.raw.keys().map(String::as_str)
    }

    pub fn contains(&self, name: &str) -> bool {
        self.raw.contains_key(name)
    }

    /// The run `name` in `profile`: base table overlaid with the profile table.
    pub fn resolve(&self, name: &str, profile: Profile) -> Result<RunDef, ConfigError> {
        let file = self.path.as_path();
        let base = self.raw.get(name).ok_or_else(|| {
            ConfigError::invalid(
                file,
                "runs",
                name,
                format!("one of the defined runs: {}", self.names().collect::<Vec<_>>().join(", ")),
            )
        })?;
        for (p, t) in [(Profile::Paper, &base.paper), (Profile::Quick, &base.quick)] {
            if let Some(t) = t
                && (t.paper.is_some() || t.quick.is_some())
            {
                return Err(ConfigError::invalid(
                    file,
                    format!("runs.{name}.{}", p.name()),
                    "a nested profile table",
                    "run keys only (profile tables do not nest)",
                ));
            }
        }
        let over = match profile {
            Profile::Paper => base.paper.as_deref(),
            Profile::Quick => base.quick.as_deref(),
        };
        let prefix = format!("runs.{name}");
        macro_rules! pick {
            ($field:ident) => {{
                let from_profile = over.and_then(|o| o.$field.clone());
                let key = if from_profile.is_some() {
                    format!("{prefix}.{}.{}", profile.name(), stringify!($field))
                } else {
                    format!("{prefix}.{}", stringify!($field))
                };
                (from_profile.or_else(|| base.$field.clone()), key)
            }};
        }
        macro_rules! required {
            ($field:ident, $allowed:expr) => {{
                let (v, key) = pick!($field);
                match v {
                    Some(v) => (v, key),
                    None => {
                        return Err(ConfigError::missing(
                            file,
                            format!("{prefix}.{} (or {prefix}.{}.{})", stringify!($field), profile.name(), stringify!($field)),
                            $allowed,
                        ));
                    }
                }
            }};
        }

        let (engine, _) = required!(engine, ENGINES);
        let (n_particles, k) = required!(n_particles, "an integer in [2, 1000000]");
        if !(2..=1_000_000).contains(&n_particles) {
            return Err(ConfigError::invalid(file, k, n_particles, "an integer in [2, 1000000]"));
        }
        let kn = k;
        let (density, k) = required!(density, "a number in (0, 0.5]");
        if !(density > 0.0 && density <= 0.5) {
            return Err(ConfigError::invalid(file, k, density, "a number in (0, 0.5] (dilute gas)"));
        }
        if engine == Engine::Edmd && (n_particles as f64 / density).sqrt() < sim::params::EDMD_MIN_BOX_SIDE {
            let fewest = (sim::params::EDMD_MIN_BOX_SIDE.powi(2) * density).ceil();
            return Err(ConfigError::invalid(
                file,
                kn,
                n_particles,
                format!(
                    "at least {fewest} at density {density} for engine = \"edmd\" (a box side sqrt(N/n) of at least 4 \
                     sqrt(5)/2 sigma: 4 cells per side)"
                ),
            ));
        }
        let (shear_rate, k) = required!(shear_rate, "a number in (0, 1]");
        if !(shear_rate > 0.0 && shear_rate <= 1.0) {
            return Err(ConfigError::invalid(
                file,
                k,
                shear_rate,
                "a number in (0, 1] (units sqrt(T(0)/m)/sigma; 0 has no steady state)",
            ));
        }
        let (alpha, k) = required!(alpha, "a non-empty list of numbers in (0, 1)");
        if alpha.is_empty() {
            return Err(ConfigError::invalid(file, k, "[]", "a non-empty list of numbers in (0, 1)"));
        }
        for (i, &a) in alpha.iter().enumerate() {
            if !(a > 0.0 && a < 1.0) {
                return Err(ConfigError::invalid(
                    file,
                    format!("{k}[{i}]"),
                    a,
                    "numbers in (0, 1) (alpha = 1 under shear heats forever: no steady state)",
                ));
            }
        }
        check_unique(file, &k, &alpha)?;
        let (trajectories, k) = required!(trajectories, "an integer in [2, 100000]");
        if !(2..=100_000).contains(&trajectories) {
            return Err(ConfigError::invalid(
                file,
                k,
                trajectories,
                "an integer in [2, 100000] (error bars need >= 2 independent trajectories)",
            ));
        }
        let (base_seed, _) = required!(base_seed, "a non-negative integer");
        let (transient_relaxation_times, k) = required!(transient_relaxation_times, "a number in [0, 100]");
        if !(0.0..=100.0).contains(&transient_relaxation_times) {
            return Err(ConfigError::invalid(
                file,
                k,
                transient_relaxation_times,
                "a number in [0, 100] (multiples of the temperature relaxation time 1/lambda_2)",
            ));
        }
        let (measure, k) = required!(measure_collisions_per_particle, "a number in (0, 100000]");
        if !(measure > 0.0 && measure <= 1e5) {
            return Err(ConfigError::invalid(file, k, measure, "a number in (0, 100000]"));
        }
        let (collision_rate_factor, kc) = pick!(collision_rate_factor);
        let collision_rate_factor = match (engine, collision_rate_factor) {
            (_, None) => 1.0,
            (Engine::Dsmc, Some(f)) if f > 0.0 && f <= 10.0 => f,
            (Engine::Dsmc, Some(f)) => {
                return Err(ConfigError::invalid(file, kc, f, "a number in (0, 10] (dsmc only)"));
            }
            (Engine::Edmd, Some(f)) => {
                return Err(ConfigError::invalid(file, kc, f, "absent for engine = \"edmd\" (MD has its own collision rate)"));
            }
        };
        let (final_velocities, kf) = pick!(final_velocities);
        let final_velocities = match (engine, final_velocities) {
            (Engine::Edmd, Some(true)) => {
                return Err(ConfigError::invalid(file, kf, true, "false or absent for engine = \"edmd\" (dsmc only)"));
            }
            (_, f) => f.unwrap_or(false),
        };
        let (source, ks) = pick!(source);
        let source = source.unwrap_or_else(|| match (engine, final_velocities) {
            (_, true) => crate::quantity::MEASURED_SOURCE.to_string(),
            (Engine::Edmd, _) => "md".to_string(),
            (Engine::Dsmc, _) => "dsmc".to_string(),
        });
        if final_velocities && source != crate::quantity::MEASURED_SOURCE {
            return Err(ConfigError::invalid(
                file,
                ks,
                format!("{source:?}"),
                format!(
                    "\"{}\" or absent when final_velocities = true (the report reads the route by it)",
                    crate::quantity::MEASURED_SOURCE
                ),
            ));
        }
        check_name(file, &ks, &source)?;
        let (start, kst) = pick!(start);
        let mut prerun_window_key = None;
        let prerun_keys =
            (pick!(prerun_trajectories), pick!(prerun_transient_relaxation_times), pick!(prerun_collisions_per_particle));
        let start = match start.as_deref() {
            None | Some("maxwellian") => {
                let ((t, kt), (r, kr), (c, kc)) = prerun_keys;
                let stray = [(t.is_some(), kt), (r.is_some(), kr), (c.is_some(), kc)].into_iter().find(|p| p.0);
                if let Some((_, key)) = stray {
                    return Err(ConfigError::invalid(file, key, "a value", "absent unless start = \"measured\""));
                }
                StartDef::Maxwellian
            }
            Some("measured") => {
                let ((t, kt), (r, kr), (c, kc)) = prerun_keys;
                let missing = |key: &str, allowed: &str| {
                    ConfigError::missing(file, key, format!("{allowed} (start = \"measured\" needs a pre-run)"))
                };
                let trajectories = t.ok_or_else(|| missing(&kt, "an integer in [1, 1000]"))?;
                if !(1..=1000).contains(&trajectories) {
                    return Err(ConfigError::invalid(file, kt, trajectories, "an integer in [1, 1000]"));
                }
                let relax = r.ok_or_else(|| missing(&kr, "a number in [0, 100]"))?;
                if !(0.0..=100.0).contains(&relax) {
                    return Err(ConfigError::invalid(
                        file,
                        kr,
                        relax,
                        "a number in [0, 100] (multiples of 1/lambda_2, from the Maxwellian start)",
                    ));
                }
                let cpp = c.ok_or_else(|| missing(&kc, "a number in (0, 100000]"))?;
                if !(cpp > 0.0 && cpp <= 1e5) {
                    return Err(ConfigError::invalid(file, kc, cpp, "a number in (0, 100000]"));
                }
                prerun_window_key = Some(kc);
                StartDef::Measured(PreRunDef {
                    trajectories,
                    transient_relaxation_times: relax,
                    measure_collisions_per_particle: cpp,
                })
            }
            Some(other) => return Err(ConfigError::invalid(file, kst, format!("{other:?}"), STARTS)),
        };
        let (sample_every_s, k) = required!(sample_every_s, "a number > 0");
        let (max_lag_s, kl) = pick!(max_lag_s);
        let mut run = RunDef {
            name: name.to_string(),
            profile,
            engine,
            source,
            n_particles,
            density,
            shear_rate,
            alpha,
            trajectories,
            base_seed,
            transient_relaxation_times,
            measure_collisions_per_particle: measure,
            sample_every_s,
            max_lag_s: None,
            collision_rate_factor,
            final_velocities,
            start,
        };
        let window = run.measure_window_s();
        if !(sample_every_s > 0.0 && sample_every_s <= window / 10.0) {
            return Err(ConfigError::invalid(
                file,
                k,
                sample_every_s,
                format!(
                    "a number in (0, {:.4}] (at least 10 samples in the measurement window of \
                     about {window:.3} s units)",
                    window / 10.0
                ),
            ));
        }
        if let (StartDef::Measured(pre), Some(kc)) = (run.start, prerun_window_key) {
            let prerun_window = pre.measure_collisions_per_particle / run.collisions_per_s();
            if sample_every_s > prerun_window / 10.0 {
                return Err(ConfigError::invalid(
                    file,
                    kc,
                    pre.measure_collisions_per_particle,
                    format!(
                        "at least {:.1} (10 samples of sample_every_s = {sample_every_s} in the pre-run's window)",
                        10.0 * sample_every_s * run.collisions_per_s()
                    ),
                ));
            }
        }
        if let (true, Some(lag)) = (final_velocities, max_lag_s) {
            return Err(ConfigError::invalid(
                file,
                kl,
                lag,
                "absent when final_velocities = true (a snapshot run is one-time only)",
            ));
        }
        if let Some(lag) = max_lag_s {
            if !(lag >= sample_every_s && lag <= window / 2.0) {
                return Err(ConfigError::invalid(
                    file,
                    kl,
                    lag,
                    format!(
                        "a number in [sample_every_s = {sample_every_s}, {:.4}] (half the \
                         measurement window, so every lag averages over many time origins)",
                        window / 2.0
                    ),
                ));
            }
            run.max_lag_s = Some(lag);
        }
        Ok(run)
    }
}

/// Names used in paths and table cells: `[a-z0-9_-]+`.
pub fn check_name(file: &Path, key: &str, name: &str) -> Result<(), ConfigError> {
    let ok = !name.is_empty()
        && name.len() <= 64
        && name.bytes().all(|b| b.is_ascii_lowercase() || b.is_ascii_digit() || b == b'_' || b == b'-');
    if ok {
        Ok(())
    } else {
        Err(ConfigError::invalid(file, key, format!("{name:?}"), "1 to 64 characters from a-z, 0-9, `_`, `-`"))
    }
}
