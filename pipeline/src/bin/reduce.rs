//! `reduce`: the measured tables `source,alpha,quantity,s,value,stderr,n_traj`
//! of the figures, from the cached trajectories.
//!
//!     reduce --profile quick                   # every figure with a [reduced] table
//!     reduce --profile paper --figures fig5 --out data/reduced
//!
//! All tables are computed before any is written; a missing trajectory is
//! an error unless --allow-partial.

use anyhow::{Context, Result};
use clap::Parser;
use pipeline::cli::{Selection, init_threads};
use pipeline::config::{Figures, TimeAxis};
use pipeline::reduce::{self, JobReduction};
use pipeline::simulate;
use pipeline::table;
use serde::Serialize;
use std::collections::BTreeMap;
use std::path::PathBuf;

#[derive(Parser, Debug)]
#[command(about = "Reduce cached trajectories to the figures' tables, with jackknife errors")]
struct Args {
    #[command(flatten)]
    sel: Selection,
    /// Output directory of the tables.
    #[arg(long, default_value = "data/reduced")]
    out: PathBuf,
    /// Reduce whatever trajectories exist instead of failing on missing ones.
    #[arg(long)]
    allow_partial: bool,
    #[arg(long)]
    threads: Option<usize>,
}

#[derive(Serialize)]
struct Meta<'a> {
    table: &'a str,
    figure: &'a str,
    profile: &'a str,
    time_axis: &'a str,
    jobs: Vec<&'a JobReduction>,
}

fn main() -> std::process::ExitCode {
    pipeline::cli::run_main(run)
}

fn run() -> Result<()> {
    host::sigpipe::restore_default();
    let args = Args::parse();
    init_threads(args.threads)?;
    let figs = Figures::load(&args.sel.figures_dir)?;
    let sel = args.sel.figure_names();
    let chosen: Vec<_> = figs.select(&sel)?.into_iter().filter(|f| f.reduced.is_some()).collect();

    // Each (run key, threshold) is reduced once, however many figures use it.
    let mut cache: BTreeMap<(String, u64), JobReduction> = BTreeMap::new();
    let mut outputs = Vec::new();
    for fig in &chosen {
        let spec = fig.reduced.as_ref().expect("filtered");
        let mut rows = Vec::new();
        let mut replicates = Vec::new();
        let mut used = Vec::new();
        for run_name in &fig.runs {
            let run = figs.runs.resolve(run_name, args.sel.profile)?;
            for &alpha in &run.alpha {
                if spec.alpha.as_ref().is_some_and(|a| !a.contains(&alpha)) {
                    continue;
                }
                let mut job = simulate::job_for(&run, alpha, &args.sel.data)?;
                let k = (job.key.0.clone(), spec.homogeneity_threshold.to_bits());
                if !cache.contains_key(&k) {
                    simulate::resolve_start(&mut job)?;
                    let r = reduce::reduce_job(&job, &run, spec.homogeneity_threshold, args.allow_partial)?;
                    report(&r);
                    cache.insert(k.clone(), r);
                }
                let r = &cache[&k];
                rows.extend(reduce::rows_for(spec, r));
                replicates.extend(reduce::replicate_rows_for(spec, r));
                used.push(k);
            }
        }
        outputs.push((fig, spec, rows, replicates, used));
    }
    // every figure's table, replicates and metadata land together or not at all (a full disk
    // leaves the previous set whole)
    let mut set = pipeline::atomic::FileSet::new();
    let mut lines = Vec::new();
    let mut stale = Vec::new();
    for (fig, spec, rows, replicates, used) in &outputs {
        let stem = args.out.join(&spec.name);
        let replicates_file =
            if replicates.is_empty() { None } else { Some(table::stage_replicates(&mut set, replicates, &stem)?) };
        let [csv, pq] = table::stage_reduced(&mut set, rows, &stem)?;
        let meta = Meta {
            table: &spec.name,
            figure: &fig.name,
            profile: args.sel.profile.name(),
            time_axis: match spec.time_axis {
                TimeAxis::Boltzmann => "boltzmann: s = t v_s n sigma (measured v_s)",
                TimeAxis::Enskog => "enskog: s = chi t v_s n sigma (collision-counted)",
            },
            jobs: used.iter().map(|k| &cache[k]).collect(),
        };
        let text = toml::to_string(&meta).context("serialising the reduce metadata")?;
        let meta_path = stem.with_extension("meta.toml");
        set.add(&meta_path, text.as_bytes()).with_context(|| format!("writing {}", meta_path.display()))?;
        match replicates_file {
            Some(p) => lines.push(format!("reduce: {}: {} jackknife replicates -> {}", fig.name, replicates.len(), p.display())),
            None => stale.push(table::replicates_path(&stem)),
        }
        lines.push(format!("reduce: {}: {} rows -> {}, {}", fig.name, rows.len(), csv.display(), pq.display()));
    }
    table::commit(set, &args.out)?;
    for p in stale.iter().filter(|p| p.is_file()) {
        // an earlier run's replicates would not belong to the new table
        std::fs::remove_file(p).with_context(|| format!("removing {}", p.display()))?;
    }
    for l in lines {
        eprintln!("{l}");
    }
    // each run key once, whatever the homogeneity thresholds it was reduced with
    let by_key: BTreeMap<&str, (f64, usize)> =
        cache.values().map(|r| (r.key.as_str(), (r.transient.z, r.used as usize))).collect();
    let drifts: Vec<(f64, usize)> = by_key.into_values().collect();
    match reduce::drift_summary(&drifts) {
        Err(e) => eprintln!("reduce: no drift summary over the jobs: {e}"),
        Ok(d) => eprintln!(
            "reduce: window drift over {} jobs: mean z = {:+.2} (+- {:.2} if stationary), {} of them negative; chi2 = {:.1} on {} \
             (p = {:.2})",
            d.jobs,
            d.mean_z,
            1.0 / (d.jobs as f64).sqrt(),
            d.negative,
            d.significance.chi2,
            d.jobs,
            d.significance.p_value
        ),
    }
    Ok(())
}

