//! `{{diagnosis fig fig …}}`: for each one-time quantity that a listed figure has from both MD
//! and DSMC, MD against DSMC (what the Boltzmann description leaves out: finite density and
//! spatial modes) beside each theory route against DSMC (the theory's own approximations), and
//! the reading of that table by a stated rule.

use super::tmpl;
use super::verdict::{badge, tolerance, verdict_attrs};
use crate::quantity::MEASURED_SOURCE;
use crate::report::compare::{self, Pairing, Score, Verdict, same};
use crate::report::directive::Directive;
use crate::report::html::{block, element};
use crate::report::markdown::inline_markup;
use crate::report::math::inline as tex;
use crate::report::numbers::{p_formula, pct, repr, span};
use crate::report::render::{Ctx, FigureInputs};
use crate::report::series::{Model, PointsSeries, pairing, points_series};
use crate::report::spans::{ThAt, key_span, md_cells, md_reldiff_span, th_span, z_span};
use crate::report::{ReportError, names};
use crate::table::{ReducedRow, TheoryRow};
use maud::{Markup, html};

/// A judgement cell: badge, size and p-value; `kind` `verdict` (against a theory route) or
/// `sources` (one source against another), recomputed by the checker from `attrs`.
fn judgement_cell(kind: &str, attrs: &[(&str, String)], sc: &Score) -> Markup {
    let inner = html! { (badge(sc.verdict)) " " (pct(sc.size)) ", " (tex(&p_formula(sc.significance.p_value))) };
    element("td", Some("l"), kind, attrs, inner)
}

/// The attributes of one source against another.
fn sources_attrs(fig: &FigureInputs, q: &str, src: &str, reference: &str, tol: f64, sc: &Score) -> Vec<(&'static str, String)> {
    vec![
        ("table", fig.reduced_path.display().to_string()),
        ("src", src.to_string()),
        ("ref", reference.to_string()),
        ("q", q.to_string()),
        ("tol", repr(tol)),
        ("verdict", sc.verdict.name().to_string()),
        ("p", repr(sc.significance.p_value)),
        ("chi2", repr(sc.significance.chi2)),
        ("points", sc.significance.points.to_string()),
        ("size", repr(sc.size)),
    ]
}

/// The z of one source against another at one α, with both error bars, tagged for the checker.
fn zsrc_span(fig: &FigureInputs, a: &ReducedRow, b: &ReducedRow) -> Markup {
    let z = (a.value - b.value) / (a.stderr.unwrap_or(f64::NAN).powi(2) + b.stderr.unwrap_or(f64::NAN).powi(2)).sqrt();
    let attrs = vec![
        ("table", fig.reduced_path.display().to_string()),
        ("q", a.quantity.clone()),
        ("src", a.source.clone()),
        ("ref", b.source.clone()),
        ("alpha", repr(a.alpha)),
    ];
    span("zsrc", &attrs, z, 1)
}

fn dashes(n: usize) -> Markup {
    html! { @for _ in 0..n { td { "—" } } }
}

