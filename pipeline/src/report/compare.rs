//! Simulation against theory: the pairing of rows, z-scores, and the verdict on a series.
//!
//! z = (MD − theory) / stderr(MD): the theory is a number without error, and the MD standard error
//! comes from independent trajectories (jackknife in `reduce`). A series is judged by
//! [`Comparison::score`] with the rule of [`stats::verdict`]:
//!
//! - **significance**: for one-time quantities against α (each α its own trajectories) the
//!   t-corrected chi-square of the independent points; for a two-time curve (all lags from the
//!   same trajectories, strongly correlated) Hotelling's T² at up to
//!   [`stats::verdict::MAX_CURVE_POINTS`] lags spread over the scored range, with the lag–lag
//!   covariance from the jackknife replicates that `reduce` writes next to the table;
//! - **size**: the largest |MD − theory| relative to the theory (one-time) or to the theory
//!   curve's value at s = 0 (two-time; 1 for a normalised curve), over every scored point;
//! - **verdict**: *agrees* if p ≥ [`P_RESOLVED`] (no resolved difference), *close* if resolved
//!   but the size is within the tolerance of the claim, *differs* otherwise.

use crate::table::{ReducedRow, ReplicateRow, TheoryRow};
use stats::verdict::{self, Rule, Significance};
pub use stats::verdict::{P_RESOLVED, Verdict};

/// Pointwise |z| at or above this is marked in the tables (a visual aid, not the verdict).
pub const Z_MARK: f64 = 3.0;
/// The size tolerance of a claim unless the verdict directive states another (a fraction).
pub const DEFAULT_TOLERANCE: f64 = 0.03;

/// Two grid coordinates are the same point (alpha grids are built as from + i·step).
pub fn same(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * (1.0 + a.abs().max(b.abs()))
}

/// Lagrange interpolation through the 4 grid points around `x` (3rd order: exact for cubics;
/// error ~ h⁴ f⁗/24: about 1e-5 relative for a decay rate of order 1 on the 0.1 grid in s,
/// far below the MD error bars).
/// `xs` ascending, at least 2 points; None outside [xs[0], xs[last]].
pub fn lagrange4(xs: &[f64], ys: &[f64], x: f64) -> Option<f64> {
    let n = xs.len();
    if n < 2 || n != ys.len() || x < xs[0] - 1e-12 || x > xs[n - 1] + 1e-12 {
        return None;
    }
    if let Some(i) = xs.iter().position(|&g| same(g, x)) {
        return Some(ys[i]);
    }
    let hi = xs.partition_point(|&g| g < x).clamp(1, n - 1);
    let lo = hi.saturating_sub(2).min(n.saturating_sub(4));
    let idx: Vec<usize> = (lo..(lo + 4).min(n)).collect();
    let mut sum = 0.0;
    for &i in &idx {
        let mut w = 1.0;
        for &j in &idx {
            if i != j {
                w *= (x - xs[j]) / (xs[i] - xs[j]);
            }
        }
        sum += w * ys[i];
    }
    Some(sum)
}

/// A theory curve (one route, quantity, alpha), sorted in s; or one value for a one-time quantity.
#[derive(Debug, Clone)]
pub struct Curve {
    pub s: Vec<f64>,
    pub y: Vec<f64>,
    pub one_time: Option<f64>,
}

pub fn curve(theory: &[TheoryRow], route: &str, quantity: &str, alpha: f64) -> Option<Curve> {
    let mut pts: Vec<(Option<f64>, f64)> = theory
        .iter()
        .filter(|r| r.route == route && r.quantity == quantity && same(r.alpha, alpha))
        .map(|r| (r.s, r.value))
        .collect();
    if pts.is_empty() {
        return None;
    }
    let one_time = pts.iter().find(|p| p.0.is_none()).map(|p| p.1);
    pts.retain(|p| p.0.is_some());
    pts.sort_by(|a, b| a.0.partial_cmp(&b.0).expect("finite s"));
    Some(Curve { s: pts.iter().map(|p| p.0.unwrap_or_default()).collect(), y: pts.iter().map(|p| p.1).collect(), one_time })
}

