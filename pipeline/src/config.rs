//! Figure and run configuration (serde + toml). Every key is validated:
//! unknown keys are rejected, ranges are checked, and each error names the
//! file, the dotted key and what is allowed. Nothing is written before the
//! whole configuration has been validated.
//!
//! # Schema
//!
//! ## `figures/runs.toml`: the simulation runs, each defined once
//!
//! ```toml
//! [runs.<name>]                       # name: [a-z0-9_-]+
//! note = "free text"                  # optional, ignored
//! engine = "edmd"                     # "edmd" | "dsmc"
//! source = "md"                       # optional label for the reduced tables'
//!                                     # `source` column (default md / dsmc)
//! n_particles = 2000                  # N, integer in [2, 1e6]
//! density = 0.02                      # n sigma^2, (0, 0.5]
//! shear_rate = 6.32e-3                # a in sqrt(T(0)/m)/sigma, (0, 1]
//! alpha = [0.6, 0.7]                  # restitution coefficients, each in (0, 1), unique
//! trajectories = 300                  # independent trajectories per alpha, [2, 1e5]
//! base_seed = 1                       # u64; trajectory seeds derive from
//!                                     # (base_seed, alpha, trajectory index)
//! transient_relaxation_times = 5.0    # discarded transient, in units of the
//!                                     # temperature relaxation time 1/lambda_2
//!                                     # (theory, exact route), [0, 100]
//! measure_collisions_per_particle = 150  # measurement window, (0, 1e5]
//! sample_every_s = 0.5                # sampling interval in s = t v_s n sigma,
//!                                     # (0, window/10]
//! max_lag_s = 20.0                    # optional: present => two-time run;
//!                                     # longest lag, [sample_every_s, window/2]
//! collision_rate_factor = 1.025       # dsmc only, (0, 10], default 1
//! final_velocities = true             # dsmc only, default false: each trajectory
//!                                     # also stores its last velocities, and the
//!                                     # run's rows in a figure are the `measured`
//!                                     # theory route (B_ij(0), C_ij) fed by them;
//!                                     # no max_lag_s
//! start = "measured"                  # optional, default "maxwellian": an isotropic
//!                                     # Maxwellian at the theory's T_s / chi^2;
//!                                     # "measured": a Gaussian with the T and kinetic
//!                                     # pressure tensor a pre-run measures (the
//!                                     # three keys below, required then, else absent)
//! prerun_trajectories = 8             # [1, 1000], from the Maxwellian start
//! prerun_transient_relaxation_times = 6  # [0, 100], in units of 1/lambda_2
//! prerun_collisions_per_particle = 50 # the pre-run's window, (0, 1e5]
//!
//! [runs.<name>.paper]                 # optional: any of the keys above
//! [runs.<name>.quick]                 # (except paper/quick) overriding the
//!                                     # base table in that profile
//! ```
//!
//! After merging, every key without a default must be present, in both
//! profiles. The window in s is estimated as
//! `measure_collisions_per_particle / (sqrt(2 pi) chi)`.
//!
//! ## `figures/<fig>.toml`: what one figure needs
//!
//! ```toml
//! runs = ["alpha_scan"]               # names from runs.toml (may be empty for
//!                                     # theory-only figures)
//!
//! [reduced]                           # optional; -> data/reduced/<name>.{csv,parquet}
//! name = "fig1"                       # optional, default: file stem
//! quantities = ["B22_0"]              # see `ReducedQuantity::ALL`
//! alpha = [0.9]                       # optional subset of the runs' alphas
//! time_axis = "boltzmann"             # two-time only: "boltzmann" (s = t v_s n sigma)
//!                                     # or "enskog" (s = chi t v_s n sigma)
//! homogeneity_threshold = 3.0         # optional, (1, 1000]: a trajectory whose
//!                                     # homogeneity-mode window mean exceeds this
//!                                     # multiple of the ensemble median is excluded
//!
//! [theory]                            # optional; -> data/theory/<name>.{csv,parquet}
//! name = "fig1"                       # optional, default: file stem
//! routes = ["paper", "exact", "printed"]
//! quantities = ["B22_0"]              # theory::Quantity names
//! alpha = { from = 0.5, to = 1.0, steps = 101 }   # or a list; each in (0, 1]
//! s = { from = 0.0, to = 20.0, steps = 201 }      # required iff a two-time
//!                                     # quantity is requested; each s >= 0
//! density = 0.02                      # optional (only T_over_T0 uses them)
//! shear_rate = 6.32e-3
//!
//! [plot]                              # owned by the plot stage: passed through
//!                                     # untouched as a `toml::Table`
//! ```
//!
//! A `predict --config file.toml` file is the `[theory]` table at top level.
//!
//! ## What the plot stage reads
//!
//! - `data/theory/<theory.name>.{csv,parquet}`: columns
//!   `route,alpha,quantity,s,value` (s null for one-time quantities; the
//!   `printed` route appears only where it differs from `paper`).
//! - `data/reduced/<reduced.name>.{csv,parquet}`: columns
//!   `source,alpha,quantity,s,value,stderr,n_traj` (s null for one-time
//!   quantities; `n_traj` = trajectories used). Besides the requested
//!   quantities every (source, alpha) has a row `n_unstable` (value =
//!   trajectories excluded by the homogeneity check, n_traj = trajectories
//!   simulated) and rows `T_s`, `v_s`.
//! - `data/reduced/<reduced.name>.meta.toml`: profile, run keys, time axis,
//!   transient check, per alpha.
//! - [`FigureConfig::load`] gives the figure's `plot` table and the table names.

