//! `bench-error`: standard error of B_22(0), B_33(0) and <c^4> against the
//! CPU time spent, for EDMD and DSMC (issue 6). See `pipeline::bench_error`.
//!
//!     bench-error                 # full: windows 25,50,100,200 cpp; 4..128 trajectories
//!     bench-error --quick         # windows 25,50,100 cpp; 4..16 trajectories
//!
//! Writes `<out>/bench_error.csv` (engine,alpha,quantity,trajectories,
//! window_cpp,cpu_seconds,value,stderr), `<out>/bench_error_summary.csv`
//! (kind,engine,alpha,quantity,value,uncertainty,detail) and
//! `<out>/bench_error.svg`, each atomically, then prints the summary.

use anyhow::{Context, Result, bail};
use clap::Parser;
use pipeline::atomic::write_bytes_atomic;
use pipeline::bench_error::{self as be, Measured, QUANTITIES};
use pipeline::plot::{font, palette};
use plotters::prelude::*;
use rayon::prelude::*;
use sim::Engine;
use std::fmt::Write as _;
use std::path::PathBuf;

/// Large arrays on transparent huge pages (faster for large systems; see `host::huge_pages`).
#[global_allocator]
static ALLOC: host::huge_pages::HugePageAlloc = host::huge_pages::HugePageAlloc;

#[derive(Parser, Debug)]
#[command(about = "Benchmark of run time against statistical error, EDMD vs DSMC")]
struct Args {
    /// About one minute of CPU instead of about ten.
    #[arg(long)]
    quick: bool,
    /// Output directory.
    #[arg(long, default_value = "figures/out")]
    out: PathBuf,
    /// Comma-separated alphas.
    #[arg(long, default_value = "0.9,0.7")]
    alphas: String,
    /// Override the windows (collisions per particle), comma-separated.
    #[arg(long)]
    windows: Option<String>,
    /// Override the trajectory counts, comma-separated.
    #[arg(long)]
    trajectories: Option<String>,
    #[arg(long)]
    threads: Option<usize>,
    /// Also write a PNG of the figure here (for looking at it).
    #[arg(long)]
    png: Option<PathBuf>,
}

fn parse_list<T: std::str::FromStr>(s: &str, what: &str) -> Result<Vec<T>> {
    s.split(',').map(|x| x.trim().parse::<T>().map_err(|_| anyhow::anyhow!("bad {what} `{x}`"))).collect()
}

struct Point {
    engine: Engine,
    alpha: f64,
    q: usize,
    trajectories: usize,
    window: f64,
    cpu: f64,
    value: f64,
    stderr: f64,
}

struct Group {
    engine: Engine,
    alpha: f64,
    collisions: u64,
    cpu: f64,
}

fn main() -> std::process::ExitCode {
    pipeline::cli::run_main(run)
}

