//! `{{decomposition alpha=…}}`: each gap between MD and theory in B_ij(0) split, by eq. `defB`
//! (B_ij(0) = ⟨b_i b_j|χ⟩ + C_ij, for MD and theory alike), into its one-particle part (the
//! moment: the Jenkins–Richman distribution) and its correlation part (C_ij: the closure
//! `aprox2` and the JR collision integrals T_ij). The parts add up to the gap exactly.

use super::compare::{Pairing, same};
use super::directive::Directive;
use super::html::{block, text};
use super::numbers::{repr, span};
use super::render::{Ctx, FigureInputs, z_span};
use super::{ReportError, names};
use crate::quantity::CORRELATION_PARTS;
use crate::table::ReducedRow;

/// MD − theory of one quantity at one α, tagged (kind `mdth`) so that the checker recomputes it.
fn gap_cells(fig: &FigureInputs, route: &str, md: &ReducedRow, th: f64) -> String {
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
    format!("<td>{}</td><td>{}</td>", span("mdth", &attrs, md.value - th, 4), z_span(fig, &p, md.alpha, None, z))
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

pub(super) fn decomposition_directive(ctx: &mut Ctx, d: &Directive) -> Result<String, ReportError> {
    d.only(0..=0, &["alpha", "route"]).map_err(super::render::tmpl)?;
    let route = d.opts.get("route").cloned().unwrap_or_else(|| "paper".into());
    let alphas: Vec<f64> = d
        .opts
        .get("alpha")
        .ok_or_else(|| super::render::tmpl(format!("{}: decomposition needs alpha=a,b,…", d.at())))?
        .split(',')
        .map(|x| x.parse::<f64>().map_err(|_| super::render::tmpl(format!("{}: alpha must be a list of numbers", d.at()))))
        .collect::<Result<_, _>>()?;
    if !ctx.missing.is_empty() {
        return Ok(block("<div class=\"missing\">No decomposition: inputs are missing.</div>"));
    }
    let mut rows = String::new();
    for (c, b, m) in CORRELATION_PARTS {
        for &a in &alphas {
            let (Some(fb), Some(fm), Some(fc)) = (find(ctx, b, &route, a), find(ctx, m, &route, a), find(ctx, c, &route, a))
            else {
                return Err(super::render::tmpl(format!(
                    "{}: no MD and `{route}` rows of {b}, {m} and {c} at α = {a} in the figures' tables",
                    d.at()
                )));
            };
            rows += &format!(
                "<tr><th class=\"l\">{}</th><td class=\"l\">{}</td>{}{}{}</tr>",
                names::quantity_html(b),
                super::render::key_span("alpha", a, 2),
                gap_cells(fb.0, &route, fb.1, fb.2),
                gap_cells(fm.0, &route, fm.1, fm.2),
                gap_cells(fc.0, &route, fc.1, fc.2)
            );
        }
    }
    Ok(block(&format!(
        "<table class=\"data decomposition\" id=\"decomposition\"><caption>Each gap MD − theory (route <code>{}</code>) in \
        B_ij(0), \
         split by eq. defB into the one-particle part ⟨b_i b_j⟩ (MD against Jenkins–Richman) and the correlation part C_ij = \
         B_ij(0) − ⟨b_i b_j⟩ (MD, jackknifed as a difference, against the theory's C_ij of eq. cij). The two parts add up to the \
         gap. z = gap / stderr(MD).</caption><thead><tr><th class=\"l\">B_ij(0)</th><th class=\"l\">α</th><th>gap in \
         B_ij(0)</th><th>z</th>\
         <th>one-particle part</th><th>z</th><th>correlation part</th><th>z</th></tr></thead><tbody>{rows}</tbody></table>",
        text(&route)
    )))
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