mod error;
pub mod figure;
pub mod grid;
pub mod runs;
#[cfg(test)]
mod tests;

pub use error::{ConfigError, MAX_CONFIG_BYTES, key_at, parse_toml, parse_toml_str, read_config_text};
pub use figure::{FigureConfig, ReducedSpec, TheorySpec, TimeAxis};
pub use grid::{GridSpec, RangeSpec, linspace};
pub use runs::{PreRunDef, RunDef, RunsFile, StartDef};

use serde::Deserialize;
use std::path::{Path, PathBuf};

/// Statistics profile: the paper's statistics, or a fast one for CI.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Profile {
    Paper,
    Quick,
}

impl Profile {
    pub const ALL: [Profile; 2] = [Profile::Paper, Profile::Quick];

    pub fn name(self) -> &'static str {
        match self {
            Profile::Paper => "paper",
            Profile::Quick => "quick",
        }
    }

    pub fn from_name(name: &str) -> Option<Profile> {
        Profile::ALL.into_iter().find(|p| p.name() == name)
    }
}

impl std::str::FromStr for Profile {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        Profile::from_name(s).ok_or_else(|| format!("unknown profile {s:?}: allowed: paper, quick"))
    }
}

/// The runs file and every figure config of a directory, validated together.
#[derive(Debug, Clone)]
pub struct Figures {
    pub dir: PathBuf,
    pub runs: RunsFile,
    /// Sorted by name (fig1, fig2, ...).
    pub figures: Vec<FigureConfig>,
}

impl Figures {
    /// Loads `<dir>/runs.toml` and every `<dir>/*.toml` other than it.
    pub fn load(dir: &Path) -> Result<Self, ConfigError> {
        let runs_path = dir.join("runs.toml");
        let runs = RunsFile::load(&runs_path)?;
        let mut paths: Vec<PathBuf> = std::fs::read_dir(dir)
            .map_err(|source| ConfigError::Io { file: dir.to_path_buf(), source })?
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.extension().is_some_and(|x| x == "toml") && p.file_name() != Some("runs.toml".as_ref()))
            .collect();
        paths.sort_by_key(|p| natural_key(p));
        let figures = paths.iter().map(|p| FigureConfig::load(p, &runs)).collect::<Result<Vec<_>, _>>()?;
        if figures.is_empty() {
            return Err(ConfigError::missing(dir, "<figure configs>", "at least one figure config (*.toml beside runs.toml)"));
        }
        Ok(Figures { dir: dir.to_path_buf(), runs, figures })
    }

    /// The figures named in `selection` (e.g. `["fig1", "fig5"]`), in the
    /// given order; all figures when `selection` is empty.
    pub fn select(&self, selection: &[String]) -> Result<Vec<&FigureConfig>, ConfigError> {
        if selection.is_empty() {
            return Ok(self.figures.iter().collect());
        }
        selection
            .iter()
            .map(|name| {
                self.figures.iter().find(|f| &f.name == name).ok_or_else(|| {
                    ConfigError::invalid(
                        &self.dir,
                        "--figures",
                        name,
                        format!(
                            "figure configs in this directory: {}",
                            self.figures.iter().map(|f| f.name.as_str()).collect::<Vec<_>>().join(", ")
                        ),
                    )
                })
            })
            .collect()
    }

    /// Union of the runs the given figures need, resolved for `profile`,
    /// each once, in name order.
    pub fn runs_for(&self, figures: &[&FigureConfig], profile: Profile) -> Result<Vec<RunDef>, ConfigError> {
        let mut names: Vec<&str> = figures.iter().flat_map(|f| f.runs.iter().map(String::as_str)).collect();
        names.sort_unstable();
        names.dedup();
        names.into_iter().map(|n| self.runs.resolve(n, profile)).collect()
    }
}

/// Sort key putting fig2 before fig10.
fn natural_key(p: &Path) -> (String, u64, String) {
    let stem = p.file_stem().and_then(|s| s.to_str()).unwrap_or("").to_string();
    let prefix: String = stem.chars().take_while(|c| !c.is_ascii_digit()).collect();
    let digits: String = stem[prefix.len()..].chars().take_while(|c| c.is_ascii_digit()).collect();
    (prefix, digits.parse().unwrap_or(0), stem)
}