impl Curve {
    pub fn at(&self, s: Option<f64>) -> Option<f64> {
        match s {
            None => self.one_time,
            Some(s) => lagrange4(&self.s, &self.y, s),
        }
    }
}

pub fn z(md: f64, theory: f64, stderr: Option<f64>) -> Option<f64> {
    stderr.filter(|e| e.is_finite() && *e > 0.0).map(|e| (md - theory) / e)
}

#[derive(Debug, Clone)]
pub struct Point {
    pub alpha: f64,
    pub s: Option<f64>,
    pub md: f64,
    pub stderr: Option<f64>,
    pub n_traj: i64,
    pub theory: Option<f64>,
    pub z: Option<f64>,
    /// What the size of a deviation is relative to: |theory| (one-time) or |theory at s = 0| (two-time).
    pub scale: Option<f64>,
}

/// What to compare: MD `quantity` of `source` against theory `th_quantity` of `route`.
#[derive(Debug, Clone, PartialEq)]
pub struct Pairing {
    pub source: String,
    pub quantity: String,
    pub th_quantity: String,
    pub route: String,
    /// Only MD rows at this alpha (two-time panels).
    pub alpha: Option<f64>,
    /// Only MD rows with s in this closed range (two-time).
    pub s_range: Option<(f64, f64)>,
}

#[derive(Debug, Clone)]
pub struct Comparison {
    pub pairing: Pairing,
    pub points: Vec<Point>,
}

impl Comparison {
    /// Points with a z-score (theory available, MD error > 0).
    pub fn scored(&self) -> impl Iterator<Item = (&Point, f64)> {
        self.points.iter().filter_map(|p| p.z.map(|z| (p, z)))
    }
    /// Points without theory (outside the theory grid) or without an error bar.
    pub fn unscored(&self) -> usize {
        self.points.len() - self.scored().count()
    }
    pub fn worst(&self) -> Option<(&Point, f64)> {
        self.scored().max_by(|a, b| a.1.abs().partial_cmp(&b.1.abs()).expect("finite z"))
    }
}

/// Where a point lies: its α and, for a two-time point, its s.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct At {
    pub alpha: f64,
    pub s: Option<f64>,
}

/// The verdict on a series, with the numbers it rests on.
#[derive(Debug, Clone, PartialEq)]
pub struct Score {
    pub significance: Significance,
    pub verdict: Verdict,
    pub tolerance: f64,
    /// Largest |MD − theory| / scale over the scored points, and where.
    pub size: f64,
    pub size_at: At,
    /// Largest |z| over the scored points, and where.
    pub worst_z: f64,
    pub worst_at: At,
    /// Points with a theory value, an error bar and a scale.
    pub scored: usize,
    /// The s of the lags in the chi-square (two-time curves; empty for one-time series).
    pub lags: Vec<f64>,
}

impl Score {
    pub fn two_time(&self) -> bool {
        self.size_at.s.is_some()
    }
}

