//! The reproducibility pipeline: configs, the data cache and the stage
//! binaries `predict` (theory tables), `simulate` (trajectories), `reduce`
//! (measured tables) and `plot` (figures).
//!
//! Data layout (relative to the working directory, by default `data/`):
//! - `data/theory/<name>.{csv,parquet}`    `route,alpha,quantity,s,value`
//! - `data/runs/<run-key>/manifest.toml`   the spec the key hashes
//! - `data/runs/<run-key>/traj-NNNNN.parquet`  one trajectory's time series
//! - `data/reduced/<name>.{csv,parquet}`   `source,alpha,quantity,s,value,stderr,n_traj`
//! - `data/reduced/<name>.meta.toml`       provenance and checks of a reduced table

pub mod atomic;
pub mod bench_error;
pub mod cache;
pub mod claim;
pub mod cli;
pub mod config;
pub mod plot;
pub mod predict;
pub mod prerun;
pub mod quantity;
pub mod reduce;
pub mod relaxation;
pub mod report;
pub mod simulate;
pub mod table;
pub mod trajectory_io;
pub mod units;
