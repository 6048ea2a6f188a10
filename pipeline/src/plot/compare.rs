//! The figure-diff rules: a fresh figure's plotted data against its committed reference.
//!
//! Series are matched by name and points by position (both files are sorted by x).
//! - Theory curves (rows without `yerr`) must agree to `curve_rtol` (default 1e-9) relative to
//!   max(|y|, 1e-3 × the series' largest |y|); the floor keeps values that cross zero (B₂₃ at
//!   α → 1) from demanding an absolute 1e-18.
//! - Simulation points (rows with `yerr`): in the `quick` profile, which is deterministic, value
//!   and error bar must be identical ([`PointRule::Exact`]) or agree to a stated relative
//!   tolerance ([`PointRule::Relative`]); against a fresh `paper` run they must agree within
//!   `z_max` combined standard errors, z = |y − y_ref| / sqrt(σ² + σ_ref²) ([`PointRule::ZScore`]).
//! - Abscissae must agree to 1e-12 relative; a series that appears, disappears or changes its
//!   number of points is a finding too.

use std::fmt;

use super::plotted::Row;

#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PointRule {
    Exact,
    Relative(f64),
    ZScore(f64),
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rules {
    pub curve_rtol: f64,
    pub point: PointRule,
}

pub const CURVE_RTOL: f64 = 1e-9;
pub const Z_MAX: f64 = 4.0;
const X_RTOL: f64 = 1e-12;

impl Rules {
    pub fn quick() -> Self {
        Rules { curve_rtol: CURVE_RTOL, point: PointRule::Exact }
    }
    pub fn paper() -> Self {
        Rules { curve_rtol: CURVE_RTOL, point: PointRule::ZScore(Z_MAX) }
    }
}

/// How far a point moved, in the unit of the rule that judged it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Measure {
    /// Relative difference.
    Rel(f64),
    /// Difference in combined standard errors.
    Z(f64),
}

impl Measure {
    pub fn value(self) -> f64 {
        match self {
            Measure::Rel(v) | Measure::Z(v) => v,
        }
    }
}

impl fmt::Display for Measure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Measure::Rel(v) => write!(f, "rel {v:.3e}"),
            Measure::Z(v) => write!(f, "z {v:.2}"),
        }
    }
}

#[derive(Debug, Clone, PartialEq)]
pub enum Finding {
    MissingSeries {
        series: String,
    },
    NewSeries {
        series: String,
    },
    Length {
        series: String,
        reference: usize,
        fresh: usize,
    },
    XMoved {
        series: String,
        index: usize,
        reference: f64,
        fresh: f64,
    },
    Moved {
        series: String,
        index: usize,
        x: f64,
        reference: (f64, Option<f64>),
        fresh: (f64, Option<f64>),
        measure: Measure,
        limit: f64,
    },
}

impl Finding {
    pub fn series(&self) -> &str {
        match self {
            Finding::MissingSeries { series }
            | Finding::NewSeries { series }
            | Finding::Length { series, .. }
            | Finding::XMoved { series, .. }
            | Finding::Moved { series, .. } => series,
        }
    }
}

fn pm(v: (f64, Option<f64>)) -> String {
    match v.1 {
        Some(e) => format!("{:.6e} ± {:.2e}", v.0, e),
        None => format!("{:.12e}", v.0),
    }
}

impl fmt::Display for Finding {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Finding::MissingSeries { series } => write!(f, "{series}: in the reference, missing from the fresh figure"),
            Finding::NewSeries { series } => write!(f, "{series}: new, not in the reference"),
            Finding::Length { series, reference, fresh } => {
                write!(f, "{series}: {fresh} points, the reference has {reference}")
            }
            Finding::XMoved { series, index, reference, fresh } => {
                write!(f, "{series} point {index}: x = {fresh:?}, the reference has x = {reference:?}")
            }
            Finding::Moved { series, index, x, reference, fresh, measure, limit } => write!(
                f,
                "{series} point {index} at x = {x}: {} -> {} (Δ = {:+.3e}, {measure} > {limit:e})",
                pm(*reference),
                pm(*fresh),
                fresh.0 - reference.0
            ),
        }
    }
}

/// The worst agreement found in one series, for the summary printed on success too.
#[derive(Debug, Clone, PartialEq)]
pub struct Worst {
    pub series: String,
    pub points: usize,
    pub measure: Measure,
}