/// The replicate matrix `[group][lag]` of the curve `(source, quantity, alpha)` at the lags `s`,
/// checked against the table: as many groups as trajectories, and the jackknife stderr of every
/// lag equal to the table's (a replicate file from another run fails here).
// `!(|a - b| <= tol)` deliberately also rejects NaN (e.g. a missing stderr): NaN must fail the check.
#[allow(clippy::neg_cmp_op_on_partial_ord)]
fn curve_replicates(reps: &[ReplicateRow], p: &Pairing, alpha: f64, pts: &[&Point]) -> Result<Vec<Vec<f64>>, String> {
    let groups = pts[0].n_traj as usize;
    let mut m = vec![vec![f64::NAN; pts.len()]; groups];
    let mut filled = 0usize;
    for r in reps.iter().filter(|r| r.source == p.source && r.quantity == p.quantity && same(r.alpha, alpha)) {
        let Some(j) = pts.iter().position(|pt| pt.s.is_some_and(|s| same(s, r.s))) else { continue };
        let g = usize::try_from(r.group).ok().filter(|&g| g < groups).ok_or_else(|| {
            format!(
                "jackknife table: group {} of {} at α = {alpha}, but the table has {groups} trajectories",
                r.group, p.quantity
            )
        })?;
        if m[g][j].is_nan() {
            filled += 1;
        }
        m[g][j] = r.value;
    }
    if filled != groups * pts.len() {
        return Err(format!(
            "jackknife table: {filled} of the {} replicates of {} at α = {alpha} (stale or foreign file: rerun `reduce`)",
            groups * pts.len(),
            p.quantity
        ));
    }
    let cov = verdict::jackknife_covariance(&m).map_err(|e| e.to_string())?;
    for (j, pt) in pts.iter().enumerate() {
        let (a, b) = (cov[(j, j)].sqrt(), pt.stderr.unwrap_or(f64::NAN));
        if !((a - b).abs() <= 1e-8 * b.abs().max(1e-300)) {
            return Err(format!(
                "jackknife table: {} at α = {alpha}, s = {:?}: replicates give stderr {a}, the table {b} (stale or foreign \
                file: rerun `reduce`)",
                p.quantity, pt.s
            ));
        }
    }
    Ok(m)
}

impl Comparison {
    /// The verdict on the series (None if no point can be scored). Two-time series need the
    /// jackknife replicates of their table.
    pub fn score(&self, replicates: Option<&[ReplicateRow]>, tolerance: f64) -> Result<Option<Score>, String> {
        let pts: Vec<&Point> =
            self.points.iter().filter(|p| p.z.is_some() && p.scale.is_some_and(|s| s > 0.0) && p.n_traj >= 2).collect();
        if pts.is_empty() {
            return Ok(None);
        }
        let dev = |p: &Point| p.md - p.theory.expect("scored");
        let (i_size, size) = verdict::largest_relative(
            &pts.iter().map(|p| dev(p)).collect::<Vec<_>>(),
            &pts.iter().map(|p| p.scale.expect("scored")).collect::<Vec<_>>(),
        )
        .ok_or("no finite deviation")?;
        let (i_z, worst_z) = pts
            .iter()
            .enumerate()
            .map(|(i, p)| (i, p.z.expect("scored").abs()))
            .max_by(|a, b| a.1.total_cmp(&b.1))
            .expect("non-empty");
        let at = |p: &Point| At { alpha: p.alpha, s: p.s };
        let two_time = pts[0].s.is_some();
        let (significance, lags) = if two_time {
            let alpha = pts[0].alpha;
            if pts.iter().any(|p| !same(p.alpha, alpha) || p.s.is_none() || p.n_traj != pts[0].n_traj) {
                return Err(format!(
                    "{}: a two-time series must be one curve (one α, one set of trajectories)",
                    self.pairing.quantity
                ));
            }
            let reps =
                replicates.ok_or_else(|| format!("{}: no jackknife table for the two-time series", self.pairing.quantity))?;
            let groups = pts[0].n_traj as usize;
            let idx = verdict::spread_indices(pts.len(), verdict::max_curve_points(groups));
            let chosen: Vec<&Point> = idx.iter().map(|&i| pts[i]).collect();
            let m = curve_replicates(reps, &self.pairing, alpha, &chosen)?;
            let cov = verdict::jackknife_covariance(&m).map_err(|e| e.to_string())?;
            let d: Vec<f64> = chosen.iter().map(|p| dev(p)).collect();
            let sig = verdict::hotelling(&d, &cov, groups).map_err(|e| format!("{}: {e}", self.pairing.quantity))?;
            (sig, chosen.iter().map(|p| p.s.expect("two-time")).collect())
        } else {
            let z: Vec<f64> = pts.iter().map(|p| p.z.expect("scored")).collect();
            let g: Vec<usize> = pts.iter().map(|p| p.n_traj as usize).collect();
            (verdict::independent_points(&z, &g).map_err(|e| e.to_string())?, Vec::new())
        };
        let verdict = Rule::with_tolerance(tolerance).decide(significance.p_value, size);
        Ok(Some(Score {
            significance,
            verdict,
            tolerance,
            size,
            size_at: at(pts[i_size]),
            worst_z,
            worst_at: at(pts[i_z]),
            scored: pts.len(),
            lags,
        }))
    }

