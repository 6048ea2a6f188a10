//! `predict`: kinetic-theory tables `route,alpha,quantity,s,value`.
//!
//!     predict --config my.toml                 # -> data/theory/<name>.{csv,parquet}
//!     predict --figures figures                # every [theory] table of figures/*.toml
//!     predict --figures figures --figure fig1,fig5
//!     predict --alpha 0.5,0.8,0.9 --routes exact [--quantities B22_0,c4] [--s 0,1,2]
//!                                              # tidy CSV on stdout, nothing written
//!
//! Every input is validated before anything is computed or written.

use anyhow::{Context, Result, bail};
use clap::Parser;
use pipeline::config::{self, Figures, GridSpec, TheorySpec, figure::RawTheory};
use pipeline::predict::predict;
use pipeline::table::{self, TheoryRow};
use std::io::Write;
use std::path::{Path, PathBuf};

#[derive(Parser, Debug)]
#[command(about = "Kinetic-theory predictions as tidy tables (route,alpha,quantity,s,value)")]
struct Args {
    /// A theory config file (the [theory] schema of pipeline::config at top level).
    #[arg(long, conflicts_with_all = ["figures", "alpha"])]
    config: Option<PathBuf>,
    /// Directory of the figure configs (with runs.toml): write the [theory]
    /// table of each figure config there.
    #[arg(long, conflicts_with = "alpha")]
    figures: Option<PathBuf>,
    /// With --figures: only these comma-separated figures (default: all).
    #[arg(long, requires = "figures", value_delimiter = ',')]
    figure: Vec<String>,
    /// Accepted for uniformity with the other stages; theory tables do not
    /// depend on the statistics profile.
    #[arg(long)]
    profile: Option<pipeline::config::Profile>,
    /// Output directory for --config and --figures.
    #[arg(long, default_value = "data/theory")]
    out: PathBuf,
    /// Quick look-up: comma-separated alphas, each in (0, 1]; prints CSV to stdout.
    #[arg(long, value_delimiter = ',', allow_negative_numbers = true)]
    alpha: Option<Vec<f64>>,
    /// Routes for the quick look-up (default: all).
    #[arg(long, alias = "route", value_delimiter = ',')]
    routes: Vec<String>,
    /// Quantities for the quick look-up (default: every one-time quantity,
    /// plus the two-time ones when --s is given).
    #[arg(long, alias = "quantity", value_delimiter = ',')]
    quantities: Vec<String>,
    /// s grid for two-time quantities in the quick look-up.
    #[arg(long, value_delimiter = ',', allow_negative_numbers = true)]
    s: Option<Vec<f64>>,
    /// Number density (only T_over_T0 depends on it).
    #[arg(long)]
    density: Option<f64>,
    /// Shear rate in sqrt(T(0)/m)/sigma (only T_over_T0 depends on it).
    #[arg(long)]
    shear_rate: Option<f64>,
}

fn main() -> std::process::ExitCode {
    pipeline::cli::run_main(run)
}

fn run() -> Result<()> {
    host::sigpipe::restore_default();
    let args = Args::parse();
    let _profile_does_not_matter = args.profile;
    if let Some(path) = &args.config {
        let spec = TheorySpec::load(path)?;
        let rows = predict(&spec)?;
        write(&args.out, &spec.name, &rows)?;
    } else if let Some(dir) = &args.figures {
        let figs = Figures::load(dir)?;
        let chosen = figs.select(&args.figure)?;
        let specs: Vec<&TheorySpec> = chosen.iter().filter_map(|f| f.theory.as_ref()).collect();
        for (i, a) in specs.iter().enumerate() {
            if let Some(b) = specs[..i].iter().find(|b| b.name == a.name && **b != *a) {
                bail!(
                    "two figure configs define different [theory] tables named `{}`; give one a distinct theory.name ({:?} vs \
                    {:?})",
                    a.name,
                    a,
                    b
                );
            }
        }
        // Compute everything first: a failure writes nothing.
        let mut tables = Vec::new();
        for s in &specs {
            if tables.iter().any(|(n, _): &(String, Vec<TheoryRow>)| *n == s.name) {
                continue;
            }
            tables.push((s.name.clone(), predict(s)?));
        }
        // ... and every table lands, or none (a full disk leaves the previous tables whole)
        let mut set = pipeline::atomic::FileSet::new();
        let mut lines = Vec::new();
        for (name, rows) in &tables {
            let [csv, pq] = table::stage_theory(&mut set, rows, &args.out.join(name))?;
            lines.push(format!("predict: wrote {} rows to {} and {}", rows.len(), csv.display(), pq.display()));
        }
        table::commit(set, &args.out)?;
        for l in lines {
            eprintln!("{l}");
        }
    } else if let Some(alpha) = &args.alpha {
        let routes = if args.routes.is_empty() {
            config::figure::route_names().into_iter().map(String::from).collect()
        } else {
            args.routes.clone()
        };
        let quantities = if args.quantities.is_empty() {
            theory::Quantity::ALL.iter().filter(|q| args.s.is_some() || !q.needs_time()).map(|q| q.name().to_string()).collect()
        } else {
            args.quantities.clone()
        };
        let raw = RawTheory {
            name: Some("stdout".into()),
            routes,
            quantities,
            alpha: GridSpec::List(alpha.clone()),
            s: args.s.clone().map(GridSpec::List),
            density: args.density,
            shear_rate: args.shear_rate,
        };
        let spec = TheorySpec::from_raw(Path::new("<command line>"), "--", raw, "stdout")?;
        let rows = predict(&spec)?;
        let mut df = table::theory_frame(&rows)?;
        let bytes = table::csv_bytes(&mut df)?;
        std::io::stdout().lock().write_all(&bytes).context("writing to stdout")?;
    } else {
        bail!("nothing to do: give --config FILE, --figures DIR [--figure fig1,...], or --alpha LIST (see --help)");
    }
    Ok(())
}

fn write(out: &Path, name: &str, rows: &[TheoryRow]) -> Result<()> {
    let [csv, pq] = table::write_theory(rows, &out.join(name))?;
    eprintln!("predict: wrote {} rows to {} and {}", rows.len(), csv.display(), pq.display());
    Ok(())
}