#[derive(Debug, Clone, Default, PartialEq)]
pub struct Comparison {
    pub findings: Vec<Finding>,
    pub worst: Vec<Worst>,
}

impl Comparison {
    pub fn passed(&self) -> bool {
        self.findings.is_empty()
    }
}

fn group(rows: &[Row]) -> Vec<(String, Vec<&Row>)> {
    let mut out: Vec<(String, Vec<&Row>)> = Vec::new();
    for r in rows {
        match out.iter_mut().find(|g| g.0 == r.series) {
            Some(g) => g.1.push(r),
            None => out.push((r.series.clone(), vec![r])),
        }
    }
    out
}

fn rel(a: f64, b: f64, floor: f64) -> f64 {
    if a.to_bits() == b.to_bits() {
        return 0.0;
    }
    (a - b).abs() / a.abs().max(b.abs()).max(floor)
}

// `!(v <= limit)` deliberately also reports NaN as moved: NaN must fail the check.
#[allow(clippy::neg_cmp_op_on_partial_ord)]
pub fn compare(reference: &[Row], fresh: &[Row], rules: &Rules) -> Comparison {
    let (r, n) = (group(reference), group(fresh));
    let mut c = Comparison::default();
    for (name, rrows) in &r {
        let Some((_, nrows)) = n.iter().find(|g| &g.0 == name) else {
            c.findings.push(Finding::MissingSeries { series: name.clone() });
            continue;
        };
        if rrows.len() != nrows.len() {
            c.findings.push(Finding::Length { series: name.clone(), reference: rrows.len(), fresh: nrows.len() });
            continue;
        }
        let is_points = rrows.iter().any(|q| q.yerr.is_some());
        let scale = rrows.iter().map(|q| q.y.abs()).fold(0.0, f64::max);
        let mut worst = match (is_points, rules.point) {
            (true, PointRule::ZScore(_)) => Measure::Z(0.0),
            _ => Measure::Rel(0.0),
        };
        for (i, (a, b)) in rrows.iter().zip(nrows).enumerate() {
            if (a.x - b.x).abs() > X_RTOL * a.x.abs().max(1.0) {
                c.findings.push(Finding::XMoved { series: name.clone(), index: i, reference: a.x, fresh: b.x });
                continue;
            }
            let (measure, limit) = if !is_points {
                (Measure::Rel(rel(a.y, b.y, 1e-3 * scale)), rules.curve_rtol)
            } else {
                let (ea, eb) = (a.yerr.unwrap_or(0.0), b.yerr.unwrap_or(0.0));
                match rules.point {
                    PointRule::Exact => {
                        let same = a.y.to_bits() == b.y.to_bits() && ea.to_bits() == eb.to_bits();
                        (
                            Measure::Rel(if same {
                                0.0
                            } else {
                                rel(a.y, b.y, 0.0).max(rel(ea, eb, 0.0)).max(f64::MIN_POSITIVE)
                            }),
                            0.0,
                        )
                    }
                    PointRule::Relative(t) => (Measure::Rel(rel(a.y, b.y, 0.0).max(rel(ea, eb, 0.0))), t),
                    PointRule::ZScore(z) => {
                        let s = (ea * ea + eb * eb).sqrt();
                        let d = (a.y - b.y).abs();
                        let zz = if d == 0.0 {
                            0.0
                        } else if s > 0.0 {
                            d / s
                        } else {
                            f64::INFINITY
                        };
                        (Measure::Z(zz), z)
                    }
                }
            };
            let v = measure.value();
            if !(v <= limit) {
                c.findings.push(Finding::Moved {
                    series: name.clone(),
                    index: i,
                    x: a.x,
                    reference: (a.y, a.yerr),
                    fresh: (b.y, b.yerr),
                    measure,
                    limit,
                });
            }
            if v > worst.value() || v.is_nan() {
                worst = measure;
            }
        }
        c.worst.push(Worst { series: name.clone(), points: rrows.len(), measure: worst });
    }
    for (name, _) in &n {
        if !r.iter().any(|g| &g.0 == name) {
            c.findings.push(Finding::NewSeries { series: name.clone() });
        }
    }
    c
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rows() -> Vec<Row> {
        let mut v = Vec::new();
        for i in 0..5 {
            let x = 0.6 + 0.1 * i as f64;
            v.push(Row { series: "a/md:B22_0".into(), x, y: 1.0 + x, yerr: Some(0.01) });
            v.push(Row { series: "a/paper:B22_0".into(), x, y: 1.0 + 0.9 * x, yerr: None });
        }
        v
    }

    #[test]
    fn identical_passes_under_every_rule() {
        for rules in [Rules::quick(), Rules::paper(), Rules { curve_rtol: 0.0, point: PointRule::Relative(0.0) }] {
            let c = compare(&rows(), &rows(), &rules);
            assert!(c.passed(), "{:?}", c.findings);
            assert_eq!(c.worst.len(), 2);
        }
    }

    #[test]
    fn a_moved_point_is_reported_with_series_index_and_size() {
        let mut fresh = rows();
        fresh[4].y += 0.07; // point 2 of the md series: z = 0.07 / (0.01 √2) = 4.95
        let c = compare(&rows(), &fresh, &Rules::paper());
        assert_eq!(c.findings.len(), 1);
        let msg = c.findings[0].to_string();
        assert!(msg.contains("a/md:B22_0 point 2") && msg.contains("+7.000e-2") && msg.contains("z 4.95"), "{msg}");
        // The same move passes a threshold above it and is then the series' worst.
        let c = compare(&rows(), &fresh, &Rules { curve_rtol: CURVE_RTOL, point: PointRule::ZScore(5.0) });
        assert!(c.passed());
        assert!(matches!(c.worst[0].measure, Measure::Z(z) if (z - 0.07 / (0.01 * 2f64.sqrt())).abs() < 1e-9));
        // The quick profile demands exact equality, even of the error bar.
        let mut fresh = rows();
        fresh[0].yerr = Some(0.010000000000000002);
        let c = compare(&rows(), &fresh, &Rules::quick());
        assert_eq!(c.findings.len(), 1, "{:?}", c.findings);
    }

    #[test]
    fn curve_tolerance_edges() {
        let mut fresh = rows();
        let y = fresh[1].y;
        fresh[1].y = y * (1.0 + 0.9e-9);
        assert!(compare(&rows(), &fresh, &Rules::quick()).passed());
        fresh[1].y = y * (1.0 + 1.1e-9);
        let c = compare(&rows(), &fresh, &Rules::quick());
        assert_eq!(c.findings.len(), 1);
        assert!(c.findings[0].to_string().contains("a/paper:B22_0 point 0"));
    }

    #[test]
    fn near_zero_curves_use_the_series_scale_floor() {
        let reference = vec![
            Row { series: "b/paper:B23_0".into(), x: 0.9, y: -0.2, yerr: None },
            Row { series: "b/paper:B23_0".into(), x: 1.0, y: 0.0, yerr: None },
        ];
        let mut fresh = reference.clone();
        fresh[1].y = 1e-17; // round-off at the elastic limit: passes
        assert!(compare(&reference, &fresh, &Rules::quick()).passed());
        fresh[1].y = 1e-12; // 5e-9 of 1e-3 × 0.2: fails
        assert!(!compare(&reference, &fresh, &Rules::quick()).passed());
    }

    #[test]
    fn structural_changes_are_findings() {
        let mut fresh = rows();
        fresh.retain(|r| !(r.series == "a/paper:B22_0" && r.x > 0.95));
        fresh.push(Row { series: "a/exact:B22_0".into(), x: 0.9, y: 1.0, yerr: None });
        fresh[0].x = 0.61;
        let c = compare(&rows(), &fresh, &Rules::quick());
        let kinds: Vec<String> = c.findings.iter().map(|f| f.to_string()).collect();
        assert!(kinds.iter().any(|k| k.contains("a/md:B22_0 point 0: x = 0.61")), "{kinds:?}");
        assert!(kinds.iter().any(|k| k.contains("a/paper:B22_0: 4 points, the reference has 5")), "{kinds:?}");
        assert!(kinds.iter().any(|k| k.contains("a/exact:B22_0: new")), "{kinds:?}");
        let c = compare(&rows(), &[], &Rules::quick());
        assert_eq!(c.findings.len(), 2);
    }
}