    /// For a one-time series, the verdict at each α alone (a claim that holds at some α and not
    /// at others holds in part).
    pub fn point_verdicts(&self, tolerance: f64) -> Vec<(f64, Verdict)> {
        self.points
            .iter()
            .filter(|p| p.s.is_none() && p.scale.is_some_and(|s| s > 0.0) && p.n_traj >= 2)
            .filter_map(|p| {
                let z = p.z?;
                let sig = verdict::independent_points(&[z], &[p.n_traj as usize]).ok()?;
                let size = ((p.md - p.theory?) / p.scale?).abs();
                Some((p.alpha, Rule::with_tolerance(tolerance).decide(sig.p_value, size)))
            })
            .collect()
    }
}

/// What a claim of the paper comes to against the verdicts.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Outcome {
    Holds,
    InPart,
    Fails,
}

impl Outcome {
    pub fn name(self) -> &'static str {
        match self {
            Outcome::Holds => "holds",
            Outcome::InPart => "holds in part",
            Outcome::Fails => "fails",
        }
    }
    pub fn class(self) -> &'static str {
        match self {
            Outcome::Holds => "claim-ok",
            Outcome::InPart => "claim-part",
            Outcome::Fails => "claim-no",
        }
    }
}

/// A claim that the theory *agrees* holds if the series agrees or is close, holds in part if it
/// does so at some α alone (`points`, one-time series), and fails otherwise. A claim that it
/// *deviates* holds if the series differs, holds in part if it is close, and fails if it agrees.
pub fn claim_outcome(claims_agreement: bool, series: Verdict, points: &[(f64, Verdict)]) -> Outcome {
    let ok = |v: Verdict| matches!(v, Verdict::Agrees | Verdict::Close);
    match (claims_agreement, series) {
        (true, v) if ok(v) => Outcome::Holds,
        (true, _) if points.iter().any(|p| ok(p.1)) => Outcome::InPart,
        (true, _) => Outcome::Fails,
        (false, Verdict::Differs) => Outcome::Holds,
        (false, Verdict::Close) => Outcome::InPart,
        (false, Verdict::Agrees) => Outcome::Fails,
    }
}

/// Two simulation series of one quantity against each other (MD against DSMC) at every α both
/// have: z = (a − b)/(se_a² + se_b²)^½ with min(n_a, n_b) trajectories, sizes relative to b.
pub fn compare_sources(reduced: &[ReducedRow], quantity: &str, a: &str, b: &str) -> Comparison {
    let rows = |src: &str| {
        let mut v: Vec<&ReducedRow> =
            reduced.iter().filter(|r| r.source == src && r.quantity == quantity && r.s.is_none()).collect();
        v.sort_by(|x, y| x.alpha.total_cmp(&y.alpha));
        v
    };
    let bs = rows(b);
    let points = rows(a)
        .into_iter()
        .filter_map(|ra| {
            let rb = bs.iter().find(|rb| same(rb.alpha, ra.alpha))?;
            let se = match (ra.stderr, rb.stderr) {
                (Some(x), Some(y)) => Some((x * x + y * y).sqrt()),
                _ => None,
            };
            Some(Point {
                alpha: ra.alpha,
                s: None,
                md: ra.value,
                stderr: se,
                n_traj: ra.n_traj.min(rb.n_traj),
                theory: Some(rb.value),
                z: z(ra.value, rb.value, se),
                scale: Some(rb.value.abs()),
            })
        })
        .collect();
    let pairing = Pairing {
        source: a.into(),
        quantity: quantity.into(),
        th_quantity: quantity.into(),
        route: b.into(),
        alpha: None,
        s_range: None,
    };
    Comparison { pairing, points }
}

