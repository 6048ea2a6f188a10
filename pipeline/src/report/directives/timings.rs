//! `{{timings}}` (the wall time of every stage, from `data/provenance/timings.tsv`) and
//! `{{stage-time stage}}` (one stage's, inline).

use super::tmpl;
use crate::report::directive::Directive;
use crate::report::html::{block, missing_box};
use crate::report::numbers::span;
use crate::report::render::Ctx;
use crate::report::{Options, ReportError, provenance};
use maud::{Markup, html};
use std::path::PathBuf;

fn timings_path(opts: &Options) -> PathBuf {
    opts.data.join("provenance").join("timings.tsv")
}

fn missing_what(opts: &Options) -> String {
    format!("{}: stage timings — run the stages through `scripts/timed` (`make figures`)", timings_path(opts).display())
}

fn load_timings(ctx: &mut Ctx) -> Result<Option<Vec<provenance::Timing>>, ReportError> {
    let p = timings_path(ctx.opts);
    match std::fs::read_to_string(&p) {
        Ok(t) => {
            let mut all = provenance::parse_timings(&t).map_err(|e| ReportError::Input(format!("{}: {e}", p.display())))?;
            if let Some(rows) = ctx.opts.timing_rows {
                if rows > all.len() {
                    return Err(ReportError::Input(format!(
                        "{}: the page was built from {rows} timing records, the file has {}",
                        p.display(),
                        all.len()
                    )));
                }
                all.truncate(rows);
            }
            Ok(Some(all))
        }
        Err(_) => {
            ctx.miss(missing_what(ctx.opts));
            Ok(None)
        }
    }
}

/// A stage time in seconds (`scale` 1) or minutes (60), with the number of timing records the
/// page read (`rows`): the checker reads the same records, so a stage that appends its own line
/// later (`paper` itself) cannot make the page and its check disagree.
fn timing_span(opts: &Options, stage: &str, secs: f64, rows: usize, scale: u32) -> Markup {
    let mut attrs = vec![("file", timings_path(opts).display().to_string()), ("stage", stage.to_string())];
    if scale != 1 {
        attrs.push(("scale", scale.to_string()));
    }
    attrs.push(("rows", rows.to_string()));
    span("timing", &attrs, secs / f64::from(scale), if scale == 1 { 0 } else { 1 })
}

pub(super) fn timings(ctx: &mut Ctx, d: &Directive) -> Result<String, ReportError> {
    d.only(0..=0, &[]).map_err(tmpl)?;
    let Some(t) = load_timings(ctx)? else { return Ok(block(missing_box(&missing_what(ctx.opts)))) };
    let n = t.len();
    let opts = ctx.opts;
    Ok(block(html! {
        table.data.timings {
            caption {
                "Wall time of each stage (its longest successful run: the cost from scratch; runs that hit the cache are \
                 shorter), from " code { (timings_path(opts).display()) } ", measured on this machine ("
                (provenance::machine().nproc) " logical CPUs)."
            }
            thead { tr { th.l { "stage" } th { "seconds" } th { "minutes" } th.l { "status" } } }
            tbody {
                @for (t, _) in provenance::latest(&t) {
                    tr {
                        td.l { code { (t.stage) } }
                        td { (timing_span(opts, &t.stage, t.seconds, n, 1)) }
                        td { (timing_span(opts, &t.stage, t.seconds, n, 60)) }
                        td.l { @if t.exit == 0 { "ok" } @else { "failed (exit status " code { (t.exit) } ")" } }
                    }
                }
            }
        }
    }))
}

pub(super) fn stage_time(ctx: &mut Ctx, d: &Directive) -> Result<String, ReportError> {
    d.only(1..=1, &[]).map_err(tmpl)?;
    let stage = d.arg(0, "stage").map_err(tmpl)?.to_string();
    let Some(t) = load_timings(ctx)? else { return Ok(html! { span.missing { "(timings missing)" } }.into_string()) };
    Ok(match provenance::latest(&t).into_iter().find(|(x, _)| x.stage == stage) {
        Some((x, _)) => html! { (timing_span(ctx.opts, &stage, x.seconds, t.len(), 1)) " s" },
        None => html! { span.missing { "(no timing recorded for stage " code { (stage) } ")" } },
    }
    .into_string())
}
