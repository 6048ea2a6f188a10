//! `traj-dump FILE.parquet`: prints one cached trajectory as CSV (for
//! inspection with any tool), with its metadata as `#` comment lines.

use anyhow::{Context, Result};
use pipeline::trajectory_io::{read_trajectory, trajectory_frame};
use std::io::Write;

fn main() -> std::process::ExitCode {
    pipeline::cli::run_main(run)
}

fn run() -> Result<()> {
    host::sigpipe::restore_default();
    let path = std::env::args_os().nth(1).context("usage: traj-dump FILE.parquet")?;
    let (tr, id, _) = read_trajectory(path.as_ref())?;
    let mut out = std::io::stdout().lock();
    writeln!(out, "# trajectory {} seed {}", id.index, id.seed)?;
    for line in toml::to_string(&tr.stats)?.lines() {
        writeln!(out, "# {line}")?;
    }
    let mut df = trajectory_frame(&tr)?;
    out.write_all(&pipeline::table::csv_bytes(&mut df)?)?;
    Ok(())
}