/// The diagnosis at every α of one quantity.
fn detail_rows(fig: &FigureInputs, ps: &PointsSeries, reduced: &[ReducedRow], theory: &[TheoryRow]) -> Vec<Markup> {
    let rows = |src: &str| {
        let mut v: Vec<&ReducedRow> =
            reduced.iter().filter(|r| r.source == src && r.quantity == ps.quantity && r.s.is_none()).collect();
        v.sort_by(|x, y| x.alpha.total_cmp(&y.alpha));
        v
    };
    let (dsmc, measured) = (rows("dsmc"), rows(MEASURED_SOURCE));
    let path = fig.reduced_path.display().to_string();
    let theory_cells = |alpha: f64| {
        html! {
            @for route in ["paper", "exact"] {
                @let m = Model { th_q: ps.quantity.clone(), route: route.into(), label: route.into() };
                @let p = pairing(&PointsSeries { source: "dsmc".into(), ..ps.clone() }, &m, None);
                @let c = compare::compare(reduced, theory, &p);
                @match c.points.iter().find(|pt| same(pt.alpha, alpha)).and_then(|pt| Some((pt, pt.theory?, pt.z?))) {
                    Some((pt, v, z)) => {
                        td { (th_span(&fig.theory_path, ThAt { route, q: &ps.quantity, alpha: pt.alpha, s: None }, true, v, 4)) }
                        td { (z_span(fig, &p, pt.alpha, None, z)) }
                    },
                    None => (dashes(2)),
                }
            }
        }
    };
    rows("md")
        .into_iter()
        .filter_map(|md| {
            let ds = dsmc.iter().find(|r| same(r.alpha, md.alpha))?;
            let me = measured.iter().find(|r| same(r.alpha, md.alpha));
            Some(html! {
                tr {
                    th.l { (names::quantity_html(&ps.quantity)) } td.l { (key_span("alpha", md.alpha, 2)) }
                    (md_cells(fig, md)) (md_cells(fig, ds)) td { (md_reldiff_span(&path, md, ds)) } td { (zsrc_span(fig, md, ds)) }
                    (theory_cells(md.alpha))
                    @match me { Some(me) => { (md_cells(fig, me)) td { (zsrc_span(fig, me, ds)) } }, None => (dashes(2)) }
                }
            })
        })
        .collect()
}

/// One quantity of the diagnosis: its row of judgements, and the verdicts its reading uses.
struct QuantityRow {
    quantity: String,
    row: Markup,
    /// MD against DSMC; the paper route and the exact route against DSMC; the measured route
    /// against DSMC and against the exact route.
    md: Verdict,
    paper: Option<Verdict>,
    exact: Option<Verdict>,
    measured: Option<Verdict>,
    measured_vs_exact: Option<Verdict>,
}

fn quantity_row(
    fig: &FigureInputs,
    ps: &PointsSeries,
    reduced: &[ReducedRow],
    theory: &[TheoryRow],
    tol: f64,
) -> Result<Option<QuantityRow>, ReportError> {
    let q = &ps.quantity;
    let Some(sc) = compare::compare_sources(reduced, q, "md", "dsmc").score(None, tol).map_err(ReportError::Input)? else {
        return Ok(None);
    };
    // the `measured` route against DSMC: what the closure and the modes leave out
    let scm = compare::compare_sources(reduced, q, MEASURED_SOURCE, "dsmc").score(None, tol).map_err(ReportError::Input)?;
    let against = |route: &str, source: &PointsSeries| -> Result<Option<(Pairing, Score)>, ReportError> {
        let Some(m) = ps.models.iter().find(|m| m.route == route && &m.th_q == q) else { return Ok(None) };
        let p = pairing(source, m, None);
        Ok(compare::compare(reduced, theory, &p).score(None, tol).map_err(ReportError::Input)?.map(|sc| (p, sc)))
    };
    let paper = against("paper", ps)?;
    let exact = against("exact", ps)?;
    // the measured route against the exact route (the same system with the JR inputs): is what
    // the one-particle inputs change resolved at the measured route's own error bars?
    let vs_exact = match scm {
        Some(_) => against("exact", &PointsSeries { source: MEASURED_SOURCE.into(), ..ps.clone() })?,
        None => None,
    };
    let cell = |x: &Option<(Pairing, Score)>| match x {
        Some((p, sc)) => judgement_cell("verdict", &verdict_attrs(fig, p, sc), sc),
        None => dashes(1),
    };
    let row = html! {
        tr {
            th.l { (names::quantity_html(q)) " (Fig. " (names::figure_number(&fig.name)) ")" }
            (judgement_cell("sources", &sources_attrs(fig, q, "md", "dsmc", tol, &sc), &sc))
            (cell(&paper)) (cell(&exact))
            @match &scm { Some(scm) => (judgement_cell("sources", &sources_attrs(fig, q, MEASURED_SOURCE, "dsmc", tol, scm), scm)), None => (dashes(1)) }
            (cell(&vs_exact))
        }
    };
    Ok(Some(QuantityRow {
        quantity: q.clone(),
        row,
        md: sc.verdict,
        paper: paper.map(|x| x.1.verdict),
        exact: exact.map(|x| x.1.verdict),
        measured: scm.map(|s| s.verdict),
        measured_vs_exact: vs_exact.map(|x| x.1.verdict),
    }))
}

