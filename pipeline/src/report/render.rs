//! The directives of `paper/*.md` turned into HTML from the tables, and the Markdown turned into
//! the page. Every number goes through [`numbers::span`], so the checker can read it back.

use super::compare::{self, Comparison, Pairing, Z_MARK, same};
use super::directive::{self, Directive, Piece};
use super::html::{self, attr, block, text};
use super::numbers::{decimals_for_stderr, fixed, repr, span};
use super::{Options, ReportError, base64, decomposition, names, provenance, steady, verdicts};
use crate::config::{FigureConfig, Figures};
use crate::plot::spec::{PlotSpec, SeriesSpec, XVar};
use crate::table::{self, ReducedRow, ReplicateRow, TheoryRow};
use pulldown_cmark::{CowStr, Event, HeadingLevel, Options as MdOptions, Parser, Tag, TagEnd};
use std::path::{Path, PathBuf};

/// A figure's config and tables; a table that is absent is `None` (and recorded as missing).
pub struct FigureInputs {
    pub name: String,
    pub config: FigureConfig,
    pub spec: PlotSpec,
    pub theory_path: PathBuf,
    pub theory: Option<Vec<TheoryRow>>,
    pub reduced_path: PathBuf,
    pub reduced: Option<Vec<ReducedRow>>,
    /// The jackknife replicates of the two-time rows (figures with two-time quantities only).
    pub replicates_path: PathBuf,
    pub replicates: Option<Vec<ReplicateRow>>,
}

/// The `.parquet` table if present, else the `.csv`; the `.parquet` path when neither exists.
fn table_path(data: &Path, section: &str, name: &str) -> PathBuf {
    let pq = data.join(section).join(format!("{name}.parquet"));
    let csv = data.join(section).join(format!("{name}.csv"));
    if !pq.is_file() && csv.is_file() { csv } else { pq }
}

pub(super) struct Ctx<'a> {
    pub opts: &'a Options,
    pub config: Figures,
    pub figs: Vec<FigureInputs>,
    pub errata: String,
    pub missing: Vec<String>,
    /// The paper's claims as judged by the verdicts rendered so far (for `{{conclusions}}`).
    pub claims: Vec<String>,
}

/// Two-time tables show the MD lag nearest to each of these s (all lags enter the verdict).
const S_TARGETS: [f64; 10] = [0.5, 1.0, 2.0, 3.0, 5.0, 8.0, 12.0, 16.0, 20.0, 25.0];

impl<'a> Ctx<'a> {
    pub fn load(opts: &'a Options) -> Result<Self, ReportError> {
        let config = Figures::load(&opts.figures_dir).map_err(|e| ReportError::Input(e.to_string()))?;
        let mut figs = Vec::new();
        let mut missing = Vec::new();
        for fc in &config.figures {
            let Some(spec) = PlotSpec::from_config_file(&fc.path).map_err(|e| ReportError::Input(e.to_string()))? else {
                continue;
            };
            let tname = fc.theory.as_ref().map(|t| t.name.clone()).unwrap_or_else(|| fc.name.clone());
            let rname = fc.reduced.as_ref().map(|r| r.name.clone()).unwrap_or_else(|| fc.name.clone());
            let theory_path = table_path(&opts.data, "theory", &tname);
            let reduced_path = table_path(&opts.data, "reduced", &rname);
            let theory = load_table(&theory_path, fc.theory.is_some(), "theory", &fc.name, &mut missing, table::read_theory)?;
            let reduced =
                load_table(&reduced_path, fc.reduced.is_some(), "reduced", &fc.name, &mut missing, table::read_reduced)?;
            let two_time = fc.reduced.as_ref().is_some_and(|r| r.quantities.iter().any(|q| q.is_two_time()));
            let replicates_path = table::replicates_path(&opts.data.join("reduced").join(&rname));
            let replicates = load_table(&replicates_path, two_time, "jackknife", &fc.name, &mut missing, table::read_replicates)?;
            figs.push(FigureInputs {
                name: fc.name.clone(),
                config: fc.clone(),
                spec,
                theory_path,
                theory,
                reduced_path,
                reduced,
                replicates_path,
                replicates,
            });
        }
        let errata =
            std::fs::read_to_string(&opts.errata).map_err(|e| ReportError::Io { path: opts.errata.clone(), source: e })?;
        Ok(Ctx { opts, config, figs, errata, missing, claims: Vec::new() })
    }

    pub(super) fn fig(&self, name: &str, d: &Directive) -> Result<&FigureInputs, ReportError> {
        self.figs.iter().find(|f| f.name == name).ok_or_else(|| {
            ReportError::Template(format!(
                "{}: no figure config `{name}` with a [plot] table (have: {})",
                d.at(),
                self.figs.iter().map(|f| f.name.as_str()).collect::<Vec<_>>().join(", ")
            ))
        })
    }

    pub(super) fn miss(&mut self, what: String) -> String {
        let html = format!("<div class=\"missing\">Missing input: <code>{}</code></div>", text(&what));
        if !self.missing.contains(&what) {
            self.missing.push(what);
        }
        html
    }
}

pub(super) fn tmpl(e: String) -> ReportError {
    ReportError::Template(e)
}

// ---------------------------------------------------------------------------------------------
// Spans: every number with where it came from

pub(super) fn md_span(path: &Path, r: &ReducedRow, field: &str, dp: usize) -> String {
    let mut a = vec![
        ("t", "reduced".to_string()),
        ("table", path.display().to_string()),
        ("src", r.source.clone()),
        ("q", r.quantity.clone()),
        ("alpha", repr(r.alpha)),
        ("field", field.to_string()),
    ];
    if let Some(s) = r.s {
        a.push(("s", repr(s)));
    }
    let v = match field {
        "stderr" => r.stderr.unwrap_or(f64::NAN),
        "n_traj" => r.n_traj as f64,
        _ => r.value,
    };
    span("value", &a, v, dp)
}

/// Where a theory value sits in its table: route, quantity, alpha and (two-time curves) s.
#[derive(Debug, Clone, Copy)]
pub(super) struct ThAt<'a> {
    pub route: &'a str,
    pub q: &'a str,
    pub alpha: f64,
    pub s: Option<f64>,
}

pub(super) fn th_span(path: &Path, at: ThAt, on_grid: bool, v: f64, dp: usize) -> String {
    let ThAt { route, q, alpha, s } = at;
    let mut a = vec![
        ("t", "theory".to_string()),
        ("table", path.display().to_string()),
        ("src", route.to_string()),
        ("q", q.to_string()),
        ("alpha", repr(alpha)),
        ("field", "value".to_string()),
    ];
    if let Some(s) = s {
        a.push(("s", repr(s)));
        if !on_grid {
            a.push(("interp", "lagrange4".to_string()));
        }
    }
    span("value", &a, v, dp)
}

