//! `relaxation`: the ensemble-averaged temperature T(t) of EDMD runs from their start, from an
//! isotropic Maxwellian and from the steady state's pressure tensor (issue 25; see
//! `pipeline::relaxation`), over the first `--relaxation-times` 1/lambda_2.
//!
//!     relaxation --out bench/results/<date>-<host>-steady-start
//!
//! Writes `<out>/relaxation.csv` (alpha,start,s,s_lambda2,T_over_Tstart,stderr,Pxy_over_nT,stderr),
//! `<out>/relaxation_summary.csv` and `<out>/relaxation.svg` (T over the plateau against
//! s lambda_2), each atomically, and prints the summary. The plateau is the mean T of both
//! starts over the last `--plateau` relaxation times.

use anyhow::{Context, Result, bail};
use clap::Parser;
use pipeline::atomic::write_bytes_atomic;
use pipeline::plot::{font, palette};
use pipeline::relaxation::{self, Approach, Setup, Start, measure, start_state};
use plotters::prelude::*;
use std::fmt::Write as _;
use std::path::PathBuf;

#[derive(Parser, Debug)]
#[command(about = "Approach to the steady state from a Maxwellian and from the steady pressure tensor")]
struct Args {
    /// Output directory.
    #[arg(long)]
    out: PathBuf,
    /// Comma-separated alphas.
    #[arg(long, default_value = "0.6,0.9,0.98")]
    alphas: String,
    /// Trajectories per alpha and start.
    #[arg(long, default_value_t = 64)]
    trajectories: u64,
    /// Disks.
    #[arg(long, default_value_t = 2000)]
    n: usize,
    /// How far to run, in relaxation times 1/lambda_2.
    #[arg(long, default_value_t = 8.0)]
    relaxation_times: f64,
    /// The plateau: the last this many relaxation times.
    #[arg(long, default_value_t = 3.0)]
    plateau: f64,
    /// Grid points per relaxation time.
    #[arg(long, default_value_t = 8)]
    per_relaxation_time: usize,
    #[arg(long)]
    threads: Option<usize>,
    /// The measurement window the transient precedes, in collisions per particle.
    #[arg(long, default_value_t = 150.0)]
    window_cpp: f64,
    /// The relative standard error of T that the bias must stay below a fraction of.
    #[arg(long, default_value_t = 6e-4)]
    t_stderr: f64,
    /// That fraction.
    #[arg(long, default_value_t = 0.2)]
    bias_fraction: f64,
    /// Also write a PNG of the figure here (for looking at it).
    #[arg(long)]
    png: Option<PathBuf>,
}

/// The paper's system.
const DENSITY: f64 = 0.02;
const SHEAR_RATE: f64 = 6.32e-3;

fn main() -> std::process::ExitCode {
    pipeline::cli::run_main(run)
}

struct Result1 {
    alpha: f64,
    relax: f64,
    /// From a Maxwellian, from the theory's steady state, from the measured plateau.
    starts: [Start; 3],
    runs: [Approach; 3],
    plateau: f64,
}

/// The mean of `pick` over the grid points from `from` on, pooled over the approaches.
fn tail_mean(runs: &[&Approach], from: f64, pick: fn(&Approach) -> &Vec<(f64, f64)>) -> f64 {
    let xs: Vec<f64> =
        runs.iter().flat_map(|a| a.s.iter().zip(pick(a)).filter(|(s, _)| **s >= from - 1e-12).map(|(_, v)| v.0)).collect();
    xs.iter().sum::<f64>() / xs.len() as f64
}

