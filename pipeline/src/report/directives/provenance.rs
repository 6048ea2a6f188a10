//! `{{provenance}}`: the commit, profile, engines and machine; the blake3 of every figure config
//! and input table; and every run with its seeds, key and cache state.

use super::tmpl;
use crate::report::directive::Directive;
use crate::report::html::block;
use crate::report::math::inline as tex;
use crate::report::numbers::fixed;
use crate::report::render::Ctx;
use crate::report::{ReportError, provenance};
use maud::{Markup, html};
use std::path::Path;

/// "EDMD v2, DSMC v2": the versions in every run key of the report.
pub(super) fn engine_versions() -> String {
    format!("EDMD v{}, DSMC v{}", sim::EDMD_VERSION, sim::DSMC_VERSION)
}

/// A file and its blake3 (tagged for the checker), or "missing".
fn hash_row(p: &Path, hash: Option<String>) -> Markup {
    html! {
        tr {
            td.l { code { (p.display()) } }
            @match hash {
                Some(h) => td.l.hash { span data-kind="blake3" data-file=(p.display()) { (h) } },
                None => td.l { "missing" },
            }
        }
    }
}

/// The commit and whether the working tree differs from it.
fn git_state(repo: &Path) -> Markup {
    match provenance::git(repo) {
        Some(g) => html! {
            code { (g.commit) } ", "
            @if g.dirty.is_empty() {
                "clean working tree"
            } @else {
                strong { "dirty" } ": " (g.dirty.len()) " path(s) differ from the commit ("
                @for (k, p) in g.dirty.iter().take(12).enumerate() { @if k > 0 { ", " } code { (p) } }
                @if g.dirty.len() > 12 { ", …" }
                ")"
            }
        },
        None => html! { "not a git checkout (or git unavailable): the commit is unknown" },
    }
}

/// One row per run and α: seeds, the run key and whether the cache holds it.
fn run_rows(ctx: &Ctx) -> Result<Vec<Markup>, ReportError> {
    let opts = ctx.opts;
    let mut names: Vec<String> = ctx.figs.iter().flat_map(|f| f.config.runs.clone()).collect();
    names.sort();
    names.dedup();
    let cached = |job: &crate::simulate::Job| match crate::cache::read_manifest(&job.dir).ok() {
        Some(m) if m.engine_version == m.spec.engine.version() => "cached".to_string(),
        Some(m) => format!("cached, engine v{} ≠ v{}", m.engine_version, m.spec.engine.version()),
        None => "not in cache".to_string(),
    };
    let row = |name: &str, alpha: f64, n: usize, trajectories: u64, base_seed: u64, key: &str, cached: &str| {
        html! {
            tr {
                td.l { code { (name) } }
                td { (fixed(alpha, 2)) } td { (n) } td { (trajectories) } td { (base_seed) }
                td { (crate::cache::trajectory_seed(base_seed, alpha, 0)) }
                td.l.hash { (key) } td.l { (cached) }
            }
        }
    };
    let mut rows = Vec::new();
    for name in &names {
        let run = ctx.config.runs.resolve(name, opts.profile).map_err(|e| ReportError::Input(e.to_string()))?;
        for &alpha in &run.alpha {
            match crate::simulate::job_for(&run, alpha, &opts.data) {
                Ok(job) => {
                    rows.push(row(name, alpha, run.n_particles, job.trajectories, job.base_seed, &job.key.0, &cached(&job)));
                    // a measured start's pre-run is a run of its own, with seeds of its own
                    if let crate::simulate::JobStart::Measured { prerun, .. } = &job.start {
                        let label = format!("{name} (pre-run)");
                        rows.push(row(
                            &label,
                            alpha,
                            run.n_particles,
                            prerun.trajectories,
                            prerun.base_seed,
                            &prerun.key.0,
                            &cached(prerun),
                        ));
                    }
                }
                Err(e) => rows.push(row(
                    name,
                    alpha,
                    run.n_particles,
                    run.trajectories as u64,
                    run.base_seed,
                    &format!("(no key: {e})"),
                    "",
                )),
            }
        }
    }
    Ok(rows)
}

pub(super) fn provenance(ctx: &mut Ctx, d: &Directive) -> Result<String, ReportError> {
    d.only(0..=0, &[]).map_err(tmpl)?;
    let opts = ctx.opts;
    let m = provenance::machine();
    let configs = provenance::config_hashes(&opts.figures_dir)
        .map_err(|e| ReportError::Io { path: opts.figures_dir.clone(), source: e })?;
    let inputs: Vec<(&Path, Option<String>)> = ctx
        .figs
        .iter()
        .flat_map(|f| [f.theory_path.as_path(), f.reduced_path.as_path()])
        .map(|p| (p, std::fs::read(p).ok().map(|b| blake3::hash(&b).to_hex().to_string())))
        .collect();
    let runs = run_rows(ctx)?;
    Ok(block(html! {
        div.provenance {
            table.meta {
                tbody {
                    tr { th.l { "commit" } td.l { (git_state(&opts.repo)) } }
                    tr { th.l { "statistics profile" } td.l { code { (opts.profile.name()) } } }
                    tr { th.l { "engine versions" } td.l { (engine_versions()) } }
                    tr {
                        th.l { "machine" }
                        td.l {
                            (m.nproc) " logical CPUs, " (m.cpu)
                            @if let Some(g) = m.mem_gib { ", " (fixed(g, 1)) " GiB memory" }
                            ", " (m.os)
                        }
                    }
                    tr { th.l { "report built by" } td.l { code { "paper" } " of pipeline " (env!("CARGO_PKG_VERSION")) } }
                }
            }
            table.meta {
                caption { "blake3 of each figure config." }
                thead { tr { th.l { "config" } th.l { "blake3" } } }
                tbody { @for (p, h) in &configs { (hash_row(p, Some(h.clone()))) } }
            }
            table.meta {
                caption {
                    "Simulation runs of profile " code { (opts.profile.name()) } " (" code { (opts.figures_dir.join("runs.toml").display()) }
                    "): trajectory " (tex("i")) " at " (tex(r"\alpha")) " has seed " code { "trajectory_seed(base_seed, alpha, i)" } " (blake3, " code { "pipeline::cache" }
                    "), independent of thread count and sharding; the run key hashes physics, numerics, seed and engine version."
                }
                thead {
                    tr {
                        th.l { "run" } th { (tex(r"\alpha")) } th { "N" } th { "traj." } th { "base seed" } th { "seed of traj. 0" }
                        th.l { "run key" } th.l { "cache" }
                    }
                }
                tbody { @for r in &runs { (r) } }
            }
            table.meta {
                caption { "blake3 of each table the numbers above were read from." }
                thead { tr { th.l { "table" } th.l { "blake3" } } }
                tbody { @for (p, h) in &inputs { (hash_row(p, h.clone())) } }
            }
        }
    }))
}
