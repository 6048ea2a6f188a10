//! `{{table fig [extra=q,q]}}`: each points series of a figure against every theory model of its
//! panel, a row per α (one-time) or per selected lag (two-time), with a z-score per model.

use super::{name_list, tmpl};
use crate::report::compare::{self, Comparison, Point, Z_MARK, same};
use crate::report::directive::Directive;
use crate::report::html::block;
use crate::report::markdown::inline_markup;
use crate::report::math::inline as tex;
use crate::report::numbers::fixed;
use crate::report::render::{Ctx, FigureInputs};
use crate::report::series::{Model, pairing, points_series};
use crate::report::spans::{ThAt, key_span, md_cells, md_span, th_span, z_cell, z_span};
use crate::report::{ReportError, names};
use crate::table::{ReducedRow, TheoryRow};
use maud::{Markup, html};

/// Two-time tables show the MD lag nearest to each of these s (all lags enter the verdict).
pub(super) const S_TARGETS: [f64; 10] = [0.5, 1.0, 2.0, 3.0, 5.0, 8.0, 12.0, 16.0, 20.0, 25.0];

/// The theory value of a model at a point; interpolated in s where the point's lag is off the grid.
fn th_cell(fig: &FigureInputs, m: &Model, pt: &Point, theory: &[TheoryRow]) -> Markup {
    match pt.theory {
        Some(v) => {
            let on_grid = pt.s.is_none_or(|s| {
                theory.iter().any(|r| {
                    r.route == m.route && r.quantity == m.th_q && same(r.alpha, pt.alpha) && r.s.is_some_and(|g| same(g, s))
                })
            });
            let at = ThAt { route: &m.route, q: &m.th_q, alpha: pt.alpha, s: pt.s };
            html! { td { (th_span(&fig.theory_path, at, on_grid, v, 4)) } }
        }
        None => html! { td { "—" } },
    }
}

/// The rows a series' table shows: every α, or of a two-time curve the lag nearest each of [`S_TARGETS`].
fn shown_rows(mut rows: Vec<&ReducedRow>, two_time: bool) -> Vec<&ReducedRow> {
    rows.sort_by(|a, b| (a.alpha, a.s.unwrap_or(0.0)).partial_cmp(&(b.alpha, b.s.unwrap_or(0.0))).expect("finite"));
    if !two_time {
        return rows;
    }
    let mut chosen: Vec<&ReducedRow> = Vec::new();
    let smax = rows.iter().filter_map(|r| r.s).fold(f64::NEG_INFINITY, f64::max);
    for t in S_TARGETS.iter().filter(|&&t| t <= smax + 0.5) {
        if let Some(r) = rows
            .iter()
            .min_by(|a, b| (a.s.unwrap_or(0.0) - t).abs().partial_cmp(&(b.s.unwrap_or(0.0) - t).abs()).expect("finite"))
            && !chosen.iter().any(|c| std::ptr::eq(*c, *r))
        {
            chosen.push(r);
        }
    }
    chosen
}