/// The data attributes naming a pairing's tables and series, shared by every checkable number
/// that compares simulation with theory.
pub(super) fn pairing_attrs(fig: &FigureInputs, p: &Pairing) -> Vec<(&'static str, String)> {
    vec![
        ("table", fig.reduced_path.display().to_string()),
        ("thtable", fig.theory_path.display().to_string()),
        ("src", p.source.clone()),
        ("q", p.quantity.clone()),
        ("tq", p.th_quantity.clone()),
        ("route", p.route.clone()),
    ]
}

pub(super) fn z_span(fig: &FigureInputs, p: &Pairing, alpha: f64, s: Option<f64>, z: f64) -> String {
    let mut a = pairing_attrs(fig, p);
    a.push(("alpha", repr(alpha)));
    if let Some(s) = s {
        a.push(("s", repr(s)));
    }
    span("z", &a, z, 1)
}

pub(super) fn key_span(kind: &str, x: f64, dp: usize) -> String {
    span(kind, &[("value", repr(x))], x, dp)
}

// ---------------------------------------------------------------------------------------------
// What a figure compares: its points series against the theory curves of the same quantity

#[derive(Debug, Clone)]
pub(super) struct Model {
    pub th_q: String,
    pub route: String,
    pub label: String,
}

#[derive(Debug, Clone)]
pub(super) struct PointsSeries {
    pub quantity: String,
    pub source: String,
    pub alpha: Option<f64>,
    pub two_time: bool,
    pub models: Vec<Model>,
    /// Routes left out because they equal another route at every tabulated point.
    pub identical: Vec<(String, String)>,
}

/// The theory models of a points series: each route of each theory quantity in `th_qs` (the
/// series' own and its variants drawn in the same panel: `_bgk`, the BGK one-particle moments;
/// `_eps2`, a normalised curve with the ratio expanded to O(ε²)), leaving out a model equal to an
/// earlier one everywhere.
fn models_for(theory: &[TheoryRow], th_qs: &[String], alpha: Option<f64>) -> (Vec<Model>, Vec<(String, String)>) {
    let mut models: Vec<Model> = Vec::new();
    let mut identical = Vec::new();
    let in_scope = |r: &&TheoryRow| alpha.is_none_or(|a| same(a, r.alpha));
    for tq in th_qs {
        let rows: Vec<&TheoryRow> = theory.iter().filter(|r| &r.quantity == tq).filter(in_scope).collect();
        let mut routes: Vec<String> = rows.iter().map(|r| r.route.clone()).collect();
        routes.sort_by_key(|r| names::route_rank(r));
        routes.dedup();
        for route in &routes {
            let mine: Vec<&&TheoryRow> = rows.iter().filter(|r| &r.route == route).collect();
            // A model equal to an earlier one everywhere adds a column of the same numbers.
            if let Some(prev) = models.iter().find(|m| {
                mine.iter().all(|r| {
                    theory.iter().any(|o| {
                        o.route == m.route && o.quantity == m.th_q && same(o.alpha, r.alpha) && o.s == r.s && o.value == r.value
                    })
                })
            }) {
                let what = |q: &str, r: &str| if q == tq { r.to_string() } else { format!("{r} ({})", names::quantity(q)) };
                identical.push((what(tq, route), what(&prev.th_q, &prev.route)));
                continue;
            }
            let label = if th_qs.len() == 1 {
                route.clone()
            } else if tq.ends_with("_bgk") {
                format!("BGK {route}")
            } else if tq.ends_with("_eps2") {
                format!("{route}, ratio expanded to O(ε²)")
            } else if th_qs.iter().any(|t| t.ends_with("_bgk")) {
                format!("JR {route}")
            } else if route == "exact" {
                route.clone()
            } else {
                format!("{route}, ratio of the O(ε²) forms")
            };
            models.push(Model { th_q: tq.clone(), route: route.clone(), label });
        }
    }
    (models, identical)
}

/// The figure's points series (MD and DSMC), each with the theory curves of its panel, then the
/// one-time quantities `extra` of its reduced table that no panel draws (source MD, every route).
pub(super) fn points_series(fig: &FigureInputs, extra: &[String]) -> Vec<PointsSeries> {
    let theory = fig.theory.as_deref().unwrap_or(&[]);
    let mut out: Vec<PointsSeries> = Vec::new();
    for panel in &fig.spec.panels {
        for s in &panel.series {
            let SeriesSpec::Points { quantity, source, alpha, .. } = s else { continue };
            // the `measured` route's points are theory, read by the diagnosis, not scored against curves
            if source == crate::quantity::MEASURED_SOURCE {
                continue;
            }
            if out.iter().any(|o| &o.quantity == quantity && &o.source == source && o.alpha == *alpha) {
                continue;
            }
            let mut th_qs = vec![quantity.clone()];
            for c in &panel.series {
                if let SeriesSpec::Curve { quantity: cq, .. } = c
                    && cq != quantity
                    && (cq.strip_suffix("_bgk") == Some(quantity) || cq.strip_suffix("_eps2") == Some(quantity))
                    && !th_qs.contains(cq)
                {
                    th_qs.push(cq.clone());
                }
            }
            let (models, identical) = models_for(theory, &th_qs, *alpha);
            out.push(PointsSeries {
                quantity: quantity.clone(),
                source: source.clone(),
                alpha: *alpha,
                two_time: panel.x == XVar::S,
                models,
                identical,
            });
        }
    }
    for q in extra {
        if out.iter().any(|o| &o.quantity == q && o.source == "md") {
            continue;
        }
        let mut th_qs = vec![q.clone()];
        let bgk = format!("{q}_bgk");
        if theory.iter().any(|r| r.quantity == bgk) {
            th_qs.push(bgk);
        }
        let (models, identical) = models_for(theory, &th_qs, None);
        out.push(PointsSeries { quantity: q.clone(), source: "md".into(), alpha: None, two_time: false, models, identical });
    }
    out
}

pub(super) fn pairing(ps: &PointsSeries, m: &Model, s_range: Option<(f64, f64)>) -> Pairing {
    Pairing {
        source: ps.source.clone(),
        quantity: ps.quantity.clone(),
        th_quantity: m.th_q.clone(),
        route: m.route.clone(),
        alpha: ps.alpha,
        s_range,
    }
}

fn z_cell(fig: &FigureInputs, p: &Pairing, pt: &compare::Point) -> String {
    match pt.z {
        Some(z) => {
            let class = if z.abs() < Z_MARK { "z-ok" } else { "z-bad" };
            format!("<td class=\"{class}\">{}</td>", z_span(fig, p, pt.alpha, pt.s, z))
        }
        None => "<td>—</td>".into(),
    }
}

