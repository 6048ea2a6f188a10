//! The report's judgements: the verdict on each series of a figure (`{{verdict}}`), the paper's
//! claims gathered into a conclusion (`{{conclusions}}`), and the Boltzmann-level diagnosis that
//! sets MD and theory against DSMC of the Boltzmann equation (`{{diagnosis}}`). The statistics
//! are [`compare::Comparison::score`]'s; every judgement is an element whose attributes name its
//! tables and state its numbers, so that `paper --check` can recompute it.

use super::compare::{self, Comparison, DEFAULT_TOLERANCE, Outcome, Pairing, Score, claim_outcome, same};
use super::directive::Directive;
use super::html::{attr, block, text};
use super::numbers::{fixed, fmt_p, pct, repr, span};
use super::render::{
    Ctx, FigureInputs, Model, PointsSeries, ThAt, key_span, md_cells, pairing, pairing_attrs, points_series, th_span, tmpl,
    z_span,
};
use super::steady::md_reldiff_span;
use super::{ReportError, names};
use crate::quantity::MEASURED_SOURCE;
use crate::table::ReducedRow;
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

/// "at α = 0.80" or "at s = 1.20".
fn at_text(a: compare::At) -> String {
    match a.s {
        Some(s) => format!("s = {}", key_span("s", s, 2)),
        None => format!("α = {}", key_span("alpha", a.alpha, 2)),
    }
}

/// The sentence of the numbers a verdict rests on; `paper --check` finds each in the element's text.
pub fn significance_text(sc: &Score) -> String {
    let sig = &sc.significance;
    let law = match sig.method {
        Method::Independent => format!("χ² = {} over {} independent values of α", fixed(sig.chi2, 1), sig.points),
        Method::Hotelling { groups } => format!(
            "Hotelling T² = {} at {} lags spread over s = {}–{} (covariance from {groups} trajectories)",
            fixed(sig.chi2, 1),
            sig.points,
            fixed(sc.lags.first().copied().unwrap_or(f64::NAN), 1),
            fixed(sc.lags.last().copied().unwrap_or(f64::NAN), 1)
        ),
    };
    let resolved = if sig.resolved() { "resolved" } else { "not resolved" };
    format!("{law}, p = {} ({resolved})", fmt_p(sig.p_value))
}

pub fn size_text(sc: &Score) -> String {
    let of = if sc.two_time() { " of the curve's value at s = 0" } else { "" };
    format!("largest deviation {}{of} (tolerance {})", pct(sc.size), pct(sc.tolerance))
}

