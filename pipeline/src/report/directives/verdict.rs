//! `{{verdict fig …}}`: the verdict on each series of a figure against each theory model, and
//! the paper's claims about it; `{{conclusions}}`: every claim judged so far, in page order.
//! The statistics are [`compare::Comparison::score`]'s; every judgement is an element whose
//! attributes name its tables and state its numbers, so that `paper --check` can recompute it.

use super::{name_list, tmpl};
use crate::report::compare::{self, Comparison, DEFAULT_TOLERANCE, Outcome, Pairing, Score, claim_outcome};
use crate::report::directive::Directive;
use crate::report::html::{block, element};
use crate::report::markdown::inline_markup;
use crate::report::math::inline as tex;
use crate::report::numbers::{fixed, p_formula, pct, repr};
use crate::report::render::{Ctx, FigureInputs};
use crate::report::series::{Model, PointsSeries, pairing, points_series};
use crate::report::spans::{key_span, pairing_attrs, z_span_with};
use crate::report::{ReportError, names};
use maud::{Markup, html};
use stats::verdict::{Method, P_RESOLVED};

/// A claim of the paper about one series: `quantity@route:agrees|deviates`.
#[derive(Debug, Clone)]
struct Claim {
    quantity: String,
    route: String,
    agrees: bool,
}

fn parse_claims(d: &Directive) -> Result<Vec<Claim>, ReportError> {
    let Some(e) = d.opts.get("expect") else { return Ok(Vec::new()) };
    e.split(',')
        .map(|item| {
            let (key, claim) = item
                .split_once(':')
                .ok_or_else(|| tmpl(format!("{}: expect items are `quantity@route:agrees|deviates`, got `{item}`", d.at())))?;
            if claim != "agrees" && claim != "deviates" {
                return Err(tmpl(format!("{}: claim must be `agrees` or `deviates`, got `{claim}`", d.at())));
            }
            let (q, r) =
                key.split_once('@').ok_or_else(|| tmpl(format!("{}: expect key `{key}` must be quantity@route", d.at())))?;
            Ok(Claim { quantity: q.into(), route: r.into(), agrees: claim == "agrees" })
        })
        .collect()
}

/// `tol=` in percent (default [`DEFAULT_TOLERANCE`]), as a fraction.
pub(super) fn tolerance(d: &Directive) -> Result<f64, ReportError> {
    match d.opt_f64("tol").map_err(tmpl)? {
        None => Ok(DEFAULT_TOLERANCE),
        Some(t) if t.is_finite() && t > 0.0 && t < 100.0 => Ok(t / 100.0),
        Some(t) => Err(tmpl(format!("{}: tol is a percentage in (0, 100), got {t}", d.at()))),
    }
}

/// "α = 0.80" or "s = 1.20": the symbol typeset, the number a checked span.
fn at_markup(a: compare::At) -> Markup {
    match a.s {
        Some(s) => html! { (tex("s =")) (key_span("s", s, 2)) },
        None => html! { (tex(r"\alpha =")) (key_span("alpha", a.alpha, 2)) },
    }
}

/// The numbers a verdict rests on, in Markdown with LaTeX (`$\chi^2 = 4.1$ over …`); the page
/// typesets it, and `paper --check` finds it in the element's text with each formula read back
/// as its LaTeX source.
pub fn significance_text(sc: &Score) -> String {
    let sig = &sc.significance;
    let law = match sig.method {
        Method::Independent => format!("$\\chi^2 = {}$ over {} independent values of $\\alpha$", fixed(sig.chi2, 1), sig.points),
        Method::Hotelling { groups } => format!(
            "Hotelling $T^2 = {}$ at {} lags spread over ${} \\le s \\le {}$ (covariance from {groups} trajectories)",
            fixed(sig.chi2, 1),
            sig.points,
            fixed(sc.lags.first().copied().unwrap_or(f64::NAN), 1),
            fixed(sc.lags.last().copied().unwrap_or(f64::NAN), 1)
        ),
    };
    let resolved = if sig.resolved() { "resolved" } else { "not resolved" };
    format!("{law}, ${}$ ({resolved})", p_formula(sig.p_value))
}

/// The size of a verdict's largest deviation against its tolerance, in Markdown with LaTeX.
pub fn size_text(sc: &Score) -> String {
    let of = if sc.two_time() { " of the curve's value at $s = 0$" } else { "" };
    format!("largest deviation {}{of} (tolerance {})", pct(sc.size), pct(sc.tolerance))
}