fn th_cell(fig: &FigureInputs, m: &Model, pt: &compare::Point, theory: &[TheoryRow]) -> String {
    match pt.theory {
        Some(v) => {
            let on_grid = pt.s.is_none_or(|s| {
                theory.iter().any(|r| {
                    r.route == m.route && r.quantity == m.th_q && same(r.alpha, pt.alpha) && r.s.is_some_and(|g| same(g, s))
                })
            });
            format!(
                "<td>{}</td>",
                th_span(&fig.theory_path, ThAt { route: &m.route, q: &m.th_q, alpha: pt.alpha, s: pt.s }, on_grid, v, 4)
            )
        }
        None => "<td>—</td>".into(),
    }
}

pub(super) fn md_cells(fig: &FigureInputs, r: &ReducedRow) -> String {
    let dp = decimals_for_stderr(r.stderr.unwrap_or(0.0));
    let err = match r.stderr {
        Some(_) => format!(" <span class=\"pm\">±</span> {}", md_span(&fig.reduced_path, r, "stderr", dp)),
        None => String::new(),
    };
    format!("<td>{}{err}</td>", md_span(&fig.reduced_path, r, "value", dp))
}

fn table_directive(ctx: &mut Ctx, d: &Directive) -> Result<String, ReportError> {
    d.only(1..=1, &["extra"]).map_err(tmpl)?;
    let extra: Vec<String> = d.opts.get("extra").map(|e| e.split(',').map(str::to_string).collect()).unwrap_or_default();
    let name = d.arg(0, "figure").map_err(tmpl)?.to_string();
    let fig = ctx.fig(&name, d)?;
    let (Some(theory), Some(reduced)) = (fig.theory.clone(), fig.reduced.clone()) else {
        let (tp, rp) = (fig.theory_path.clone(), fig.reduced_path.clone());
        let mut s = String::new();
        if !tp.is_file() {
            s += &ctx.miss(format!("{} (or .csv): theory table of {name} — run `make figures`", tp.display()));
        }
        if !rp.is_file() {
            s += &ctx.miss(format!("{} (or .csv): reduced table of {name} — run `make figures`", rp.display()));
        }
        return Ok(block(&s));
    };
    let fig = ctx.fig(&name, d)?;
    let num = names::figure_number(&name);
    let mut out = String::new();
    for ps in points_series(fig, &extra) {
        let comps: Vec<Comparison> =
            ps.models.iter().map(|m| compare::compare(&reduced, &theory, &pairing(&ps, m, None))).collect();
        let qn = names::quantity_html(&ps.quantity);
        let at = ps.alpha.map(names::at_alpha_html).unwrap_or_default();
        let identical = if ps.identical.is_empty() {
            String::new()
        } else {
            format!(
                " Not shown: {}.",
                ps.identical
                    .iter()
                    .map(|(a, b)| format!("route <code>{a}</code> equals <code>{b}</code> at every tabulated point"))
                    .collect::<Vec<_>>()
                    .join("; ")
            )
        };
        let first = if ps.two_time { "s" } else { "α" };
        let mut head1 = format!("<tr><th class=\"l\">{first}</th>");
        let mut head2 = "<tr><th></th>".to_string();
        if !ps.two_time {
            head1 += "<th>n</th><th>excl.</th>";
            head2 += "<th></th><th></th>";
        }
        head1 += &format!("<th>{} ({qn})</th>", text(&ps.source.to_uppercase()));
        head2 += "<th>mean ± stderr</th>";
        for m in &ps.models {
            head1 += &format!("<th colspan=\"2\">{}</th>", text(&m.label));
            head2 += "<th>theory</th><th>z</th>";
        }
        let mut rows = String::new();
        let md_rows: Vec<&ReducedRow> = {
            let mut v: Vec<&ReducedRow> = reduced
                .iter()
                .filter(|r| r.source == ps.source && r.quantity == ps.quantity && ps.alpha.is_none_or(|a| same(a, r.alpha)))
                .collect();
            v.sort_by(|a, b| (a.alpha, a.s.unwrap_or(0.0)).partial_cmp(&(b.alpha, b.s.unwrap_or(0.0))).expect("finite"));
            if ps.two_time {
                let mut chosen: Vec<&ReducedRow> = Vec::new();
                let smax = v.iter().filter_map(|r| r.s).fold(f64::NEG_INFINITY, f64::max);
                for t in S_TARGETS.iter().filter(|&&t| t <= smax + 0.5) {
                    if let Some(r) = v.iter().min_by(|a, b| {
                        (a.s.unwrap_or(0.0) - t).abs().partial_cmp(&(b.s.unwrap_or(0.0) - t).abs()).expect("finite")
                    }) && !chosen.iter().any(|c| std::ptr::eq(*c, *r))
                    {
                        chosen.push(r);
                    }
                }
                chosen
            } else {
                v
            }
        };
        for r in &md_rows {
            let mut row = String::from("<tr>");
            if ps.two_time {
                row += &format!("<td class=\"l\">{}</td>", key_span("s", r.s.unwrap_or(f64::NAN), 2));
            } else {
                row += &format!(
                    "<td class=\"l\">{}</td><td>{}</td>",
                    key_span("alpha", r.alpha, 2),
                    md_span(&fig.reduced_path, r, "n_traj", 0)
                );
                let excl = reduced
                    .iter()
                    .find(|u| u.quantity == crate::quantity::N_UNSTABLE && u.source == r.source && same(u.alpha, r.alpha));
                row += &match excl {
                    Some(u) => format!("<td>{}</td>", md_span(&fig.reduced_path, u, "value", 0)),
                    None => "<td>—</td>".into(),
                };
            }
            row += &md_cells(fig, r);
            for (m, c) in ps.models.iter().zip(&comps) {
                match c.points.iter().find(|p| same(p.alpha, r.alpha) && p.s == r.s) {
                    Some(pt) => {
                        row += &th_cell(fig, m, pt, &theory);
                        row += &z_cell(fig, &c.pairing, pt);
                    }
                    None => row += "<td>—</td><td>—</td>",
                }
            }
            row += "</tr>";
            rows += &row;
        }
        let n_all = reduced
            .iter()
            .filter(|r| r.source == ps.source && r.quantity == ps.quantity && ps.alpha.is_none_or(|a| same(a, r.alpha)))
            .count();
        let subset = if ps.two_time {
            format!(
                " Shown: the lags nearest to selected s; all {} lags enter the verdict. Theory interpolated in s (4-point \
                Lagrange) where the MD lag is off its grid.",
                n_all
            )
        } else {
            " n: independent trajectories used; excl.: trajectories flagged inhomogeneous and excluded.".into()
        };
        let z_rule = format!(
            "{}; {}",
            super::math::inline(r"z = (\mathrm{MD} - \mathrm{theory})/\mathrm{stderr}"),
            super::math::inline(&format!(r"|z| \ge {Z_MARK}"))
        );
        let id = format!("tab-{name}-{}{}", ps.quantity, ps.alpha.map(|a| format!("-{}", fixed(a, 2))).unwrap_or_default());
        out += &format!(
            "<table class=\"data\" id=\"{}\"><caption><b>Table {num}·{qn}{at}.</b> {}{} from <code>{}</code> against theory from \
            <code>{}</code>. {z_rule} in red.{subset}{identical}</caption>\
            <thead>{head1}</tr>{head2}</tr></thead><tbody>{rows}</tbody></table>\n",
            attr(&id),
            qn,
            at,
            text(&fig.reduced_path.display().to_string()),
            text(&fig.theory_path.display().to_string()),
        );
    }
    Ok(block(&out))
}

