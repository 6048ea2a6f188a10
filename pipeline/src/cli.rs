//! Command-line pieces shared by the binaries: the figure selection, the thread pool, and how
//! an error is printed.

use crate::config::Profile;
use anyhow::Context;
use std::path::PathBuf;

/// Which figures, in which profile, from which configs and data root.
#[derive(clap::Args, Debug)]
pub struct Selection {
    /// Statistics profile.
    #[arg(long, default_value = "paper")]
    pub profile: Profile,
    /// `all`, or comma-separated figure names.
    #[arg(long, default_value = "all")]
    pub figures: String,
    /// Directory of the figure configs (with runs.toml).
    #[arg(long, default_value = "figures")]
    pub figures_dir: PathBuf,
    /// Data directory (trajectories live in <data>/runs/<run-key>/).
    #[arg(long, default_value = "data")]
    pub data: PathBuf,
}

impl Selection {
    /// The requested figure names; empty means all.
    pub fn figure_names(&self) -> Vec<String> {
        if self.figures == "all" { Vec::new() } else { self.figures.split(',').map(|s| s.trim().to_string()).collect() }
    }
}

/// The most worker threads a stage accepts (a larger number is a typo, not a machine).
pub const MAX_THREADS: usize = 1024;

/// The stack of each worker thread. Reading a Parquet file's footer (polars' Thrift decoder)
/// needs more than the 2 MiB threads get by default: verifying the paper profile's cache
/// overflowed it. Only the pages a thread touches are committed.
pub const WORKER_STACK_BYTES: usize = 64 << 20;

/// Sets up rayon's global pool: `threads` workers (`None`: all cores), each with
/// [`WORKER_STACK_BYTES`] of stack. Results never depend on the thread count.
pub fn init_threads(threads: Option<usize>) -> anyhow::Result<()> {
    let mut pool = rayon::ThreadPoolBuilder::new().stack_size(WORKER_STACK_BYTES);
    if let Some(n) = threads {
        if n == 0 || n > MAX_THREADS {
            anyhow::bail!("--threads {n}: allowed: 1 to {MAX_THREADS} (default: all cores)");
        }
        pool = pool.num_threads(n);
    }
    pool.build_global().context("setting up the thread pool")
}

/// A clap value parser for a tolerance: a finite number > 0.
pub fn positive_finite(s: &str) -> Result<f64, String> {
    match s.trim().parse::<f64>() {
        Ok(x) if x.is_finite() && x > 0.0 => Ok(x),
        Ok(x) => Err(format!("{x} is not allowed: a finite number > 0")),
        Err(e) => Err(format!("{s:?}: {e}: a finite number > 0")),
    }
}

/// Runs a binary's body; an error is printed once, as `Error: <message>` and its causes, without a
/// backtrace whatever `RUST_BACKTRACE` says (a user error is not a crash), and the exit status is 1.
pub fn run_main(body: impl FnOnce() -> anyhow::Result<()>) -> std::process::ExitCode {
    match body() {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("{}", error_text(&e));
            std::process::ExitCode::FAILURE
        }
    }
}

/// The text [`run_main`] prints for `e`: the message, then each cause on its own line, except a
/// cause the message above it already spells out (`{path}: {source}` errors), so that nothing is
/// printed twice.
pub fn error_text(e: &anyhow::Error) -> String {
    let mut s = format!("Error: {e}");
    let mut above = e.to_string();
    let mut causes: Vec<String> = Vec::new();
    for c in e.chain().skip(1).map(|c| c.to_string()) {
        if !above.contains(&c) {
            causes.push(c.clone());
        }
        above = c;
    }
    if !causes.is_empty() {
        s.push_str("\n\nCaused by:");
        for (i, c) in causes.iter().enumerate() {
            s.push_str(&format!("\n    {i}: {c}"));
        }
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tolerances_must_be_finite_and_positive_and_threads_bounded() {
        assert_eq!(positive_finite("0.5"), Ok(0.5));
        for bad in ["inf", "NaN", "0", "-1", "x", "1e999"] {
            assert!(positive_finite(bad).unwrap_err().contains("finite number > 0"), "{bad}");
        }
        for bad in [0, MAX_THREADS + 1, 1_000_000_000] {
            assert!(init_threads(Some(bad)).unwrap_err().to_string().contains("allowed: 1 to"), "{bad}");
        }
    }

    #[test]
    fn error_text_has_the_message_and_causes_and_no_backtrace() {
        let e = anyhow::Error::from(std::io::Error::other("disk full")).context("writing fig1.csv");
        let t = error_text(&e);
        assert_eq!(t, "Error: writing fig1.csv\n\nCaused by:\n    0: disk full");
    }

    #[test]
    fn a_cause_the_message_already_holds_is_not_repeated() {
        let io = std::io::Error::other("No space left on device (os error 28)");
        let e = anyhow::Error::from(crate::table::TableError::Io { path: "out/fig5.csv".into(), source: io });
        assert_eq!(error_text(&e), "Error: out/fig5.csv: No space left on device (os error 28)");
        let e = e.context("reducing fig5");
        let t = error_text(&e);
        assert_eq!(t.matches("No space left").count(), 1, "{t}");
        assert!(t.starts_with("Error: reducing fig5\n\nCaused by:\n    0: out/fig5.csv: No space"), "{t}");
    }
}
