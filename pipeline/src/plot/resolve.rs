//! From a `[plot]` table and the tables to what is drawn: the selection of rows, nothing else.

use super::PlotError;
use super::palette::{self, Style};
use super::spec::{LegendPos, PanelSpec, PlotSpec, SeriesSpec, XVar, panel_id};
use super::tables::{Tables, same};
use super::ticks::{Scale, auto_range};

#[derive(Debug, Clone, PartialEq)]
pub struct Point {
    pub x: f64,
    pub y: f64,
    /// One standard error; `None` for curves.
    pub err: Option<f64>,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// `<panel>/<what>:<quantity>[@alpha]`, the name in the plotted-data CSV.
    pub key: String,
    pub label: String,
    pub style: Style,
    pub points: Vec<Point>,
    /// Trajectories behind each point (simulation series), for the caption.
    pub n_traj: Vec<i64>,
    /// Whether the legend shows it. Series with the same label share one legend entry; a series
    /// without points is a legend-only key.
    pub in_legend: bool,
}

impl Series {
    pub fn is_points(&self) -> bool {
        self.style.marker.is_some()
    }
    pub fn is_key(&self) -> bool {
        self.points.is_empty()
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct Panel {
    pub tag: Option<String>,
    pub x_label: String,
    pub y_label: String,
    pub x: Scale,
    pub y: Scale,
    pub legend: LegendPos,
    pub series: Vec<Series>,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Figure {
    pub name: String,
    pub size: (u32, u32),
    pub panels: Vec<Panel>,
    /// Facts about the selection worth a line in the caption (skipped optional series, points
    /// outside the axis range).
    pub remarks: Vec<String>,
}

pub(crate) fn style_of(s: &SeriesSpec) -> Style {
    let color = |c: &Option<String>| c.as_deref().and_then(|c| palette::parse_color(c).ok());
    match s {
        SeriesSpec::Points { quantity, source, color: c, marker, filled, .. } => {
            let mut st = palette::points_style(quantity, source);
            if let Some(c) = color(c) {
                st.color = c;
            }
            if let Some((m, f)) = st.marker.as_mut() {
                *m = marker.unwrap_or(*m);
                *f = filled.unwrap_or(*f);
            }
            st
        }
        SeriesSpec::Curve { quantity, route, color: c, line, .. } => {
            let mut st = palette::curve_style(quantity, route);
            st.color = color(c).unwrap_or(st.color);
            st.line = line.or(st.line);
            st
        }
        SeriesSpec::Slope { color: c, line, .. } => {
            let mut st = palette::slope_style();
            st.color = color(c).unwrap_or(st.color);
            st.line = line.or(st.line);
            st
        }
        SeriesSpec::Key { color: c, line, marker, filled, .. } => Style {
            color: color(c).unwrap_or(palette::BLACK),
            line: *line,
            marker: marker.map(|m| (m, filled.unwrap_or(true))),
            width: if marker.is_some() { 1.2 } else { 2.0 },
            size: 1.0,
        },
    }
}

/// Whether a row's `s` belongs to a panel with abscissa `x` (and the series' alpha).
fn row_x(x: XVar, want_alpha: Option<f64>, alpha: f64, s: Option<f64>) -> Option<f64> {
    match (x, s, want_alpha) {
        (XVar::Alpha, None, _) => Some(alpha),
        (XVar::S, Some(s), Some(a)) if same(a, alpha) => Some(s),
        _ => None,
    }
}

fn theory_one(t: &Tables, fig: &str, key: &str, route: &str, quantity: &str, alpha: f64) -> Result<f64, PlotError> {
    t.theory
        .iter()
        .find(|r| r.route == route && r.quantity == quantity && r.s.is_none() && same(r.alpha, alpha))
        .map(|r| r.value)
        .ok_or_else(|| PlotError::MissingData {
            figure: fig.into(),
            series: key.into(),
            table: "theory",
            filter: format!("route={route}, quantity={quantity}, alpha={alpha}, s empty"),
        })
}

/// y of a tabulated curve at `x`, interpolated linearly in log y (the curves decay exponentially).
fn interpolate(curve: &[(f64, f64)], x: f64) -> Option<f64> {
    curve.windows(2).find(|w| w[0].0 <= x && x <= w[1].0).map(|w| {
        let ((x0, y0), (x1, y1)) = (w[0], w[1]);
        let t = if x1 > x0 { (x - x0) / (x1 - x0) } else { 0.0 };
        if y0 > 0.0 && y1 > 0.0 { (y0.ln() + t * (y1.ln() - y0.ln())).exp() } else { y0 + t * (y1 - y0) }
    })
}

fn select(fig: &str, panel_x: XVar, key: &str, s: &SeriesSpec, t: &Tables) -> Result<(Vec<Point>, Vec<i64>), PlotError> {
    let missing =
        |table: &'static str, filter: String| PlotError::MissingData { figure: fig.into(), series: key.into(), table, filter };
    let where_x = |alpha: Option<f64>| match (panel_x, alpha) {
        (XVar::Alpha, _) => "s empty".to_string(),
        (XVar::S, a) => format!("alpha={}, s given", a.unwrap_or(f64::NAN)),
    };
    let mut out: Vec<(Point, i64)> = match s {
        SeriesSpec::Points { quantity, source, alpha, .. } => t
            .reduced
            .iter()
            .filter(|r| &r.source == source && &r.quantity == quantity)
            .filter_map(|r| {
                row_x(panel_x, *alpha, r.alpha, r.s).map(|x| {
                    let err = r.stderr.is_finite().then_some(r.stderr);
                    (Point { x, y: r.value, err: Some(err.unwrap_or(0.0)) }, r.n_traj)
                })
            })
            .collect(),
        SeriesSpec::Curve { quantity, route, alpha, .. } => t
            .theory
            .iter()
            .filter(|r| &r.route == route && &r.quantity == quantity)
            .filter_map(|r| row_x(panel_x, *alpha, r.alpha, r.s).map(|x| (Point { x, y: r.value, err: None }, 0)))
            .collect(),
        SeriesSpec::Key { .. } => vec![],
        SeriesSpec::Slope { rate, route, alpha, x_span, anchor_x, anchor_y, anchor_quantity, anchor_factor, .. } => {
            let r = theory_one(t, fig, key, route, rate, *alpha)?;
            let x0 = anchor_x.unwrap_or(x_span[0]);
            let y0 = match (anchor_y, anchor_quantity) {
                (Some(y), _) => *y,
                (None, Some(q)) => {
                    let mut curve: Vec<(f64, f64)> = t
                        .theory
                        .iter()
                        .filter(|row| &row.route == route && &row.quantity == q)
                        .filter_map(|row| row_x(panel_x, Some(*alpha), row.alpha, row.s).map(|x| (x, row.value)))
                        .collect();
                    curve.sort_by(|a, b| a.0.total_cmp(&b.0));
                    interpolate(&curve, x0)
                        .ok_or_else(|| missing("theory", format!("route={route}, quantity={q}, alpha={alpha}, s around {x0}")))?
                }
                (None, None) => unreachable!("validated: one anchor is given"),
            } * anchor_factor.unwrap_or(1.0);
            // A straight line on a log axis; sampled so that it is also right on a linear one.
            let n = 64;
            (0..=n)
                .map(|i| {
                    let x = x_span[0] + (x_span[1] - x_span[0]) * i as f64 / n as f64;
                    (Point { x, y: y0 * (-r * (x - x0)).exp(), err: None }, 0)
                })
                .collect()
        }
    };
    if out.is_empty() {
        let filter = match s {
            SeriesSpec::Points { quantity, source, alpha, .. } => {
                format!("source={source}, quantity={quantity}, {}", where_x(*alpha))
            }
            SeriesSpec::Curve { quantity, route, alpha, .. } => {
                format!("route={route}, quantity={quantity}, {}", where_x(*alpha))
            }
            SeriesSpec::Slope { .. } => "the slope's x_span".into(),
            SeriesSpec::Key { .. } => return Ok((vec![], vec![])),
        };
        return Err(missing(if matches!(s, SeriesSpec::Points { .. }) { "reduced" } else { "theory" }, filter));
    }
    out.sort_by(|a, b| a.0.x.total_cmp(&b.0.x));
    if let SeriesSpec::Points { every: Some(k), .. } = s {
        out = out.into_iter().step_by(*k).collect();
    }
    Ok(out.into_iter().unzip())
}

/// A panel around its series: axis ranges (given, or from the data), labels, tag.
pub(crate) fn panel(
    name: &str,
    i: usize,
    two: bool,
    p: &PanelSpec,
    series: Vec<Series>,
    remarks: &mut Vec<String>,
) -> Result<Panel, PlotError> {
    let xs = || series.iter().flat_map(|s| s.points.iter().map(|p| p.x));
    let ys = || {
        series.iter().flat_map(|s| {
            s.points.iter().flat_map(|p| {
                let e = p.err.unwrap_or(0.0);
                [p.y - e, p.y + e]
            })
        })
    };
    let bad = |what: &str| PlotError::Figure {
        figure: name.into(),
        msg: format!("panel {}: no finite data to choose the {what} range from; give it in [plot]", panel_id(i)),
    };
    let (x0, x1) = match p.x_range {
        Some([a, b]) => (a, b),
        None => auto_range(xs(), false, 0.04).ok_or_else(|| bad("x"))?,
    };
    let (y0, y1) = match p.y_range {
        Some([a, b]) => (a, b),
        None => auto_range(ys(), p.log_y, 0.06).ok_or_else(|| bad("y"))?,
    };
    let x = Scale::Linear { lo: x0, hi: x1 };
    let y = if p.log_y { Scale::Log10 { lo: y0, hi: y1 } } else { Scale::Linear { lo: y0, hi: y1 } };
    for s in &series {
        let outside = s.points.iter().filter(|q| !x.contains(q.x) || !y.contains(q.y)).count();
        if outside > 0 && s.is_points() {
            remarks.push(format!(
                "{outside} of {} points of “{}” ({}) lie outside the axis range and are not drawn.",
                s.points.len(),
                s.label,
                s.key
            ));
        }
    }
    let tag = p.tag.clone().or_else(|| two.then(|| format!("({})", panel_id(i))));
    let x_label = p.x_label.clone().unwrap_or_else(|| match p.x {
        XVar::Alpha => "α".into(),
        XVar::S => "s".into(),
    });
    Ok(Panel { tag, x_label, y_label: p.y_label.clone(), x, y, legend: p.legend, series })
}

/// Resolves every series of `spec` against the tables. A missing non-optional series is an error
/// naming the figure, the series and the filter that found nothing.
pub fn resolve(name: &str, spec: &PlotSpec, tables: &Tables) -> Result<Figure, PlotError> {
    let mut remarks = Vec::new();
    let mut panels = Vec::new();
    let two = spec.panels.len() > 1;
    for (i, p) in spec.panels.iter().enumerate() {
        let mut series = Vec::new();
        for s in &p.series {
            let key = format!("{}/{}", panel_id(i), s.key());
            let optional = matches!(s, SeriesSpec::Points { optional: true, .. } | SeriesSpec::Curve { optional: true, .. });
            match select(name, p.x, &key, s, tables) {
                Ok((points, n_traj)) => series.push(Series {
                    key,
                    label: s.label().to_string(),
                    style: style_of(s),
                    points,
                    n_traj,
                    in_legend: s.in_legend(),
                }),
                Err(PlotError::MissingData { .. }) if optional => {
                    remarks.push(format!("“{}” ({key}) is not drawn: the table has no rows for it.", s.label()));
                }
                Err(e) => return Err(e),
            }
        }
        panels.push(panel(name, i, two, p, series, &mut remarks)?);
    }
    Ok(Figure { name: name.into(), size: spec.canvas(), panels, remarks })
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::plot::tables::{ReducedRow, TheoryRow};

    pub(crate) fn synthetic_tables() -> Tables {
        let mut t = Tables::default();
        for (i, a) in [0.6, 0.7, 0.8, 0.9, 1.0].into_iter().enumerate() {
            let e2 = 1.0 - a * a;
            t.theory.push(TheoryRow {
                route: "paper".into(),
                alpha: a,
                quantity: "B22_0".into(),
                s: None,
                value: 1.0 + 0.8 * e2,
            });
            t.theory.push(TheoryRow {
                route: "exact".into(),
                alpha: a,
                quantity: "B22_0".into(),
                s: None,
                value: 1.0 + 0.85 * e2,
            });
            t.reduced.push(ReducedRow {
                source: "md".into(),
                alpha: a,
                quantity: "B22_0".into(),
                s: None,
                value: 1.0 + 0.9 * e2,
                stderr: 0.01 + 0.002 * i as f64,
                n_traj: 20,
            });
        }
        t.theory.push(TheoryRow { route: "exact".into(), alpha: 0.9, quantity: "lambda2".into(), s: None, value: 0.05 });
        for k in 0..=20 {
            let s = k as f64 * 5.0;
            t.theory.push(TheoryRow {
                route: "exact".into(),
                alpha: 0.9,
                quantity: "B22_s_norm".into(),
                s: Some(s),
                value: (-0.05 * s).exp(),
            });
            t.reduced.push(ReducedRow {
                source: "md".into(),
                alpha: 0.9,
                quantity: "B22_s_norm".into(),
                s: Some(s),
                value: (-0.052 * s).exp(),
                stderr: 0.01,
                n_traj: 20,
            });
        }
        t
    }

    pub(crate) fn synthetic_spec() -> PlotSpec {
        let t: toml::Table = r#"
            [plot]
            title = "synthetic"
            caption = "A synthetic two-panel figure."
            [[plot.panel]]
            x = "alpha"
            y_label = "B₂₂(0)"
            legend = "upper-right"
            [[plot.panel.series]]
            kind = "points"
            quantity = "B22_0"
            label = "MD"
            [[plot.panel.series]]
            kind = "curve"
            quantity = "B22_0"
            route = "paper"
            label = "theory, O(ε²)"
            [[plot.panel.series]]
            kind = "curve"
            quantity = "B22_0"
            route = "exact"
            label = "theory, exact in α"
            [[plot.panel.series]]
            kind = "curve"
            quantity = "B22_0"
            route = "printed"
            label = "as printed"
            optional = true
            [[plot.panel]]
            x = "s"
            y_label = "B₂₂(s)/B₂₂(0)"
            log_y = true
            legend = "lower-left"
            [[plot.panel.series]]
            kind = "points"
            quantity = "B22_s_norm"
            alpha = 0.9
            label = "MD"
            [[plot.panel.series]]
            kind = "curve"
            quantity = "B22_s_norm"
            route = "exact"
            alpha = 0.9
            label = "theory"
            [[plot.panel.series]]
            kind = "slope"
            rate = "lambda2"
            route = "exact"
            alpha = 0.9
            x_span = [40.0, 100.0]
            anchor_quantity = "B22_s_norm"
            anchor_factor = 2.0
            label = "slope −λ₂"
        "#
        .parse()
        .unwrap();
        PlotSpec::from_toml("synthetic.toml", t["plot"].clone()).unwrap()
    }

    #[test]
    fn selects_rows_sorted_and_skips_optional_series() {
        let f = resolve("syn", &synthetic_spec(), &synthetic_tables()).unwrap();
        let a = &f.panels[0];
        assert_eq!(a.series.len(), 3, "printed is optional and absent");
        assert!(f.remarks[0].contains("as printed"));
        assert_eq!(a.series[0].key, "a/md:B22_0");
        assert_eq!(a.series[0].points.len(), 5);
        assert!(a.series[0].points.windows(2).all(|w| w[0].x < w[1].x));
        assert_eq!(f.panels[1].series[0].points.len(), 21);
        assert_eq!(f.panels[1].series[0].points[0].err, Some(0.01));
        assert_eq!(f.panels[1].y, Scale::Log10 { lo: 0.001, hi: 10.0 });
    }

    #[test]
    fn slope_line_has_the_theory_rate_and_passes_through_its_anchor() {
        let f = resolve("syn", &synthetic_spec(), &synthetic_tables()).unwrap();
        let s = &f.panels[1].series[2];
        let (p, q) = (&s.points[0], s.points.last().unwrap());
        let slope = (q.y.ln() - p.y.ln()) / (q.x - p.x);
        assert!((slope + 0.05).abs() < 1e-12, "{slope}");
        // Anchored at x = 40 on the tabulated curve, times the factor 2.
        assert!((p.y - 2.0 * (-0.05f64 * 40.0).exp()).abs() < 1e-12);
    }

    /// `every = 4` keeps the first point and every fourth after it, in x
    /// order, with their values and error bars; `every = 1` keeps all.
    #[test]
    fn every_kth_point_of_a_long_series() {
        let all = resolve("syn", &synthetic_spec(), &synthetic_tables()).unwrap().panels[1].series[0].points.clone();
        for (k, want) in [(4usize, 6usize), (1, 21), (50, 1)] {
            let mut spec = synthetic_spec();
            if let SeriesSpec::Points { every, .. } = &mut spec.panels[1].series[0] {
                *every = Some(k);
            }
            let kept = resolve("syn", &spec, &synthetic_tables()).unwrap().panels[1].series[0].points.clone();
            assert_eq!(kept.len(), want, "every {k}");
            for (j, p) in kept.iter().enumerate() {
                assert_eq!(p, &all[j * k], "every {k}, point {j}");
            }
        }
    }

    #[test]
    fn missing_series_names_figure_series_and_filter() {
        let mut t = synthetic_tables();
        t.reduced.retain(|r| r.quantity != "B22_0");
        let e = resolve("syn", &synthetic_spec(), &t).unwrap_err().to_string();
        assert!(e.contains("figure syn") && e.contains("a/md:B22_0") && e.contains("source=md"), "{e}");
    }
}