#[allow(clippy::neg_cmp_op_on_partial_ord)]
fn run() -> Result<()> {
    let args = Args::parse();
    pipeline::cli::init_threads(args.threads)?;
    if !(args.relaxation_times > args.plateau && args.plateau > 0.0) {
        bail!("--plateau {} must be in (0, --relaxation-times {})", args.plateau, args.relaxation_times);
    }
    let alphas: Vec<f64> = args
        .alphas
        .split(',')
        .map(|x| x.trim().parse::<f64>().with_context(|| format!("--alphas: `{x}` is not a number")))
        .collect::<Result<_>>()?;
    let mut results = Vec::new();
    for &alpha in &alphas {
        let setup = Setup { n_particles: args.n, density: DENSITY, shear_rate: SHEAR_RATE, alpha };
        let (_, _, relax) = start_state(&setup, Start::Steady).map_err(|e| anyhow::anyhow!("alpha {alpha}: {e}"))?;
        let points = (args.relaxation_times * args.per_relaxation_time as f64).round() as usize;
        let grid: Vec<f64> = (0..=points).map(|k| k as f64 * args.relaxation_times * relax / points as f64).collect();
        let started = std::time::Instant::now();
        let old = measure(&setup, Start::Maxwellian, &grid, args.trajectories, 1).map_err(|e| anyhow::anyhow!(e))?;
        let new = measure(&setup, Start::Steady, &grid, args.trajectories, 1).map_err(|e| anyhow::anyhow!(e))?;
        // the plateau of both: what a pre-run would measure
        let from = (args.relaxation_times - args.plateau) * relax;
        let plateau = tail_mean(&[&old, &new], from, |a| &a.temperature);
        let measured = Start::Measured {
            temperature_ratio: plateau,
            xy: tail_mean(&[&old, &new], from, |a| &a.shear_stress),
            yy: tail_mean(&[&old, &new], from, |a| &a.normal_stress),
        };
        let pre = measure(&setup, measured, &grid, args.trajectories, 1_000_001).map_err(|e| anyhow::anyhow!(e))?;
        eprintln!(
            "relaxation: alpha {alpha}: 1/lambda_2 = {relax:.2} s, plateau T/T_start {plateau:.4}, {measured:?} ({:.0} s)",
            started.elapsed().as_secs_f64()
        );
        results.push(Result1 {
            alpha,
            relax,
            starts: [Start::Maxwellian, Start::Steady, measured],
            runs: [old, new, pre],
            plateau,
        });
    }
    let mut csv = String::from("alpha,start,s,s_lambda2,T_over_Tstart,stderr,Pxy_over_nT,Pxy_stderr\n");
    let mut sum = String::from(
        "alpha,start,relaxation_s,plateau_T_over_Tstart,min_T_over_plateau,at_s_lambda2,last_off_by_1pct_s_lambda2,\
         last_off_by_3se_s_lambda2,tail_amplitude,tail_amplitude_stderr,window_relaxation_times,transient_needed,\
         transient_needed_2se\n",
    );
    for r in &results {
        for (start, a) in r.starts.iter().map(|s| s.name()).zip(&r.runs) {
            for (k, &s) in a.s.iter().enumerate() {
                let (t, te) = a.temperature[k];
                let (p, pe) = a.shear_stress[k];
                writeln!(csv, "{},{},{s:.6},{:.6},{t:.6},{te:.6},{p:.6},{pe:.6}", r.alpha, start, s / r.relax)?;
            }
            let rel: Vec<(f64, f64, f64)> =
                a.s.iter().zip(&a.temperature).map(|(s, t)| (s / r.relax, t.0 / r.plateau, t.1 / r.plateau)).collect();
            let (min_at, min) = rel.iter().map(|x| (x.0, x.1)).fold((0.0, f64::INFINITY), |b, x| if x.1 < b.1 { x } else { b });
            let last = |off: &dyn Fn(&(f64, f64, f64)) -> bool| rel.iter().filter(|x| off(x)).map(|x| x.0).fold(0.0, f64::max);
            let by_pct = last(&|x| (x.1 - 1.0).abs() > 0.01);
            let by_se = last(&|x| (x.1 - 1.0).abs() > 3.0 * x.2);
            // the tail beyond one relaxation time as A e^{-s lambda_2}, and the transient that leaves
            // a window-mean bias of T below the allowed fraction of its standard error
            let dev: Vec<(f64, f64, f64)> = rel.iter().map(|&(x, t, e)| (x, t - 1.0, e)).collect();
            let (amp, amp_se) = relaxation::tail_amplitude(&dev, 1.0).unwrap_or((f64::NAN, f64::NAN));
            let chi = pipeline::units::enskog_chi(pipeline::units::packing_fraction(DENSITY));
            let window = args.window_cpp / (pipeline::units::BOLTZMANN_COLLISIONS_PER_S * chi) / r.relax;
            let limit = args.bias_fraction * args.t_stderr;
            let need = relaxation::transient_for(amp, window, limit);
            let need_2se = relaxation::transient_for(amp.abs() + 2.0 * amp_se, window, limit);
            writeln!(
                sum,
                "{},{},{:.3},{:.5},{min:.4},{min_at:.3},{by_pct:.3},{by_se:.3},{amp:.5},{amp_se:.5},{window:.2},{need:.2},{need_2se:.2}",
                r.alpha, start, r.relax, r.plateau
            )?;
        }
    }
    std::fs::create_dir_all(&args.out).with_context(|| format!("{}: cannot create", args.out.display()))?;
    write_bytes_atomic(&args.out.join("relaxation.csv"), csv.as_bytes())?;
    write_bytes_atomic(&args.out.join("relaxation_summary.csv"), sum.as_bytes())?;
    let mut svg = String::new();
    draw(
        SVGBackend::with_string(&mut svg, (760, 480)).into_drawing_area(),
        &results,
        args.relaxation_times,
        args.n,
        args.trajectories,
    )?;
    write_bytes_atomic(&args.out.join("relaxation.svg"), svg.as_bytes())?;
    if let Some(png) = &args.png {
        draw(
            BitMapBackend::new(png, (760, 480)).into_drawing_area(),
            &results,
            args.relaxation_times,
            args.n,
            args.trajectories,
        )?;
    }
    print!("{sum}");
    eprintln!("wrote {}/relaxation.csv, relaxation_summary.csv, relaxation.svg", args.out.display());
    Ok(())
}

