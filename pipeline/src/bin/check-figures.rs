//! `check-figures`: compares freshly drawn figures with the committed references
//! (rules in `pipeline::plot::compare`).
//!
//!     check-figures --profile quick --fresh figures/out/quick   # CSV data + SVG bytes
//!     check-figures --profile paper --fresh figures/out         # CSV data by z-score
//!     check-figures --profile quick --fresh figures/out/quick --update   # accept the fresh ones
//!
//! References: `figures/reference/quick/<fig>.{csv,svg}` and `figures/reference/paper/<fig>.csv`.
//! On failure: what moved is printed, and visual diffs are written to `<fresh>/diff/`.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use clap::{Parser, ValueEnum};
use pipeline::plot::{self, compare, diff, plotted, render};

#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
enum Profile {
    Quick,
    Paper,
}

impl Profile {
    fn dir(self) -> &'static str {
        match self {
            Profile::Quick => "quick",
            Profile::Paper => "paper",
        }
    }
}

#[derive(Parser)]
#[command(about = "Compare fresh figures with figures/reference, or --update the references")]
struct Args {
    /// Statistics profile of the fresh figures.
    #[arg(long, value_enum)]
    profile: Profile,
    /// Figures to check (names); default: every figure config with a [plot] table.
    figures: Vec<String>,
    /// Directory holding the fresh <fig>.csv and <fig>.svg.
    #[arg(long, default_value = "figures/out")]
    fresh: PathBuf,
    #[arg(long, default_value = "figures/reference")]
    reference: PathBuf,
    #[arg(long, default_value = "figures")]
    figures_dir: PathBuf,
    /// Replace the references by the fresh figures (the only way references change).
    #[arg(long)]
    update: bool,
    /// Relative tolerance of theory curves.
    #[arg(long, default_value_t = compare::CURVE_RTOL, value_parser = pipeline::cli::positive_finite)]
    curve_rtol: f64,
    /// Quick profile: relative tolerance of simulation points (default: exact equality).
    #[arg(long, value_parser = pipeline::cli::positive_finite)]
    point_rtol: Option<f64>,
    /// Paper profile: largest accepted |difference| / combined standard error.
    #[arg(long, default_value_t = compare::Z_MAX, value_parser = pipeline::cli::positive_finite)]
    z_max: f64,
    /// At most this many findings printed per figure.
    #[arg(long, default_value_t = 25)]
    max_report: usize,
}

fn read(path: &Path) -> Result<String> {
    std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))
}

fn main() -> std::process::ExitCode {
    pipeline::cli::run_main(run)
}