pub fn compare(reduced: &[ReducedRow], theory: &[TheoryRow], pairing: &Pairing) -> Comparison {
    let mut md: Vec<&ReducedRow> = reduced
        .iter()
        .filter(|r| r.source == pairing.source && r.quantity == pairing.quantity)
        .filter(|r| pairing.alpha.is_none_or(|a| same(a, r.alpha)))
        .filter(|r| match (pairing.s_range, r.s) {
            (Some((lo, hi)), Some(s)) => s >= lo - 1e-12 && s <= hi + 1e-12,
            _ => true,
        })
        .collect();
    md.sort_by(|a, b| {
        (a.alpha, a.s.unwrap_or(f64::NEG_INFINITY)).partial_cmp(&(b.alpha, b.s.unwrap_or(f64::NEG_INFINITY))).expect("finite")
    });
    let mut curves: Vec<(f64, Option<Curve>)> = Vec::new();
    let points = md
        .into_iter()
        .map(|r| {
            let c = match curves.iter().position(|(a, _)| same(*a, r.alpha)) {
                Some(i) => &curves[i].1,
                None => {
                    curves.push((r.alpha, curve(theory, &pairing.route, &pairing.th_quantity, r.alpha)));
                    &curves.last().expect("pushed").1
                }
            };
            let th = c.as_ref().and_then(|c| c.at(r.s));
            let scale = match r.s {
                None => th.map(f64::abs),
                Some(_) => c.as_ref().and_then(|c| c.at(Some(0.0))).map(f64::abs),
            };
            Point {
                alpha: r.alpha,
                s: r.s,
                md: r.value,
                stderr: r.stderr,
                n_traj: r.n_traj,
                theory: th,
                z: th.and_then(|t| z(r.value, t, r.stderr)),
                scale,
            }
        })
        .collect();
    Comparison { pairing: pairing.clone(), points }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lagrange4_is_exact_for_cubics_and_accurate_for_exponentials() {
        let xs: Vec<f64> = (0..=20).map(|i| i as f64 * 0.1).collect();
        let cubic = |x: f64| 1.0 - 2.0 * x + 0.5 * x * x - 0.3 * x * x * x;
        let ys: Vec<f64> = xs.iter().map(|&x| cubic(x)).collect();
        for &x in &[0.0, 0.03, 0.55, 1.234, 1.97, 2.0] {
            assert!((lagrange4(&xs, &ys, x).unwrap() - cubic(x)).abs() < 1e-12, "{x}");
        }
        let ye: Vec<f64> = xs.iter().map(|&x| (-1.3 * x).exp()).collect();
        for &x in &[0.05, 0.777, 1.95] {
            let rel = lagrange4(&xs, &ye, x).unwrap() / (-1.3 * x).exp() - 1.0;
            assert!(rel.abs() < 2e-5, "{x}: {rel}");
        }
        assert_eq!(lagrange4(&xs, &ys, 2.1), None);
        assert_eq!(lagrange4(&xs, &ys, -0.01), None);
        // a grid point is returned as tabulated, not re-interpolated
        assert_eq!(lagrange4(&xs, &ys, xs[7]), Some(ys[7]));
    }

    fn md(alpha: f64, s: Option<f64>, v: f64, e: f64) -> ReducedRow {
        ReducedRow { source: "md".into(), alpha, quantity: "q".into(), s, value: v, stderr: Some(e), n_traj: 10 }
    }
    fn th(alpha: f64, s: Option<f64>, v: f64) -> TheoryRow {
        TheoryRow { route: "paper".into(), alpha, quantity: "q".into(), s, value: v }
    }

    #[test]
    fn compare_pairs_rows_and_scores() {
        // theory on a grid built by accumulation (0.55 + 10·0.005 != 0.6 exactly)
        let grid: Vec<f64> = (0..=20).map(|i| 0.55 + i as f64 * 0.005).collect();
        let theory: Vec<TheoryRow> = grid.iter().map(|&a| th(a, None, 2.0 * a)).collect();
        let reduced = vec![md(0.6, None, 1.2 + 0.02, 0.01), md(0.65, None, 1.3 - 0.05, 0.01), md(0.9, None, 1.0, 0.1)];
        let p = Pairing {
            source: "md".into(),
            quantity: "q".into(),
            th_quantity: "q".into(),
            route: "paper".into(),
            alpha: None,
            s_range: None,
        };
        let c = compare(&reduced, &theory, &p);
        assert_eq!(c.points.len(), 3);
        assert!((c.points[0].z.unwrap() - 2.0).abs() < 1e-9);
        assert!((c.points[1].z.unwrap() + 5.0).abs() < 1e-9);
        assert!(c.points[2].theory.is_none(), "0.9 is outside the theory grid");
        assert_eq!(c.unscored(), 1);
        assert!((c.worst().unwrap().1 + 5.0).abs() < 1e-9);
        let sc = c.score(None, 0.03).unwrap().unwrap();
        assert_eq!(sc.scored, 2);
        assert!(sc.significance.resolved(), "z = 2 and -5: p = {}", sc.significance.p_value);
        // sizes 0.02/1.2 and 0.05/1.3: the largest is 3.8 % at 0.65 (> 3 %)
        assert!((sc.size - 0.05 / 1.3).abs() < 1e-9 && same(sc.size_at.alpha, 0.65));
        assert_eq!(sc.verdict, Verdict::Differs);
        assert_eq!(c.score(None, 0.05).unwrap().unwrap().verdict, Verdict::Close);
        let pv = c.point_verdicts(0.05);
        assert_eq!(pv.len(), 2);
        assert_eq!((pv[0].1, pv[1].1), (Verdict::Agrees, Verdict::Close));
    }

    /// A two-time curve from `g` groups with replicates built so that their jackknife stderr is `e`.
    fn curve_with_replicates(g: usize, e: f64, offset: f64) -> (Vec<ReducedRow>, Vec<ReplicateRow>, Vec<TheoryRow>) {
        let lags: Vec<f64> = (0..=40).map(|i| i as f64 * 0.5).collect();
        let theory: Vec<TheoryRow> = lags.iter().map(|&s| th(0.8, Some(s), (-0.3 * s).exp())).collect();
        let mut reduced = Vec::new();
        let mut reps = Vec::new();
        // replicate k of lag j: value + a pseudo-random deviation, centred and scaled so that the
        // jackknife stderr of every lag is exactly e
        let gf = g as f64;
        for (j, &s) in lags.iter().enumerate() {
            let v = (-0.3 * s).exp() + if s < 3.0 { offset } else { 0.0 };
            let mut r = md(0.8, Some(s), v, e);
            r.n_traj = g as i64;
            reduced.push(r);
            let u: Vec<f64> = (0..g).map(|k| ((k * 7919 + j * 104729 + k * j * 31) % 1000) as f64 / 500.0 - 1.0).collect();
            let mean = u.iter().sum::<f64>() / gf;
            let ss: f64 = u.iter().map(|x| (x - mean).powi(2)).sum::<f64>() * (gf - 1.0) / gf;
            for (k, x) in u.iter().enumerate() {
                let value = v + (x - mean) * e / ss.sqrt();
                reps.push(ReplicateRow { source: "md".into(), alpha: 0.8, quantity: "q".into(), s, group: k as i64, value });
            }
        }
        (reduced, reps, theory)
    }

    #[test]
    fn claims_and_sources() {
        use Verdict::*;
        assert_eq!(claim_outcome(true, Close, &[]), Outcome::Holds);
        assert_eq!(claim_outcome(true, Differs, &[(0.9, Agrees), (0.6, Differs)]), Outcome::InPart);
        assert_eq!(claim_outcome(true, Differs, &[(0.6, Differs)]), Outcome::Fails);
        assert_eq!(claim_outcome(false, Differs, &[]), Outcome::Holds);
        assert_eq!(claim_outcome(false, Close, &[]), Outcome::InPart);
        assert_eq!(claim_outcome(false, Agrees, &[(0.6, Differs)]), Outcome::Fails);
        let mut red = vec![md(0.6, None, 1.0, 0.03), md(0.8, None, 2.0, 0.03)];
        red.push(ReducedRow { source: "dsmc".into(), ..md(0.6, None, 1.1, 0.04) });
        let c = compare_sources(&red, "q", "md", "dsmc");
        assert_eq!(c.points.len(), 1, "only the alphas both sources have");
        assert!((c.points[0].z.unwrap() + 0.1 / 0.05).abs() < 1e-12);
        assert!((c.score(None, 0.03).unwrap().unwrap().size - 0.1 / 1.1).abs() < 1e-12);
    }

    #[test]
    fn two_time_scores_use_the_replicates_and_reject_a_stale_file() {
        let p = Pairing {
            source: "md".into(),
            quantity: "q".into(),
            th_quantity: "q".into(),
            route: "paper".into(),
            alpha: Some(0.8),
            s_range: Some((0.5, 20.0)),
        };
        let (reduced, reps, theory) = curve_with_replicates(100, 0.01, 0.0);
        let c = compare(&reduced, &theory, &p);
        assert!(c.score(None, 0.03).is_err(), "a curve needs its replicates");
        let sc = c.score(Some(&reps), 0.03).unwrap().unwrap();
        assert_eq!(sc.lags.len(), 24.min(c.points.len()));
        assert!(matches!(sc.significance.method, verdict::Method::Hotelling { groups: 100 }));
        assert!(sc.size < 1e-9 && sc.verdict == Verdict::Agrees, "{sc:?}");
        // an offset of 5 stderr below s = 3: resolved, and 0.05 of the curve's initial value
        let (reduced, reps, theory) = curve_with_replicates(100, 0.01, 0.05);
        let sc = compare(&reduced, &theory, &p).score(Some(&reps), 0.03).unwrap().unwrap();
        assert!(sc.significance.resolved() && (sc.size - 0.05).abs() < 1e-9, "{sc:?}");
        assert_eq!(sc.verdict, Verdict::Differs);
        // replicates of another run (other stderr), or too few of them, are refused
        let (_, other, _) = curve_with_replicates(100, 0.02, 0.05);
        let e = compare(&reduced, &theory, &p).score(Some(&other), 0.03).unwrap_err();
        assert!(e.contains("stale or foreign"), "{e}");
        let e = compare(&reduced, &theory, &p).score(Some(&reps[..reps.len() / 2]), 0.03).unwrap_err();
        assert!(e.contains("stale or foreign"), "{e}");
    }

    #[test]
    fn two_time_points_are_interpolated_and_filtered() {
        let theory: Vec<TheoryRow> = (0..=30).map(|i| th(0.8, Some(i as f64 * 0.1), (-(i as f64) * 0.1).exp())).collect();
        let reduced = vec![
            md(0.8, Some(0.0), 1.0, 0.0),
            md(0.8, Some(0.333), (-0.333f64).exp(), 0.01),
            md(0.8, Some(3.5), 0.03, 0.01),
            md(0.9, Some(0.333), 0.5, 0.01),
        ];
        let p = Pairing {
            source: "md".into(),
            quantity: "q".into(),
            th_quantity: "q".into(),
            route: "paper".into(),
            alpha: Some(0.8),
            s_range: None,
        };
        let c = compare(&reduced, &theory, &p);
        assert_eq!(c.points.len(), 3);
        assert!(c.points[0].z.is_none(), "zero error bar at s = 0");
        assert!(c.points[1].z.unwrap().abs() < 1e-3);
        assert!(c.points[2].theory.is_none(), "beyond the theory grid");
        let p2 = Pairing { s_range: Some((0.2, 1.0)), ..p };
        assert_eq!(compare(&reduced, &theory, &p2).points.len(), 1);
    }
}