/// Attributes of a verdict element: where its inputs are and what it states.
fn verdict_attrs(fig: &FigureInputs, p: &Pairing, sc: &Score) -> Vec<(&'static str, String)> {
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

fn attrs_html(a: &[(&str, String)]) -> String {
    a.iter().map(|(k, v)| format!(" data-{k}=\"{}\"", attr(v))).collect()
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
) -> String {
    let p = &c.pairing;
    let mut a = verdict_attrs(fig, p, sc);
    let qn = names::quantity_html(&ps.quantity);
    let at = ps.alpha.map(names::at_alpha_html).unwrap_or_default();
    let figure = if with_figure { format!(" (Fig. {})", names::figure_number(&fig.name)) } else { String::new() };
    let src = if ps.source == "md" { String::new() } else { format!("{} ", ps.source.to_uppercase()) };
    let worst = z_span(fig, p, sc.worst_at.alpha, sc.worst_at.s, sc.worst_z).replacen(
        "data-kind=\"z\"",
        "data-kind=\"z\" data-abs=\"1\"",
        1,
    );
    let unscored = match c.unscored() {
        0 => String::new(),
        n => format!("; {n} point(s) without theory or error bar not scored"),
    };
    let claim_html = match claim {
        None => String::new(),
        Some((cl, o)) => {
            a.push(("claim", if cl.agrees { "agrees" } else { "deviates" }.to_string()));
            a.push(("outcome", o.name().to_string()));
            let detail = if o == Outcome::InPart && cl.agrees {
                let off: Vec<String> = c
                    .point_verdicts(sc.tolerance)
                    .into_iter()
                    .filter(|(_, v)| *v == compare::Verdict::Differs)
                    .map(|(al, _)| key_span("alpha", al, 2))
                    .collect();
                if off.is_empty() {
                    " (no single α differs on its own: the difference is resolved only jointly)".to_string()
                } else {
                    format!(" (it differs at α = {})", off.join(", "))
                }
            } else {
                String::new()
            };
            format!(
                " — the paper says it {}: <span class=\"{}\">{}</span>{detail}",
                if cl.agrees { "agrees" } else { "deviates" },
                o.class(),
                o.name()
            )
        }
    };
    format!(
        "<li data-kind=\"verdict\"{}><span class=\"badge {v}\">{v}</span> {src}{}{}{figure} against <em>{}</em>: {}; {} at {}; \
        largest |z| = {worst} at {}{unscored}{claim_html}.</li>",
        attrs_html(&a),
        qn,
        at,
        text(&m.label),
        text(&significance_text(sc)),
        text(&size_text(sc)),
        at_text(sc.size_at),
        at_text(sc.worst_at),
        v = sc.verdict.name(),
    )
}

/// `{{verdict fig [expect=q@route:agrees|deviates,…] [tol=3] [s_min=] [s_max=] [extra=q,q]}}`.
pub(super) fn verdict_directive(ctx: &mut Ctx, d: &Directive) -> Result<String, ReportError> {
    d.only(1..=1, &["expect", "s_min", "s_max", "tol", "extra", "only"]).map_err(tmpl)?;
    let name = d.arg(0, "figure").map_err(tmpl)?.to_string();
    let (smin, smax) = (d.opt_f64("s_min").map_err(tmpl)?, d.opt_f64("s_max").map_err(tmpl)?);
    let s_range = (smin.is_some() || smax.is_some()).then(|| (smin.unwrap_or(f64::NEG_INFINITY), smax.unwrap_or(f64::INFINITY)));
    let tol = tolerance(d)?;
    let claims = parse_claims(d)?;
    let list = |k: &str| -> Vec<String> { d.opts.get(k).map(|e| e.split(',').map(str::to_string).collect()).unwrap_or_default() };
    // `only=`: just these quantities of the reduced table (as `extra`), not the panels' series
    let only = list("only");
    let extra = if only.is_empty() { list("extra") } else { only.clone() };
    let fig = ctx.fig(&name, d)?;
    let (Some(theory), Some(reduced)) = (fig.theory.as_deref(), fig.reduced.as_deref()) else {
        let s = ctx.miss(format!("tables of {name} (see above): no verdict without them"));
        return Ok(block(&s));
    };
    let mut items = String::new();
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
                items += &format!(
                    "<li>{} against <em>{}</em>: no point with both a theory value and an error bar.</li>",
                    names::quantity_html(&ps.quantity),
                    text(&m.label)
                );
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
            items += &verdict_item(fig, &ps, m, &c, &sc, outcome, false);
            if outcome.is_some() {
                for_conclusions.push(verdict_item(fig, &ps, m, &c, &sc, outcome, true));
            }
        }
    }
    for (i, cl) in claims.iter().enumerate() {
        if !used[i] {
            return Err(tmpl(format!(
                "{}: expect names {}@{}, which figure {name} does not compare",
                d.at(),
                cl.quantity,
                cl.route
            )));
        }
    }
    ctx.claims.extend(for_conclusions);
    let range = match s_range {
        Some((lo, hi)) => format!(
            " Only lags with {} ≤ s ≤ {} are scored.",
            if lo.is_finite() { fixed(lo, 1) } else { "−∞".into() },
            if hi.is_finite() { fixed(hi, 1) } else { "∞".into() }
        ),
        None => String::new(),
    };
    let summary = if claims.is_empty() {
        String::new()
    } else {
        format!(" Of the paper's {} claim(s) about this figure, {held} hold(s) and {part} hold(s) in part.", claims.len())
    };
    Ok(block(&format!(
        "<div class=\"verdict\" id=\"verdict-{name}{}\"><strong>Verdict (computed).</strong> {} Tolerance of this figure's \
        claims: {}.{range}{summary}<ul>{items}</ul></div>",
        if only.is_empty() { "" } else { "-only" },
        rule_text(),
        pct(tol)
    )))
}