/// The names of the quantities whose row satisfies `pred`, or "none".
fn names_where(rows: &[QuantityRow], pred: impl Fn(&QuantityRow) -> bool) -> Markup {
    let v: Vec<&QuantityRow> = rows.iter().filter(|r| pred(r)).collect();
    html! {
        @if v.is_empty() { "none" }
        @for (k, r) in v.iter().enumerate() { @if k > 0 { ", " } (names::quantity_html(&r.quantity)) }
    }
}

/// The reading of the diagnosis table, by the rules it states.
fn reading(rows: &[QuantityRow]) -> Markup {
    use Verdict::{Agrees, Close, Differs};
    let shared = |r: &QuantityRow| r.md != Differs && r.paper == Some(Differs);
    let n_shared = rows.iter().filter(|r| shared(r)).count();
    let n_gap = rows.iter().filter(|r| r.paper == Some(Differs)).count();
    let not_differs = |v: Option<Verdict>| matches!(v, Some(Agrees | Close));
    html! {
        p.reading {
            strong { "Reading (computed from the table by this rule:" }
            " a gap between theory and MD that DSMC shares — MD against DSMC agrees or is close while theory against DSMC \
             differs — lies in the theory's approximations; a gap that DSMC does not share is a finite-density or spatial \
             effect" strong { ")." }
            " MD against DSMC: no resolved difference for " (names_where(rows, |r| r.md == Agrees))
            "; resolved but within the tolerance for " (names_where(rows, |r| r.md == Close))
            "; larger for " (names_where(rows, |r| r.md == Differs)) ". The " (tex(r"O(\varepsilon^2)"))
            " theory differs from DSMC for " (names_where(rows, |r| r.paper == Some(Differs))) ". Of these " (n_gap) " gaps, "
            (n_shared) " are shared by DSMC and are therefore the theory's own approximations, not finite-density effects: "
            (names_where(rows, shared)) "."
        }
        @if rows.iter().any(|r| r.measured.is_some()) {
            p.reading {
                strong { "The one-particle inputs or the closure (same table, by this rule:" }
                " the " code { "measured" } " route is the exact route's correlation system fed with the one-particle inputs \
                 of the DSMC itself (" (tex("T_{ij}")) ", the moments, and the steady state the modes are linearised about) \
                 instead of the Jenkins–Richman distribution and the Grad steady state built on it. Where the exact route \
                 differs from DSMC, the measured route does not, and the two routes differ from each other, the gap is the \
                 theory's one-particle inputs'; where the measured route differs from DSMC as well, the closure " code { "aprox2" }
                " or the mode structure leave a resolved gap; \"does not differ\" means no difference resolved at the measured \
                 route's own error bars, which are comparable to DSMC's" strong { ")." }
                " The exact route differs from DSMC for " (names_where(rows, |r| r.exact == Some(Differs)))
                ". The gap is the one-particle inputs' for "
                (names_where(rows, |r| r.exact == Some(Differs) && not_differs(r.measured) && r.measured_vs_exact == Some(Differs)))
                "; the closure or the modes leave a resolved gap for " (names_where(rows, |r| r.measured == Some(Differs)))
                "; the measured route resolves neither reading for "
                (names_where(rows, |r| r.exact == Some(Differs) && not_differs(r.measured) && r.measured_vs_exact != Some(Differs)))
                "."
            }
        }
    }
}