/// Attributes of a verdict element: where its inputs are and what it states.
pub(super) fn verdict_attrs(fig: &FigureInputs, p: &Pairing, sc: &Score) -> Vec<(&'static str, String)> {
    let mut a = pairing_attrs(fig, p);
    a.extend([
        ("tol", repr(sc.tolerance)),
        ("verdict", sc.verdict.name().to_string()),
        ("p", repr(sc.significance.p_value)),
        ("chi2", repr(sc.significance.chi2)),
        ("points", sc.significance.points.to_string()),
        ("size", repr(sc.size)),
    ]);
    if sc.two_time() {
        a.push(("jktable", fig.replicates_path.display().to_string()));
    }
    if let Some(al) = p.alpha {
        a.push(("alpha", repr(al)));
    }
    if let Some((lo, hi)) = p.s_range {
        a.push(("smin", repr(lo)));
        a.push(("smax", repr(hi)));
    }
    a
}

/// The verdict's badge: agrees, close or differs.
pub(super) fn badge(v: compare::Verdict) -> Markup {
    html! { span class={ "badge " (v.name()) } { (v.name()) } }
}

/// One verdict as a list item: badge, series, numbers, and the claim's outcome if there is one.
fn verdict_item(
    fig: &FigureInputs,
    ps: &PointsSeries,
    m: &Model,
    c: &Comparison,
    sc: &Score,
    claim: Option<(&Claim, Outcome)>,
    with_figure: bool,
) -> Markup {
    let p = &c.pairing;
    let mut a = verdict_attrs(fig, p, sc);
    let worst = z_span_with(fig, p, sc.worst_at.alpha, sc.worst_at.s, sc.worst_z, &[("abs", "1".into())]);
    let claim_html = claim.map(|(cl, o)| {
        a.push(("claim", if cl.agrees { "agrees" } else { "deviates" }.to_string()));
        a.push(("outcome", o.name().to_string()));
        let off: Vec<f64> = c
            .point_verdicts(sc.tolerance)
            .into_iter()
            .filter(|(_, v)| *v == compare::Verdict::Differs)
            .map(|(al, _)| al)
            .collect();
        html! {
            " — the paper says it " (if cl.agrees { "agrees" } else { "deviates" }) ": " span class=(o.class()) { (o.name()) }
            @if o == Outcome::InPart && cl.agrees {
                @if off.is_empty() {
                    " (no single " (tex(r"\alpha")) " differs on its own: the difference is resolved only jointly)"
                } @else {
                    " (it differs at " (tex(r"\alpha ="))
                    @for (k, al) in off.iter().enumerate() { @if k > 0 { ", " } (key_span("alpha", *al, 2)) }
                    ")"
                }
            }
        }
    });
    let inner = html! {
        (badge(sc.verdict)) " "
        @if ps.source != "md" { (ps.source.to_uppercase()) " " }
        (names::quantity_html(&ps.quantity)) @if let Some(al) = ps.alpha { (names::at_alpha_html(al)) }
        @if with_figure { " (Fig. " (names::figure_number(&fig.name)) ")" }
        " against " em { (inline_markup(&m.label)) } ": " (inline_markup(&significance_text(sc))) "; " (inline_markup(&size_text(sc)))
        " at " (at_markup(sc.size_at)) "; largest " (tex("|z|")) " = " (worst) " at " (at_markup(sc.worst_at))
        @match c.unscored() { 0 => {}, n => { "; " (n) " point(s) without theory or error bar not scored" } }
        @if let Some(h) = &claim_html { (h) }
        "."
    };
    element("li", None, "verdict", &a, inner)
}