// ---------------------------------------------------------------------------------------------
// Figures

fn figure_directive(ctx: &mut Ctx, d: &Directive) -> Result<String, ReportError> {
    d.only(1..=1, &[]).map_err(tmpl)?;
    let name = d.arg(0, "figure").map_err(tmpl)?.to_string();
    let fig = ctx.fig(&name, d)?;
    let (title, caption, not_rep) = (fig.spec.title.clone(), fig.spec.caption.clone(), fig.spec.not_reproduced.clone());
    let out = &ctx.opts.figures_out;
    let (svg_p, csv_p, cap_p) =
        (out.join(format!("{name}.svg")), out.join(format!("{name}.csv")), out.join(format!("{name}.caption.md")));
    let mut missing = String::new();
    let read = |p: &Path| std::fs::read(p).ok();
    let img = match read(&svg_p) {
        Some(b) => format!(
            "<img alt=\"{}\" src=\"data:image/svg+xml;base64,{}\">",
            attr(&format!("Figure {}: {title}", names::figure_number(&name))),
            base64::encode(&b)
        ),
        None => {
            missing += &ctx.miss(format!("{}: figure {name} — run `make figures`", svg_p.display()));
            String::new()
        }
    };
    let data = match read(&csv_p) {
        Some(b) => format!(
            " Plotted data: <a download=\"{name}.csv\" href=\"data:text/csv;base64,{}\">{name}.csv</a>.",
            base64::encode(&b)
        ),
        None => {
            missing += &ctx.miss(format!("{}: plotted data of {name} — run `make figures`", csv_p.display()));
            String::new()
        }
    };
    let cap_file = match std::fs::read_to_string(&cap_p) {
        Ok(t) => format!(
            "<details><summary>Caption file written by <code>plot</code> ({})</summary>{}</details>",
            text(&cap_p.display().to_string()),
            markdown(&demote(&t, 3), false).0
        ),
        Err(_) => {
            missing += &ctx.miss(format!("{}: caption file of {name} — run `make figures`", cap_p.display()));
            String::new()
        }
    };
    let nr = if not_rep.is_empty() {
        String::new()
    } else {
        format!(" <em>Not reproduced:</em> {}", not_rep.iter().map(|n| text(n)).collect::<Vec<_>>().join(" "))
    };
    Ok(block(&format!(
        "<figure class=\"fig\" id=\"{name}\">{img}{missing}<figcaption><b>Figure {}.</b> {}{nr}<span \
        class=\"files\">{data}</span>{cap_file}</figcaption></figure>",
        names::figure_number(&name),
        inline_md(&caption)
    )))
}

// ---------------------------------------------------------------------------------------------
// Inline numbers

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
        Ok(format!("<span class=\"missing\">[{} — input missing]</span>", text(&at)))
    }
}

fn value_directive(ctx: &mut Ctx, d: &Directive) -> Result<String, ReportError> {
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
        Ok(match field {
            "stderr" => md_span(&fig.reduced_path, &r, "stderr", dp),
            "pm" => format!("{} ± {}", md_span(&fig.reduced_path, &r, "value", dp), md_span(&fig.reduced_path, &r, "stderr", dp)),
            _ => md_span(&fig.reduced_path, &r, "value", dp),
        })
    } else {
        let alpha_row = fig
            .theory
            .as_ref()
            .and_then(|t| t.iter().find(|r| r.route == src && r.quantity == q && same(r.alpha, alpha)).map(|r| r.alpha))
            .unwrap_or(alpha);
        Ok(th_span(&fig.theory_path, ThAt { route: src, q, alpha: alpha_row, s: rs }, true, v, dp))
    }
}

fn reldiff_directive(ctx: &mut Ctx, d: &Directive) -> Result<String, ReportError> {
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
    let mut at = vec![
        ("table", fa.theory_path.display().to_string()),
        ("reftable", fb.theory_path.display().to_string()),
        ("q", q.to_string()),
        ("src", a.to_string()),
        ("ref", b.to_string()),
        ("alpha", repr(alpha)),
    ];
    if let (Some(sa), Some(sb)) = (sa, sb) {
        at.push(("s", repr(sa)));
        at.push(("refs", repr(sb)));
    }
    let sp = span("reldiff", &at, rel, dp);
    Ok(format!("{}{sp} %", if rel > 0.0 { "+" } else { "" }))
}

fn z_directive(ctx: &mut Ctx, d: &Directive) -> Result<String, ReportError> {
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
        Some((pt, z)) => Ok(z_span(fig, &p, pt.alpha, pt.s, z)),
        None => not_found(ctx, d),
    }
}

// ---------------------------------------------------------------------------------------------
// Errata

/// Erratum `n` of errata.md: the heading `### n. …`, or the whole paragraph of a list item `n. …`.
pub fn erratum_title(errata: &str, n: u32) -> Option<String> {
    let pre = format!("{n}. ");
    let lines: Vec<&str> = errata.lines().collect();
    for (i, l) in lines.iter().enumerate() {
        if let Some(t) = l.strip_prefix("### ").and_then(|h| h.strip_prefix(&pre)) {
            return Some(t.trim().to_string());
        }
        if let Some(t) = l.strip_prefix(&pre) {
            let mut out = t.trim().to_string();
            for c in &lines[i + 1..] {
                if c.trim().is_empty() || !c.starts_with(' ') {
                    break;
                }
                out.push(' ');
                out.push_str(c.trim());
            }
            return Some(out);
        }
    }
    None
}

