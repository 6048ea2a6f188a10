//! `{{routes Q A B [from=] [alpha=] [s=1,2,5]}}`: two theory routes side by side, their relative
//! difference, and the MD with its z-score under each route where MD exists.

use super::table::S_TARGETS;
use super::{number_list, tmpl};
use crate::report::compare::{self, Pairing, same};
use crate::report::directive::Directive;
use crate::report::html::block;
use crate::report::math::inline as tex;
use crate::report::numbers::fixed;
use crate::report::render::{Ctx, FigureInputs};
use crate::report::spans::{RelAt, ThAt, key_span, md_cells, reldiff_span, th_span, z_cell, z_span};
use crate::report::{ReportError, names};
use crate::table::{ReducedRow, TheoryRow};
use maud::{Markup, html};

/// One row: the key, both routes' values, their relative difference, and the MD against each.
fn row(
    fig: &FigureInputs,
    theory: &[TheoryRow],
    (a, b, q): (&str, &str, &str),
    alpha: f64,
    s: Option<f64>,
    md: Option<&ReducedRow>,
) -> Option<Markup> {
    let va = compare::curve(theory, a, q, alpha)?.at(s)?;
    let vb = compare::curve(theory, b, q, alpha)?.at(s)?;
    let at = RelAt { table: &fig.theory_path, reftable: &fig.theory_path, q, src: a, reference: b, alpha, s: s.map(|s| (s, s)) };
    let z_under = |m: &ReducedRow, route: &str, th: f64| {
        let p = Pairing {
            source: m.source.clone(),
            quantity: q.to_string(),
            th_quantity: q.to_string(),
            route: route.to_string(),
            alpha: Some(alpha),
            s_range: None,
        };
        let z = compare::z(m.value, th, m.stderr);
        z_cell(z.map(|z| z_span(fig, &p, alpha, s, z)), z)
    };
    Some(html! {
        tr {
            td.l { @match s { Some(s) => (key_span("s", s, 2)), None => (key_span("alpha", alpha, 2)) } }
            td { (th_span(&fig.theory_path, ThAt { route: a, q, alpha, s }, true, va, 4)) }
            td { (th_span(&fig.theory_path, ThAt { route: b, q, alpha, s }, true, vb, 4)) }
            td { (reldiff_span(at, 100.0 * (va / vb - 1.0), 1)) }
            @match md {
                Some(m) => { (md_cells(fig, m)) (z_under(m, a, va)) (z_under(m, b, vb)) },
                None => { td { "—" } td { "—" } td { "—" } }
            }
        }
    })
}

pub(super) fn routes(ctx: &mut Ctx, d: &Directive) -> Result<String, ReportError> {
    d.only(3..=3, &["from", "alpha", "s"]).map_err(tmpl)?;
    let (q, a, b) = (
        d.arg(0, "quantity").map_err(tmpl)?.to_string(),
        d.arg(1, "route").map_err(tmpl)?.to_string(),
        d.arg(2, "reference route").map_err(tmpl)?.to_string(),
    );
    let alpha = d.opt_f64("alpha").map_err(tmpl)?;
    let s_list = number_list(d, "s")?;
    let from = d.opts.get("from").cloned();
    let fig = ctx
        .figs
        .iter()
        .find(|f| {
            from.as_ref().is_none_or(|n| &f.name == n)
                && f.config.theory.as_ref().is_some_and(|t| t.quantities.iter().any(|x| x.name() == q))
        })
        .ok_or_else(|| tmpl(format!("{}: no figure config tabulates theory quantity {q}", d.at())))?;
    let Some(theory) = fig.theory.as_deref() else {
        let m = format!("{} (or .csv): theory table of {} — run `make figures`", fig.theory_path.display(), fig.name);
        return Ok(block(ctx.miss(m)));
    };
    let reduced = fig.reduced.as_deref().unwrap_or(&[]);
    let names3 = (a.as_str(), b.as_str(), q.as_str());
    let two_time = theory.iter().any(|r| r.quantity == q && r.s.is_some());
    let mut rows: Vec<Markup> = Vec::new();
    if two_time {
        let alpha = alpha.ok_or_else(|| tmpl(format!("{}: {q} is two-time; give alpha=", d.at())))?;
        let grid: Vec<f64> = compare::curve(theory, &b, &q, alpha).map(|c| c.s).unwrap_or_default();
        for t in s_list.unwrap_or_else(|| S_TARGETS.to_vec()) {
            // snap to the theory grid: the comparison is between tabulated numbers
            if let Some(&g) = grid.iter().min_by(|x, y| (*x - t).abs().partial_cmp(&(*y - t).abs()).expect("finite")) {
                rows.extend(row(fig, theory, names3, alpha, Some(g), None));
            }
        }
    } else {
        let mut alphas: Vec<f64> = reduced.iter().filter(|r| r.quantity == q && r.s.is_none()).map(|r| r.alpha).collect();
        if alphas.is_empty() {
            // no MD yet: the alphas the runs of this figure would simulate
            for run in &fig.config.runs {
                if let Ok(rd) = ctx.config.runs.resolve(run, ctx.opts.profile) {
                    alphas.extend(rd.alpha);
                }
            }
        }
        alphas.sort_by(|x, y| x.partial_cmp(y).expect("finite"));
        alphas.dedup_by(|x, y| same(*x, *y));
        for al in alphas.into_iter().filter(|x| alpha.is_none_or(|a| same(a, *x))) {
            let md = reduced.iter().find(|r| r.quantity == q && r.s.is_none() && r.source == "md" && same(r.alpha, al));
            rows.extend(row(fig, theory, names3, al, None, md));
        }
    }
    let ratio = format!(r"\Delta = \mathrm{{{a}}}/\mathrm{{{b}}} - 1");
    Ok(block(html! {
        table.data {
            caption {
                (names::quantity_html(&q)) " by route " code { (a) } " against " code { (b) }
                @if let Some(x) = alpha { " at " (tex(&format!(r"\alpha = {}", fixed(x, 2)))) }
                ", from " code { (fig.theory_path.display()) } "; " (tex(&ratio)) ". "
                (tex(r"z = (\mathrm{MD} - \mathrm{theory})/\mathrm{stderr}")) " under each route."
            }
            thead {
                tr {
                    th.l { (tex(if two_time { "s" } else { r"\alpha" })) }
                    th { (a) } th { (b) } th { (tex(r"\Delta")) " (%)" } th { "MD" } th { (tex("z")) " (" (a) ")" } th { (tex("z")) " (" (b) ")" }
                }
            }
            tbody { @for r in &rows { (r) } }
        }
    }))
}
