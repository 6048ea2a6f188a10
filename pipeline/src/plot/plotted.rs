//! The plotted data of a figure, `series,x,y,yerr`: what the figure-diff checks compare.
//!
//! Numbers are written with Rust's shortest round-trip formatting, so parsing gives back the
//! exact f64 that was drawn. `yerr` is empty for curves.

use super::resolve::Figure;

#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    pub series: String,
    pub x: f64,
    pub y: f64,
    pub yerr: Option<f64>,
}

pub const HEADER: &str = "series,x,y,yerr";

pub fn rows(fig: &Figure) -> Vec<Row> {
    fig.panels
        .iter()
        .flat_map(|p| &p.series)
        .flat_map(|s| s.points.iter().map(|q| Row { series: s.key.clone(), x: q.x, y: q.y, yerr: q.err }))
        .collect()
}

pub fn to_csv(rows: &[Row]) -> String {
    let mut out = String::from(HEADER);
    out.push('\n');
    for r in rows {
        let e = r.yerr.map(|e| format!("{e:?}")).unwrap_or_default();
        out.push_str(&format!("{},{:?},{:?},{}\n", r.series, r.x, r.y, e));
    }
    out
}

pub fn parse_csv(text: &str) -> Result<Vec<Row>, String> {
    let mut lines = text.lines().enumerate();
    match lines.next() {
        Some((_, h)) if h.trim() == HEADER => {}
        other => return Err(format!("line 1: expected header `{HEADER}`, found {:?}", other.map(|o| o.1))),
    }
    let num = |s: &str, i: usize, col: &str| s.parse::<f64>().map_err(|e| format!("line {}: {col} `{s}`: {e}", i + 1));
    lines
        .filter(|(_, l)| !l.trim().is_empty())
        .map(|(i, l)| {
            let f: Vec<&str> = l.split(',').collect();
            if f.len() != 4 {
                return Err(format!("line {}: expected 4 fields, found {}", i + 1, f.len()));
            }
            let yerr = if f[3].is_empty() { None } else { Some(num(f[3], i, "yerr")?) };
            Ok(Row { series: f[0].to_string(), x: num(f[1], i, "x")?, y: num(f[2], i, "y")?, yerr })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csv_round_trips_exactly() {
        let rows = vec![
            Row { series: "a/md:B22_0".into(), x: 0.1 + 0.2, y: 1.0 / 3.0, yerr: Some(1e-17) },
            Row { series: "a/paper:B22_0".into(), x: 0.9, y: -2.5e-300, yerr: None },
        ];
        let back = parse_csv(&to_csv(&rows)).unwrap();
        assert_eq!(back, rows);
        assert!(parse_csv("x,y\n").is_err());
        assert!(parse_csv("series,x,y,yerr\na,1,zz,\n").unwrap_err().contains("line 2"));
    }
}
