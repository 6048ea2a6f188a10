//! `{{steady fig alpha=…}}`: the stationary USF state of the runs, theory against MD and DSMC:
//! T_s/T(0), the kinetic P_xy,s/(n T_s) and P_yy,s/(n T_s), and the collision rate per particle
//! per unit of s. MD collides χ times more often than the Boltzmann equation at the same
//! temperature (the Enskog factor), so its steady temperature is about T_s/χ² and its rate per
//! unit s about χ times DSMC's.

use super::ReportError;
use super::compare::same;
use super::directive::Directive;
use super::html::{block, text};
use super::math::inline as m;
use super::numbers::repr;
use super::numbers::{fixed, span};
use super::render::{Ctx, md_cells, tmpl};
use crate::quantity::COLLISION_RATE;
use crate::table::ReducedRow;
use crate::units::{BOLTZMANN_COLLISIONS_PER_S, enskog_chi, packing_fraction};
use theory::{Conditions, Quantity, Route};

/// (reduced quantity, theory quantity, label: LaTeX, then text).
const ROWS: [(&str, Option<&str>, (&str, &str)); 4] = [
    ("T_s", Some("T_over_T0"), ("T_s/T(0)", "")),
    ("Pxy_s", Some("Pxy_s"), ("P_{xy,s}/(n T_s)", ", kinetic")),
    ("Pyy_s", Some("Pyy_s"), ("P_{yy,s}/(n T_s)", ", kinetic")),
    (COLLISION_RATE, None, ("", "collisions per particle per unit s")),
];

/// 100 (a/b − 1) of two reduced rows, tagged so that the checker recomputes it.
pub(super) fn md_reldiff_span(path: &str, a: &ReducedRow, b: &ReducedRow) -> String {
    let attrs = vec![
        ("table", path.to_string()),
        ("q", a.quantity.clone()),
        ("src", a.source.clone()),
        ("ref", b.source.clone()),
        ("alpha", super::numbers::repr(a.alpha)),
    ];
    let rel = 100.0 * (a.value / b.value - 1.0);
    format!("{}{} %", if rel > 0.0 { "+" } else { "" }, span("mdrel", &attrs, rel, 1))
}

/// A theory value computed here (not read from a table: the steady state is not tabulated by
/// any figure), tagged with everything `paper --check` needs to compute it again.
fn theory_cell(route: &str, q: &str, alpha: f64, cond: &Conditions) -> Option<String> {
    let r = Route::from_name(route)?;
    let quantity = Quantity::from_name(q)?;
    let v = theory::evaluate(r, alpha, quantity, None, cond).ok()??;
    let attrs = vec![
        ("route", route.to_string()),
        ("q", q.to_string()),
        ("alpha", repr(alpha)),
        ("density", repr(cond.density)),
        ("shear", repr(cond.shear_rate)),
    ];
    Some(format!("<td>{}</td>", span("theory", &attrs, v, 4)))
}

pub(super) fn steady_directive(ctx: &mut Ctx, d: &Directive) -> Result<String, ReportError> {
    d.only(1..=1, &["alpha"]).map_err(tmpl)?;
    let name = d.arg(0, "figure").map_err(tmpl)?.to_string();
    let alphas: Vec<f64> = d
        .opts
        .get("alpha")
        .ok_or_else(|| tmpl(format!("{}: steady needs alpha=a,b,…", d.at())))?
        .split(',')
        .map(|x| x.parse::<f64>().map_err(|_| tmpl(format!("{}: alpha must be a list of numbers", d.at()))))
        .collect::<Result<_, _>>()?;
    let fig = ctx.fig(&name, d)?;
    let Some(reduced) = fig.reduced.as_deref() else {
        let s = ctx.miss(format!("tables of {name}: no steady-state table without them"));
        return Ok(block(&s));
    };
    let run = ctx.config.runs.resolve(&fig.config.runs[0], ctx.opts.profile).map_err(|e| ReportError::Input(e.to_string()))?;
    let (density, cond) = (run.density, Conditions { density: run.density, shear_rate: run.shear_rate });
    let chi = enskog_chi(packing_fraction(density));
    let find = |src: &str, q: &str, a: f64| reduced.iter().find(|r| r.source == src && r.quantity == q && same(r.alpha, a));
    let mut rows = String::new();
    for &a in &alphas {
        for (i, (q, tq, label)) in ROWS.iter().enumerate() {
            let th = |route: &str| tq.and_then(|tq| theory_cell(route, tq, a, &cond));
            let (Some(md), Some(ds)) = (find("md", q, a), find("dsmc", q, a)) else {
                return Err(tmpl(format!("{}: no MD and DSMC rows of {q} at α = {a} in {}", d.at(), fig.reduced_path.display())));
            };
            let alpha_cell = if i == 0 {
                format!("<th class=\"l\" rowspan=\"{}\">{}</th>", ROWS.len(), m(&format!(r"\alpha = {}", fixed(a, 2))))
            } else {
                String::new()
            };
            rows += &format!(
                "<tr>{alpha_cell}<th class=\"l\">{}{}</th>{}{}{}{}<td>{}</td></tr>",
                if label.0.is_empty() { String::new() } else { m(label.0) },
                text(label.1),
                th("paper").unwrap_or_else(|| "<td>—</td>".into()),
                th("exact").unwrap_or_else(|| "<td>—</td>".into()),
                md_cells(fig, md),
                md_cells(fig, ds),
                md_reldiff_span(&fig.reduced_path.display().to_string(), md, ds)
            );
        }
    }
    Ok(block(&format!(
        "<table class=\"data steady\" id=\"steady-state\"><caption>The steady state of the runs, from <code>{}</code> \
         ({}, {}). Theory (computed by the <code>theory</code> crate when the page is built): the Boltzmann equation \
         with Grad's closure and the Jenkins–Richman distribution (routes <code>paper</code>, {}, and \
         <code>exact</code>). At {} the Enskog factor of the equilibrium fluid is {} (packing \
         fraction {}): the collision rate alone would put MD's {} at {}, {} % below DSMC, and its collisions \
         per unit {} at {} times DSMC's; the last column shows what MD does. A Maxwellian gives {} collisions per particle \
         per unit {}. {} is the kinetic part only ({}); MD's collisional \
         transfer is not included.</caption><thead><tr><th class=\"l\"></th><th class=\"l\">quantity</th><th>theory (paper)</th>\
         <th>theory (exact)</th><th>MD</th><th>DSMC</th><th>MD/DSMC − 1</th></tr></thead><tbody>{rows}</tbody></table>",
        text(&fig.reduced_path.display().to_string()),
        m(&format!("a = {}", super::numbers::repr(cond.shear_rate))),
        m(&format!("n = {}", fixed(density, 2))),
        m(r"O(\varepsilon^2)"),
        m(&format!("n = {}", fixed(density, 2))),
        m(&format!(r"\chi = {}", fixed(chi, 4))),
        fixed(packing_fraction(density), 4),
        m("T_s"),
        m(r"T_s(\mathrm{Boltzmann})/\chi^2"),
        fixed(100.0 * (1.0 - 1.0 / (chi * chi)), 1),
        m("s"),
        m(r"\chi"),
        m(&format!(r"\sqrt{{2\pi}} = {}", fixed(BOLTZMANN_COLLISIONS_PER_S, 4))),
        m("s"),
        m("P"),
        m(r"\langle V_i V_j \rangle / T_s"),
    )))
}
