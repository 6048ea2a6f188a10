//! `{{decomposition alpha=…}}`: each gap between MD and theory in B_ij(0) split, by eq. `defB`
//! (B_ij(0) = ⟨b_i b_j|χ⟩ + C_ij, for MD and theory alike), into its one-particle part (the
//! moment: the Jenkins–Richman distribution) and its correlation part (C_ij: the closure
//! `aprox2` and the JR collision integrals T_ij). The parts add up to the gap exactly.

use super::{number_list, tmpl};
use crate::quantity::CORRELATION_PARTS;
use crate::report::compare::{Pairing, same};
use crate::report::directive::Directive;
use crate::report::html::block;
use crate::report::markdown::inline_markup;
use crate::report::math::inline as tex;
use crate::report::numbers::{repr, span};
use crate::report::render::{Ctx, FigureInputs};
use crate::report::spans::{key_span, z_span};
use crate::report::{ReportError, names};
use crate::table::ReducedRow;
use maud::{Markup, html};

/// MD − theory of one quantity at one α, tagged (kind `mdth`) so that the checker recomputes it.
fn gap_cells(fig: &FigureInputs, route: &str, md: &ReducedRow, th: f64) -> Markup {
    let p = Pairing {
        source: md.source.clone(),
        quantity: md.quantity.clone(),
        th_quantity: md.quantity.clone(),
        route: route.into(),
        alpha: Some(md.alpha),
        s_range: None,
    };
    let attrs = vec![
        ("table", fig.reduced_path.display().to_string()),
        ("thtable", fig.theory_path.display().to_string()),
        ("src", md.source.clone()),
        ("q", md.quantity.clone()),
        ("tq", md.quantity.clone()),
        ("route", route.to_string()),
        ("alpha", repr(md.alpha)),
    ];
    let z = (md.value - th) / md.stderr.unwrap_or(f64::NAN);
    html! { td { (span("mdth", &attrs, md.value - th, 4)) } td { (z_span(fig, &p, md.alpha, None, z)) } }
}

/// The first figure whose tables hold MD `q` and theory `route` `q` at `alpha`.
fn find<'c>(ctx: &'c Ctx, q: &str, route: &str, alpha: f64) -> Option<(&'c FigureInputs, &'c ReducedRow, f64)> {
    ctx.figs.iter().find_map(|f| {
        let md =
            f.reduced.as_ref()?.iter().find(|r| r.source == "md" && r.quantity == q && r.s.is_none() && same(r.alpha, alpha))?;
        let th =
            f.theory.as_ref()?.iter().find(|r| r.route == route && r.quantity == q && r.s.is_none() && same(r.alpha, alpha))?;
        md.stderr.filter(|e| *e > 0.0)?;
        Some((f, md, th.value))
    })
}

pub(super) fn decomposition(ctx: &mut Ctx, d: &Directive) -> Result<String, ReportError> {
    d.only(0..=0, &["alpha", "route"]).map_err(tmpl)?;
    let route = d.opts.get("route").cloned().unwrap_or_else(|| "paper".into());
    let alphas = number_list(d, "alpha")?.ok_or_else(|| tmpl(format!("{}: decomposition needs alpha=a,b,…", d.at())))?;
    if !ctx.missing.is_empty() {
        return Ok(block(html! { div.missing { "No decomposition: inputs are missing." } }));
    }
    let mut rows = Vec::new();
    for (c, b, m) in CORRELATION_PARTS {
        for &a in &alphas {
            let (Some(fb), Some(fm), Some(fc)) = (find(ctx, b, &route, a), find(ctx, m, &route, a), find(ctx, c, &route, a))
            else {
                return Err(tmpl(format!(
                    "{}: no MD and `{route}` rows of {b}, {m} and {c} at α = {a} in the figures' tables",
                    d.at()
                )));
            };
            rows.push(html! {
                tr {
                    th.l { (names::quantity_html(b)) } td.l { (key_span("alpha", a, 2)) }
                    (gap_cells(fb.0, &route, fb.1, fb.2)) (gap_cells(fm.0, &route, fm.1, fm.2)) (gap_cells(fc.0, &route, fc.1, fc.2))
                }
            });
        }
    }
    let caption = format!(
        "Each gap $\\mathrm{{MD}} - \\mathrm{{theory}}$ (route `{route}`) in $B_{{ij}}(0)$, split by eq. `defB` into the one-particle part \
         $\\langle b_i b_j \\rangle$ (MD against Jenkins–Richman) and the correlation part \
         $C_{{ij}} = B_{{ij}}(0) - \\langle b_i b_j \\rangle$ (MD, jackknifed as a difference, against the theory's $C_{{ij}}$ \
         of eq. `cij`). The two parts add up to the gap. $z = \\mathrm{{gap}} / \\mathrm{{stderr}}(\\mathrm{{MD}})$."
    );
    Ok(block(html! {
        table.data.decomposition id="decomposition" {
            caption { (inline_markup(&caption)) }
            thead {
                tr {
                    th.l { (tex("B_{ij}(0)")) } th.l { (tex(r"\alpha")) } th { "gap in " (tex("B_{ij}(0)")) } th { (tex("z")) }
                    th { "one-particle part" } th { (tex("z")) } th { "correlation part" } th { (tex("z")) }
                }
            }
            tbody { @for r in &rows { (r) } }
        }
    }))
}

#[cfg(test)]
mod tests {
    #[test]
    fn every_b_has_its_moment_and_correlation_part() {
        for (c, b, m) in super::CORRELATION_PARTS {
            assert_eq!(&c[1..], &b[1..3], "{c} belongs to {b}");
            assert!(theory::Quantity::from_name(c).is_some() && theory::Quantity::from_name(m).is_some());
        }
    }
}
