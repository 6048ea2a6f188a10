//! What a figure compares: its points series (MD, DSMC) against the theory curves drawn in the
//! same panel, one [`Model`] per route of each theory quantity.

use super::compare::{Pairing, same};
use super::names;
use super::render::FigureInputs;
use crate::plot::spec::{SeriesSpec, XVar};
use crate::table::TheoryRow;

#[derive(Debug, Clone)]
pub struct Model {
    pub th_q: String,
    pub route: String,
    /// Markdown with LaTeX.
    pub label: String,
}

#[derive(Debug, Clone)]
pub struct PointsSeries {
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
                format!("{route}, ratio expanded to $O(\\varepsilon^2)$")
            } else if th_qs.iter().any(|t| t.ends_with("_bgk")) {
                format!("JR {route}")
            } else if route == "exact" {
                route.clone()
            } else {
                format!("{route}, ratio of the $O(\\varepsilon^2)$ forms")
            };
            models.push(Model { th_q: tq.clone(), route: route.clone(), label });
        }
    }
    (models, identical)
}

/// The figure's points series (MD and DSMC), each with the theory curves of its panel, then the
/// one-time quantities `extra` of its reduced table that no panel draws (source MD, every route).
pub fn points_series(fig: &FigureInputs, extra: &[String]) -> Vec<PointsSeries> {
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

pub fn pairing(ps: &PointsSeries, m: &Model, s_range: Option<(f64, f64)>) -> Pairing {
    Pairing {
        source: ps.source.clone(),
        quantity: ps.quantity.clone(),
        th_quantity: m.th_q.clone(),
        route: m.route.clone(),
        alpha: ps.alpha,
        s_range,
    }
}