fn erratum_directive(ctx: &mut Ctx, d: &Directive) -> Result<String, ReportError> {
    d.only(1..=1, &[]).map_err(tmpl)?;
    let n: u32 = d
        .arg(0, "erratum number")
        .map_err(tmpl)?
        .parse()
        .map_err(|_| tmpl(format!("{}: erratum number must be an integer", d.at())))?;
    let t = erratum_title(&ctx.errata, n)
        .ok_or_else(|| tmpl(format!("{}: {} has no erratum {n}", d.at(), ctx.opts.errata.display())))?;
    let stop = if t.ends_with('.') { "" } else { "." };
    Ok(format!(
        "<span class=\"erratum\" id=\"erratum-{n}\"><b>Erratum {n}</b> (<a href=\"#errata-md\">errata.md</a>): {}{stop}</span>",
        inline_md(&t)
    ))
}

/// `{{routes Q A B [from=] [alpha=] [s=1,2,5]}}`: two routes side by side, with the MD where it exists.
fn routes_directive(ctx: &mut Ctx, d: &Directive) -> Result<String, ReportError> {
    d.only(3..=3, &["from", "alpha", "s"]).map_err(tmpl)?;
    let (q, a, b) = (
        d.arg(0, "quantity").map_err(tmpl)?.to_string(),
        d.arg(1, "route").map_err(tmpl)?.to_string(),
        d.arg(2, "reference route").map_err(tmpl)?.to_string(),
    );
    let alpha = d.opt_f64("alpha").map_err(tmpl)?;
    let s_list: Option<Vec<f64>> = d
        .opts
        .get("s")
        .map(|v| {
            v.split(',')
                .map(|x| x.parse::<f64>().map_err(|_| tmpl(format!("{}: s must be a comma-separated list of numbers", d.at()))))
                .collect()
        })
        .transpose()?;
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
        return Ok(block(&ctx.miss(m)));
    };
    let reduced = fig.reduced.as_deref().unwrap_or(&[]);
    let qn = names::quantity_html(&q);
    let mut rows = String::new();
    let mut push = |alpha: f64, s: Option<f64>, md: Option<&ReducedRow>| {
        let ca = compare::curve(theory, &a, &q, alpha);
        let cb = compare::curve(theory, &b, &q, alpha);
        let (Some(va), Some(vb)) = (ca.and_then(|c| c.at(s)), cb.and_then(|c| c.at(s))) else { return };
        let mut r = format!(
            "<tr><td class=\"l\">{}</td>",
            match s {
                Some(s) => key_span("s", s, 2),
                None => key_span("alpha", alpha, 2),
            }
        );
        r += &format!(
            "<td>{}</td><td>{}</td>",
            th_span(&fig.theory_path, ThAt { route: &a, q: &q, alpha, s }, true, va, 4),
            th_span(&fig.theory_path, ThAt { route: &b, q: &q, alpha, s }, true, vb, 4)
        );
        let mut at = vec![
            ("table", fig.theory_path.display().to_string()),
            ("reftable", fig.theory_path.display().to_string()),
            ("q", q.clone()),
            ("src", a.clone()),
            ("ref", b.clone()),
            ("alpha", repr(alpha)),
        ];
        if let Some(s) = s {
            at.push(("s", repr(s)));
            at.push(("refs", repr(s)));
        }
        r += &format!("<td>{}</td>", span("reldiff", &at, 100.0 * (va / vb - 1.0), 1));
        match md {
            Some(m) => {
                r += &md_cells(fig, m);
                for route in [&a, &b] {
                    let p = Pairing {
                        source: m.source.clone(),
                        quantity: q.clone(),
                        th_quantity: q.clone(),
                        route: route.clone(),
                        alpha: Some(alpha),
                        s_range: None,
                    };
                    let th = if route == &a { va } else { vb };
                    r += &match compare::z(m.value, th, m.stderr) {
                        Some(z) => format!(
                            "<td class=\"{}\">{}</td>",
                            if z.abs() < Z_MARK { "z-ok" } else { "z-bad" },
                            z_span(fig, &p, alpha, s, z)
                        ),
                        None => "<td>—</td>".into(),
                    };
                }
            }
            None => r += "<td>—</td><td>—</td><td>—</td>",
        }
        rows += &(r + "</tr>");
    };
    let two_time = theory.iter().any(|r| r.quantity == q && r.s.is_some());
    if two_time {
        let alpha = alpha.ok_or_else(|| tmpl(format!("{}: {q} is two-time; give alpha=", d.at())))?;
        let grid: Vec<f64> = compare::curve(theory, &b, &q, alpha).map(|c| c.s).unwrap_or_default();
        for t in s_list.unwrap_or_else(|| S_TARGETS.to_vec()) {
            // snap to the theory grid: the comparison is between tabulated numbers
            if let Some(&g) = grid.iter().min_by(|x, y| (*x - t).abs().partial_cmp(&(*y - t).abs()).expect("finite")) {
                push(alpha, Some(g), None);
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
            push(al, None, md);
        }
    }
    let first = if two_time { "s" } else { "α" };
    Ok(block(&format!(
        "<table class=\"data\"><caption>{} by route <code>{a}</code> against <code>{b}</code>{}, from <code>{}</code>; Δ = \
        {a}/{b} − 1. \
         z = (MD − theory)/stderr under each route.</caption><thead><tr><th \
         class=\"l\">{first}</th><th>{a}</th><th>{b}</th><th>Δ (%)</th><th>MD</th><th>z ({a})</th><th>z \
         ({b})</th></tr></thead><tbody>{rows}</tbody></table>",
        qn,
        alpha.map(|x| format!(" at α = {}", fixed(x, 2))).unwrap_or_default(),
        text(&fig.theory_path.display().to_string())
    )))
}

fn errata_appendix(ctx: &Ctx) -> String {
    block(&format!("<section class=\"appendix\" id=\"errata-md\">{}</section>", markdown(&demote(&ctx.errata, 2), false).0))
}

// ---------------------------------------------------------------------------------------------
// Provenance and timings

fn timings_path(opts: &Options) -> PathBuf {
    opts.data.join("provenance").join("timings.tsv")
}

fn load_timings(ctx: &mut Ctx) -> Result<Option<Vec<provenance::Timing>>, ReportError> {
    let p = timings_path(ctx.opts);
    match std::fs::read_to_string(&p) {
        Ok(t) => {
            let mut all = provenance::parse_timings(&t).map_err(|e| ReportError::Input(format!("{}: {e}", p.display())))?;
            if let Some(rows) = ctx.opts.timing_rows {
                if rows > all.len() {
                    return Err(ReportError::Input(format!(
                        "{}: the page was built from {rows} timing records, the file has {}",
                        p.display(),
                        all.len()
                    )));
                }
                all.truncate(rows);
            }
            Ok(Some(all))
        }
        Err(_) => {
            ctx.miss(format!("{}: stage timings — run the stages through `scripts/timed` (`make figures`)", p.display()));
            Ok(None)
        }
    }
}