pub(super) fn diagnosis(ctx: &mut Ctx, d: &Directive) -> Result<String, ReportError> {
    d.only(1..=8, &["tol"]).map_err(tmpl)?;
    let tol = tolerance(d)?;
    let mut rows: Vec<QuantityRow> = Vec::new();
    let mut detail: Vec<Markup> = Vec::new();
    let mut seen: Vec<String> = Vec::new();
    for name in &d.args {
        let fig = ctx.fig(name, d)?;
        let (Some(theory), Some(reduced)) = (fig.theory.as_deref(), fig.reduced.as_deref()) else {
            let s = ctx.miss(format!("tables of {name}: no diagnosis without them"));
            return Ok(block(s));
        };
        let series = points_series(fig, &[]);
        for ps in series.iter().filter(|p| p.source == "dsmc" && !p.two_time && !p.quantity.ends_with("_bgk")) {
            if seen.contains(&ps.quantity) || !series.iter().any(|o| o.source == "md" && o.quantity == ps.quantity) {
                continue;
            }
            seen.push(ps.quantity.clone());
            if let Some(r) = quantity_row(fig, ps, reduced, theory, tol)? {
                rows.push(r);
                detail.extend(detail_rows(fig, ps, reduced, theory));
            }
        }
    }
    if rows.is_empty() {
        return Err(tmpl(format!("{}: none of the figures has a quantity from both MD and DSMC", d.at())));
    }
    let caption = format!(
        "The Boltzmann-level diagnosis. DSMC solves the Boltzmann equation (no finite density, no spatial modes); \
         $\\mathrm{{MD}} - \\mathrm{{DSMC}}$ is what the Boltzmann description leaves out, $\\mathrm{{theory}} - \\mathrm{{DSMC}}$ \
         is what the theory's approximations leave out. Each cell: the verdict over every $\\alpha$ both series have \
         (tolerance {}), the largest relative deviation from DSMC, and the p-value ($\\mathrm{{MD}} - \\mathrm{{DSMC}}$ and \
         $\\mathrm{{measured}} - \\mathrm{{DSMC}}$: $z$ with both error bars; the last column: the measured route against the \
         exact route, with the measured route's error bars).",
        pct(tol)
    );
    let detail_caption = "Per $\\alpha$ and quantity. $\\mathrm{MD} - \\mathrm{DSMC}$: relative difference and $z$ with both \
         error bars; theory: the value and $z = (\\mathrm{DSMC} - \\mathrm{theory})/\\mathrm{stderr}(\\mathrm{DSMC})$; measured: \
         the value and $z$ of $\\mathrm{measured} - \\mathrm{DSMC}$ with both error bars.";
    let reading = reading(&rows);
    let z_of = |a: &str, b: &str| html! { (tex("z")) " (" (tex(&format!(r"\mathrm{{{a}}} - \mathrm{{{b}}}"))) ")" };
    Ok(block(html! {
        table.data.diagnosis id="diagnosis" {
            caption { (inline_markup(&caption)) }
            thead {
                tr {
                    th.l { "quantity" } th.l { "MD against DSMC" } th.l { "theory (paper, " (tex(r"O(\varepsilon^2)")) ") against DSMC" }
                    th.l { "theory (exact route) against DSMC" } th.l { "theory fed by DSMC's " (tex(r"\chi")) " (measured) against DSMC" }
                    th.l { "measured against the exact route" }
                }
            }
            tbody { @for r in &rows { (r.row) } }
        }
        (reading)
        details {
            summary { "At every " (tex(r"\alpha")) ": MD, DSMC and the theory, with " (tex(r"\mathrm{MD} - \mathrm{DSMC}")) " and " (tex(r"\mathrm{theory} - \mathrm{DSMC}")) }
            table.data.diagnosis-detail {
                caption { (inline_markup(detail_caption)) }
                thead {
                    tr {
                        th.l { "quantity" } th.l { (tex(r"\alpha")) } th { "MD" } th { "DSMC" }
                        th { (tex(r"\mathrm{MD}/\mathrm{DSMC} - 1")) } th { (z_of("MD", "DSMC")) }
                        th { "paper" } th { (tex("z")) " (DSMC)" } th { "exact" } th { (tex("z")) " (DSMC)" }
                        th { "measured" } th { (z_of("measured", "DSMC")) }
                    }
                }
                tbody { @for r in &detail { (r) } }
            }
        }
    }))
}
