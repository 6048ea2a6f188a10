//! The inline numbers of the prose: `{{value q src alpha}}`, `{{reldiff q a b alpha}}` and
//! `{{z q route alpha}}`, each a checked span read from the figures' tables.

use super::tmpl;
use crate::report::ReportError;
use crate::report::compare::{self, Pairing, same};
use crate::report::directive::Directive;
use crate::report::numbers::decimals_for_stderr;
use crate::report::render::{Ctx, FigureInputs};
use crate::report::spans::{RelAt, ThAt, md_span, reldiff_span, th_span, z_span};
use crate::table::ReducedRow;
use maud::html;

/// A row found by [`lookup`]: its figure, s, value, stderr, and whether it is a reduced (MD) row.
type Found<'c> = (&'c FigureInputs, Option<f64>, f64, Option<f64>, bool);

/// The table rows holding `quantity` of `src` (`md` etc. from reduced tables, else a theory route).
fn lookup<'c>(
    ctx: &'c Ctx,
    d: &Directive,
    q: &str,
    src: &str,
    alpha: f64,
    s: Option<f64>,
) -> Result<Option<Found<'c>>, ReportError> {
    let from = d.opts.get("from");
    for fig in ctx.figs.iter().filter(|f| from.is_none_or(|n| &f.name == n)) {
        let near = |rs: Option<f64>| match (s, rs) {
            (None, None) => Some(0.0),
            (Some(t), Some(x)) => Some((t - x).abs()),
            _ => None,
        };
        let tol = s.map(|t| 0.05f64.max(0.05 * t.abs())).unwrap_or(0.0);
        if let Some(red) = &fig.reduced {
            let best = red
                .iter()
                .filter(|r| r.source == src && r.quantity == q && same(r.alpha, alpha))
                .filter_map(|r| near(r.s).filter(|&dist| dist <= tol).map(|dist| (dist, r)))
                .min_by(|a, b| a.0.partial_cmp(&b.0).expect("finite"));
            if let Some((_, r)) = best {
                return Ok(Some((fig, r.s, r.value, r.stderr, true)));
            }
        }
        if let Some(th) = &fig.theory {
            let best = th
                .iter()
                .filter(|r| r.route == src && r.quantity == q && same(r.alpha, alpha))
                .filter_map(|r| near(r.s).filter(|&dist| dist <= tol).map(|dist| (dist, r)))
                .min_by(|a, b| a.0.partial_cmp(&b.0).expect("finite"));
            if let Some((_, r)) = best {
                return Ok(Some((fig, r.s, r.value, None, false)));
            }
        }
    }
    Ok(None)
}

fn not_found(ctx: &mut Ctx, d: &Directive) -> Result<String, ReportError> {
    if ctx.missing.is_empty() {
        // With every table present, a reference to a row that does not exist is a template error.
        Err(tmpl(format!("{}: no table row matches (check quantity, source/route, alpha, s, from=)", d.at())))
    } else {
        // without the braces: a draft page must not look like it has unrendered placeholders
        let at = d.at().replace("{{", "").replace("}}", "");
        Ok(html! { span.missing { "[" (at) " — input missing]" } }.into_string())
    }
}