/// A stage time, with the number of timing records the page read (`rows`): the checker reads the
/// same records, so a stage that appends its own line later (`paper` itself) cannot make the
/// page and its check disagree.
fn timing_span(opts: &Options, stage: &str, secs: f64, rows: usize) -> String {
    let attrs = [("file", timings_path(opts).display().to_string()), ("stage", stage.to_string()), ("rows", rows.to_string())];
    span("timing", &attrs, secs, 0)
}

fn timing_minutes_span(opts: &Options, stage: &str, secs: f64, rows: usize) -> String {
    let attrs = [
        ("file", timings_path(opts).display().to_string()),
        ("stage", stage.to_string()),
        ("scale", "60".into()),
        ("rows", rows.to_string()),
    ];
    span("timing", &attrs, secs / 60.0, 1)
}

fn timings_directive(ctx: &mut Ctx, d: &Directive) -> Result<String, ReportError> {
    d.only(0..=0, &[]).map_err(tmpl)?;
    let Some(t) = load_timings(ctx)? else {
        let m = format!(
            "{}: stage timings — run the stages through `scripts/timed` (`make figures`)",
            timings_path(ctx.opts).display()
        );
        return Ok(block(&format!("<div class=\"missing\">Missing input: <code>{}</code></div>", text(&m))));
    };
    let mach = provenance::machine();
    let n = t.len();
    let mut rows = String::new();
    for (t, _) in provenance::latest(&t) {
        rows += &format!(
            "<tr><td class=\"l\"><code>{}</code></td><td>{}</td><td>{}</td><td class=\"l\">{}</td></tr>",
            text(&t.stage),
            timing_span(ctx.opts, &t.stage, t.seconds, n),
            timing_minutes_span(ctx.opts, &t.stage, t.seconds, n),
            if t.exit == 0 { "ok".to_string() } else { format!("failed (exit status <code>{}</code>)", t.exit) }
        );
    }
    Ok(block(&format!(
        "<table class=\"data timings\"><caption>Wall time of each stage (its longest successful run: the cost from scratch; \
        runs that hit the cache are shorter), from <code>{}</code>, measured on this machine ({} logical CPUs).</caption>\
         <thead><tr><th class=\"l\">stage</th><th>seconds</th><th>minutes</th><th \
             class=\"l\">status</th></tr></thead><tbody>{rows}</tbody></table>",
        text(&timings_path(ctx.opts).display().to_string()),
        mach.nproc
    )))
}

fn stage_time_directive(ctx: &mut Ctx, d: &Directive) -> Result<String, ReportError> {
    d.only(1..=1, &[]).map_err(tmpl)?;
    let stage = d.arg(0, "stage").map_err(tmpl)?.to_string();
    let Some(t) = load_timings(ctx)? else { return Ok("<span class=\"missing\">(timings missing)</span>".into()) };
    match provenance::latest(&t).into_iter().find(|(x, _)| x.stage == stage) {
        Some((x, _)) => Ok(format!("{} s", timing_span(ctx.opts, &stage, x.seconds, t.len()))),
        None => Ok(format!("<span class=\"missing\">(no timing recorded for stage <code>{}</code>)</span>", text(&stage))),
    }
}

fn provenance_directive(ctx: &mut Ctx, d: &Directive) -> Result<String, ReportError> {
    d.only(0..=0, &[]).map_err(tmpl)?;
    let opts = ctx.opts;
    let mut s = String::from("<div class=\"provenance\">");
    let git = match provenance::git(&opts.repo) {
        Some(g) => {
            let state = if g.dirty.is_empty() {
                "clean working tree".to_string()
            } else {
                let shown: Vec<String> = g.dirty.iter().take(12).map(|p| format!("<code>{}</code>", text(p))).collect();
                format!(
                    "<strong>dirty</strong>: {} path(s) differ from the commit ({}{})",
                    g.dirty.len(),
                    shown.join(", "),
                    if g.dirty.len() > 12 { ", …" } else { "" }
                )
            };
            format!("<code>{}</code>, {state}", text(&g.commit))
        }
        None => "not a git checkout (or git unavailable): the commit is unknown".into(),
    };
    let m = provenance::machine();
    let mem = m.mem_gib.map(|g| format!(", {} GiB memory", fixed(g, 1))).unwrap_or_default();
    s += &format!(
        "<table class=\"meta\"><tbody>\
         <tr><th class=\"l\">commit</th><td class=\"l\">{git}</td></tr>\
         <tr><th class=\"l\">statistics profile</th><td class=\"l\"><code>{}</code></td></tr>\
         <tr><th class=\"l\">engine versions</th><td class=\"l\">{}</td></tr>\
         <tr><th class=\"l\">machine</th><td class=\"l\">{} logical CPUs, {}{mem}, {}</td></tr>\
         <tr><th class=\"l\">report built by</th><td class=\"l\"><code>paper</code> of pipeline {}</td></tr>\
         </tbody></table>",
        opts.profile.name(),
        engine_versions(),
        m.nproc,
        text(&m.cpu),
        text(&m.os),
        env!("CARGO_PKG_VERSION")
    );
    // configs
    let hashes = provenance::config_hashes(&opts.figures_dir)
        .map_err(|e| ReportError::Io { path: opts.figures_dir.clone(), source: e })?;
    let mut rows = String::new();
    for (p, h) in &hashes {
        rows += &format!(
            "<tr><td class=\"l\"><code>{}</code></td><td class=\"l hash\"><span data-kind=\"blake3\" \
            data-file=\"{}\">{h}</span></td></tr>",
            text(&p.display().to_string()),
            attr(&p.display().to_string())
        );
    }
    s += &format!(
        "<table class=\"meta\"><caption>blake3 of each figure config.</caption><thead><tr><th class=\"l\">config</th><th \
        class=\"l\">blake3</th></tr></thead><tbody>{rows}</tbody></table>"
    );
    // runs and seeds
    let mut rows = String::new();
    let mut names: Vec<String> = ctx.figs.iter().flat_map(|f| f.config.runs.clone()).collect();
    names.sort();
    names.dedup();
    for name in &names {
        let run = ctx.config.runs.resolve(name, opts.profile).map_err(|e| ReportError::Input(e.to_string()))?;
        for &alpha in &run.alpha {
            let (key, cached) = match crate::simulate::job_for(&run, alpha, &opts.data) {
                Ok(job) => {
                    let man = crate::cache::read_manifest(&job.dir).ok();
                    let c = match man {
                        Some(m) if m.engine_version == m.spec.engine.version() => "cached".to_string(),
                        Some(m) => format!("cached, engine v{} ≠ v{}", m.engine_version, m.spec.engine.version()),
                        None => "not in cache".to_string(),
                    };
                    (job.key.0, c)
                }
                Err(e) => (format!("(no key: {e})"), String::new()),
            };
            rows += &format!(
                "<tr><td class=\"l\"><code>{}</code></td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td class=\"l \
                hash\">{}</td><td class=\"l\">{}</td></tr>",
                text(name),
                fixed(alpha, 2),
                run.n_particles,
                run.trajectories,
                run.base_seed,
                crate::cache::trajectory_seed(run.base_seed, alpha, 0),
                text(&key),
                text(&cached)
            );
        }
    }
    s += &format!(
        "<table class=\"meta\"><caption>Simulation runs of profile <code>{}</code> (<code>{}</code>): trajectory i at α has seed \
         <code>trajectory_seed(base_seed, α, i)</code> (blake3, <code>pipeline::cache</code>), independent of thread count and \
         sharding; \
         the run key hashes physics, numerics, seed and engine version.</caption>\
         <thead><tr><th class=\"l\">run</th><th>α</th><th>N</th><th>traj.</th><th>base seed</th><th>seed of traj. 0</th><th \
             class=\"l\">run key</th><th class=\"l\">cache</th></tr></thead><tbody>{rows}</tbody></table>",
        opts.profile.name(),
        text(&opts.figures_dir.join("runs.toml").display().to_string())
    );
    // inputs
    let mut rows = String::new();
    for f in &ctx.figs {
        for p in [&f.theory_path, &f.reduced_path] {
            let h = std::fs::read(p).map(|b| blake3::hash(&b).to_hex().to_string());
            rows += &match h {
                Ok(h) => format!(
                    "<tr><td class=\"l\"><code>{}</code></td><td class=\"l hash\"><span data-kind=\"blake3\" \
                    data-file=\"{}\">{h}</span></td></tr>",
                    text(&p.display().to_string()),
                    attr(&p.display().to_string())
                ),
                Err(_) => format!(
                    "<tr><td class=\"l\"><code>{}</code></td><td class=\"l\">missing</td></tr>",
                    text(&p.display().to_string())
                ),
            };
        }
    }
    s += &format!(
        "<table class=\"meta\"><caption>blake3 of each table the numbers above were read from.</caption><thead><tr><th \
        class=\"l\">table</th><th class=\"l\">blake3</th></tr></thead><tbody>{rows}</tbody></table>"
    );
    s += "</div>";
    Ok(block(&s))
}

