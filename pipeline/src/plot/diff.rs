//! Visual diffs for a failed figure check.
//!
//! - [`overlay`]: the figure redrawn from the two plotted-data files, the reference in grey under
//!   the fresh data in colour, every point that moved ringed in red.
//! - [`svg_overlay`]: for a figure whose data agree but whose SVG bytes do not (a style change),
//!   both SVGs stacked in one file, the reference tinted red and the fresh one blue at half
//!   opacity, so that what moved shows as colour fringes.

use super::PlotError;
use super::compare::Finding;
use super::palette::{self, MarkerKind, Style};
use super::plotted::Row;
use super::resolve::{self, Figure, Point, Series};
use super::spec::{PlotSpec, panel_id};

fn series_from_rows(key: &str, label: String, style: Style, rows: &[Row]) -> Option<Series> {
    let points: Vec<Point> = rows.iter().filter(|r| r.series == key).map(|r| Point { x: r.x, y: r.y, err: r.yerr }).collect();
    (!points.is_empty()).then(|| Series { key: key.to_string(), label, style, n_traj: vec![], points, in_legend: true })
}

/// The overlay figure of a failed data check.
pub fn overlay(name: &str, spec: &PlotSpec, reference: &[Row], fresh: &[Row], findings: &[Finding]) -> Result<Figure, PlotError> {
    let mut remarks = Vec::new();
    let mut panels = Vec::new();
    let two = spec.panels.len() > 1;
    for (i, p) in spec.panels.iter().enumerate() {
        let mut series = Vec::new();
        let mut fresh_series = Vec::new();
        let mut moved = Vec::new();
        for s in &p.series {
            let key = format!("{}/{}", panel_id(i), s.key());
            let style = resolve::style_of(s);
            let mut grey = style;
            grey.color = palette::Rgb(150, 150, 150);
            if let Some((m, _)) = grey.marker.as_mut() {
                grey.marker = Some((*m, false));
            }
            series.extend(series_from_rows(&key, s.label().to_string(), grey, reference).map(|mut r| {
                r.in_legend = false;
                r
            }));
            fresh_series.extend(series_from_rows(&key, s.label().to_string(), style, fresh));
            for f in findings {
                if let Finding::Moved { series: k, index, .. } | Finding::XMoved { series: k, index, .. } = f
                    && *k == key
                    && let Some(r) = fresh.iter().filter(|r| r.series == key).nth(*index)
                {
                    moved.push(Point { x: r.x, y: r.y, err: None });
                }
            }
        }
        // One legend entry for all of the reference, so the legend stays as small as the figure's.
        let grey = Style {
            color: palette::Rgb(150, 150, 150),
            line: Some(palette::LineKind::Solid),
            marker: Some((MarkerKind::Circle, false)),
            width: 1.6,
            size: 1.0,
        };
        series.push(Series {
            key: format!("{}/reference", panel_id(i)),
            label: "reference".into(),
            style: grey,
            points: vec![],
            n_traj: vec![],
            in_legend: true,
        });
        series.extend(fresh_series);
        if !moved.is_empty() {
            let style =
                Style { color: palette::ALERT, line: None, marker: Some((MarkerKind::Circle, false)), width: 1.6, size: 2.2 };
            series.push(Series {
                key: format!("{}/moved", panel_id(i)),
                label: format!("moved ({})", moved.len()),
                style,
                points: moved,
                n_traj: vec![],
                in_legend: true,
            });
        }
        panels.push(resolve::panel(name, i, two, p, series, &mut remarks)?);
    }
    Ok(Figure { name: format!("{name} (reference vs fresh)"), size: spec.canvas(), panels, remarks })
}

/// Both SVGs in one, for eyes: the reference red, the fresh one blue.
pub fn svg_overlay(reference: &str, fresh: &str) -> String {
    let header_end = |s: &str| s.find('>').map(|i| i + 1).unwrap_or(0);
    let size = &fresh[..header_end(fresh)];
    let body = |s: &str| {
        let s = &s[header_end(s)..];
        s.rfind("</svg>").map(|i| s[..i].to_string()).unwrap_or_default()
    };
    format!(
        "{size}\n<defs>\
         <filter id=\"red\"><feColorMatrix type=\"matrix\" values=\"0 0 0 0 1  0 0 0 0 0  0 0 0 0 0  -0.33 -0.33 -0.33 1 \
         0\"/></filter>\
         <filter id=\"blue\"><feColorMatrix type=\"matrix\" values=\"0 0 0 0 0  0 0 0 0 0  0 0 0 0 1  -0.33 -0.33 -0.33 1 \
         0\"/></filter>\
         </defs>\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n\
         <g filter=\"url(#red)\" opacity=\"0.6\">{}</g>\n<g filter=\"url(#blue)\" opacity=\"0.6\">{}</g>\n</svg>\n",
        body(reference),
        body(fresh)
    )
}

/// The first line where two texts differ, with its number, for the terminal.
pub fn first_difference(reference: &str, fresh: &str) -> Option<(usize, String, String)> {
    let (mut a, mut b) = (reference.lines(), fresh.lines());
    for i in 1.. {
        match (a.next(), b.next()) {
            (None, None) => return None,
            (x, y) if x == y => continue,
            (x, y) => return Some((i, x.unwrap_or("<end of file>").to_string(), y.unwrap_or("<end of file>").to_string())),
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plot::compare::{Rules, compare};
    use crate::plot::plotted;
    use crate::plot::resolve::{resolve, tests as rt};

    #[test]
    fn overlay_rings_the_moved_point() {
        let spec = rt::synthetic_spec();
        let fig = resolve("syn", &spec, &rt::synthetic_tables()).unwrap();
        let reference = plotted::rows(&fig);
        let mut fresh = reference.clone();
        fresh[3].y += 0.2;
        let c = compare(&reference, &fresh, &Rules::quick());
        let o = overlay("syn", &spec, &reference, &fresh, &c.findings).unwrap();
        let moved = o.panels[0].series.iter().find(|s| s.key == "a/moved").unwrap();
        assert_eq!(moved.points, vec![Point { x: fresh[3].x, y: fresh[3].y, err: None }]);
        assert_eq!(o.panels[0].series.len(), 2 * 3 + 2);
        assert!(crate::plot::render::svg(&o).is_ok());
    }

    #[test]
    fn svg_overlay_and_first_difference() {
        let a = "<svg width=\"2\" height=\"2\">\n<line a/>\n</svg>\n";
        let b = "<svg width=\"2\" height=\"2\">\n<line b/>\n</svg>\n";
        let o = svg_overlay(a, b);
        assert!(o.contains("<line a/>") && o.contains("<line b/>") && o.ends_with("</svg>\n"));
        assert_eq!(first_difference(a, b), Some((2, "<line a/>".into(), "<line b/>".into())));
        assert_eq!(first_difference(a, a), None);
    }
}