// `!(w > 0.0)` deliberately also rejects a NaN window: NaN must fail the check.
#[allow(clippy::neg_cmp_op_on_partial_ord)]
fn run() -> Result<()> {
    host::sigpipe::restore_default();
    let args = Args::parse();
    pipeline::cli::init_threads(args.threads)?;
    let alphas: Vec<f64> = parse_list(&args.alphas, "alpha")?;
    let mut windows: Vec<f64> = match &args.windows {
        Some(w) => parse_list(w, "window")?,
        None if args.quick => vec![25.0, 50.0, 100.0],
        None => vec![25.0, 50.0, 100.0, 200.0],
    };
    let mut counts: Vec<usize> = match &args.trajectories {
        Some(t) => parse_list(t, "trajectory count")?,
        None if args.quick => vec![4, 8, 16],
        None => vec![4, 8, 16, 32, 64, 128],
    };
    windows.sort_by(f64::total_cmp);
    counts.sort();
    if counts.first().is_none_or(|&c| c < 2) || windows.first().is_none_or(|&w| !(w > 0.0)) {
        bail!("need trajectory counts >= 2 and windows > 0");
    }
    let (max_w, max_t) = (*windows.last().unwrap(), *counts.last().unwrap());
    eprintln!(
        "bench-error: N = {}, n = {}, a = {}, alphas {alphas:?}, windows {windows:?} cpp, trajectories {counts:?}, {} threads",
        be::N_PARTICLES,
        be::DENSITY,
        be::SHEAR_RATE,
        rayon::current_num_threads()
    );

    let mut points = Vec::new();
    let mut groups = Vec::new();
    let mut clock = None;
    for &alpha in &alphas {
        for engine in [Engine::Edmd, Engine::Dsmc] {
            let spec = be::spec_for(engine, alpha, max_w)?;
            let wall = std::time::Instant::now();
            let runs: Vec<Measured> = (0..max_t)
                .into_par_iter()
                .map(|i| be::measure(&spec, be::seed_for(engine, alpha, i)))
                .collect::<Result<_, _>>()
                .with_context(|| format!("{} at alpha = {alpha}", be::engine_name(engine)))?;
            clock = Some(runs[0].clock);
            let cpu: f64 = runs.iter().map(|m| m.cpu_seconds_total()).sum();
            let collisions: u64 = runs.iter().map(|m| m.total_collisions).sum();
            eprintln!(
                "  {} alpha = {alpha}: {max_t} trajectories, transient {:.1} cpp, {:.3e} collisions, {cpu:.1} s CPU ({:.1} s \
                wall), {:.3e} collisions / CPU s",
                be::engine_name(engine),
                spec.transient_collisions_per_particle,
                collisions as f64,
                wall.elapsed().as_secs_f64(),
                collisions as f64 / cpu
            );
            groups.push(Group { engine, alpha, collisions, cpu });
            for &w in &windows {
                for &t in &counts {
                    let cpu: f64 = runs[..t].iter().map(|m| m.cpu_seconds_within(w, be::N_PARTICLES)).sum();
                    for (q, (value, stderr)) in be::estimate(&runs, t, w)?.into_iter().enumerate() {
                        points.push(Point { engine, alpha, q, trajectories: t, window: w, cpu, value, stderr });
                    }
                }
            }
        }
    }

    // The tidy table.
    let mut csv = String::from("engine,alpha,quantity,trajectories,window_cpp,cpu_seconds,value,stderr\n");
    for p in &points {
        writeln!(
            csv,
            "{},{},{},{},{},{:.6e},{:.10e},{:.6e}",
            be::engine_name(p.engine),
            p.alpha,
            QUANTITIES[p.q].0,
            p.trajectories,
            p.window,
            p.cpu,
            p.value,
            p.stderr
        )?;
    }
    std::fs::create_dir_all(&args.out)?;
    write_bytes_atomic(&args.out.join("bench_error.csv"), csv.as_bytes())?;

    // Summary: throughput, fitted slopes, cost to 1 % on B22(0), DSMC - MD.
    let mut sum = String::from("kind,engine,alpha,quantity,value,uncertainty,detail\n");
    let mut fits = Vec::new();
    for g in &groups {
        let e = be::engine_name(g.engine);
        writeln!(
            sum,
            "throughput,{e},{},collisions_per_cpu_second,{:.4e},,{} collisions in {:.2} CPU s; thread clock {}",
            g.alpha,
            g.collisions as f64 / g.cpu,
            g.collisions,
            g.cpu,
            clock.map_or("-", |c| c.name())
        )?;
        for (q, (qn, _)) in QUANTITIES.iter().enumerate() {
            let sel: Vec<&Point> =
                points.iter().filter(|p| p.engine == g.engine && p.alpha == g.alpha && p.q == q && p.stderr > 0.0).collect();
            let x: Vec<f64> = sel.iter().map(|p| p.cpu.ln()).collect();
            let y: Vec<f64> = sel.iter().map(|p| p.stderr.ln()).collect();
            let Some(fit) = be::fit_line(&x, &y) else { continue };
            writeln!(
                sum,
                "slope,{e},{},{qn},{:.4},{:.4},log(stderr) = c + slope log(cpu) over {} points",
                g.alpha, fit.slope, fit.slope_stderr, fit.points
            )?;
            fits.push((g.engine, g.alpha, q, fit));
            let best = points
                .iter()
                .find(|p| p.engine == g.engine && p.alpha == g.alpha && p.q == q && p.trajectories == max_t && p.window == max_w);
            if let (0, Some(b)) = (q, best) {
                writeln!(
                    sum,
                    "cpu_to_1pct_fit,{e},{},{qn},{:.4e},,CPU seconds where the fitted line reaches 1% of |value|",
                    g.alpha,
                    be::cpu_for_relative_error(&fit, b.value, 0.01)
                )?;
                // Per window, from its largest trajectory count with se ~ 1/sqrt(trajectories).
                for &w in &windows {
                    if let Some(p) = points.iter().find(|p| {
                        p.engine == g.engine && p.alpha == g.alpha && p.q == 0 && p.trajectories == max_t && p.window == w
                    }) {
                        let rel = p.stderr / p.value.abs();
                        writeln!(
                            sum,
                            "cpu_to_1pct_scaled,{e},{},{qn},{:.4e},,window {w} cpp: {max_t} trajectories give {:.3}% in {:.2} \
                            CPU s; scaled with 1/sqrt(trajectories) -> {:.0} trajectories",
                            g.alpha,
                            be::cpu_scaled_to(p.cpu, rel, 0.01),
                            100.0 * rel,
                            p.cpu,
                            (max_t as f64 * (rel / 0.01).powi(2)).ceil()
                        )?;
                    }
                }
            }
        }
    }
    let cond = be::conditions();
    for &alpha in &alphas {
        for (q, (qn, _)) in QUANTITIES.iter().enumerate() {
            let at = |engine| {
                points
                    .iter()
                    .find(|p| p.engine == engine && p.alpha == alpha && p.q == q && p.trajectories == max_t && p.window == max_w)
            };
            let (Some(md), Some(ds)) = (at(Engine::Edmd), at(Engine::Dsmc)) else { continue };
            let th = theory::Quantity::from_name(qn)
                .and_then(|tq| theory::evaluate(theory::Route::Exact, alpha, tq, None, &cond).ok().flatten());
            writeln!(sum, "value,edmd,{alpha},{qn},{:.6},{:.6},{max_t} trajectories x {max_w} cpp", md.value, md.stderr)?;
            writeln!(
                sum,
                "value,dsmc,{alpha},{qn},{:.6},{:.6},{max_t} trajectories x {max_w} cpp; rate factor chi = {:.5}",
                ds.value,
                ds.stderr,
                be::chi()
            )?;
            if let Some(t) = th {
                writeln!(sum, "value,theory_exact,{alpha},{qn},{t:.6},,theory::Route::Exact")?;
            }
            let d = ds.value - md.value;
            let e = md.stderr.hypot(ds.stderr);
            let gap = th.map_or(String::from("no theory value"), |t| format!("theory - MD = {:.5}", t - md.value));
            writeln!(sum, "dsmc_minus_md,dsmc-edmd,{alpha},{qn},{d:.6},{e:.6},{:.2} sigma; {gap}", d / e)?;
        }
    }
    write_bytes_atomic(&args.out.join("bench_error_summary.csv"), sum.as_bytes())?;

    let size = (640 * alphas.len() as u32, 520);
    let mut svg = String::new();
    draw(SVGBackend::with_string(&mut svg, size).into_drawing_area(), &points, &fits, &alphas)?;
    write_bytes_atomic(&args.out.join("bench_error.svg"), svg.as_bytes())?;
    if let Some(png) = &args.png {
        draw(BitMapBackend::new(png, size).into_drawing_area(), &points, &fits, &alphas)?;
    }
    print!("{sum}");
    eprintln!("wrote {}/bench_error.csv, bench_error_summary.csv, bench_error.svg", args.out.display());
    Ok(())
}