fn draw<DB: DrawingBackend>(
    root: DrawingArea<DB, plotters::coord::Shift>,
    results: &[Result1],
    x1: f64,
    n: usize,
    m: u64,
) -> Result<()> {
    let de = |e: DrawingAreaErrorKind<DB::ErrorType>| anyhow::anyhow!("drawing relaxation: {e:?}");
    font::ensure_registered().map_err(|e| anyhow::anyhow!("{e}"))?;
    let fam = font::family();
    let ys: Vec<f64> =
        results.iter().flat_map(|r| r.runs.iter().flat_map(|a| a.temperature.iter()).map(move |t| t.0 / r.plateau)).collect();
    let y0 = ys.iter().cloned().fold(f64::INFINITY, f64::min).min(0.99) - 0.01;
    let y1 = ys.iter().cloned().fold(0.0, f64::max).max(1.01) + 0.01;
    root.fill(&WHITE).map_err(de)?;
    let mut chart = ChartBuilder::on(&root)
        .caption(
            format!(
                "EDMD, N = {n}, {m} trajectories per curve. Dashed: from a Maxwellian; solid: theory's steady P; dotted: measured"
            ),
            (fam, 15),
        )
        .margin(12)
        .x_label_area_size(44)
        .y_label_area_size(64)
        .build_cartesian_2d(0.0..x1, y0..y1)
        .map_err(de)?;
    chart
        .configure_mesh()
        .x_desc("s λ₂ (relaxation times from the start)")
        .y_desc("T / T_plateau")
        .label_style((fam, 13))
        .axis_desc_style((fam, 15))
        .light_line_style(WHITE)
        .draw()
        .map_err(de)?;
    chart
        .draw_series(LineSeries::new([(0.0, 1.0), (x1, 1.0)], ShapeStyle::from(&BLACK.mix(0.35)).stroke_width(1)))
        .map_err(de)?;
    for (r, c) in results.iter().zip([palette::BLUE, palette::VERMILLION, palette::GREEN, palette::PURPLE]) {
        let color = RGBColor(c.0, c.1, c.2);
        let pts = |a: &Approach| a.s.iter().zip(&a.temperature).map(|(s, t)| (s / r.relax, t.0 / r.plateau)).collect::<Vec<_>>();
        chart
            .draw_series(LineSeries::new(pts(&r.runs[1]), ShapeStyle::from(&color).stroke_width(2)))
            .map_err(de)?
            .label(format!("α = {}", r.alpha))
            .legend(move |(x, y)| PathElement::new([(x, y), (x + 18, y)], ShapeStyle::from(&color).stroke_width(2)));
        chart.draw_series(DashedLineSeries::new(pts(&r.runs[0]), 6, 4, ShapeStyle::from(&color).stroke_width(2))).map_err(de)?;
        chart.draw_series(DashedLineSeries::new(pts(&r.runs[2]), 2, 3, ShapeStyle::from(&color).stroke_width(2))).map_err(de)?;
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::LowerRight)
        .background_style(WHITE.mix(0.9))
        .border_style(BLACK.mix(0.4))
        .label_font((fam, 13))
        .draw()
        .map_err(de)?;
    root.present().map_err(de)?;
    Ok(())
}