pub(super) fn table(ctx: &mut Ctx, d: &Directive) -> Result<String, ReportError> {
    d.only(1..=1, &["extra"]).map_err(tmpl)?;
    let extra = name_list(d, "extra");
    let name = d.arg(0, "figure").map_err(tmpl)?.to_string();
    let fig = ctx.fig(&name, d)?;
    let (Some(theory), Some(reduced)) = (fig.theory.clone(), fig.reduced.clone()) else {
        let (tp, rp) = (fig.theory_path.clone(), fig.reduced_path.clone());
        let mut boxes = Vec::new();
        if !tp.is_file() {
            boxes.push(ctx.miss(format!("{} (or .csv): theory table of {name} — run `make figures`", tp.display())));
        }
        if !rp.is_file() {
            boxes.push(ctx.miss(format!("{} (or .csv): reduced table of {name} — run `make figures`", rp.display())));
        }
        return Ok(block(html! { @for b in boxes { (b) } }));
    };
    let fig = ctx.fig(&name, d)?;
    let num = names::figure_number(&name);
    let z_rule = html! {
        (tex(r"z = (\mathrm{MD} - \mathrm{theory})/\mathrm{stderr}")) "; " (tex(&format!(r"|z| \ge {Z_MARK}"))) " in red."
    };
    let tables = points_series(fig, &extra).into_iter().map(|ps| {
        let comps: Vec<Comparison> =
            ps.models.iter().map(|m| compare::compare(&reduced, &theory, &pairing(&ps, m, None))).collect();
        let mine: Vec<&ReducedRow> = reduced
            .iter()
            .filter(|r| r.source == ps.source && r.quantity == ps.quantity && ps.alpha.is_none_or(|a| same(a, r.alpha)))
            .collect();
        let n_all = mine.len();
        let rows = shown_rows(mine, ps.two_time);
        let excluded = |r: &ReducedRow| {
            reduced.iter().find(|u| u.quantity == crate::quantity::N_UNSTABLE && u.source == r.source && same(u.alpha, r.alpha))
        };
        let id = format!("tab-{name}-{}{}", ps.quantity, ps.alpha.map(|a| format!("-{}", fixed(a, 2))).unwrap_or_default());
        html! {
            table.data id=(id) {
                caption {
                    b { "Table " (num) "·" (names::quantity_html(&ps.quantity)) @if let Some(a) = ps.alpha { (names::at_alpha_html(a)) } "." }
                    " " (names::quantity_html(&ps.quantity)) @if let Some(a) = ps.alpha { (names::at_alpha_html(a)) }
                    " from " code { (fig.reduced_path.display()) } " against theory from " code { (fig.theory_path.display()) } ". "
                    (z_rule)
                    @if ps.two_time {
                        " Shown: the lags nearest to selected " (tex("s")) "; all " (n_all) " lags enter the verdict. Theory interpolated in "
                        (tex("s")) " (4-point Lagrange) where the MD lag is off its grid."
                    } @else {
                        " n: independent trajectories used; excl.: trajectories flagged inhomogeneous and excluded."
                    }
                    @if !ps.identical.is_empty() {
                        " Not shown: "
                        @for (k, (a, b)) in ps.identical.iter().enumerate() {
                            @if k > 0 { "; " }
                            "route " code { (a) } " equals " code { (b) } " at every tabulated point"
                        }
                        "."
                    }
                }
                thead {
                    tr {
                        th.l { (tex(if ps.two_time { "s" } else { r"\alpha" })) }
                        @if !ps.two_time { th { "n" } th { "excl." } }
                        th { (ps.source.to_uppercase()) " (" (names::quantity_html(&ps.quantity)) ")" }
                        @for m in &ps.models { th colspan="2" { (inline_markup(&m.label)) } }
                    }
                    tr {
                        th {}
                        @if !ps.two_time { th {} th {} }
                        th { "mean ± stderr" }
                        @for _ in &ps.models { th { "theory" } th { (tex("z")) } }
                    }
                }
                tbody {
                    @for r in &rows {
                        tr {
                            @if ps.two_time {
                                td.l { (key_span("s", r.s.unwrap_or(f64::NAN), 2)) }
                            } @else {
                                td.l { (key_span("alpha", r.alpha, 2)) }
                                td { (md_span(&fig.reduced_path, r, "n_traj", 0)) }
                                @match excluded(r) {
                                    Some(u) => td { (md_span(&fig.reduced_path, u, "value", 0)) },
                                    None => td { "—" },
                                }
                            }
                            (md_cells(fig, r))
                            @for (m, c) in ps.models.iter().zip(&comps) {
                                @match c.points.iter().find(|p| same(p.alpha, r.alpha) && p.s == r.s) {
                                    Some(pt) => {
                                        (th_cell(fig, m, pt, &theory))
                                        (z_cell(pt.z.map(|z| z_span(fig, &c.pairing, pt.alpha, pt.s, z)), pt.z))
                                    }
                                    None => { td { "—" } td { "—" } }
                                }
                            }
                        }
                    }
                }
            }
            "\n"
        }
    });
    let all: Vec<Markup> = tables.collect();
    Ok(block(html! { @for t in all { (t) } }))
}