fn report(r: &JobReduction) {
    let t = &r.transient;
    let one = |n: &str| r.one_time.iter().find(|x| x.0 == n).map(|x| (x.1, x.2)).unwrap_or((f64::NAN, f64::NAN));
    let (ts, ets) = one("T_s");
    // a snapshot run's B22_0 is the `measured` route's, not the short window's
    let (b22, eb22, which) = match r.measured.iter().find(|x| x.0 == "B22_0") {
        Some(m) => (m.1, m.2, " (measured route)"),
        None => {
            let (v, e) = one("B22_0");
            (v, e, "")
        }
    };
    eprintln!(
        "reduce: {} alpha {:.4}: {} of {} trajectories used ({} unstable, {} failed, {} missing); T_s = {:.6} +- {:.1e}, \
        B22_0{which} = {:.4} +- {:.4}",
        r.run,
        r.alpha,
        r.used,
        r.planned,
        r.unstable.len(),
        r.failed,
        r.planned - r.present - r.failed,
        ts,
        ets,
        b22,
        eb22
    );
    if r.unverified > 0 {
        eprintln!(
            "        warning: {} of {} trajectories were written before trajectory files carried a checksum: read, not verified \
             (delete the run's directory and rerun simulate to have them verified)",
            r.unverified, r.present
        );
    }
    let m = |n: &str| r.measured.iter().find(|x| x.0 == n).map(|x| (x.1, x.2));
    if let (Some(a), Some(ai), Some(rxy), Some(ryy), Some(t13)) =
        (m("a_s"), m("a_s_imposed"), m("grad_residual_xy"), m("grad_residual_yy"), m("T13_over_identity"))
    {
        eprintln!(
            "        measured steady state: a_s (energy balance) = {:.5} +- {:.1e} against a/(n v_s) = {:.5} +- {:.1e}; \
             Grad balances xy {:+.3} +- {:.1e}, yy {:+.3} +- {:.1e}; T_13 / (a_s P_yy / 2) = {:.4} +- {:.1e}",
            a.0, a.1, ai.0, ai.1, rxy.0, rxy.1, ryy.0, ryy.1, t13.0, t13.1
        );
    }
    eprintln!(
        "        transient {:.1}/lambda_2 = {:.2} s: start mismatch {:+.2e} -> expected residual {:+.1e}; window drift (T_1st - \
        T_2nd)/T = {:+.2e} +- {:.1e} (z = {:+.2}) {}",
        t.transient_relaxation_times,
        t.transient_s,
        t.start_mismatch,
        t.expected_residual,
        t.relative_drift,
        t.stderr,
        t.z,
        if t.ok { "ok" } else { "NOT STATIONARY: lengthen transient_relaxation_times" }
    );
    let m = r.median_over_ideal;
    eprintln!(
        "        homogeneity: ensemble medians / ideal gas: density_x {:.2}, density_y {:.2}, velocity_profile {:.2}",
        m[0], m[1], m[2]
    );
    for u in &r.unstable {
        eprintln!(
            "        excluded trajectory {}: {} window mean = {:.1} x the ensemble median (threshold {})",
            u.index, u.mode, u.ratio, r.homogeneity_threshold
        );
    }
}
