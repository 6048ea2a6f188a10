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

/// Sizes rayon's global pool; `None` keeps the default (all cores). Results never depend on it.
pub fn init_threads(threads: Option<usize>) -> anyhow::Result<()> {
    if let Some(n) = threads {
        rayon::ThreadPoolBuilder::new().num_threads(n).build_global().context("setting up the thread pool")?;
    }
    Ok(())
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

/// The text [`run_main`] prints for `e`: the message, then each cause on its own line.
pub fn error_text(e: &anyhow::Error) -> String {
    let mut s = format!("Error: {e}");
    let causes: Vec<String> = e.chain().skip(1).map(|c| c.to_string()).collect();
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
    fn error_text_has_the_message_and_causes_and_no_backtrace() {
        let e = anyhow::Error::from(std::io::Error::other("disk full")).context("writing fig1.csv");
        let t = error_text(&e);
        assert_eq!(t, "Error: writing fig1.csv\n\nCaused by:\n    0: disk full");
    }
}
