//! One look for every figure: a quantity keeps its colour and marker wherever it appears, a theory
//! variant keeps its line style (the paper's convention: Jenkins-Richman/eps^2 solid, BGK dashed).
//!
//! Colours are the Okabe-Ito set, distinguishable with the common colour-vision deficiencies and
//! in greyscale print together with the markers and line styles.

use serde::Deserialize;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Rgb(pub u8, pub u8, pub u8);

pub const BLACK: Rgb = Rgb(0, 0, 0);
pub const ORANGE: Rgb = Rgb(230, 159, 0);
pub const SKY: Rgb = Rgb(86, 180, 233);
pub const GREEN: Rgb = Rgb(0, 158, 115);
pub const YELLOW: Rgb = Rgb(240, 228, 66);
pub const BLUE: Rgb = Rgb(0, 114, 178);
pub const VERMILLION: Rgb = Rgb(213, 94, 0);
pub const PURPLE: Rgb = Rgb(204, 121, 167);
pub const GREY: Rgb = Rgb(110, 110, 110);
/// For the figure-diff overlays only: what moved.
pub const ALERT: Rgb = Rgb(220, 0, 0);

const NAMED: [(&str, Rgb); 10] = [
    ("black", BLACK),
    ("orange", ORANGE),
    ("sky", SKY),
    ("green", GREEN),
    ("yellow", YELLOW),
    ("blue", BLUE),
    ("vermillion", VERMILLION),
    ("purple", PURPLE),
    ("grey", GREY),
    ("red", ALERT),
];

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum MarkerKind {
    Circle,
    Square,
    Triangle,
    Diamond,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum LineKind {
    Solid,
    Dashed,
    Longdash,
    Dotted,
    Dashdot,
}

impl LineKind {
    /// On/off lengths in multiples of the line width (empty: solid).
    pub fn pattern(self) -> &'static [f64] {
        match self {
            LineKind::Solid => &[],
            LineKind::Dashed => &[3.0, 2.0],
            LineKind::Longdash => &[7.0, 2.5],
            LineKind::Dotted => &[1.0, 1.6],
            LineKind::Dashdot => &[5.0, 1.8, 1.0, 1.8],
        }
    }
}

/// How one series is drawn.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Style {
    pub color: Rgb,
    /// Curves: the line; points: none.
    pub line: Option<LineKind>,
    /// Points: the marker and whether it is filled; curves: none.
    pub marker: Option<(MarkerKind, bool)>,
    /// Line width in nominal px.
    pub width: f64,
    /// Marker size relative to the standard one.
    pub size: f64,
}

/// `"blue"` or `"#0072b2"`.
pub fn parse_color(s: &str) -> Result<Rgb, String> {
    if let Some(hex) = s.strip_prefix('#') {
        let ok = hex.len() == 6 && hex.bytes().all(|b| b.is_ascii_hexdigit());
        if ok {
            let c = |i: usize| u8::from_str_radix(&hex[i..i + 2], 16).unwrap_or(0);
            return Ok(Rgb(c(0), c(2), c(4)));
        }
    }
    NAMED.iter().find(|(n, _)| *n == s).map(|(_, c)| *c).ok_or_else(|| {
        let names: Vec<_> = NAMED.iter().map(|(n, _)| *n).collect();
        format!("\"{s}\" is neither #rrggbb nor one of {}", names.join(", "))
    })
}

/// The quantity without its time/model decoration: `B22_0_bgk`, `B22_s_norm` -> `B22`.
pub fn family(quantity: &str) -> &str {
    let q = quantity.strip_suffix("_bgk").unwrap_or(quantity);
    let q = q.strip_suffix("_norm").unwrap_or(q);
    q.strip_suffix("_0").or_else(|| q.strip_suffix("_s")).unwrap_or(q)
}

/// Colour and marker of a quantity family (Fig. 2's circles, squares, triangles included).
pub fn quantity_look(quantity: &str) -> (Rgb, MarkerKind) {
    match family(quantity) {
        "B22" => (BLUE, MarkerKind::Circle),
        "B24" => (VERMILLION, MarkerKind::Circle),
        "B44" => (GREEN, MarkerKind::Square),
        "B33" => (PURPLE, MarkerKind::Triangle),
        "B34" => (ORANGE, MarkerKind::Circle),
        "B23" => (SKY, MarkerKind::Square),
        "c4" => (GREEN, MarkerKind::Diamond),
        "c2cy2" => (ORANGE, MarkerKind::Diamond),
        _ => (BLACK, MarkerKind::Circle),
    }
}

/// Line style of a theory variant: the route, and BGK moments dashed as in the paper.
pub fn route_line(route: &str, quantity: &str) -> LineKind {
    let bgk = quantity.ends_with("_bgk");
    match (route, bgk) {
        ("exact", true) => LineKind::Dashdot,
        (_, true) => LineKind::Dashed,
        ("exact", false) => LineKind::Longdash,
        ("printed", false) => LineKind::Dotted,
        _ => LineKind::Solid,
    }
}

pub fn points_style(quantity: &str, source: &str) -> Style {
    let (color, marker) = quantity_look(quantity);
    // Filled for molecular dynamics, open for any other simulation (e.g. DSMC); the `measured`
    // theory route (fed by the DSMC's velocities) open, smaller and joined by a dash-dotted line.
    let measured = source == crate::quantity::MEASURED_SOURCE;
    let line = measured.then_some(LineKind::Dashdot);
    Style { color, line, marker: Some((marker, source == "md")), width: 1.2, size: if measured { 0.7 } else { 1.0 } }
}

pub fn curve_style(quantity: &str, route: &str) -> Style {
    let (color, _) = quantity_look(quantity);
    Style { color, line: Some(route_line(route, quantity)), marker: None, width: 2.0, size: 1.0 }
}

pub fn slope_style() -> Style {
    Style { color: BLACK, line: Some(LineKind::Dashdot), marker: None, width: 1.4, size: 1.0 }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn families_share_a_look_across_figures() {
        assert_eq!(family("B22_0"), "B22");
        assert_eq!(family("B22_0_bgk"), "B22");
        assert_eq!(family("B22_s_norm"), "B22");
        assert_eq!(family("B33_s"), "B33");
        assert_eq!(family("c4_bgk"), "c4");
        assert_eq!(family("c2cy2"), "c2cy2");
        assert_eq!(quantity_look("B22_0"), quantity_look("B22_s_norm"));
        assert_eq!(curve_style("c4_bgk", "paper").line, Some(LineKind::Dashed));
        assert_eq!(curve_style("c4", "paper").line, Some(LineKind::Solid));
        assert_eq!(curve_style("B22_0", "printed").line, Some(LineKind::Dotted));
    }

    #[test]
    fn colours_parse_by_name_and_hex() {
        assert_eq!(parse_color("blue"), Ok(BLUE));
        assert_eq!(parse_color("#0072B2"), Ok(BLUE));
        assert!(parse_color("#0072B").is_err());
        assert!(parse_color("teal").unwrap_err().contains("vermillion"));
    }
}