/// `{{verdict fig [expect=q@route:agrees|deviates,…] [tol=3] [s_min=] [s_max=] [extra=q,q] [only=q,q]}}`.
pub(super) fn verdict(ctx: &mut Ctx, d: &Directive) -> Result<String, ReportError> {
    d.only(1..=1, &["expect", "s_min", "s_max", "tol", "extra", "only"]).map_err(tmpl)?;
    let name = d.arg(0, "figure").map_err(tmpl)?.to_string();
    let (smin, smax) = (d.opt_f64("s_min").map_err(tmpl)?, d.opt_f64("s_max").map_err(tmpl)?);
    let s_range = (smin.is_some() || smax.is_some()).then(|| (smin.unwrap_or(f64::NEG_INFINITY), smax.unwrap_or(f64::INFINITY)));
    let tol = tolerance(d)?;
    let claims = parse_claims(d)?;
    // `only=`: just these quantities of the reduced table (as `extra`), not the panels' series
    let only = name_list(d, "only");
    let extra = if only.is_empty() { name_list(d, "extra") } else { only.clone() };
    let fig = ctx.fig(&name, d)?;
    let (Some(theory), Some(reduced)) = (fig.theory.as_deref(), fig.reduced.as_deref()) else {
        let s = ctx.miss(format!("tables of {name} (see above): no verdict without them"));
        return Ok(block(s));
    };
    let mut items = Vec::new();
    let mut for_conclusions = Vec::new();
    let mut used = vec![false; claims.len()];
    let (mut held, mut part) = (0, 0);
    let series: Vec<PointsSeries> =
        points_series(fig, &extra).into_iter().filter(|ps| only.is_empty() || only.contains(&ps.quantity)).collect();
    for ps in series {
        for m in &ps.models {
            let p = pairing(&ps, m, s_range);
            let c = compare::compare(reduced, theory, &p);
            let score = c.score(fig.replicates.as_deref(), tol).map_err(|e| ReportError::Input(format!("{}: {e}", d.at())))?;
            let Some(sc) = score else {
                items.push(html! {
                    li { (names::quantity_html(&ps.quantity)) " against " em { (inline_markup(&m.label)) } ": no point with both a theory value and an error bar." }
                });
                continue;
            };
            let claim = claims.iter().position(|cl| cl.quantity == m.th_q && cl.route == m.route && ps.source == "md");
            let outcome = claim.map(|i| {
                used[i] = true;
                let o = claim_outcome(claims[i].agrees, sc.verdict, &c.point_verdicts(tol));
                match o {
                    Outcome::Holds => held += 1,
                    Outcome::InPart => part += 1,
                    Outcome::Fails => {}
                }
                (&claims[i], o)
            });
            items.push(verdict_item(fig, &ps, m, &c, &sc, outcome, false));
            if outcome.is_some() {
                for_conclusions.push(verdict_item(fig, &ps, m, &c, &sc, outcome, true));
            }
        }
    }
    if let Some(cl) = claims.iter().zip(&used).find(|(_, u)| !**u).map(|(c, _)| c) {
        return Err(tmpl(format!("{}: expect names {}@{}, which figure {name} does not compare", d.at(), cl.quantity, cl.route)));
    }
    ctx.claims.extend(for_conclusions);
    let bound = |x: f64, inf: &str| if x.is_finite() { fixed(x, 1) } else { inf.to_string() };
    Ok(block(html! {
        div.verdict id={ "verdict-" (name) @if !only.is_empty() { "-only" } } {
            strong { "Verdict (computed)." } " " (rule_markup()) " Tolerance of this figure's claims: " (pct(tol)) "."
            @if let Some((lo, hi)) = s_range {
                " Only lags with " (tex(&format!(r"{} \le s \le {}", bound(lo, r"-\infty"), bound(hi, r"\infty")))) " are scored."
            }
            @if !claims.is_empty() {
                " Of the paper's " (claims.len()) " claim(s) about this figure, " (held) " hold(s) and " (part) " hold(s) in part."
            }
            ul { @for i in &items { (i) } }
        }
    }))
}

/// The verdict rule in words, shown in every verdict box.
pub fn rule_markup() -> Markup {
    html! {
        "Rule (" a href="#how-to-read-this-report" { "how to read" } "): " em { "agrees" } " if the difference is not resolved ("
        (tex(&format!(r"p \ge {P_RESOLVED}"))) ", i.e. within " (tex(r"3\sigma")) "), " em { "close" }
        " if it is resolved but its size is within the tolerance, " em { "differs" } " otherwise."
    }
}

/// `{{conclusions}}`: every claim judged by the verdict directives above it, in page order.
pub(super) fn conclusions(ctx: &mut Ctx, d: &Directive) -> Result<String, ReportError> {
    d.only(0..=0, &[]).map_err(tmpl)?;
    if ctx.claims.is_empty() {
        if ctx.missing.is_empty() {
            return Err(tmpl(format!("{}: no claim has been judged yet (place {{{{conclusions}}}} after the verdicts)", d.at())));
        }
        return Ok(block(html! { div.missing { "No claims judged: inputs are missing." } }));
    }
    Ok(block(html! { ul.conclusions { @for c in &ctx.claims { (c) } } }))
}