fn run() -> Result<()> {
    host::sigpipe::restore_default();
    let args = Args::parse();
    let mut configs = plot::figure_configs(&args.figures_dir)?;
    if !args.figures.is_empty() {
        for f in &args.figures {
            if !configs.iter().any(|c| &c.0 == f) {
                bail!("no figure config {}/{f}.toml with a [plot] table", args.figures_dir.display());
            }
        }
        configs.retain(|c| args.figures.contains(&c.0));
    }
    if configs.is_empty() {
        bail!("no figure configs with a [plot] table in {}", args.figures_dir.display());
    }
    let refdir = args.reference.join(args.profile.dir());
    let exts: &[&str] = match args.profile {
        Profile::Quick => &["csv", "svg"],
        Profile::Paper => &["csv"],
    };

    if args.update {
        std::fs::create_dir_all(&refdir)?;
        for (name, _, _) in &configs {
            for ext in exts {
                let (src, dst) = (args.fresh.join(format!("{name}.{ext}")), refdir.join(format!("{name}.{ext}")));
                let new = std::fs::read(&src).with_context(|| format!("reading {}", src.display()))?;
                let state = match std::fs::read(&dst) {
                    Ok(old) if old == new => "unchanged",
                    Ok(_) => "updated",
                    Err(_) => "created",
                };
                if state != "unchanged" {
                    plot::write_atomic(&dst, &new)?;
                }
                println!("{state:9} {}", dst.display());
            }
        }
        return Ok(());
    }

    let rules = match (args.profile, args.point_rtol) {
        (Profile::Quick, None) => compare::Rules { curve_rtol: args.curve_rtol, point: compare::PointRule::Exact },
        (Profile::Quick, Some(r)) => compare::Rules { curve_rtol: args.curve_rtol, point: compare::PointRule::Relative(r) },
        (Profile::Paper, _) => compare::Rules { curve_rtol: args.curve_rtol, point: compare::PointRule::ZScore(args.z_max) },
    };
    let diffdir = args.fresh.join("diff");
    let mut failed = Vec::new();
    for (name, _, spec) in &configs {
        let rcsv = refdir.join(format!("{name}.csv"));
        if !rcsv.exists() {
            println!("FAIL {name}: no reference {} (create it with --update)", rcsv.display());
            failed.push(name.clone());
            continue;
        }
        let reference = plotted::parse_csv(&read(&rcsv)?).map_err(|e| anyhow::anyhow!("{}: {e}", rcsv.display()))?;
        let fcsv = args.fresh.join(format!("{name}.csv"));
        let fresh = plotted::parse_csv(&read(&fcsv)?).map_err(|e| anyhow::anyhow!("{}: {e}", fcsv.display()))?;
        let c = compare::compare(&reference, &fresh, &rules);
        // The worst agreement over curves and over points, for the log of a passing check.
        let worst: Vec<String> = c
            .worst
            .iter()
            .fold(Vec::<&compare::Worst>::new(), |mut acc, w| {
                let same_kind = |a: &compare::Worst| {
                    std::mem::discriminant(&a.measure) == std::mem::discriminant(&w.measure)
                        && fresh.iter().any(|r| r.series == a.series && r.yerr.is_some())
                            == fresh.iter().any(|r| r.series == w.series && r.yerr.is_some())
                };
                match acc.iter_mut().find(|a| same_kind(a)) {
                    Some(a) if w.measure.value() > a.measure.value() => *a = w,
                    Some(_) => {}
                    None => acc.push(w),
                }
                acc
            })
            .iter()
            .map(|w| format!("{} ({})", w.measure, w.series))
            .collect();
        if !c.passed() {
            println!("FAIL {name}: {} finding(s) in the plotted data", c.findings.len());
            for f in c.findings.iter().take(args.max_report) {
                println!("  {f}");
            }
            if c.findings.len() > args.max_report {
                println!("  … and {} more", c.findings.len() - args.max_report);
            }
            std::fs::create_dir_all(&diffdir)?;
            let o = diff::overlay(name, spec, &reference, &fresh, &c.findings)?;
            let (w, h, px) = render::raster(&o)?;
            let p = diffdir.join(format!("{name}.overlay.png"));
            render::write_png(&p, w, h, &px)?;
            println!("  overlay (reference grey, fresh in colour, moved ringed red): {}", p.display());
            failed.push(name.clone());
            continue;
        }
        if args.profile == Profile::Quick {
            let (rsvg, fsvg) = (refdir.join(format!("{name}.svg")), args.fresh.join(format!("{name}.svg")));
            let (a, b) = (read(&rsvg)?, read(&fsvg)?);
            if a != b {
                println!(
                    "FAIL {name}: data agree but {} differs from {} (style or layout change)",
                    fsvg.display(),
                    rsvg.display()
                );
                if let Some((line, x, y)) = diff::first_difference(&a, &b) {
                    println!("  first difference at line {line}:\n    reference: {x:.160}\n    fresh:     {y:.160}");
                }
                std::fs::create_dir_all(&diffdir)?;
                let p = diffdir.join(format!("{name}.svgdiff.svg"));
                plot::write_atomic(&p, diff::svg_overlay(&a, &b).as_bytes())?;
                println!("  overlay (reference red, fresh blue): {}", p.display());
                failed.push(name.clone());
                continue;
            }
        }
        println!("ok   {name}: {} series, {} points; worst: {}", c.worst.len(), fresh.len(), worst.join(", "));
    }
    if !failed.is_empty() {
        bail!(
            "{} of {} figures differ from {}: {}. If the change is intended: \
             check-figures --profile {} --fresh {} --update",
            failed.len(),
            configs.len(),
            refdir.display(),
            failed.join(" "),
            args.profile.dir(),
            args.fresh.display()
        );
    }
    Ok(())
}
