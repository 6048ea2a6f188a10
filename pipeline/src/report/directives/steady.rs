//! `{{steady fig alpha=…}}`: the stationary USF state of the runs, theory against MD and DSMC:
//! T_s/T(0), the kinetic P_xy,s/(n T_s) and P_yy,s/(n T_s), and the collision rate per particle
//! per unit of s. MD collides χ times more often than the Boltzmann equation at the same
//! temperature (the Enskog factor), so its steady temperature is about T_s/χ² and its rate per
//! unit s about χ times DSMC's.

use super::{number_list, tmpl};
use crate::quantity::COLLISION_RATE;
use crate::report::ReportError;
use crate::report::compare::same;
use crate::report::directive::Directive;
use crate::report::html::block;
use crate::report::markdown::inline_markup;
use crate::report::math::inline as tex;
use crate::report::numbers::{fixed, repr, span};
use crate::report::render::Ctx;
use crate::report::spans::{md_cells, md_reldiff_span};
use crate::units::{BOLTZMANN_COLLISIONS_PER_S, enskog_chi, packing_fraction};
use maud::{Markup, html};
use theory::{Conditions, Quantity, Route};

/// (reduced quantity, theory quantity, label: LaTeX, then Markdown).
const ROWS: [(&str, Option<&str>, (&str, &str)); 4] = [
    ("T_s", Some("T_over_T0"), ("T_s/T(0)", "")),
    ("Pxy_s", Some("Pxy_s"), ("P_{xy,s}/(n T_s)", ", kinetic")),
    ("Pyy_s", Some("Pyy_s"), ("P_{yy,s}/(n T_s)", ", kinetic")),
    (COLLISION_RATE, None, ("", "collisions per particle per unit $s$")),
];

/// A theory value computed here (not read from a table: the steady state is not tabulated by
/// any figure), tagged with everything `paper --check` needs to compute it again.
fn theory_cell(route: &str, q: &str, alpha: f64, cond: &Conditions) -> Option<Markup> {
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
    Some(html! { td { (span("theory", &attrs, v, 4)) } })
}

pub(super) fn steady(ctx: &mut Ctx, d: &Directive) -> Result<String, ReportError> {
    d.only(1..=1, &["alpha"]).map_err(tmpl)?;
    let name = d.arg(0, "figure").map_err(tmpl)?.to_string();
    let alphas = number_list(d, "alpha")?.ok_or_else(|| tmpl(format!("{}: steady needs alpha=a,b,…", d.at())))?;
    let fig = ctx.fig(&name, d)?;
    let Some(reduced) = fig.reduced.as_deref() else {
        let s = ctx.miss(format!("tables of {name}: no steady-state table without them"));
        return Ok(block(s));
    };
    let run = ctx.config.runs.resolve(&fig.config.runs[0], ctx.opts.profile).map_err(|e| ReportError::Input(e.to_string()))?;
    let (density, cond) = (run.density, Conditions { density: run.density, shear_rate: run.shear_rate });
    let chi = enskog_chi(packing_fraction(density));
    let find = |src: &str, q: &str, a: f64| reduced.iter().find(|r| r.source == src && r.quantity == q && same(r.alpha, a));
    let dash = || html! { td { "—" } };
    let path = fig.reduced_path.display().to_string();
    let mut rows = Vec::new();
    for &a in &alphas {
        for (i, (q, tq, label)) in ROWS.iter().enumerate() {
            let th = |route: &str| tq.and_then(|tq| theory_cell(route, tq, a, &cond)).unwrap_or_else(dash);
            let (Some(md), Some(ds)) = (find("md", q, a), find("dsmc", q, a)) else {
                return Err(tmpl(format!("{}: no MD and DSMC rows of {q} at α = {a} in {}", d.at(), fig.reduced_path.display())));
            };
            rows.push(html! {
                tr {
                    @if i == 0 { th.l rowspan=(ROWS.len()) { (tex(&format!(r"\alpha = {}", fixed(a, 2)))) } }
                    th.l { @if !label.0.is_empty() { (tex(label.0)) } (inline_markup(label.1)) }
                    (th("paper")) (th("exact")) (md_cells(fig, md)) (md_cells(fig, ds))
                    td { (md_reldiff_span(&path, md, ds)) }
                }
            });
        }
    }
    let n = fixed(density, 2);
    let caption = format!(
        "The steady state of the runs, from `{path}` ($a = {}$, $n = {n}$). Theory (computed by the `theory` crate when the \
         page is built): the Boltzmann equation with Grad's closure and the Jenkins–Richman distribution (routes `paper`, \
         $O(\\varepsilon^2)$, and `exact`). At $n = {n}$ the Enskog factor of the equilibrium fluid is $\\chi = {}$ (packing \
         fraction $\\phi = {}$): the collision rate alone would put MD's $T_s$ at $T_s(\\mathrm{{Boltzmann}})/\\chi^2$, {} % \
         below DSMC, and its collisions per unit $s$ at $\\chi$ times DSMC's; the last column shows what MD does. A Maxwellian \
         gives $\\sqrt{{2\\pi}} = {}$ collisions per particle per unit $s$. $P$ is the kinetic part only \
         ($\\langle V_i V_j \\rangle / T_s$); MD's collisional transfer is not included.",
        repr(cond.shear_rate),
        fixed(chi, 4),
        fixed(packing_fraction(density), 4),
        fixed(100.0 * (1.0 - 1.0 / (chi * chi)), 1),
        fixed(BOLTZMANN_COLLISIONS_PER_S, 4),
    );
    Ok(block(html! {
        table.data.steady id="steady-state" {
            caption { (inline_markup(&caption)) }
            thead {
                tr {
                    th.l {} th.l { "quantity" } th { "theory (paper)" } th { "theory (exact)" } th { "MD" } th { "DSMC" }
                    th { (tex(r"\mathrm{MD}/\mathrm{DSMC} - 1")) }
                }
            }
            tbody { @for r in &rows { (r) } }
        }
    }))
}