pub(super) fn value(ctx: &mut Ctx, d: &Directive) -> Result<String, ReportError> {
    d.only(3..=3, &["s", "from", "field", "dp"]).map_err(tmpl)?;
    let (q, src, alpha) =
        (d.arg(0, "quantity").map_err(tmpl)?, d.arg(1, "source or route").map_err(tmpl)?, d.f64_arg(2, "alpha").map_err(tmpl)?);
    let s = d.opt_f64("s").map_err(tmpl)?;
    let field = d.opts.get("field").map(String::as_str).unwrap_or("value");
    if !["value", "stderr", "pm"].contains(&field) {
        return Err(tmpl(format!("{}: field must be value, stderr or pm", d.at())));
    }
    let Some((fig, rs, v, e, is_md)) = lookup(ctx, d, q, src, alpha, s)? else { return not_found(ctx, d) };
    let dp = match d.opts.get("dp") {
        Some(x) => x.parse().map_err(|_| tmpl(format!("{}: dp must be a small integer", d.at())))?,
        None if is_md => decimals_for_stderr(e.unwrap_or(0.0)),
        None => 4,
    };
    if is_md {
        let r = ReducedRow { source: src.into(), alpha, quantity: q.into(), s: rs, value: v, stderr: e, n_traj: 0 };
        let r = fig
            .reduced
            .as_ref()
            .and_then(|red| {
                red.iter().find(|x| x.source == r.source && x.quantity == r.quantity && same(x.alpha, alpha) && x.s == rs)
            })
            .cloned()
            .unwrap_or(r);
        let (value, stderr) = (md_span(&fig.reduced_path, &r, "value", dp), md_span(&fig.reduced_path, &r, "stderr", dp));
        Ok(match field {
            "stderr" => stderr,
            "pm" => html! { (value) " ± " (stderr) },
            _ => value,
        }
        .into_string())
    } else {
        let alpha_row = fig
            .theory
            .as_ref()
            .and_then(|t| t.iter().find(|r| r.route == src && r.quantity == q && same(r.alpha, alpha)).map(|r| r.alpha))
            .unwrap_or(alpha);
        Ok(th_span(&fig.theory_path, ThAt { route: src, q, alpha: alpha_row, s: rs }, true, v, dp).into_string())
    }
}

pub(super) fn reldiff(ctx: &mut Ctx, d: &Directive) -> Result<String, ReportError> {
    d.only(4..=4, &["s", "from", "dp"]).map_err(tmpl)?;
    let (q, a, b, alpha) = (
        d.arg(0, "quantity").map_err(tmpl)?,
        d.arg(1, "route").map_err(tmpl)?,
        d.arg(2, "reference route").map_err(tmpl)?,
        d.f64_arg(3, "alpha").map_err(tmpl)?,
    );
    let s = d.opt_f64("s").map_err(tmpl)?;
    let dp: usize = d.opts.get("dp").map(|x| x.parse().unwrap_or(1)).unwrap_or(1);
    let (Some((fa, sa, va, _, false)), Some((fb, sb, vb, _, false))) =
        (lookup(ctx, d, q, a, alpha, s)?, lookup(ctx, d, q, b, alpha, s)?)
    else {
        return not_found(ctx, d);
    };
    let rel = 100.0 * (va / vb - 1.0);
    let at = RelAt { table: &fa.theory_path, reftable: &fb.theory_path, q, src: a, reference: b, alpha, s: sa.zip(sb) };
    let sp = reldiff_span(at, rel, dp);
    Ok(html! { @if rel > 0.0 { "+" } (sp) " %" }.into_string())
}

pub(super) fn z(ctx: &mut Ctx, d: &Directive) -> Result<String, ReportError> {
    d.only(3..=3, &["tq", "from", "s", "src"]).map_err(tmpl)?;
    let (q, route, alpha) =
        (d.arg(0, "quantity").map_err(tmpl)?, d.arg(1, "route").map_err(tmpl)?, d.f64_arg(2, "alpha").map_err(tmpl)?);
    let tq = d.opts.get("tq").cloned().unwrap_or_else(|| q.to_string());
    let src = d.opts.get("src").cloned().unwrap_or_else(|| "md".into());
    let s = d.opt_f64("s").map_err(tmpl)?;
    let Some((fig, rs, _, _, true)) = lookup(ctx, d, q, &src, alpha, s)? else { return not_found(ctx, d) };
    let (Some(red), Some(th)) = (&fig.reduced, &fig.theory) else { return not_found(ctx, d) };
    let p = Pairing {
        source: src.clone(),
        quantity: q.into(),
        th_quantity: tq,
        route: route.into(),
        alpha: Some(alpha),
        s_range: None,
    };
    let c = compare::compare(red, th, &p);
    match c.points.iter().find(|pt| pt.s == rs).and_then(|pt| pt.z.map(|z| (pt, z))) {
        Some((pt, z)) => Ok(z_span(fig, &p, pt.alpha, pt.s, z).into_string()),
        None => not_found(ctx, d),
    }
}