/// The verdict rule in words, shown in every verdict box.
pub fn rule_text() -> String {
    format!(
        "Rule (<a href=\"#how-to-read-this-report\">how to read</a>): <em>agrees</em> if the difference is not resolved \
         (p ≥ {P_RESOLVED}, i.e. within 3σ), <em>close</em> if it is resolved but its size is within the tolerance, \
         <em>differs</em> otherwise."
    )
}

/// `{{conclusions}}`: every claim judged by the verdict directives above it, in page order.
pub(super) fn conclusions_directive(ctx: &mut Ctx, d: &Directive) -> Result<String, ReportError> {
    d.only(0..=0, &[]).map_err(tmpl)?;
    if ctx.claims.is_empty() {
        if ctx.missing.is_empty() {
            return Err(tmpl(format!("{}: no claim has been judged yet (place {{{{conclusions}}}} after the verdicts)", d.at())));
        }
        return Ok(block("<div class=\"missing\">No claims judged: inputs are missing.</div>"));
    }
    Ok(block(&format!("<ul class=\"conclusions\">{}</ul>", ctx.claims.join(""))))
}

/// A verdict cell of a points series against a theory route (the checker recomputes it).
fn verdict_cell(fig: &FigureInputs, p: &Pairing, sc: &Score) -> String {
    format!(
        "<td class=\"l\" data-kind=\"verdict\"{}><span class=\"badge {v}\">{v}</span> {}, p = {}</td>",
        attrs_html(&verdict_attrs(fig, p, sc)),
        pct(sc.size),
        text(&fmt_p(sc.significance.p_value)),
        v = sc.verdict.name()
    )
}

/// A verdict cell of one source against another (the checker recomputes it from `a`).
fn sources_cell(a: &[(&str, String)], sc: &Score) -> String {
    format!(
        "<td class=\"l\" data-kind=\"sources\"{}><span class=\"badge {v}\">{v}</span> {}, p = {}</td>",
        attrs_html(a),
        pct(sc.size),
        text(&fmt_p(sc.significance.p_value)),
        v = sc.verdict.name()
    )
}

