//! The `[plot]` table of a figure config (schema in the module doc of [`crate::plot`]).

use serde::Deserialize;

use super::PlotError;
use super::palette::{LineKind, MarkerKind};

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlotSpec {
    pub title: String,
    pub caption: String,
    #[serde(default)]
    pub notes: Vec<String>,
    #[serde(default)]
    pub not_reproduced: Vec<String>,
    pub size: Option<[u32; 2]>,
    #[serde(rename = "panel")]
    pub panels: Vec<PanelSpec>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum XVar {
    Alpha,
    S,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum LegendPos {
    #[default]
    UpperRight,
    UpperLeft,
    LowerLeft,
    LowerRight,
    None,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PanelSpec {
    pub x: XVar,
    pub x_label: Option<String>,
    pub y_label: String,
    pub x_range: Option<[f64; 2]>,
    pub y_range: Option<[f64; 2]>,
    #[serde(default)]
    pub log_y: bool,
    #[serde(default)]
    pub legend: LegendPos,
    pub tag: Option<String>,
    pub series: Vec<SeriesSpec>,
}

/// Palette overrides shared by every kind of series.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StyleSpec {
    pub color: Option<String>,
    pub line: Option<LineKind>,
    pub marker: Option<MarkerKind>,
    pub filled: Option<bool>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(tag = "kind", rename_all = "lowercase", deny_unknown_fields)]
pub enum SeriesSpec {
    Points {
        quantity: String,
        #[serde(default = "default_source")]
        source: String,
        alpha: Option<f64>,
        label: String,
        #[serde(default)]
        optional: bool,
        color: Option<String>,
        marker: Option<MarkerKind>,
        filled: Option<bool>,
        in_legend: Option<bool>,
        /// Draw every k-th point only (in x order, from the first): a curve of
        /// hundreds of lags as a band of overlapping markers would hide the
        /// theory behind it. The plotted table holds the points drawn.
        every: Option<usize>,
    },
    Curve {
        quantity: String,
        route: String,
        alpha: Option<f64>,
        label: String,
        #[serde(default)]
        optional: bool,
        color: Option<String>,
        line: Option<LineKind>,
        in_legend: Option<bool>,
    },
    Slope {
        rate: String,
        route: String,
        alpha: f64,
        x_span: [f64; 2],
        anchor_x: Option<f64>,
        anchor_y: Option<f64>,
        anchor_quantity: Option<String>,
        anchor_factor: Option<f64>,
        label: String,
        color: Option<String>,
        line: Option<LineKind>,
        in_legend: Option<bool>,
    },
    /// A legend entry without data, e.g. one "long dashes: modes and C unexpanded" for several curves.
    Key { label: String, color: Option<String>, line: Option<LineKind>, marker: Option<MarkerKind>, filled: Option<bool> },
}

fn default_source() -> String {
    "md".to_string()
}

impl SeriesSpec {
    pub fn label(&self) -> &str {
        match self {
            SeriesSpec::Points { label, .. }
            | SeriesSpec::Curve { label, .. }
            | SeriesSpec::Slope { label, .. }
            | SeriesSpec::Key { label, .. } => label,
        }
    }

    pub fn in_legend(&self) -> bool {
        match self {
            SeriesSpec::Points { in_legend, .. } | SeriesSpec::Curve { in_legend, .. } | SeriesSpec::Slope { in_legend, .. } => {
                in_legend.unwrap_or(true)
            }
            SeriesSpec::Key { .. } => true,
        }
    }

    pub fn alpha(&self) -> Option<f64> {
        match self {
            SeriesSpec::Points { alpha, .. } | SeriesSpec::Curve { alpha, .. } => *alpha,
            SeriesSpec::Slope { alpha, .. } => Some(*alpha),
            SeriesSpec::Key { .. } => None,
        }
    }

    /// The series' name in the plotted-data CSV, without the panel prefix.
    pub fn key(&self) -> String {
        let (what, q) = match self {
            SeriesSpec::Points { source, quantity, .. } => (source.as_str(), quantity.as_str()),
            SeriesSpec::Curve { route, quantity, .. } => (route.as_str(), quantity.as_str()),
            SeriesSpec::Slope { rate, .. } => ("slope", rate.as_str()),
            SeriesSpec::Key { label, .. } => ("key", label.as_str()),
        };
        match self.alpha() {
            Some(a) => format!("{what}:{q}@{a}"),
            None => format!("{what}:{q}"),
        }
    }
}

/// The panel prefix of series names: `a`, `b`, … in drawing order.
pub fn panel_id(index: usize) -> char {
    (b'a' + index as u8) as char
}

impl PlotSpec {
    /// Parses the `[plot]` table (already extracted from the figure config) and checks what serde
    /// cannot: counts, ranges, and the keys each kind of series needs.
    pub fn from_toml(file: &str, value: toml::Value) -> Result<Self, PlotError> {
        let err = |msg: String| PlotError::Spec { file: file.to_string(), msg };
        let spec: PlotSpec = value.try_into().map_err(|e: toml::de::Error| err(e.to_string()))?;
        spec.validate().map_err(err)?;
        Ok(spec)
    }

    /// Reads a figure config and returns its `[plot]` table; the other tables belong to the
    /// simulate/reduce/predict stages and are not looked at here.
    pub fn from_config_file(path: &std::path::Path) -> Result<Option<Self>, PlotError> {
        let file = path.display().to_string();
        let text = crate::config::read_config_text(path).map_err(|e| PlotError::io(path, e))?;
        let mut table: toml::Table =
            text.parse().map_err(|e: toml::de::Error| PlotError::Spec { file: file.clone(), msg: e.to_string() })?;
        match table.remove("plot") {
            None => Ok(None),
            Some(v) => Self::from_toml(&file, v).map(Some),
        }
    }

    // The negated comparisons (`!(a < b)`) deliberately also reject NaN: NaN must fail the checks.
    #[allow(clippy::neg_cmp_op_on_partial_ord)]
    fn validate(&self) -> Result<(), String> {
        // every text is Markdown with LaTeX that the plot can draw (`super::text`)
        let mut texts: Vec<(&str, &str)> = vec![("title", &self.title), ("caption", &self.caption)];
        texts.extend(self.notes.iter().map(|n| ("notes", n.as_str())));
        for p in &self.panels {
            texts.push(("y_label", &p.y_label));
            texts.extend(p.x_label.as_deref().map(|x| ("x_label", x)));
            texts.extend(p.tag.as_deref().map(|t| ("tag", t)));
            texts.extend(p.series.iter().map(|s| ("label", s.label())));
        }
        for (key, t) in texts {
            super::text::for_plot(t).map_err(|e| format!("{key}: {e}"))?;
        }
        if self.panels.is_empty() || self.panels.len() > 2 {
            return Err(format!("panel: {} panels given, allowed 1 or 2", self.panels.len()));
        }
        if let Some([w, h]) = self.size
            && (!(200..=4000).contains(&w) || !(150..=4000).contains(&h))
        {
            return Err(format!("size: [{w}, {h}] outside [200..4000, 150..4000] px"));
        }
        for (i, p) in self.panels.iter().enumerate() {
            let at = format!("panel[{i}]");
            for (name, r) in [("x_range", p.x_range), ("y_range", p.y_range)] {
                if let Some([lo, hi]) = r {
                    if !(lo.is_finite() && hi.is_finite() && lo < hi) {
                        return Err(format!("{at}.{name}: [{lo}, {hi}] is not an increasing finite pair"));
                    }
                    if name == "y_range" && p.log_y && lo <= 0.0 {
                        return Err(format!("{at}.y_range: log_y needs a positive range, got [{lo}, {hi}]"));
                    }
                }
            }
            if p.series.is_empty() {
                return Err(format!("{at}.series: empty; a panel needs at least one series"));
            }
            let mut keys = std::collections::BTreeSet::new();
            for (j, s) in p.series.iter().enumerate() {
                let at = format!("{at}.series[{j}]");
                match (p.x, s.alpha()) {
                    (XVar::S, None) if !matches!(s, SeriesSpec::Key { .. }) => {
                        return Err(format!("{at}.alpha: required when the panel's x = \"s\""));
                    }
                    (XVar::Alpha, Some(_)) if !matches!(s, SeriesSpec::Slope { .. }) => {
                        return Err(format!("{at}.alpha: not allowed when x = \"alpha\" (alpha is the abscissa)"));
                    }
                    _ => {}
                }
                if let Some(a) = s.alpha()
                    && !(a > 0.0 && a <= 1.0)
                {
                    return Err(format!("{at}.alpha: {a} outside (0, 1]"));
                }
                if let SeriesSpec::Points { every: Some(k), .. } = s
                    && !(1..=1000).contains(k)
                {
                    return Err(format!("{at}.every: {k} outside [1, 1000] (one point in every k is drawn)"));
                }
                if let SeriesSpec::Slope { x_span, anchor_y, anchor_quantity, anchor_factor, .. } = s {
                    if !(x_span[0] < x_span[1]) {
                        return Err(format!("{at}.x_span: [{}, {}] is not increasing", x_span[0], x_span[1]));
                    }
                    if anchor_y.is_some() == anchor_quantity.is_some() {
                        return Err(format!("{at}: give exactly one of anchor_y and anchor_quantity"));
                    }
                    if let Some(f) = anchor_factor
                        && !(*f > 0.0 && f.is_finite())
                    {
                        return Err(format!("{at}.anchor_factor: {f} must be positive"));
                    }
                }
                if let Some(c) = match s {
                    SeriesSpec::Points { color, .. }
                    | SeriesSpec::Curve { color, .. }
                    | SeriesSpec::Slope { color, .. }
                    | SeriesSpec::Key { color, .. } => color.as_deref(),
                } {
                    super::palette::parse_color(c).map_err(|e| format!("{at}.color: {e}"))?;
                }
                if !keys.insert(s.key()) {
                    return Err(format!("{at}: series {} appears twice in this panel", s.key()));
                }
            }
        }
        Ok(())
    }

    /// The canvas in px (SVG user units).
    pub fn canvas(&self) -> (u32, u32) {
        match (self.size, self.panels.len()) {
            (Some([w, h]), _) => (w, h),
            (None, 1) => (720, 540),
            (None, _) => (1280, 520),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(s: &str) -> Result<PlotSpec, PlotError> {
        let t: toml::Table = s.parse().unwrap();
        PlotSpec::from_toml("test.toml", t["plot"].clone())
    }

    const OK: &str = r#"
        [plot]
        title = "t"
        caption = "c"
        [[plot.panel]]
        x = "s"
        y_label = "B₂₂(s)/B₂₂(0)"
        log_y = true
        [[plot.panel.series]]
        kind = "points"
        quantity = "B22_s_norm"
        alpha = 0.9
        label = "MD"
        [[plot.panel.series]]
        kind = "slope"
        rate = "lambda2"
        route = "exact"
        alpha = 0.9
        x_span = [10.0, 40.0]
        anchor_quantity = "B22_s_norm"
        label = "slope"
    "#;

    #[test]
    fn parses_and_names_series() {
        let s = parse(OK).unwrap();
        assert_eq!(s.panels[0].series[0].key(), "md:B22_s_norm@0.9");
        assert_eq!(s.panels[0].series[1].key(), "slope:lambda2@0.9");
        assert_eq!(s.canvas(), (720, 540));
    }

    #[test]
    fn rejects_unknown_keys_and_bad_values() {
        let e = parse(&OK.replace("label = \"MD\"", "label = \"MD\"\nlabell = 1")).unwrap_err();
        assert!(e.to_string().contains("labell"), "{e}");
        let e = parse(&OK.replace("log_y = true", "log_y = true\ny_range = [0.0, 1.0]")).unwrap_err();
        assert!(e.to_string().contains("positive"), "{e}");
        let e = parse(&OK.replace("alpha = 0.9\n        label = \"MD\"", "label = \"MD\"")).unwrap_err();
        assert!(e.to_string().contains("alpha: required"), "{e}");
        let e = parse(&OK.replace("kind = \"points\"", "kind = \"bars\"")).unwrap_err();
        assert!(e.to_string().contains("bars"), "{e}");
        let e = parse(&OK.replace("anchor_quantity = \"B22_s_norm\"", "")).unwrap_err();
        assert!(e.to_string().contains("anchor_y"), "{e}");
    }
}