// ---------------------------------------------------------------------------------------------
// Markdown

/// Shifts every ATX heading down by `by` levels (so an included document nests under the page's).
pub fn demote(md: &str, by: usize) -> String {
    let mut in_code = false;
    md.lines()
        .map(|l| {
            if l.trim_start().starts_with("```") {
                in_code = !in_code;
            }
            if !in_code && l.starts_with('#') {
                let n = l.chars().take_while(|&c| c == '#').count();
                format!("{}{}", "#".repeat((n + by).min(6)), &l[n..])
            } else {
                l.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("\n")
}

fn slug(s: &str) -> String {
    let mut out = String::new();
    for c in s.chars() {
        if c.is_alphanumeric() {
            out.extend(c.to_lowercase());
        } else if !out.ends_with('-') && !out.is_empty() {
            out.push('-');
        }
    }
    out.trim_end_matches('-').to_string()
}

/// Markdown to HTML. Headings get ids; returns the HTML, the h1 text and the h2 list `(id, text)`.
pub fn markdown(md: &str, with_ids: bool) -> (String, Option<String>, Vec<(String, String)>) {
    let mut opts = MdOptions::empty();
    opts.insert(MdOptions::ENABLE_TABLES);
    opts.insert(MdOptions::ENABLE_FOOTNOTES);
    opts.insert(MdOptions::ENABLE_STRIKETHROUGH);
    opts.insert(MdOptions::ENABLE_HEADING_ATTRIBUTES);
    opts.insert(MdOptions::ENABLE_MATH);
    // $...$ and $$...$$ become MathML (report::math)
    let events: Vec<Event> = Parser::new_ext(md, opts)
        .map(|e| match e {
            Event::InlineMath(t) => Event::InlineHtml(CowStr::from(super::math::mathml(&t, false))),
            Event::DisplayMath(t) => Event::InlineHtml(CowStr::from(super::math::mathml(&t, true))),
            e => e,
        })
        .collect();
    let mut out: Vec<Event> = Vec::with_capacity(events.len());
    let (mut h1, mut toc) = (None, Vec::new());
    let mut used: Vec<String> = Vec::new();
    let mut i = 0;
    while i < events.len() {
        if let Event::Start(Tag::Heading { level, id, classes, attrs }) = &events[i] {
            let mut j = i + 1;
            let mut t = String::new();
            while !matches!(events[j], Event::End(TagEnd::Heading(_))) {
                if let Event::Text(x) | Event::Code(x) = &events[j] {
                    t.push_str(x);
                }
                j += 1;
            }
            let id = match id {
                Some(id) => id.to_string(),
                None => {
                    let base = slug(&t);
                    let mut cand = base.clone();
                    let mut k = 2;
                    while used.contains(&cand) {
                        cand = format!("{base}-{k}");
                        k += 1;
                    }
                    cand
                }
            };
            used.push(id.clone());
            if *level == HeadingLevel::H1 && h1.is_none() {
                h1 = Some(t.clone());
            }
            if *level == HeadingLevel::H2 && with_ids {
                toc.push((id.clone(), t.clone()));
            }
            out.push(Event::Start(Tag::Heading {
                level: *level,
                id: if with_ids { Some(CowStr::from(id)) } else { None },
                classes: classes.clone(),
                attrs: attrs.clone(),
            }));
            i += 1;
            continue;
        }
        out.push(events[i].clone());
        i += 1;
    }
    let mut html = String::new();
    pulldown_cmark::html::push_html(&mut html, out.into_iter());
    (html, h1, toc)
}

/// Markdown of one paragraph, without the `<p>` wrapper.
fn inline_md(s: &str) -> String {
    let (h, _, _) = markdown(s, false);
    let h = h.trim();
    h.strip_prefix("<p>").and_then(|x| x.strip_suffix("</p>")).unwrap_or(h).to_string()
}

// ---------------------------------------------------------------------------------------------
// The page

pub struct Page {
    pub html: String,
    pub title: String,
    pub sections: Vec<String>,
    pub missing: Vec<String>,
}

pub fn render(opts: &Options) -> Result<Page, ReportError> {
    let src = std::fs::read_to_string(&opts.src).map_err(|e| ReportError::Io { path: opts.src.clone(), source: e })?;
    if src.contains(['\u{E000}', '\u{E001}']) {
        return Err(tmpl(format!("{}: holds U+E000 or U+E001, which the renderer reserves", opts.src.display())));
    }
    let pieces = directive::parse(&src).map_err(|e| tmpl(format!("{}: {e}", opts.src.display())))?;
    let mut ctx = Ctx::load(opts)?;
    let mut md = String::new();
    // each directive's HTML, and whether it is a block (html::block: a paragraph of its own)
    let mut outputs: Vec<(String, bool)> = Vec::new();
    for p in pieces {
        match p {
            Piece::Text(t) => md.push_str(&t),
            Piece::Directive(d) => {
                let h = match d.name.as_str() {
                    "figure" => figure_directive(&mut ctx, &d),
                    "table" => table_directive(&mut ctx, &d),
                    "verdict" => verdicts::verdict_directive(&mut ctx, &d),
                    "conclusions" => verdicts::conclusions_directive(&mut ctx, &d),
                    "diagnosis" => verdicts::diagnosis_directive(&mut ctx, &d),
                    "steady" => steady::steady_directive(&mut ctx, &d),
                    "decomposition" => decomposition::decomposition_directive(&mut ctx, &d),
                    "value" => value_directive(&mut ctx, &d),
                    "reldiff" => reldiff_directive(&mut ctx, &d),
                    "z" => z_directive(&mut ctx, &d),
                    "erratum" => erratum_directive(&mut ctx, &d),
                    "routes" => routes_directive(&mut ctx, &d),
                    "errata-appendix" => d.only(0..=0, &[]).map_err(tmpl).map(|_| errata_appendix(&ctx)),
                    "provenance" => provenance_directive(&mut ctx, &d),
                    "timings" => timings_directive(&mut ctx, &d),
                    "stage-time" => stage_time_directive(&mut ctx, &d),
                    "engine-version" => d.only(0..=0, &[]).map_err(tmpl).map(|_| engine_versions()),
                    "profile" => d.only(0..=0, &[]).map_err(tmpl).map(|_| format!("<code>{}</code>", opts.profile.name())),
                    other => Err(tmpl(format!("{}: unknown directive `{other}` (see paper/README.md)", d.at()))),
                }
                .map_err(|e| match e {
                    ReportError::Template(m) if !m.contains(&opts.src.display().to_string()) => {
                        tmpl(format!("{}: {m}", opts.src.display()))
                    }
                    e => e,
                })?;
                // A placeholder goes through the Markdown parser instead of the HTML, whose text
                // (numbers, MathML with its LaTeX annotation) Markdown would otherwise read as
                // emphasis, strike-through or math; the HTML replaces it afterwards.
                let core = h.trim();
                let at = h.len() - h.trim_start().len();
                md.push_str(&h[..at]);
                md.push_str(&placeholder(outputs.len()));
                md.push_str(&h[at + core.len()..]);
                outputs.push((core.to_string(), h.starts_with("\n\n")));
            }
        }
    }
    ctx.missing.sort();
    ctx.missing.dedup();
    if !ctx.missing.is_empty() && !opts.allow_missing {
        return Err(ReportError::Missing(ctx.missing.clone()));
    }
    let (mut body, h1, toc) = markdown(&md, true);
    if toc.iter().any(|t| t.1.contains('\u{E000}')) || h1.as_deref().is_some_and(|t| t.contains('\u{E000}')) {
        return Err(tmpl(format!("{}: a directive in a heading is not supported", opts.src.display())));
    }
    for (k, (h, is_block)) in outputs.iter().enumerate().rev() {
        let token = placeholder(k);
        if *is_block {
            body = body.replace(&format!("<p>{token}</p>"), h);
        }
        body = body.replace(&token, h);
    }
    if body.contains('\u{E000}') {
        return Err(tmpl(format!(
            "{}: a directive's output was lost (a directive inside a link or an attribute?)",
            opts.src.display()
        )));
    }
    let failed = super::math::failed_sources(&body);
    if !failed.is_empty() {
        return Err(tmpl(format!("{}: formula(s) that do not parse: {}", opts.src.display(), failed.join("; "))));
    }
    let title = h1.unwrap_or_else(|| "Reproduction report".into());
    let html = html::page(&title, &toc, &body, &html::warning_box(&ctx.missing));
    Ok(Page { html, title, sections: toc.into_iter().map(|t| t.1).collect(), missing: ctx.missing })
}

/// The stand-in for directive k's HTML while the page's Markdown is parsed: private-use
/// characters, which Markdown leaves alone and no template contains.
fn placeholder(k: usize) -> String {
    format!("\u{E000}{k}\u{E001}")
}

/// "EDMD v2, DSMC v2": the versions in every run key of the report.
fn engine_versions() -> String {
    format!("EDMD v{}, DSMC v{}", sim::EDMD_VERSION, sim::DSMC_VERSION)
}

/// Reads one of a figure's tables if it exists; a table the figure asks for but that is absent is
/// recorded in `missing` (reported together), not an immediate error.
fn load_table<T>(
    path: &Path,
    wanted: bool,
    what: &str,
    figure: &str,
    missing: &mut Vec<String>,
    read: impl Fn(&Path) -> Result<Vec<T>, table::TableError>,
) -> Result<Option<Vec<T>>, ReportError> {
    if path.is_file() {
        return read(path).map(Some).map_err(|e| ReportError::Input(e.to_string()));
    }
    if wanted {
        missing.push(format!("{} (or .csv): {what} table of {figure} — run `make figures`", path.display()));
    }
    Ok(None)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn demote_and_slug_and_titles() {
        assert_eq!(demote("# A\ntext\n```\n# not\n```\n### B", 2), "### A\ntext\n```\n# not\n```\n##### B");
        assert_eq!(slug("2. Theory: routes & errata"), "2-theory-routes-errata");
        let e = "### 1. `predictionB`, element B_22(0)\n\n8. `eq6`: bracket\n9. two\n   lines.\n";
        assert_eq!(erratum_title(e, 1).unwrap(), "`predictionB`, element B_22(0)");
        assert_eq!(erratum_title(e, 8).unwrap(), "`eq6`: bracket");
        assert_eq!(erratum_title(e, 9).unwrap(), "two lines.");
        assert!(erratum_title(e, 2).is_none());
    }

    #[test]
    fn markdown_ids_and_toc() {
        let (h, t, toc) = markdown("# Title\n\n## One\n\n## One\n\ntext {{x}}\n", true);
        assert_eq!(t.as_deref(), Some("Title"));
        assert_eq!(toc, vec![("one".to_string(), "One".to_string()), ("one-2".to_string(), "One".to_string())]);
        assert!(h.contains("<h2 id=\"one-2\">"), "{h}");
    }
}
