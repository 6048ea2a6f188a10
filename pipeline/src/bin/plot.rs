//! `plot`: draws the paper's figures from the theory and reduced tables (no physics here).
//!
//!     plot                                  # every figures/*.toml with a [plot] table
//!     plot fig1 fig7 --profile quick --out figures/out/quick
//!     plot fig1 --theory t.csv --reduced r.parquet   # explicit tables instead of the figure's own
//!
//! By default each figure reads its own tables, `data/theory/<name>` and `data/reduced/<name>`
//! (see `pipeline::plot::figure_inputs`).

use std::path::PathBuf;

use anyhow::{Context, Result, bail};
use clap::Parser;
use pipeline::plot::{self, spec::PlotSpec, tables::Tables};

#[derive(Parser)]
#[command(about = "Draw the paper's figures from data/theory and data/reduced")]
struct Args {
    /// Figures by name (`fig1`) or config path; default: every config in --figures-dir with a [plot] table.
    figures: Vec<String>,
    /// Where the figure configs live.
    #[arg(long, default_value = "figures")]
    figures_dir: PathBuf,
    /// Root of the data cache holding theory/ and reduced/.
    #[arg(long, default_value = "data")]
    data: PathBuf,
    /// Theory tables for every figure instead of each figure's own: files or directories (all
    /// .parquet, and .csv without a .parquet twin). Repeatable.
    #[arg(long)]
    theory: Vec<PathBuf>,
    /// Reduced tables for every figure instead of each figure's own. Repeatable.
    #[arg(long)]
    reduced: Vec<PathBuf>,
    /// Output directory.
    #[arg(long, default_value = "figures/out")]
    out: PathBuf,
    /// Statistics profile that produced the tables, recorded in the caption files.
    #[arg(long)]
    profile: Option<pipeline::config::Profile>,
    /// Write SVG, CSV and caption only (the PNG takes most of the time).
    #[arg(long)]
    no_png: bool,
}

fn main() -> std::process::ExitCode {
    pipeline::cli::run_main(run)
}

fn run() -> Result<()> {
    host::sigpipe::restore_default();
    let args = Args::parse();
    let mut figs: Vec<(String, PathBuf, PlotSpec)> = Vec::new();
    if args.figures.is_empty() {
        figs = plot::figure_configs(&args.figures_dir)?;
        if figs.is_empty() {
            bail!("no figure config with a [plot] table in {}", args.figures_dir.display());
        }
    } else {
        for f in &args.figures {
            let path = if f.ends_with(".toml") { PathBuf::from(f) } else { args.figures_dir.join(format!("{f}.toml")) };
            let spec = PlotSpec::from_config_file(&path)?.with_context(|| format!("{} has no [plot] table", path.display()))?;
            let name = path.file_stem().and_then(|s| s.to_str()).unwrap_or(f).to_string();
            figs.push((name, path, spec));
        }
    }
    for (name, path, spec) in &figs {
        let (mut theory, mut reduced) = plot::figure_inputs(path, &args.data)?;
        if !args.theory.is_empty() {
            theory = args.theory.clone();
        }
        if !args.reduced.is_empty() {
            reduced = args.reduced.clone();
        }
        let tables = Tables::read(&theory, &reduced)?;
        let inputs: Vec<String> = tables.files.iter().map(|p| p.display().to_string()).collect();
        let w = plot::write_figure(name, spec, &tables, &inputs, &args.out, args.profile.map(|p| p.name()), !args.no_png)?;
        println!("{name}: {}", w.files.iter().map(|p| p.display().to_string()).collect::<Vec<_>>().join(" "));
        for r in &w.remarks {
            println!("  note: {r}");
        }
    }
    Ok(())
}