fn color(engine: Engine) -> RGBColor {
    let palette::Rgb(r, g, b) = match engine {
        Engine::Edmd => palette::BLUE,
        Engine::Dsmc => palette::VERMILLION,
    };
    RGBColor(r, g, b)
}

fn label(engine: Engine) -> &'static str {
    match engine {
        Engine::Edmd => "MD",
        Engine::Dsmc => "DSMC",
    }
}

fn marker<DB: DrawingBackend>(q: usize, (x, y): (i32, i32), c: RGBColor) -> DynElement<'static, DB, (i32, i32)> {
    let s = ShapeStyle::from(&c).filled();
    match q {
        0 => Circle::new((x, y), 4, s).into_dyn(),
        1 => Rectangle::new([(x - 4, y - 4), (x + 4, y + 4)], s).into_dyn(),
        _ => Polygon::new(vec![(x, y - 5), (x - 5, y + 4), (x + 5, y + 4)], s).into_dyn(),
    }
}

type Fit = (Engine, f64, usize, be::LineFit);

/// Relative error against CPU seconds, one panel per alpha, log-log.
fn draw<DB: DrawingBackend>(
    root: DrawingArea<DB, plotters::coord::Shift>,
    points: &[Point],
    fits: &[Fit],
    alphas: &[f64],
) -> Result<()> {
    let de = |e: DrawingAreaErrorKind<DB::ErrorType>| anyhow::anyhow!("drawing bench_error: {e:?}");
    font::ensure_registered().map_err(|e| anyhow::anyhow!("{e}"))?;
    let fam = font::family();
    let rel = |p: &Point| p.stderr / p.value.abs();
    let good = |p: &&Point| p.stderr > 0.0 && p.cpu > 0.0;
    let (xs, ys): (Vec<f64>, Vec<f64>) = points.iter().filter(good).map(|p| (p.cpu, rel(p))).unzip();
    let lo_hi = |v: &[f64], lo_extra: f64| {
        let lo = v.iter().cloned().fold(f64::INFINITY, f64::min).min(lo_extra);
        let hi = v.iter().cloned().fold(0.0, f64::max);
        (10f64.powf(lo.log10().floor()), 10f64.powf(hi.log10().ceil()))
    };
    // Two decades of room on the right: the fitted lines are extended there
    // (fainter) towards the 1 % line, and the legend sits above them.
    let (x0, x1) = lo_hi(&xs, f64::INFINITY);
    let x1 = x1 * 100.0;
    let (y0, y1) = lo_hi(&ys, 0.01);
    {
        root.fill(&WHITE).map_err(de)?;
        let panels = root.split_evenly((1, alphas.len()));
        for (area, &alpha) in panels.iter().zip(alphas) {
            let mut chart = ChartBuilder::on(area)
                .caption(format!("α = {alpha}, N = {}", be::N_PARTICLES), (fam, 18))
                .margin(12)
                .x_label_area_size(44)
                .y_label_area_size(64)
                .build_cartesian_2d((x0..x1).log_scale(), (y0..y1).log_scale())
                .map_err(de)?;
            chart
                .configure_mesh()
                .x_desc("CPU seconds")
                .y_desc("relative standard error")
                .label_style((fam, 13))
                .axis_desc_style((fam, 15))
                .x_label_formatter(&|v| format!("{v}"))
                .y_label_formatter(&|v| format!("{v}"))
                .light_line_style(WHITE)
                .draw()
                .map_err(de)?;
            chart
                .draw_series(LineSeries::new([(x0, 0.01), (x1, 0.01)], ShapeStyle::from(&BLACK.mix(0.35)).stroke_width(1)))
                .map_err(de)?
                .label("1 %")
                .legend(|(x, y)| PathElement::new([(x, y), (x + 18, y)], BLACK.mix(0.5)));
            for engine in [Engine::Edmd, Engine::Dsmc] {
                let c = color(engine);
                for (q, (_, qlabel)) in QUANTITIES.iter().enumerate() {
                    let sel: Vec<&Point> =
                        points.iter().filter(good).filter(|p| p.engine == engine && p.alpha == alpha && p.q == q).collect();
                    if sel.is_empty() {
                        continue;
                    }
                    let fit = fits.iter().find(|f| f.0 == engine && f.1 == alpha && f.2 == q).map(|f| f.3);
                    let text = match fit {
                        Some(f) => format!("{} {qlabel}: slope {:.2} ± {:.2}", label(engine), f.slope, f.slope_stderr),
                        None => format!("{} {qlabel}", label(engine)),
                    };
                    chart
                        .draw_series(sel.iter().map(|p| EmptyElement::at((p.cpu, rel(p))) + marker(q, (0, 0), c)))
                        .map_err(de)?
                        .label(text)
                        .legend(move |(x, y)| marker(q, (x + 9, y), c));
                    if let (Some(f), Some(v)) = (fit, sel.iter().map(|p| p.value.abs()).reduce(f64::max)) {
                        // The fitted line of the absolute error, divided by |value| at the largest run.
                        let (a, b) = sel.iter().fold((f64::INFINITY, 0.0f64), |(a, b), p| (a.min(p.cpu), b.max(p.cpu)));
                        let at = |x: f64| (x, (f.intercept + f.slope * x.ln()).exp() / v);
                        chart
                            .draw_series(LineSeries::new([at(a), at(b)], ShapeStyle::from(&c.mix(0.7)).stroke_width(1)))
                            .map_err(de)?;
                        let ext = (0..=40).map(|i| at(b * (x1 / b).powf(i as f64 / 40.0))).filter(|p| p.1 >= y0 && p.1 <= y1);
                        chart.draw_series(LineSeries::new(ext, ShapeStyle::from(&c.mix(0.25)).stroke_width(1))).map_err(de)?;
                    }
                }
            }
            chart
                .configure_series_labels()
                .position(SeriesLabelPosition::UpperRight)
                .label_font((fam, 12))
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK.mix(0.3))
                .draw()
                .map_err(de)?;
        }
        root.present().map_err(de)?;
    }
    Ok(())
}