/// The z of one source against another at one α, tagged for the checker.
fn zsrc_span(fig: &FigureInputs, a: &ReducedRow, b: &ReducedRow) -> String {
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

/// The diagnosis at every α of one quantity.
fn detail_rows(fig: &FigureInputs, ps: &PointsSeries, reduced: &[ReducedRow], theory: &[crate::table::TheoryRow]) -> String {
    let mut out = String::new();
    let rows = |src: &str| {
        let mut v: Vec<&ReducedRow> =
            reduced.iter().filter(|r| r.source == src && r.quantity == ps.quantity && r.s.is_none()).collect();
        v.sort_by(|x, y| x.alpha.total_cmp(&y.alpha));
        v
    };
    let dsmc = rows("dsmc");
    let measured = rows(MEASURED_SOURCE);
    for md in rows("md") {
        let Some(ds) = dsmc.iter().find(|r| same(r.alpha, md.alpha)) else { continue };
        let measured_cells = match measured.iter().find(|r| same(r.alpha, md.alpha)) {
            Some(me) => format!("{}<td>{}</td>", md_cells(fig, me), zsrc_span(fig, me, ds)),
            None => "<td>—</td><td>—</td>".into(),
        };
        let mut th_cells = String::new();
        for route in ["paper", "exact"] {
            let m = Model { th_q: ps.quantity.clone(), route: route.into(), label: route.into() };
            let p = pairing(&PointsSeries { source: "dsmc".into(), ..ps.clone() }, &m, None);
            let c = compare::compare(reduced, theory, &p);
            th_cells += &match c.points.iter().find(|pt| same(pt.alpha, md.alpha)) {
                Some(pt) if pt.theory.is_some() && pt.z.is_some() => format!(
                    "<td>{}</td><td>{}</td>",
                    th_span(
                        &fig.theory_path,
                        ThAt { route, q: &ps.quantity, alpha: pt.alpha, s: None },
                        true,
                        pt.theory.expect("some"),
                        4,
                    ),
                    z_span(fig, &p, pt.alpha, None, pt.z.expect("some"))
                ),
                _ => "<td>—</td><td>—</td>".into(),
            };
        }
        out += &format!(
            "<tr><th class=\"l\">{}</th><td class=\"l\">{}</td>{}{}<td>{}</td><td>{}</td>{th_cells}{measured_cells}</tr>",
            names::quantity_html(&ps.quantity),
            key_span("alpha", md.alpha, 2),
            md_cells(fig, md),
            md_cells(fig, ds),
            md_reldiff_span(&fig.reduced_path.display().to_string(), md, ds),
            zsrc_span(fig, md, ds)
        );
    }
    out
}

/// `{{diagnosis fig fig …}}`: for each one-time quantity that a listed figure has from both MD
/// and DSMC, MD against DSMC (finite density and spatial modes) beside each theory route against
/// DSMC (the theory's own approximations).
pub(super) fn diagnosis_directive(ctx: &mut Ctx, d: &Directive) -> Result<String, ReportError> {
    d.only(1..=8, &["tol"]).map_err(tmpl)?;
    let tol = tolerance(d)?;
    let mut rows = String::new();
    let mut detail = String::new();
    let mut seen: Vec<String> = Vec::new();
    // (quantity, MD against DSMC, paper route against DSMC)
    type Reading = (String, compare::Verdict, Option<compare::Verdict>);
    let mut reading: Vec<Reading> = Vec::new();
    // (quantity, exact route against DSMC, measured route against DSMC, measured against exact)
    type MeasuredReading = (String, Option<compare::Verdict>, Option<compare::Verdict>, Option<compare::Verdict>);
    let mut measured_reading: Vec<MeasuredReading> = Vec::new();
    for name in &d.args {
        let fig = ctx.fig(name, d)?;
        let (Some(theory), Some(reduced)) = (fig.theory.as_deref(), fig.reduced.as_deref()) else {
            let s = ctx.miss(format!("tables of {name}: no diagnosis without them"));
            return Ok(block(&s));
        };
        let series = points_series(fig, &[]);
        for ps in series.iter().filter(|p| p.source == "dsmc" && !p.two_time && !p.quantity.ends_with("_bgk")) {
            if seen.contains(&ps.quantity) || !series.iter().any(|o| o.source == "md" && o.quantity == ps.quantity) {
                continue;
            }
            seen.push(ps.quantity.clone());
            let c = compare::compare_sources(reduced, &ps.quantity, "md", "dsmc");
            let Some(sc) = c.score(None, tol).map_err(ReportError::Input)? else { continue };
            let a = vec![
                ("table", fig.reduced_path.display().to_string()),
                ("src", "md".to_string()),
                ("ref", "dsmc".to_string()),
                ("q", ps.quantity.clone()),
                ("tol", repr(tol)),
                ("verdict", sc.verdict.name().to_string()),
                ("p", repr(sc.significance.p_value)),
                ("chi2", repr(sc.significance.chi2)),
                ("points", sc.significance.points.to_string()),
                ("size", repr(sc.size)),
            ];
            let md_cell = sources_cell(&a, &sc);
            // the `measured` route against DSMC: what the closure and the modes leave out
            let cm = compare::compare_sources(reduced, &ps.quantity, MEASURED_SOURCE, "dsmc");
            let (measured_cell, measured_verdict) = match cm.score(None, tol).map_err(ReportError::Input)? {
                Some(scm) => {
                    let am = vec![
                        ("table", fig.reduced_path.display().to_string()),
                        ("src", MEASURED_SOURCE.to_string()),
                        ("ref", "dsmc".to_string()),
                        ("q", ps.quantity.clone()),
                        ("tol", repr(tol)),
                        ("verdict", scm.verdict.name().to_string()),
                        ("p", repr(scm.significance.p_value)),
                        ("chi2", repr(scm.significance.chi2)),
                        ("points", scm.significance.points.to_string()),
                        ("size", repr(scm.size)),
                    ];
                    (sources_cell(&am, &scm), Some(scm.verdict))
                }
                None => ("<td>—</td>".to_string(), None),
            };
            let mut th_cells = String::new();
            let (mut paper_verdict, mut exact_verdict) = (None, None);
            for route in ["paper", "exact"] {
                let m = ps.models.iter().find(|m| m.route == route && m.th_q == ps.quantity);
                th_cells += &match m {
                    Some(m) => {
                        let p = pairing(ps, m, None);
                        let c = compare::compare(reduced, theory, &p);
                        match c.score(None, tol).map_err(ReportError::Input)? {
                            Some(sc) => {
                                if route == "paper" {
                                    paper_verdict = Some(sc.verdict);
                                } else {
                                    exact_verdict = Some(sc.verdict);
                                }
                                verdict_cell(fig, &p, &sc)
                            }
                            None => "<td>—</td>".into(),
                        }
                    }
                    None => "<td>—</td>".into(),
                };
            }
            // the measured route against the exact route (the same system with the JR inputs): is what
            // the one-particle inputs change resolved at the measured route's own error bars?
            let exact_model = ps.models.iter().find(|m| m.route == "exact" && m.th_q == ps.quantity);
            let (vs_exact_cell, vs_exact) = match (exact_model, measured_verdict) {
                (Some(m), Some(_)) => {
                    let p = pairing(&PointsSeries { source: MEASURED_SOURCE.into(), ..ps.clone() }, m, None);
                    match compare::compare(reduced, theory, &p).score(None, tol).map_err(ReportError::Input)? {
                        Some(sc) => (verdict_cell(fig, &p, &sc), Some(sc.verdict)),
                        None => ("<td>—</td>".to_string(), None),
                    }
                }
                _ => ("<td>—</td>".to_string(), None),
            };
            rows += &format!(
                "<tr><th class=\"l\">{} (Fig. {})</th>{md_cell}{th_cells}{measured_cell}{vs_exact_cell}</tr>",
                names::quantity_html(&ps.quantity),
                names::figure_number(name)
            );
            reading.push((ps.quantity.clone(), sc.verdict, paper_verdict));
            measured_reading.push((ps.quantity.clone(), exact_verdict, measured_verdict, vs_exact));
            detail += &detail_rows(fig, ps, reduced, theory);
        }
    }
    if rows.is_empty() {
        return Err(tmpl(format!("{}: none of the figures has a quantity from both MD and DSMC", d.at())));
    }
    let list = |pred: &dyn Fn(&Reading) -> bool| {
        let v: Vec<String> = reading.iter().filter(|r| pred(r)).map(|r| names::quantity_html(&r.0)).collect();
        if v.is_empty() { "none".to_string() } else { v.join(", ") }
    };
    use compare::Verdict::{Agrees, Close, Differs};
    let shared = |r: &Reading| r.1 != Differs && r.2 == Some(Differs);
    let n_shared = reading.iter().filter(|r| shared(r)).count();
    let n_gap = reading.iter().filter(|r| r.2 == Some(Differs)).count();
    let summary = format!(
        "<p class=\"reading\"><strong>Reading (computed from the table by this rule:</strong> a gap between theory and MD that \
        DSMC \
         shares — MD against DSMC agrees or is close while theory against DSMC differs — lies in the theory's approximations; a \
         gap \
         that DSMC does not share is a finite-density or spatial effect<strong>).</strong> MD against DSMC: no resolved \
         difference for \
         {}; resolved but within the tolerance for {}; larger for {}. The O(ε²) theory differs from DSMC for {}. Of these \
         {n_gap} gaps, \
         {n_shared} are shared by DSMC and are therefore the theory's own approximations, not finite-density effects: {}.</p>",
        list(&|r| r.1 == Agrees),
        list(&|r| r.1 == Close),
        list(&|r| r.1 == Differs),
        list(&|r| r.2 == Some(Differs)),
        list(&shared),
    );
    let mlist = |pred: &dyn Fn(&MeasuredReading) -> bool| {
        let v: Vec<String> = measured_reading.iter().filter(|r| pred(r)).map(|r| names::quantity_html(&r.0)).collect();
        if v.is_empty() { "none".to_string() } else { v.join(", ") }
    };
    let summary = if measured_reading.iter().any(|r| r.2.is_some()) {
        let not_differs = |v: Option<compare::Verdict>| matches!(v, Some(Agrees | Close));
        format!(
            "{summary}<p class=\"reading\"><strong>The one-particle inputs or the closure (same table, by this rule:</strong> \
            the \
             <code>measured</code> route is the exact route's correlation system fed with the one-particle inputs of the DSMC \
             itself \
             (T_ij, the moments, and the steady state the modes are linearised about) instead of the Jenkins–Richman \
             distribution and \
             the Grad steady state built on it. Where the exact route differs from DSMC, the measured route does not, and the \
             two \
             routes differ from each other, the gap is the theory's one-particle inputs'; where the measured route differs from \
             DSMC \
             as well, the closure aprox2 or the mode structure leave a resolved gap; \"does not differ\" means no difference \
             resolved \
             at the measured route's own error bars, which are comparable to DSMC's<strong>).</strong> \
             The exact route differs from DSMC for {}. The gap is the one-particle inputs' for {}; the closure or the modes \
             leave a \
             resolved gap for {}; the measured route resolves neither reading for {}.</p>",
            mlist(&|r| r.1 == Some(Differs)),
            mlist(&|r| r.1 == Some(Differs) && not_differs(r.2) && r.3 == Some(Differs)),
            mlist(&|r| r.2 == Some(Differs)),
            mlist(&|r| r.1 == Some(Differs) && not_differs(r.2) && r.3 != Some(Differs)),
        )
    } else {
        summary
    };
    Ok(block(&format!(
        "<table class=\"data diagnosis\" id=\"diagnosis\"><caption>The Boltzmann-level diagnosis. DSMC solves the Boltzmann \
        equation \
         (no finite density, no spatial modes); MD − DSMC is what the Boltzmann description leaves out, theory − DSMC is \
         what the theory's approximations leave out. Each cell: the verdict over every α both series have (tolerance {}), \
         the largest relative deviation from DSMC, and the p-value (MD − DSMC and measured − DSMC: z with both error bars; the \
         last \
         column: the measured route against the exact route, with the measured route's error bars).</caption>\
         <thead><tr><th class=\"l\">quantity</th><th class=\"l\">MD against DSMC</th><th class=\"l\">theory (paper, O(ε²)) \
         against DSMC</th>\
         <th class=\"l\">theory (exact route) against DSMC</th><th class=\"l\">theory fed by DSMC's χ (measured) against \
         DSMC</th>\
         <th class=\"l\">measured against the exact route</th></tr></thead><tbody>{rows}</tbody></table>{summary}\
         <details><summary>At every α: MD, DSMC and the theory, with MD − DSMC and theory − DSMC</summary>\
         <table class=\"data diagnosis-detail\"><caption>Per α and quantity. MD − DSMC: relative difference and z with both \
         error \
         bars; theory: the value and z = (DSMC − theory)/stderr(DSMC); measured: the value and z = (measured − DSMC) with both \
         error bars.</caption><thead><tr><th class=\"l\">quantity</th><th class=\"l\">α</th>\
         <th>MD</th><th>DSMC</th><th>MD/DSMC − 1</th><th>z (MD − DSMC)</th><th>paper</th><th>z (DSMC)</th><th>exact</th><th>z \
         (DSMC)</th>\
         <th>measured</th><th>z (measured − DSMC)</th></tr></thead>\
         <tbody>{detail}</tbody></table></details>",
        pct(tol)
    )))
}
